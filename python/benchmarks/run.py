"""diffipc beside IPC Toolkit 1.6.1, in one process on the same arrays: median times and ratios.

Run with `make bench` (the extension built with --release). Each row calls both libraries
on identical inputs and reports the median over repeats of the time for a batch of calls;
ratio = ipctk time / diffipc time (above 1: diffipc is faster). Per-call rows include each
library's Python binding overhead, which dominates for single small kernels.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import diffipc

try:
    import ipctk
except ImportError:
    sys.exit("ipctk is not installed: `make bench` installs it into .venv")

REPEATS = 7


def median_time(fn, args_list) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for args in args_list:
            fn(*args)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def rows(rng):
    pt = [tuple(rng.uniform(-1, 1, (4, 3))) for _ in range(2000)]
    ee = [tuple(rng.uniform(-1, 1, (4, 3))) for _ in range(2000)]
    pe = [tuple(rng.uniform(-1, 1, (3, 3))) for _ in range(2000)]
    for name, args in [("point_edge_distance", pe), ("point_triangle_distance", pt), ("edge_edge_distance", ee)]:
        for suffix in ("", "_gradient", "_hessian"):
            yield name + suffix, args
    yield "point_triangle_distance_type", pt
    yield "edge_edge_distance_type", ee
    d = [(x, 1e-3) for x in rng.uniform(0, 1e-3, 2000)]
    for name in ("barrier", "barrier_first_derivative", "barrier_second_derivative"):
        yield name, d
    m = [(a + a.T,) for a in rng.normal(size=(500, 12, 12))]
    yield "project_to_psd (12x12)", m


def scenes():
    """(name, rest, edges, faces, vertices, dhat): the tutorial case and two generated ones."""
    import pathlib

    import meshio

    data = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"
    m = meshio.read(data / "bunny.ply")
    V, F = np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])
    squashed = V.copy()
    squashed[:, 1] *= 0.01
    yield "bunny squashed (2.5k)", V, ipctk.edges(F), F, squashed, 1e-3
    for segments, label in [((128, 80), "torus squashed (10k)"), ((256, 160), "torus squashed (41k)")]:
        V, F = diffipc.torus(*segments)
        squashed = V.copy()
        squashed[:, 2] *= 0.02  # top and bottom of the tube 1e-2 apart
        yield label, V, ipctk.edges(F), F, squashed, 2e-3


def median_call(fn) -> float:
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def scene_rows():
    for name, rest, E, F, V, dhat in scenes():
        ours_mesh, theirs_mesh = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
        ours_c, theirs_c = diffipc.Candidates(), ipctk.Candidates()

        def ours():
            ours_c.build(ours_mesh, V, inflation_radius=dhat)

        def theirs():
            theirs_c.build(theirs_mesh, V, inflation_radius=dhat)

        ours(), theirs()
        count = len(theirs_c.ee_candidates) + len(theirs_c.fv_candidates)
        assert len(ours_c) == count + len(theirs_c.vv_candidates) + len(theirs_c.ev_candidates)
        yield f"candidates build, {name}, {count} pairs", ours, theirs


def main():
    rng = np.random.default_rng(0)
    print(f"{'operation':52} {'diffipc ms':>11} {'ipctk ms':>10} {'ratio':>7}")
    for name, args in rows(rng):
        fname = name.split(" ")[0]
        ours = median_time(getattr(diffipc, fname), args) * 1e3
        theirs = median_time(getattr(ipctk, fname), args) * 1e3
        print(f"{name + f' x{len(args)}':52} {ours:11.3f} {theirs:10.3f} {theirs / ours:7.2f}")
    for name, ours_fn, theirs_fn in scene_rows():
        ours, theirs = median_call(ours_fn) * 1e3, median_call(theirs_fn) * 1e3
        print(f"{name:52} {ours:11.3f} {theirs:10.3f} {theirs / ours:7.2f}")


if __name__ == "__main__":
    main()
