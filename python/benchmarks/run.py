"""diffipc beside IPC Toolkit 1.6.1, in one process on the same arrays: median times and ratios.

Run with `make bench` (the extension built with --release). Each row calls both libraries
on identical inputs and reports the median over repeats of the time for a batch of calls;
ratio = ipctk time / diffipc time (above 1: diffipc is faster). Per-call rows include each
library's Python binding overhead, which dominates for single small kernels.

Rows are printed to stderr as they finish; at the end ONE table for the whole API goes to
stdout, grouped by area (kernels, collisions, potentials, friction, CCD, step size, input
layout) with each area's geometric-mean ratio. The "input layout" rows call the same
functions on C-ordered float64 vertices (read in place, no copy), their Fortran-ordered
copy, a strided view and float32 (converted once per call), in both libraries.
"""

from __future__ import annotations

import math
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
    for subdivisions, label in [(5, "icosphere squashed (10k)"), (6, "icosphere squashed (41k)")]:
        V, F = diffipc.icosphere(subdivisions)
        squashed = V.copy()
        squashed[:, 1] *= 0.01  # the tutorial's squash: top and bottom 2e-2 apart at the pole
        yield label, V, ipctk.edges(F), F, squashed, 1e-3


def median_call(fn) -> float:
    """Median time per call over REPEATS samples, after a pause and one warm-up call. Calls
    shorter than BATCH_SECONDS are timed in batches of that length (as `timeit` does): a single
    0.1 ms call right after the other library's row measures mostly thread wake-ups, and moved
    by 2x between runs. The pause lets the other library's worker threads stop spinning: on 2
    cores, ipctk's TBB workers still spinning after its call slowed diffipc's bunny friction
    value from ~0.1 ms to up to 0.26 ms in about half the rounds; 5 ms of pause already
    removed that."""
    time.sleep(PAUSE_SECONDS)
    start = time.perf_counter()
    fn()
    calls = max(1, math.ceil(BATCH_SECONDS / max(time.perf_counter() - start, 1e-9)))
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times)


BATCH_SECONDS = 2e-3
PAUSE_SECONDS = 0.02


def scene_rows():
    for name, rest, E, F, V, dhat in scenes():
        ours_mesh, theirs_mesh = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
        ours_c, theirs_c = diffipc.Candidates(), ipctk.Candidates()

        def ours():
            ours_c.build(ours_mesh, V, inflation_radius=dhat)

        def theirs():
            theirs_c.build(theirs_mesh, V, inflation_radius=dhat)

        ours(), theirs()
        # ipctk's boxes are rounded to float32 and report a few pairs whose boxes miss by
        # ~5e-8; diffipc's set is exact, so it can only be smaller.
        count = len(theirs_c.ee_candidates) + len(theirs_c.fv_candidates)
        assert len(ours_c) <= count + len(theirs_c.vv_candidates) + len(theirs_c.ev_candidates)
        yield "collisions", f"candidates build, {name}, {len(ours_c)} pairs", ours, theirs

        ours_k, theirs_k = diffipc.Collisions(), ipctk.NormalCollisions()

        def ours_build():
            ours_k.build(ours_mesh, V, dhat)

        def theirs_build():
            theirs_k.build(theirs_mesh, V, dhat)

        ours_build(), theirs_build()
        assert len(ours_k) == sum(len(x) for x in (theirs_k.vv_collisions, theirs_k.ev_collisions,
                                                    theirs_k.ee_collisions, theirs_k.fv_collisions))
        yield "collisions", f"collisions build, {name}, {len(ours_k)} collisions", ours_build, theirs_build
        B, Bt = diffipc.BarrierPotential(dhat), ipctk.BarrierPotential(dhat, 1.0)
        yield "potentials", f"barrier value, {name}", lambda: B(ours_k, ours_mesh, V), lambda: Bt(theirs_k, theirs_mesh, V)
        yield ("potentials", f"barrier gradient, {name}", lambda: B.gradient(ours_k, ours_mesh, V),
               lambda: Bt.gradient(theirs_k, theirs_mesh, V))
        yield ("potentials", f"barrier hessian, {name}", lambda: B.hessian(ours_k, ours_mesh, V),
               lambda: Bt.hessian(theirs_k, theirs_mesh, V))
        clamp, clamp_t = diffipc.PSDProjectionMethod.CLAMP, ipctk.PSDProjectionMethod.CLAMP
        yield ("potentials", f"barrier hessian (PSD clamp), {name}", lambda: B.hessian(ours_k, ours_mesh, V, clamp),
               lambda: Bt.hessian(theirs_k, theirs_mesh, V, clamp_t))
        yield from friction_rows(name, rest, V, dhat, ours_mesh, theirs_mesh, ours_k, theirs_k)
        if "41k" in name:
            yield from layout_rows(name, V, dhat, ours_mesh, theirs_mesh, ours_k, theirs_k)


def layout_rows(name, V, dhat, ours_mesh, theirs_mesh, ours_k, theirs_k):
    """The barrier value (a few thousand collisions over 41k vertices, so reading the
    vertices is a visible part of the call) and the collision build on the same vertices
    in four layouts: C-ordered float64 (diffipc reads it in place), Fortran order, a strided
    view (every other row of a twice-as-long array) and float32 (both converted)."""
    doubled = np.repeat(V, 2, axis=0)
    layouts = [("C float64", np.ascontiguousarray(V)), ("Fortran float64", np.asfortranarray(V)),
               ("strided view", doubled[::2]), ("C float32", V.astype(np.float32))]
    B, Bt = diffipc.BarrierPotential(dhat), ipctk.BarrierPotential(dhat, 1.0)
    reference = B(ours_k, ours_mesh, V)
    for label, X in layouts:
        assert np.array_equal(np.asarray(X, dtype=float), V) or label == "C float32"
        if label != "C float32":
            assert B(ours_k, ours_mesh, X) == reference
        yield ("input layout", f"barrier value, {name}, {label}", lambda X=X: B(ours_k, ours_mesh, X),
               lambda X=X: Bt(theirs_k, theirs_mesh, X))
    # The same call with no collisions at all (the sphere at rest): what is left is reading
    # the vertices, so this row shows the copy that C-ordered float64 input no longer pays.
    rest = ours_mesh.rest_positions
    empty, empty_t = diffipc.Collisions(), ipctk.NormalCollisions()
    empty.build(ours_mesh, rest, dhat)
    empty_t.build(theirs_mesh, rest, dhat)
    assert len(empty) == 0
    for label, X in layouts:
        yield ("input layout", f"barrier value, no collisions, {name}, {label}", lambda X=X: B(empty, ours_mesh, X),
               lambda X=X: Bt(empty_t, theirs_mesh, X))
    ours_c, theirs_c = diffipc.Collisions(), ipctk.NormalCollisions()
    for label, X in layouts:
        yield ("input layout", f"collisions build, {name}, {label}", lambda X=X: ours_c.build(ours_mesh, X, dhat),
               lambda X=X: theirs_c.build(theirs_mesh, X, dhat))


def friction_rows(name, rest, V, dhat, ours_mesh, theirs_mesh, ours_k, theirs_k):
    """The tutorial's friction (kappa 100, mu 0.5, eps_v 1e-3) at velocities ~1e-3."""
    kappa, mu, eps_v = 100.0, 0.5, 1e-3
    velocity = 1e-3 * np.sin(0.7 * np.arange(V.size) + 0.3).reshape(V.shape)
    ours_f, theirs_f = diffipc.FrictionCollisions(), ipctk.TangentialCollisions()
    Bt = ipctk.BarrierPotential(dhat, kappa)
    B = diffipc.BarrierPotential(dhat, kappa)

    def ours_build():
        ours_f.build(ours_mesh, V, ours_k, dhat, kappa, mu)

    def theirs_build():
        theirs_f.build(theirs_mesh, V, theirs_k, Bt, mu)

    ours_build(), theirs_build()
    assert len(ours_f) == len(theirs_f)
    yield "friction", f"friction build, {name}, {len(ours_f)} collisions", ours_build, theirs_build
    D, Dt = diffipc.FrictionPotential(eps_v), ipctk.FrictionPotential(eps_v)
    args, args_t = (ours_f, ours_mesh, velocity), (theirs_f, theirs_mesh, velocity)
    yield "friction", f"friction value, {name}", lambda: D(*args), lambda: Dt(*args_t)
    yield "friction", f"friction gradient, {name}", lambda: D.gradient(*args), lambda: Dt.gradient(*args_t)
    yield "friction", f"friction hessian, {name}", lambda: D.hessian(*args), lambda: Dt.hessian(*args_t)
    u = V - rest
    yield ("friction", f"friction force, {name}", lambda: D.force(ours_f, ours_mesh, rest, u, velocity, B),
           lambda: Dt.force(theirs_f, theirs_mesh, rest, u, velocity, Bt))
    for wrt, wrt_t in [(diffipc.DiffWRT.LAGGED_DISPLACEMENTS, ipctk.TangentialPotential.DiffWRT.LAGGED_DISPLACEMENTS),
                       (diffipc.DiffWRT.VELOCITIES, ipctk.TangentialPotential.DiffWRT.VELOCITIES)]:
        yield ("friction", f"friction force jacobian ({wrt.name.lower()}), {name}",
               lambda wrt=wrt: D.force_jacobian(ours_f, ours_mesh, rest, u, velocity, B, wrt),
               lambda wrt_t=wrt_t: Dt.force_jacobian(theirs_f, theirs_mesh, rest, u, velocity, Bt, wrt_t))


def ccd_scenes():
    """(name, V0, V1, E, F, min_distance): the thick cloth, and two icospheres moving into each
    other (2 x 41k vertices, first contact at t = 0.5)."""
    import pathlib

    import meshio

    data = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"
    m0, m1 = meshio.read(data / "thick-cloth" / "t0.ply"), meshio.read(data / "thick-cloth" / "t1.ply")
    F = np.asarray(m0.cells_dict["triangle"])
    V0, V1 = np.asarray(m0.points, dtype=float), np.asarray(m1.points, dtype=float)
    yield "thick cloth (233)", V0, V1, ipctk.edges(F), F, 0.0
    yield "thick cloth (233)", V0, V1, ipctk.edges(F), F, 1e-4
    S, Fs = diffipc.icosphere(6)
    gap, travel = 0.02, 0.02  # each sphere moves `travel` towards the other
    V0 = np.vstack([S - [1 + gap / 2, 0, 0], S + [1 + gap / 2, 0, 0]])
    V1 = np.vstack([S - [1 + gap / 2 - travel, 0, 0], S + [1 + gap / 2 - travel, 0, 0]])
    F = np.vstack([Fs, Fs + len(S)])
    yield f"two icospheres ({len(V0) // 1000}k)", V0, V1, ipctk.edges(F), F, 0.0


def ccd_rows():
    for name, V0, V1, E, F, min_distance in ccd_scenes():
        ours_mesh, theirs_mesh = diffipc.CollisionMesh(V0, E, F), ipctk.CollisionMesh(V0, E, F)
        ours = diffipc.compute_collision_free_stepsize(ours_mesh, V0, V1, min_distance=min_distance)
        theirs = ipctk.compute_collision_free_stepsize(theirs_mesh, V0, V1, min_distance=min_distance)
        yield ("step size", f"collision-free step, {name}, dmin {min_distance:g}: {ours:.6f} vs {theirs:.6f}",
               lambda: diffipc.compute_collision_free_stepsize(ours_mesh, V0, V1, min_distance=min_distance),
               lambda: ipctk.compute_collision_free_stepsize(theirs_mesh, V0, V1, min_distance=min_distance))
        # ipctk assumes an intersection-free start; diffipc checks it unless told not to.
        yield ("step size", f"  same, check_intersections=False",
               lambda: diffipc.compute_collision_free_stepsize(ours_mesh, V0, V1, min_distance=min_distance,
                                                               check_intersections=False),
               lambda: ipctk.compute_collision_free_stepsize(theirs_mesh, V0, V1, min_distance=min_distance))


def ccd_queries():
    """(kind, points, truth) of the 324 benchmark queries of Wang et al. 2021 (exact doubles)."""
    import pathlib
    from fractions import Fraction

    data = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "ccd-queries" / "unit-tests"
    for kind in ("edge-edge", "vertex-face"):
        for path in sorted((data / kind).glob("data_*.csv")):
            rows = [[int(v) for v in line.split(",")] for line in path.read_text().split() if line]
            for q in range(0, len(rows), 8):
                block = rows[q:q + 8]
                points = [np.array([float(Fraction(r[2 * k], r[2 * k + 1])) for k in range(3)]) for r in block]
                yield kind, points, bool(block[0][6])


def additive_ccd_rows():
    """The whole query set with diffipc.AdditiveCCD and ipctk.AdditiveCCD; false positives."""
    queries = list(ccd_queries())
    method = {"edge-edge": "edge_edge_ccd", "vertex-face": "point_triangle_ccd"}
    ours, theirs = diffipc.AdditiveCCD(), ipctk.AdditiveCCD()
    calls = {}
    for label, ccd in (("diffipc", ours), ("ipctk", theirs)):
        calls[label] = [(getattr(ccd, method[kind]), points) for kind, points, _ in queries]
        hits = [fn(*points)[0] for fn, points in calls[label]]
        false_positives = sum(hit and not truth for hit, (_, _, truth) in zip(hits, queries))
        false_negatives = sum(truth and not hit for hit, (_, _, truth) in zip(hits, queries))
        print(f"AdditiveCCD query set: {label} {false_positives} false positives, {false_negatives} false negatives",
              file=sys.stderr)

    def run(label):
        return lambda: [fn(*points) for fn, points in calls[label]]

    yield "CCD", f"AdditiveCCD, {len(queries)} benchmark queries", run("diffipc"), run("ipctk")


def ccd_query_rows():
    """The 324 queries of Wang et al. 2021 (unit-tests) through each library's default
    TightInclusionCCD object: total time and false positives (false negatives must be 0)."""
    queries = list(ccd_queries())
    for kind, method in (("edge-edge", "edge_edge_ccd"), ("vertex-face", "point_triangle_ccd")):
        of_kind = [(points, truth) for k, points, truth in queries if k == kind]
        counts = {}
        for lib in (diffipc, ipctk):
            fn = getattr(lib.TightInclusionCCD(), method)
            hits = [fn(*points)[0] for points, _ in of_kind]
            negatives = sum(t and not h for h, (_, t) in zip(hits, of_kind))
            assert negatives == 0, (lib.__name__, kind, negatives)
            counts[lib.__name__] = sum(h and not t for h, (_, t) in zip(hits, of_kind))
        ours_fn, theirs_fn = diffipc.TightInclusionCCD(), ipctk.TightInclusionCCD()
        yield ("CCD", f"ccd queries {kind} x{len(of_kind)}, false positives {counts['diffipc']} vs {counts['ipctk']}",
               lambda f=getattr(ours_fn, method), q=of_kind: [f(*p) for p, _ in q],
               lambda f=getattr(theirs_fn, method), q=of_kind: [f(*p) for p, _ in q])


def main():
    """All rows, or those whose name contains one of the filters; `--ccd`: only CCD and step size."""
    global REPEATS
    import argparse
    import os

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("filter", nargs="*", help="run only rows whose name contains one of these substrings")
    parser.add_argument("--repeats", type=int, default=REPEATS, help=f"repeats per row (default {REPEATS})")
    parser.add_argument("--ccd", action="store_true", help="only the CCD and step-size rows")
    args = parser.parse_args()
    REPEATS = args.repeats

    def wanted(name):
        return not args.filter or any(f in name for f in args.filter)

    rng = np.random.default_rng(0)
    threads = (f"threads: diffipc (rayon) {os.environ.get('RAYON_NUM_THREADS', 'all cores')}, "
               f"ipctk {ipctk.get_num_threads()}; {os.cpu_count()} cores; load average before "
               + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    ipctk.set_logger_level(ipctk.LoggerLevel.error)
    results = []  # (area, name, diffipc ms, ipctk ms)

    def record(area, name, ours, theirs):
        results.append((area, name, ours, theirs))
        print(f"{name:72} {ours:11.3f} {theirs:10.3f} {theirs / ours:7.2f}", file=sys.stderr, flush=True)

    for name, call_args in ([] if args.ccd else rows(rng)):
        if not wanted(name):
            continue
        fname = name.split(" ")[0]
        ours = median_time(getattr(diffipc, fname), call_args) * 1e3
        theirs = median_time(getattr(ipctk, fname), call_args) * 1e3
        record("kernels (per call)", name + f" x{len(call_args)}", ours, theirs)
    scene_list = [] if args.ccd else scene_rows()
    for rows_of in (scene_list, ccd_query_rows(), additive_ccd_rows(), ccd_rows()):
        for area, name, ours_fn, theirs_fn in rows_of:
            if not wanted(name):
                continue
            record(area, name, median_call(ours_fn) * 1e3, median_call(theirs_fn) * 1e3)
    print_table(results, threads + "; after " + " ".join(f"{x:.2f}" for x in os.getloadavg()))


AREAS = ["kernels (per call)", "collisions", "potentials", "friction", "CCD", "step size", "input layout"]


def print_table(results, header):
    """The one summary table: rows grouped by area, each area closed by its geometric-mean ratio."""
    print(f"diffipc {diffipc.__version__} beside ipctk {getattr(ipctk, '__version__', '1.6.1')}, median of "
          f"{REPEATS} repeats; ratio = ipctk / diffipc (> 1: diffipc faster)")
    print(header)
    print(f"{'area':20} {'operation':72} {'diffipc ms':>11} {'ipctk ms':>10} {'ratio':>7}")
    for area in AREAS:
        of_area = [r for r in results if r[0] == area]
        for _, name, ours, theirs in of_area:
            print(f"{area:20} {name:72} {ours:11.3f} {theirs:10.3f} {theirs / ours:7.2f}")
        if of_area:
            mean = math.exp(statistics.fmean(math.log(t / o) for _, _, o, t in of_area))
            print(f"{area:20} {'geometric mean of ' + str(len(of_area)) + ' ratios':72} {'':11} {'':10} {mean:7.2f}")

if __name__ == "__main__":
    main()
