"""Many rollouts at once: N rollouts plus their backward passes of a small scene (a cube of
resolution 3 sliding on the ground with friction, 20 steps), in a Python loop of
Simulator.rollout and Rollout.backward versus one diffipc.rollout_many and one
diffipc.backward_many, in one process; then (unless --no-ray) the same work as a
diffipc.distributed.sweep on a local Ray cluster, with Ray's start-up time and the round trip
of an empty task. Each figure is the median of --repeats runs (wall clock, time.perf_counter; loop and
batched alternated);
the speed-up is loop / batched. Results are checked equal to the loop's, bit for bit.

    python python/benchmarks/batch.py [--sims 8] [--steps 20] [--repeats 3] [--no-ray]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import diffipc
from diffipc import distributed
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh


def make_sim(param):
    """Cube of resolution 3 (64 vertices), 10 cm, pushed along x at 1 m/s on the ground."""
    mu, youngs_modulus = param
    mesh = TetrahedralMesh.create_cube(3, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(ground_height=-0.0504, friction_mu=mu, barrier_stiffness=100.0)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus, 0.4), solver)
    sim.velocities = np.tile([1.0, 0.0, 0.0], (mesh.num_vertices, 1))
    return sim


def loss(rollout):
    offset = rollout.positions[-1].mean(axis=0) - [0.05, 0.0, 0.0]
    dx = np.zeros_like(rollout.positions)
    dx[-1] = 2 * offset / rollout.positions.shape[1]
    return float(offset @ offset), dx


def median_time(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sims", type=int, default=8)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-ray", action="store_true")
    args = parser.parse_args()
    params = [(0.05 + 0.4 * k / max(args.sims - 1, 1), 1e5 * (1 + k)) for k in range(args.sims)]

    def loop():
        out = []
        for p in params:
            rollout = make_sim(p).rollout(args.steps, progress=False)
            out.append((rollout, rollout.backward(loss(rollout)[1])))
        return out

    def batched():
        rollouts = diffipc.rollout_many([make_sim(p) for p in params], args.steps, progress=False)
        return list(zip(rollouts, diffipc.backward_many(rollouts, [loss(r)[1] for r in rollouts])))

    threads = os.environ.get("RAYON_NUM_THREADS", f"{os.cpu_count()} (all cores)")
    print(f"{args.sims} rollouts of {args.steps} steps + backward, cube of {make_sim(params[0]).mesh.num_vertices} "
          f"vertices; rayon threads {threads}; median of {args.repeats}")
    # Alternated, so both see the same load of a shared machine; CPU time is of all threads.
    walls, cpus, expected, got = {"loop": [], "batch": []}, {"loop": [], "batch": []}, None, None
    for _ in range(args.repeats):
        for name, fn in (("loop", loop), ("batch", batched)):
            wall, cpu = time.perf_counter(), time.process_time()
            out = fn()
            walls[name].append(time.perf_counter() - wall)
            cpus[name].append(time.process_time() - cpu)
            expected, got = (out, got) if name == "loop" else (expected, out)
    t_loop, t_batch = statistics.median(walls["loop"]), statistics.median(walls["batch"])
    c_loop, c_batch = statistics.median(cpus["loop"]), statistics.median(cpus["batch"])
    for (r, g), (er, eg) in zip(got, expected):
        assert np.array_equal(r.positions, er.positions) and g["friction_mu"] == eg["friction_mu"]
    print(f"{'python loop':<28} {t_loop:8.3f} s   (CPU {c_loop:.3f} s)")
    print(f"{'rollout_many+backward_many':<28} {t_batch:8.3f} s   speed-up {t_loop / t_batch:5.2f}x (CPU {c_batch:.3f} s)")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    if args.no_ray:
        return

    import ray

    start = time.perf_counter()
    distributed.init_local(num_cpus=os.cpu_count())
    t_start = time.perf_counter() - start
    try:
        noop = ray.remote(lambda: None)
        ray.get([noop.remote() for _ in range(os.cpu_count())])  # workers up
        t_task, _ = median_time(lambda: ray.get(noop.remote()), 20)
        t_tasks, _ = median_time(lambda: ray.get([noop.remote() for _ in range(100)]), 3)
        # The first sweep also starts workers with RAYON_NUM_THREADS set (a runtime env of its own).
        t_first, _ = median_time(lambda: distributed.sweep(make_sim, params, args.steps, loss), 1)
        t_ray, results = median_time(lambda: distributed.sweep(make_sim, params, args.steps, loss), args.repeats)
        t_ray_batch, _ = median_time(lambda: distributed.sweep(make_sim, params, args.steps, loss,
                                                               batch_size=max(args.sims // os.cpu_count(), 1)),
                                     args.repeats)
        for r, (er, eg) in zip(results, expected):
            assert np.array_equal(r.rollout.positions, er.positions) and r.gradients["friction_mu"] == eg["friction_mu"]
    finally:
        ray.shutdown()
    print(f"{'ray.init (local, 1 node)':<28} {t_start:8.3f} s")
    print(f"{'empty task round trip':<28} {1e3 * t_task:8.2f} ms  (100 at once: {1e3 * t_tasks / 100:.2f} ms each)")
    print(f"{'first ray sweep (warm-up)':<28} {t_first:8.3f} s")
    print(f"{'ray sweep, 1 point/task':<28} {t_ray:8.3f} s   speed-up {t_loop / t_ray:5.2f}x")
    print(f"{'ray sweep, batched tasks':<28} {t_ray_batch:8.3f} s   speed-up {t_loop / t_ray_batch:5.2f}x")


if __name__ == "__main__":
    main()
