"""Continuous collision detection from Python: the tutorial's assertion, the benchmark
queries with exact ground truth (no false negatives), and bad input."""

import pathlib
from fractions import Fraction

import numpy as np
import pytest

import diffipc

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "ccd-queries" / "unit-tests"


def test_tutorial_point_triangle_ccd():
    p_t0, p_t1 = np.array([0.0, -1.0, 0.0]), np.array([0.0, 1.0, 0.0])
    t0, t1, t2 = np.array([-1.0, 0.0, 1.0]), np.array([1.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])
    is_colliding, toi = diffipc.point_triangle_ccd(p_t0, t0, t1, t2, p_t1, t0, t1, t2)
    assert is_colliding and abs(toi - 0.5) < 1e-8


def queries(kind):
    # Numerators and denominators can exceed 64 bits: exact Python integers, then doubles
    # (the denominators are powers of two, so every value is an exact double).
    for path in sorted((DATA / kind).glob("data_*.csv")):
        rows = [[int(v) for v in line.split(",")] for line in path.read_text().split() if line]
        for q in range(0, len(rows), 8):
            block = rows[q:q + 8]
            points = [np.array([float(Fraction(r[2 * k], r[2 * k + 1])) for k in range(3)]) for r in block]
            yield points, bool(block[0][6])


@pytest.mark.parametrize("kind,fn", [("edge-edge", diffipc.edge_edge_ccd), ("vertex-face", diffipc.point_triangle_ccd)])
def test_benchmark_queries_have_no_false_negatives(kind, fn):
    total = false_positives = 0
    for points, truth in queries(kind):
        is_colliding, toi = fn(*points)
        total += 1
        assert is_colliding or not truth, points
        assert 0.0 <= toi <= 1.0
        false_positives += is_colliding and not truth
    assert total > 0
    print(f"{kind}: {total} queries, {false_positives} false positives")


def test_min_distance_is_kept():
    a0, a1 = np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    b0_t0, b1_t0 = np.array([0.5, 1.0, -1.0]), np.array([0.5, 1.0, 1.0])
    b0_t1, b1_t1 = b0_t0 - [0, 2, 0], b1_t0 - [0, 2, 0]
    hit, toi = diffipc.edge_edge_ccd(a0, a1, b0_t0, b1_t0, a0, a1, b0_t1, b1_t1, min_distance=0.1)
    assert hit and toi < 0.45 + 1e-6
    b0, b1 = b0_t0 + toi * (b0_t1 - b0_t0), b1_t0 + toi * (b1_t1 - b1_t0)
    assert diffipc.edge_edge_distance(a0, a1, b0, b1) >= 0.1 ** 2 * (1 - 1e-6)


def test_bad_input_raises():
    z, x = np.zeros(3), np.array([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        diffipc.point_point_ccd(z, x, np.array([np.nan, 0, 0]), x)
    with pytest.raises(ValueError, match="tolerance"):
        diffipc.point_point_ccd(z, x, z, x, tolerance=0.0)
    with pytest.raises(ValueError, match="tmax"):
        diffipc.point_point_ccd(z, x, z, x, tmax=2.0)
    with pytest.raises(ValueError, match="min_distance"):
        diffipc.point_point_ccd(z, x, z, x, min_distance=-1.0)
    with pytest.raises(ValueError):
        diffipc.point_triangle_ccd(*[np.zeros(2)] * 8)
