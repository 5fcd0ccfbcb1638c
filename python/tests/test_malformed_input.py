"""Malformed input never crashes, hangs or panics: it raises ValueError or TypeError.

Hypothesis throws random shapes, dtypes, indices (negative, out of range), NaN and
infinities at every public entry point that takes arrays. A Rust panic would surface as
pyo3's PanicException, which derives from BaseException and so fails these tests.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import diffipc

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])

floats = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.floats(-2, 2)
positions = hnp.arrays(np.float64, hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=7), elements=floats)
indices = hnp.arrays(st.sampled_from([np.int32, np.int64, np.float64, np.int8]),
                     hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=5),
                     elements=st.integers(-3, 9))
numbers = st.floats(allow_nan=True, allow_infinity=True) | st.floats(-1, 1)


def survives(fn, *args, **kwargs):
    try:
        fn(*args, **kwargs)
    except (ValueError, TypeError) as error:
        assert str(error)


@SETTINGS
@given(positions, indices, indices)
def test_collision_mesh_constructor(v, e, f):
    survives(diffipc.CollisionMesh, v, e, f)
    survives(diffipc.CollisionMesh.build_from_full_mesh, v, e, f)
    survives(diffipc.edges, f)
    survives(diffipc.world_bbox_diagonal_length, v)


@pytest.fixture(scope="module")
def mesh():
    rng = np.random.default_rng(1)
    v = rng.uniform(0, 1, (12, 3))
    f = np.array([[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11], [0, 4, 8]])
    return diffipc.CollisionMesh(v, diffipc.edges(f), f), v


@SETTINGS
@given(positions, st.one_of(st.none(), positions), numbers, numbers)
def test_candidates_collisions_and_potential(mesh, v0, v1, dhat, dmin):
    collision_mesh, rest = mesh
    c = diffipc.Candidates()
    survives(c.build, collision_mesh, v0, v1, inflation_radius=abs(dhat) if dhat == dhat else dhat)
    collisions = diffipc.Collisions()
    survives(collisions.build, collision_mesh, v0, dhat, dmin)
    survives(collisions.build, collision_mesh, rest, dhat, dmin)
    survives(collisions.compute_minimum_distance, collision_mesh, v0)
    try:
        B = diffipc.BarrierPotential(dhat)
    except ValueError:
        return
    for fn in (B, B.gradient, B.hessian):
        survives(fn, collisions, collision_mesh, v0)
        survives(fn, collisions, collision_mesh, rest)


@SETTINGS
@given(st.lists(positions, min_size=2, max_size=5))
def test_distance_functions(points):
    for name, arity in [("point_point_distance", 2), ("point_edge_distance", 3), ("point_line_distance", 3),
                        ("point_triangle_distance", 4), ("edge_edge_distance", 4), ("line_line_distance", 4),
                        ("edge_edge_cross_squarednorm", 4)]:
        if len(points) >= arity:
            for suffix in ("", "_gradient", "_hessian"):
                survives(getattr(diffipc, name + suffix), *points[:arity])
    survives(diffipc.point_plane_distance, *points[:4] if len(points) >= 4 else points[:3])
    survives(diffipc.project_to_psd, points[0])
    survives(diffipc.project_to_pd, points[0])
