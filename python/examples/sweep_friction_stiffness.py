"""A sweep over friction coefficient and Young's modulus of the sliding-cube scene, on Ray: a
10 cm cube resting on the ground is pushed along x with an initial velocity of 1 m/s; the loss
is the distance of its final centroid to a target: where a rigid block with friction 0.25
would stop after the same time, v T - mu g T^2 / 2 ahead. Every grid point is a rollout
plus its gradient (Rollout.backward, with respect to mu and E), run as Ray tasks on a local
cluster; the picture is a heat map of the loss with the negative gradient as arrows.

    python python/examples/sweep_friction_stiffness.py --grid 6 --steps 20 --out sweep.png

The arrows are the descent direction in the plot's axes: (-dL/dmu, -dL/dlog10 E), each
component scaled by its axis' span, normalised to one length.
"""

import argparse
import os
import tempfile
import time

import numpy as np

import diffipc
from diffipc import distributed
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

SIZE = 0.1
GROUND = -SIZE / 2 - 4e-4
PUSH = (1.0, 0.0, 0.0)
GRAVITY = 9.8
TARGET_MU = 0.25


def make_sim(param, resolution=3):
    """The sliding cube with friction coefficient mu and Young's modulus E (Pa)."""
    mu, youngs_modulus = param
    mesh = TetrahedralMesh.create_cube(resolution, SIZE)
    solver = diffipc.IPCImplicitEulerSolver(dt=0.01, dhat=1e-3, ground_height=GROUND, friction_mu=mu,
                                            barrier_stiffness=100.0)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus, 0.4), solver, density=1000.0)
    sim.velocities = np.tile(PUSH, (mesh.num_vertices, 1))
    return sim


def target(num_steps, dt=0.01):
    """Where a rigid block sliding at PUSH with friction TARGET_MU is after num_steps steps."""
    t = num_steps * dt
    return np.array([PUSH[0] * t - 0.5 * TARGET_MU * GRAVITY * t * t, 0.0, 0.0])


def centroid_loss(rollout):
    """L = |c_T - target|, c_T the final centroid; dL/dx_T = (c_T - target) / (L N) per vertex."""
    positions = rollout.positions
    offset = positions[-1].mean(axis=0) - target(rollout.num_steps)
    value = float(np.linalg.norm(offset))
    dx = np.zeros_like(positions)
    dx[-1] = offset / (value * positions.shape[1])
    return value, dx


def plot(path, mus, log_es, losses, d_mu, d_log_e):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    mesh = ax.pcolormesh(mus, log_es, losses.T, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="distance of final centroid to target (m)")
    span_mu, span_e = np.ptp(mus) or 1.0, np.ptp(log_es) or 1.0
    u, v = -d_mu * span_mu, -d_log_e * span_e
    norm = np.hypot(u, v)
    norm[norm == 0] = 1.0
    mu_grid, e_grid = np.meshgrid(mus, log_es, indexing="ij")
    ax.quiver(mu_grid, e_grid, (u / norm) * span_mu, (v / norm) * span_e, color="white",
              angles="xy", scale_units="xy", scale=2.5 * max(len(mus), 2), width=0.005)
    ax.set_xlabel("friction coefficient mu")
    ax.set_ylabel("log10 Young's modulus (Pa)")
    ax.set_title("sliding cube: loss and descent direction")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grid", type=int, default=6, help="points per axis (default 6)")
    parser.add_argument("--steps", type=int, default=20, help="time steps of 10 ms (default 20)")
    parser.add_argument("--num-cpus", type=int, default=2, help="CPUs of the local Ray cluster (default 2)")
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "diffipc_sweep_friction_stiffness.png"))
    # Known options only: run by another program (the example tests use runpy), its
    # arguments stay in sys.argv.
    args, _ = parser.parse_known_args()

    import ray

    started = not ray.is_initialized()
    start = time.perf_counter()
    if started:
        distributed.init_local(num_cpus=args.num_cpus)
    ray_start = time.perf_counter() - start

    mus = np.linspace(0.05, 0.5, args.grid)
    log_es = np.linspace(4.0, 6.0, args.grid)
    params = [(mu, 10.0 ** log_e) for mu in mus for log_e in log_es]
    start = time.perf_counter()
    try:
        results = distributed.sweep(make_sim, params, args.steps, centroid_loss)
    finally:
        if started:
            ray.shutdown()
    seconds = time.perf_counter() - start

    shape = (len(mus), len(log_es))
    losses = np.array([r.loss for r in results]).reshape(shape)
    d_mu = np.array([r.gradients["friction_mu"] for r in results]).reshape(shape)
    # dL/dlog10 E = dL/dE * E ln 10.
    d_log_e = np.array([r.gradients["youngs_modulus"] * p[1] * np.log(10.0)
                        for r, p in zip(results, params)]).reshape(shape)
    plot(args.out, mus, log_es, losses, d_mu, d_log_e)

    best = np.unravel_index(np.argmin(losses), shape)
    print(f"{len(params)} rollouts of {args.steps} steps with gradients on Ray: {seconds:.1f} s"
          + (f" (+ {ray_start:.1f} s to start the cluster)" if started else ""))
    print(f"loss from {losses.min():.4f} to {losses.max():.4f} m; best mu = {mus[best[0]]:.3f}, "
          f"E = {10 ** log_es[best[1]]:.3g} Pa; dL/dmu there {d_mu[best]:+.3e} m")
    print(f"heat map: {args.out}")


if __name__ == "__main__":
    main()
