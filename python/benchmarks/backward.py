"""The cost of Rollout.backward beside the forward rollout it differentiates, in one process:
the same scenes as python/benchmarks/sim.py (a cube of resolution 8 and the voxelized bunny,
dropped 5 mm onto the ground with friction 0.2, Neo-Hookean E = 1e5 Pa, nu = 0.4), a loss on
every state's positions and velocities. Prints the wall time of each and the ratio
backward / forward (the goal: at most 1).

    python python/benchmarks/backward.py [--steps N] [cube] [bunny]
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import diffipc
from diffipc.material import NeoHookean

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from sim import MATERIAL, SETTINGS, scene  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenes", nargs="*", default=["cube", "bunny"])
    parser.add_argument("--steps", type=int, default=20)
    args = parser.parse_args()
    print(f"{'scene':<8} {'vertices':>8} {'steps':>6} {'forward s':>10} {'backward s':>11} {'backward/forward':>17}")
    for name in args.scenes:
        mesh = scene(name)
        ground = float(np.asarray(mesh.vertices)[:, 1].min()) - 0.005
        solver = diffipc.IPCImplicitEulerSolver(ground_height=ground, **SETTINGS)
        sim = diffipc.Simulator(mesh, NeoHookean(**MATERIAL), solver, density=1000.0)
        start = time.perf_counter()
        rollout = sim.rollout(args.steps, progress=False)
        forward = time.perf_counter() - start
        rng = np.random.default_rng(0)
        dx = rng.uniform(-1, 1, rollout.positions.shape)
        dv = rng.uniform(-1, 1, rollout.velocities.shape)
        start = time.perf_counter()
        grads = rollout.backward(dx, dv)
        backward = time.perf_counter() - start
        assert np.all(np.isfinite(grads["initial_positions"]))
        print(f"{name:<8} {mesh.num_vertices:>8} {args.steps:>6} {forward:>10.3f} {backward:>11.3f} "
              f"{backward / forward:>17.2f}")


if __name__ == "__main__":
    main()
