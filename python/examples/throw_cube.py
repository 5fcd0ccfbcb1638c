"""Finds the initial velocity that throws a cube so that its centroid lands on a target point,
by L-BFGS-B over the adjoint gradient of an implicit-Euler IPC rollout that hits the ground,
and draws the throw before and after.

    python python/examples/throw_cube.py --out out/throw_cube

A 10 cm cube starts 1 cm above a frictionless ground (fixed barrier stiffness: the adjoint
holds the stiffness fixed, so the objective is exactly what it differentiates). The target is
where a throw at (1, 0.5, 0.5) m/s puts the centroid after 20 steps of 10 ms, the cube having
landed and slid on the ground; diffipc.optim.optimize_trajectory starts from a throw at
(0.2, 0.3, -0.2) m/s and minimises half the squared distance of the final centroid to the target.
The picture (PNG) shows the loss history, the centroid's height over time and its x-z track.
"""

import argparse
import os
import tempfile

import numpy as np

import diffipc
from diffipc import losses
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

TRUE_VELOCITY = np.array([1.0, 0.5, 0.5])
START_VELOCITY = np.array([0.2, 0.3, -0.2])


def cube_above_ground():
    """A 10 cm rubbery cube centred at the origin, 1 cm above the ground y = -0.06 m."""
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dt=0.01, ground_height=-0.06, barrier_stiffness=1e3, newton_tolerance=1e-6)
    return diffipc.Simulator(mesh, NeoHookean(youngs_modulus=1e5, poissons_ratio=0.4), solver, density=1000.0)


def throw(velocity, steps):
    sim = cube_above_ground()
    sim.velocities = np.tile(velocity, (sim.mesh.num_vertices, 1))
    return sim.rollout(steps)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=20, help="time steps of 10 ms (default 20)")
    parser.add_argument("--iterations", type=int, default=50, help="L-BFGS-B iterations at most (default 50)")
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "diffipc_throw_cube"),
                        help="directory of the picture")
    # Known options only: run by another program (the example tests use runpy), its
    # arguments stay in sys.argv.
    args, _ = parser.parse_known_args()

    target = throw(TRUE_VELOCITY, args.steps).positions[-1].mean(axis=0)
    sim = cube_above_ground()
    diagonal = np.linalg.norm(np.ptp(np.asarray(sim.mesh.vertices), axis=0))
    start = throw(START_VELOCITY, args.steps)
    found = diffipc.optim.optimize_trajectory(sim, lambda rollout: losses.centroid_distance(rollout, target), args.steps,
                                              initial=START_VELOCITY, max_iterations=args.iterations, tol=1e-10)
    result, rollout = found.result, found.rollout
    miss = np.linalg.norm(rollout.positions[-1].mean(axis=0) - target)
    contacts = sum(d["num_collisions"] > 0 for d in rollout.diagnostics)
    print(f"initial velocity {np.round(found.initial_velocity, 6)} m/s (the target was made with {TRUE_VELOCITY}); "
          f"final centroid {miss:.2e} m from the target ({miss / diagonal:.1e} of the bounding-box diagonal)")
    print(f"{result.nit} iterations, {result.nfev} rollouts with gradients ({result.message}); "
          f"{contacts} of {args.steps} steps with ground contacts")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    time = np.arange(args.steps + 1) * sim.solver.dt
    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(14, 4))
    left.semilogy(result.history.loss, ".-")
    left.set_xlabel("rollout (function evaluation)")
    left.set_ylabel("0.5 |centroid - target|² (m²)")
    left.set_title("loss history")
    for positions, label, style in ((start.positions, f"start v = {START_VELOCITY}", "C1--"),
                                    (rollout.positions, f"found v = {np.round(found.initial_velocity, 3)}", "C0-")):
        centroid = positions.mean(axis=1)
        middle.plot(time, centroid[:, 1], style, label=label)
        right.plot(centroid[:, 0], centroid[:, 2], style, label=label)
        right.plot(centroid[-1, 0], centroid[-1, 2], style[:2] + "o")
    middle.axhline(sim.solver.ground_height + 0.05, color="0.6", lw=0.8, label="resting height")
    middle.set_xlabel("time (s)")
    middle.set_ylabel("centroid height (m)")
    middle.set_title("the cube lands and slides")
    middle.legend()
    right.plot(target[0], target[2], "kx", ms=10, label="target")
    right.set_xlabel("x (m)")
    right.set_ylabel("z (m)")
    right.set_title("centroid track, seen from above")
    right.set_aspect("equal", adjustable="datalim")
    right.legend()
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "throw_cube.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"picture: {path}")


if __name__ == "__main__":
    main()
