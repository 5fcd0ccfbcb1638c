"""Every distance, its gradient, Hessian and type, equal to IPC Toolkit 1.6.1's.

Both modules are called with the same arrays; names are the same, so one table drives
the comparison. Values agree to 1e-10 relative (floor scaled to the inputs).
"""

import numpy as np
import pytest

import diffipc

ipctk = pytest.importorskip("ipctk")

N = 2000  # random inputs per function


def close(a, b, scale, rtol=1e-10):
    """|a - b|_inf <= rtol * max(|b|_inf, 1e-5 scale): 1e-10 relative, or about 5 ulps of the scale.

    The floor is what any two formulas can agree on: near contact (a point 1e-6 from the
    plane at unit scale) the squared distance keeps only about eps |x| / |r| of its digits.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    err = np.max(np.abs(a - b), initial=0.0)
    ref = max(np.max(np.abs(b), initial=0.0), 1e-5 * scale)
    return err <= rtol * ref


def random_triangle_queries(rng, n):
    """Uniform queries plus points near each triangle vertex and edge and near its plane."""
    out = []
    for k in range(n):
        t = rng.uniform(-1, 1, (3, 3))
        kind = k % 4
        if kind == 0:
            p = rng.uniform(-1, 1, 3)
        elif kind == 1:  # near a vertex
            p = t[rng.integers(3)] + 1e-3 * rng.normal(size=3)
        elif kind == 2:  # near an edge
            i = rng.integers(3)
            a = rng.uniform()
            p = (1 - a) * t[i] + a * t[(i + 1) % 3] + 1e-3 * rng.normal(size=3)
        else:  # near the plane, inside
            w = rng.dirichlet(np.ones(3))
            n_ = np.cross(t[1] - t[0], t[2] - t[0])
            p = w @ t + 1e-4 * rng.normal() * n_
        out.append((p, t[0], t[1], t[2]))
    return out


def random_edge_pairs(rng, n):
    """Uniform edge pairs plus crossing ones and exactly/nearly parallel ones (parallel branch)."""
    out = []
    for k in range(n):
        kind = k % 4
        ea0, ea1, eb0, eb1 = rng.uniform(-1, 1, (4, 3))
        if kind == 1:  # crossing near each other
            c = rng.uniform(-1, 1, 3)
            d1, d2 = rng.normal(size=(2, 3))
            ea0, ea1 = c - d1, c + d1
            off = 1e-3 * np.cross(d1, d2)
            eb0, eb1 = c - d2 + off, c + d2 + off
        elif kind == 2:  # parallel (angle far below the parallel threshold)
            d = ea1 - ea0
            eb1 = eb0 + rng.uniform(0.2, 2) * d
        elif kind == 3:  # parallel, overlapping
            d = ea1 - ea0
            eb0 = ea0 + rng.uniform(-0.5, 0.5) * d + 1e-2 * rng.normal(size=3)
            eb1 = eb0 - rng.uniform(0.2, 2) * d
        out.append((ea0, ea1, eb0, eb1))
    return out


def compare(name, args_list, scale_of=lambda args: max(1.0, max(np.max(np.abs(a)) for a in args)) ** 2):
    ours_f, theirs_f = getattr(diffipc, name), getattr(ipctk, name)
    for args in args_list:
        ours, theirs = ours_f(*args), theirs_f(*args)
        assert close(ours, theirs, scale_of(args)), (name, args, ours, theirs)


def compare_distance_family(base, args_list):
    compare(base, args_list)
    compare(base + "_gradient", args_list)
    compare(base + "_hessian", args_list)


def compare_types(name, args_list):
    ours_f, theirs_f = getattr(diffipc, name), getattr(ipctk, name)
    for args in args_list:
        assert ours_f(*args).name == theirs_f(*args).name, (name, args)


@pytest.mark.parametrize("dim", [2, 3])
def test_point_point(rng, dim):
    compare_distance_family("point_point_distance", [tuple(rng.uniform(-1, 1, (2, dim))) for _ in range(N)])


@pytest.mark.parametrize("dim", [2, 3])
def test_point_line(rng, dim):
    compare_distance_family("point_line_distance", [tuple(rng.uniform(-1, 1, (3, dim))) for _ in range(N)])


@pytest.mark.parametrize("dim", [2, 3])
def test_point_edge_and_type(rng, dim):
    args = [tuple(rng.uniform(-1, 1, (3, dim))) for _ in range(N)]
    compare_distance_family("point_edge_distance", args)
    compare_types("point_edge_distance_type", args)


def test_point_plane(rng):
    compare_distance_family("point_plane_distance", [tuple(rng.uniform(-1, 1, (4, 3))) for _ in range(N)])


def test_point_triangle_and_type(rng):
    args = random_triangle_queries(rng, N)
    compare_distance_family("point_triangle_distance", args)
    compare_types("point_triangle_distance_type", args)


def test_point_triangle_forced_types(rng):
    args = random_triangle_queries(rng, 200)
    for ours_t in diffipc.PointTriangleDistanceType.ALL:
        theirs_t = getattr(ipctk.PointTriangleDistanceType, ours_t.name)
        for a in args:
            for suffix in ("", "_gradient", "_hessian"):
                ours = getattr(diffipc, "point_triangle_distance" + suffix)(*a, dtype=ours_t)
                theirs = getattr(ipctk, "point_triangle_distance" + suffix)(*a, dtype=theirs_t)
                assert close(ours, theirs, 1.0), (ours_t, suffix, a)


def test_line_line(rng):
    args = [tuple(rng.uniform(-1, 1, (4, 3))) for _ in range(N)]
    compare_distance_family("line_line_distance", args)


def test_edge_edge_and_type(rng):
    args = random_edge_pairs(rng, N)
    compare_distance_family("edge_edge_distance", args)
    compare_types("edge_edge_distance_type", args)


def test_edge_edge_parallel_type(rng):
    args = [a for a in random_edge_pairs(rng, N) if np.linalg.norm(np.cross(a[1] - a[0], a[3] - a[2])) < 1e-12]
    assert len(args) > N // 4
    compare_types("edge_edge_parallel_distance_type", args)


def test_edge_edge_forced_types(rng):
    args = random_edge_pairs(rng, 200)[::4]  # uniform ones: every formula is well conditioned
    for ours_t in diffipc.EdgeEdgeDistanceType.ALL:
        theirs_t = getattr(ipctk.EdgeEdgeDistanceType, ours_t.name)
        for a in args:
            for suffix in ("", "_gradient", "_hessian"):
                ours = getattr(diffipc, "edge_edge_distance" + suffix)(*a, dtype=ours_t)
                theirs = getattr(ipctk, "edge_edge_distance" + suffix)(*a, dtype=theirs_t)
                assert close(ours, theirs, 1.0), (ours_t, suffix, a)


def test_edge_edge_cross_squarednorm_and_mollifier(rng):
    args = random_edge_pairs(rng, N)
    compare_distance_family("edge_edge_cross_squarednorm", args)
    for a in args[:500]:
        rest = [x + 0.1 for x in a]
        eps_x = ipctk.edge_edge_mollifier_threshold(*rest)
        assert close(diffipc.edge_edge_mollifier_threshold(*rest), eps_x, 1.0)
        # eps_x so that about half of the pairs are in the mollified range; for parallel
        # pairs x is round-off, so x / eps_x would compare noise
        x = ipctk.edge_edge_cross_squarednorm(*a)
        if x < 1e-8:
            continue
        eps_x = 2.0 * x * rng.uniform(0.1, 2.0)
        for suffix in ("", "_gradient", "_hessian"):
            ours = getattr(diffipc, "edge_edge_mollifier" + suffix)(*a, eps_x)
            theirs = getattr(ipctk, "edge_edge_mollifier" + suffix)(*a, eps_x)
            assert close(ours, theirs, 1.0), (suffix, a, eps_x)
    for x in rng.uniform(0, 2, 500):
        assert close(diffipc.edge_edge_mollifier(x, 1.0), ipctk.edge_edge_mollifier(x, 1.0), 1.0)


ARRAY_FUNCTIONS = [
    ("point_point_distance", 2),
    ("point_edge_distance", 3),
    ("point_triangle_distance", 4),
    ("edge_edge_distance", 4),
    ("line_line_distance", 4),
    ("point_plane_distance", 4),
]


@pytest.mark.parametrize("name,nargs", ARRAY_FUNCTIONS)
@pytest.mark.parametrize("suffix", ["", "_gradient", "_hessian"])
def test_bad_points_raise_value_error_naming_the_argument(name, nargs, suffix):
    f = getattr(diffipc, name + suffix)
    good = [np.array([0.1 * i, 0.3, -0.2 * i]) for i in range(nargs)]
    for i in range(nargs):
        bad = list(good)
        bad[i] = np.array([np.nan, 0.0, 0.0])
        with pytest.raises(ValueError, match="finite"):
            f(*bad)
        bad[i] = np.zeros(4)
        with pytest.raises(ValueError, match="coordinates"):
            f(*bad)
        bad[i] = "not an array"
        with pytest.raises((ValueError, TypeError)):
            f(*bad)


def test_float32_views_and_lists_are_accepted():
    p = np.arange(12, dtype=np.float32).reshape(4, 3)[:, ::-1]  # a non-contiguous view
    ours = diffipc.point_triangle_distance(p[0], p[1], p[2], p[3])
    theirs = ipctk.point_triangle_distance(*[np.asarray(x, dtype=float) for x in p])
    assert close(ours, theirs, 100.0)
    assert diffipc.point_point_distance([0.0, 0.0], [3.0, 4.0]) == 25.0
