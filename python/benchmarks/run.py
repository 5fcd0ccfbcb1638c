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


def main():
    rng = np.random.default_rng(0)
    print(f"{'operation':36} {'calls':>6} {'diffipc ms':>11} {'ipctk ms':>10} {'ratio':>7}")
    for name, args in rows(rng):
        fname = name.split(" ")[0]
        ours = median_time(getattr(diffipc, fname), args) * 1e3
        theirs = median_time(getattr(ipctk, fname), args) * 1e3
        print(f"{name:36} {len(args):6d} {ours:11.3f} {theirs:10.3f} {theirs / ours:7.2f}")


if __name__ == "__main__":
    main()
