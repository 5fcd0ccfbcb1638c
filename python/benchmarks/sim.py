"""diffipc's simulator beside a reference implicit-Euler IPC loop written in Python with ipctk
and scipy (python/benchmarks/ipctk_reference_sim.py): the same scene, tolerances and time step,
in one process. Prints per scene the median wall time per step, Newton iterations per step and
the ratio reference / diffipc (above 1: diffipc is faster).

Scenes: a cube of resolution 8 (729 vertices, 3,072 tetrahedra, side 0.1 m) dropped 5 mm
onto the ground, and the Stanford bunny voxelized at resolution 12 dropped the same way; both
Neo-Hookean E = 1e5 Pa, nu = 0.4, density 1000, dt = 0.01, dhat = 1e-3, friction 0.2.

    python python/benchmarks/sim.py [--steps N] [cube] [bunny]
"""

from __future__ import annotations

import argparse
import pathlib
import statistics
import sys
import time

import numpy as np

import diffipc
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from ipctk_reference_sim import ReferenceSimulator  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data" / "meshes"
SETTINGS = dict(dt=0.01, gravity=-9.8, dhat=1e-3, friction_mu=0.2, epsv=1e-3, newton_tolerance=1e-5)
MATERIAL = dict(youngs_modulus=1e5, poissons_ratio=0.4)


def scene(name: str) -> TetrahedralMesh:
    if name == "cube":
        return TetrahedralMesh.create_cube(8, 0.1)
    import meshio

    bunny = meshio.read(DATA / "bunny.ply")
    return TetrahedralMesh.from_surface(bunny.points, bunny.cells_dict["triangle"], 12)


def run(make, steps: int):
    sim = make()
    times, iterations = [], []
    for _ in range(steps):
        start = time.perf_counter()
        info = sim.step()
        times.append(time.perf_counter() - start)
        iterations.append(info["newton_iterations"])
    return sim, statistics.median(times), float(np.mean(iterations))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenes", nargs="*", default=["cube", "bunny"])
    parser.add_argument("--steps", type=int, default=20)
    args = parser.parse_args()
    print(f"{'scene':<8} {'vertices':>8} {'tets':>6} {'diffipc ms/step':>16} {'newton':>7} "
          f"{'reference ms/step':>18} {'newton':>7} {'ratio':>6}")
    for name in args.scenes:
        mesh = scene(name)
        vertices, tets = np.asarray(mesh.vertices), np.asarray(mesh.tetrahedra)
        ground = float(vertices[:, 1].min()) - 0.005

        def ours():
            solver = diffipc.IPCImplicitEulerSolver(ground_height=ground, **SETTINGS)
            return diffipc.Simulator(mesh, NeoHookean(**MATERIAL), solver, density=1000.0)

        def reference():
            return ReferenceSimulator(vertices, tets, density=1000.0, ground_height=ground, **MATERIAL, **SETTINGS)

        sim, ours_time, ours_newton = run(ours, args.steps)
        ref, ref_time, ref_newton = run(reference, args.steps)
        drift = np.abs(np.asarray(sim.positions) - ref.x).max()
        print(f"{name:<8} {len(vertices):>8} {len(tets):>6} {1e3 * ours_time:>16.2f} {ours_newton:>7.2f} "
              f"{1e3 * ref_time:>18.2f} {ref_newton:>7.2f} {ref_time / ours_time:>6.1f}"
              f"   (positions differ by at most {drift:.1e} m after {args.steps} steps)")


if __name__ == "__main__":
    main()
