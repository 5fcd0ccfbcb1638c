"""Drops a soft cube on the ground with the implicit-Euler IPC simulator and writes the
boundary surface of every state as PLY frames (open them in ParaView, Blender or MeshLab).

    python python/examples/drop_cube.py --steps 100 --out out/drop_cube

Every iterate stays intersection free and above the ground: the line search never takes a
step the CCD has not proved collision free.
"""

import argparse
import os
import tempfile

import diffipc
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=40, help="time steps of 10 ms (default 40)")
    parser.add_argument("--resolution", type=int, default=2, help="cells per cube edge (default 2)")
    parser.add_argument("--out", default=os.path.join(tempfile.gettempdir(), "diffipc_drop_cube"),
                        help="directory of the frames")
    # Known options only: run by another program (the example tests use runpy), its
    # arguments stay in sys.argv.
    args, _ = parser.parse_known_args()

    # A 10 cm rubbery cube centred at the origin, 2 cm above the ground.
    mesh = TetrahedralMesh.create_cube(args.resolution, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dt=0.01, dhat=1e-3, ground_height=-0.07, friction_mu=0.2)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus=1e5, poissons_ratio=0.4), solver, density=1000.0)

    frames = os.path.join(args.out, "frame_{:04d}.ply")
    result = sim.rollout(args.steps, frames=frames)

    lowest = result["positions"][:, :, 1].min()
    newton = sum(d["newton_iterations"] for d in result["diagnostics"])
    seconds = sum(d["seconds"] for d in result["diagnostics"])
    last = result["diagnostics"][-1]
    print(f"{args.steps} steps of a {mesh.num_vertices}-vertex cube: t = {sim.time:.2f} s, "
          f"{newton} Newton iterations, {seconds:.2f} s of stepping")
    print(f"lowest point {lowest:.5f} m (ground at {solver.ground_height} m), "
          f"final contacts {last['num_collisions']}, min distance {last['min_distance']:.2e} m")
    print(f"frames: {frames.format(0)} ... {frames.format(args.steps)}")


if __name__ == "__main__":
    main()
