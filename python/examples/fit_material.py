"""Recovers a cube's Young's modulus and Poisson's ratio from its simulated trajectory, with
gradients from the adjoint of every implicit-Euler IPC step, and draws the fit.

    python python/examples/fit_material.py --out out/fit_material

A 10 cm cube hangs from its top vertices under gravity; its trajectory with E = 1e5 Pa,
nu = 0.4 is the observation. diffipc.optim.fit_material starts from E = 5e5 Pa, nu = 0.3 and
minimises the relative squared error of the whole trajectory over (log E, nu) with L-BFGS-B.
The picture (PNG) shows the loss history and the height of the lowest vertex over time:
observed, at the start guess and fitted.
"""

import argparse
import os
import tempfile

import numpy as np

import diffipc
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

TRUE_E, TRUE_NU = 1e5, 0.4
START_E, START_NU = 5e5, 0.3


def hanging_cube(youngs_modulus, poissons_ratio, resolution=2, dt=0.01):
    """A 10 cm cube of density 1000 kg/m³ whose top vertices are fixed, at rest."""
    mesh = TetrahedralMesh.create_cube(resolution, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dt=dt, newton_tolerance=1e-8)
    material = NeoHookean(youngs_modulus=youngs_modulus, poissons_ratio=poissons_ratio)
    sim = diffipc.Simulator(mesh, material, solver, density=1000.0)
    top = np.flatnonzero(np.isclose(np.asarray(mesh.vertices)[:, 1], np.asarray(mesh.vertices)[:, 1].max()))
    sim.fix_vertices(top)
    return sim


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=10, help="time steps of 10 ms observed (default 10)")
    parser.add_argument("--iterations", type=int, default=50, help="L-BFGS-B iterations at most (default 50)")
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "diffipc_fit_material"),
                        help="directory of the picture")
    # Known options only: run by another program (the example tests use runpy), its
    # arguments stay in sys.argv.
    args, _ = parser.parse_known_args()

    observed = hanging_cube(TRUE_E, TRUE_NU).rollout(args.steps).positions
    sim = hanging_cube(START_E, START_NU)
    start = hanging_cube(START_E, START_NU).rollout(args.steps).positions
    fit = diffipc.optim.fit_material(sim, observed, max_iterations=args.iterations, tol=1e-14)
    result = fit.result
    print(f"recovered E = {fit.youngs_modulus:.6g} Pa (true {TRUE_E:g}, start {START_E:g}), "
          f"nu = {fit.poissons_ratio:.6f} (true {TRUE_NU}, start {START_NU})")
    print(f"relative errors: E {abs(fit.youngs_modulus / TRUE_E - 1):.2e}, nu {abs(fit.poissons_ratio / TRUE_NU - 1):.2e}; "
          f"{result.nit} iterations, {result.nfev} rollouts with gradients, final loss {result.fun:.3e} ({result.message})")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fitted = fit.rollout.positions
    time = np.arange(args.steps + 1) * sim.solver.dt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.semilogy(result.history.loss, ".-")
    left.set_xlabel("rollout (function evaluation)")
    left.set_ylabel("relative squared trajectory error")
    left.set_title("loss history")
    for positions, label, style in ((observed, f"observed (E={TRUE_E:g}, nu={TRUE_NU})", "k-"),
                                    (start, f"start (E={START_E:g}, nu={START_NU})", "C1--"),
                                    (fitted, f"fitted (E={fit.youngs_modulus:.4g}, nu={fit.poissons_ratio:.3f})", "C0:")):
        right.plot(time, positions[:, :, 1].min(axis=1), style, label=label)
    right.set_xlabel("time (s)")
    right.set_ylabel("height of the lowest vertex (m)")
    right.set_title("hanging cube")
    right.legend()
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "fit_material.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"picture: {path}")


if __name__ == "__main__":
    main()
