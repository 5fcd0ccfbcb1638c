"""The short scene rows of run.py timed as many calls in a loop: diffipc beside IPC Toolkit 1.6.1.

run.py times each scene row as 7 single calls right after the other library's row; rows of
0.1-2 ms then move by tens of percent between runs (and ipctk's TBB threads, spinning for a
while after a call, slow down what runs next on a 2-core machine). Here each operation is
called `--calls` times back to back (median per call), both libraries on the same arrays:
what a user calling the same operation in a loop sees.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python python/benchmarks/hot_loop.py [--calls 200]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import diffipc
import ipctk
from run import scenes


def median_ms(fn, calls: int) -> float:
    times = []
    for _ in range(calls):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200, help="calls per operation (default 200)")
    args = parser.parse_args()
    kappa, mu, eps_v = 100.0, 0.5, 1e-3
    print(f"{'scene':26} {'operation':18} {'diffipc ms':>10} {'ipctk ms':>9} {'ratio':>6}")
    for name, rest, E, F, V, dhat in scenes():
        om, tm = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
        ok, tk = diffipc.Collisions(), ipctk.NormalCollisions()
        ok.build(om, V, dhat)
        tk.build(tm, V, dhat)
        velocity = 1e-3 * np.sin(0.7 * np.arange(V.size) + 0.3).reshape(V.shape)
        of, tf = diffipc.FrictionCollisions(), ipctk.TangentialCollisions()
        Bk = ipctk.BarrierPotential(dhat, kappa)
        of.build(om, V, ok, dhat, kappa, mu)
        tf.build(tm, V, tk, Bk, mu)
        assert len(of) == len(tf)
        D, Dt = diffipc.FrictionPotential(eps_v), ipctk.FrictionPotential(eps_v)
        B, Bt = diffipc.BarrierPotential(dhat), ipctk.BarrierPotential(dhat, 1.0)
        rows = [
            ("barrier value", lambda: B(ok, om, V), lambda: Bt(tk, tm, V)),
            ("barrier gradient", lambda: B.gradient(ok, om, V), lambda: Bt.gradient(tk, tm, V)),
            ("friction build", lambda: of.build(om, V, ok, dhat, kappa, mu), lambda: tf.build(tm, V, tk, Bk, mu)),
            ("friction value", lambda: D(of, om, velocity), lambda: Dt(tf, tm, velocity)),
            ("friction gradient", lambda: D.gradient(of, om, velocity), lambda: Dt.gradient(tf, tm, velocity)),
        ]
        for label, ours, theirs in rows:
            o, t = median_ms(ours, args.calls), median_ms(theirs, args.calls)
            print(f"{name:26} {label:18} {o:10.3f} {t:9.3f} {t / o:6.2f}", flush=True)


if __name__ == "__main__":
    main()
