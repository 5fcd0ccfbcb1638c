"""Malformed input never crashes, hangs or panics: it raises ValueError or TypeError.

Hypothesis throws random shapes, dtypes, indices (negative, out of range), NaN and
infinities at every public entry point that takes arrays or numbers; fixed tests add empty
meshes and collision sets used with a mesh they were not built on. A Rust panic would
surface as pyo3's PanicException, which derives from BaseException and so fails these tests;
an OverflowError (pyo3's answer to a negative count) fails them too, except Python's own
for an integer beyond float range given as a float.

`test_every_public_callable_is_covered` enumerates the public callables of the package and
fails when one is neither in COVERED (exercised here) nor in EXEMPT (with the reason), so a
new public function cannot skip these tests silently.
"""

import inspect
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import diffipc
import diffipc.distributed
import diffipc.collision
import diffipc.material
import diffipc.mesh
import diffipc.verify
from diffipc.collision import IPCCollisionHandler, SimplifiedCollisionHandler
from diffipc.material import FixedCorotated, Material, NeoHookean, StableNeoHookean
from diffipc.mesh import TetrahedralMesh

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                            HealthCheck.function_scoped_fixture])
FEW = settings(SETTINGS, max_examples=60)

floats = st.floats(allow_nan=True, allow_infinity=True, width=64) | st.floats(-2, 2)
floats32 = st.floats(allow_nan=True, allow_infinity=True, width=32) | st.floats(-2, 2, width=32)
shapes = hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=7)
positions = (hnp.arrays(np.float64, shapes, elements=floats) | hnp.arrays(np.float32, shapes, elements=floats32)
             | hnp.arrays(np.float64, shapes, elements=floats).map(np.asfortranarray))
index_shapes = hnp.array_shapes(min_dims=1, max_dims=3, min_side=0, max_side=5)
indices = (hnp.arrays(st.sampled_from([np.int32, np.int64, np.float64, np.int8]), index_shapes,
                      elements=st.integers(-3, 9))
           | hnp.arrays(np.uint16, index_shapes, elements=st.integers(0, 9)))
numbers = (st.floats(allow_nan=True, allow_infinity=True) | st.floats(-1, 1) | st.integers(-3, 3)
           | st.sampled_from([0, 2**64, -2**70, 10**400]))
# Counts (iterations, resolutions, segments): small valid ones, zero, negatives, floats and
# integers beyond 64 bits.
counts = st.integers(-3, 6) | st.sampled_from([2**64, -2**63, 2**100, 1.5, float("nan"), None])
point = hnp.arrays(st.sampled_from([np.float64, np.int64]),
                   st.sampled_from([(2,), (3,), (3, 1), (1, 3), (4,), (0,), (2, 3)]), elements=st.integers(-5, 5)) | \
    hnp.arrays(np.float64, st.sampled_from([(2,), (3,), (3, 1), (4,), (0,), (2, 3)]), elements=floats)


def survives(fn, *args, **kwargs):
    """Calls fn; a ValueError or TypeError with a message is fine, anything else fails.

    One OverflowError is accepted: Python's own for an integer beyond float range passed
    as a float (``float(10**400)`` raises it too; the note names the argument)."""
    try:
        return fn(*args, **kwargs)
    except (ValueError, TypeError) as error:
        assert str(error)
    except OverflowError as error:
        assert str(error) == "int too large to convert to float", error


def survives_io(fn, *args, **kwargs):
    """As survives, also allowing OSError (for file paths)."""
    try:
        return fn(*args, **kwargs)
    except (ValueError, TypeError, OSError) as error:
        assert str(error)
    except OverflowError as error:
        assert str(error) == "int too large to convert to float", error


# ----------------------------------------------------------------------------------- scenes

def two_triangles(offset=0.0):
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.2, 0.2, 0.01 + offset], [1.2, 0.2, 0.01 + offset],
                  [0.2, 1.2, 0.01 + offset]], dtype=float)
    f = np.array([[0, 1, 2], [3, 4, 5]])
    return v, diffipc.edges(f), f


@pytest.fixture(scope="module")
def scene():
    """A two-triangle mesh with its collisions and friction collisions, a bigger second mesh
    (the mismatched one) and an empty mesh."""
    v, e, f = two_triangles()
    mesh = diffipc.CollisionMesh(v, e, f)
    collisions = diffipc.Collisions()
    collisions.build(mesh, v, 0.1)
    assert len(collisions) > 0
    barrier = diffipc.BarrierPotential(0.1, 10.0)
    friction = diffipc.FrictionCollisions()
    friction.build(mesh, v, collisions, barrier, 0.5)
    other_v, other_f = diffipc.icosphere(1)
    other = diffipc.CollisionMesh(other_v, diffipc.edges(other_f), other_f)
    empty = diffipc.CollisionMesh(np.zeros((0, 3)))
    return dict(mesh=mesh, v=v, collisions=collisions, barrier=barrier, friction=friction, other=other,
                other_v=other_v, empty=empty)


@pytest.fixture(scope="module")
def tets():
    mesh = TetrahedralMesh.create_cube(1, 1.0)
    return mesh, mesh.vertices.copy()


# ------------------------------------------------------------------- meshes and collisions

@SETTINGS
@given(positions, indices, indices)
def test_collision_mesh_constructor(v, e, f):
    survives(diffipc.CollisionMesh, v, e, f)
    survives(diffipc.CollisionMesh.build_from_full_mesh, v, e, f)
    survives(diffipc.CollisionMesh.from_tetrahedra, v, f)
    survives(diffipc.edges, f)
    survives(diffipc.world_bbox_diagonal_length, v)


@FEW
@given(positions, st.lists(st.tuples(st.lists(floats, max_size=4), st.lists(floats, max_size=4)), max_size=3))
def test_collision_mesh_methods(scene, v, planes):
    mesh = scene["mesh"]
    survives(mesh.vertices, v)
    survives(mesh.map_displacements, v)
    survives(mesh.with_planes, planes)
    survives(mesh.with_planes, v)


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
    survives(c.build, collision_mesh, rest, rest, inflation_radius=dhat)
    collisions = diffipc.Collisions()
    survives(collisions.build, collision_mesh, v0, dhat, dmin)
    survives(collisions.build, collision_mesh, rest, dhat, dmin)
    survives(collisions.build, c, collision_mesh, rest, dhat, dmin)
    survives(collisions.compute_minimum_distance, collision_mesh, v0)
    survives(collisions.to_array, str(dhat))
    survives(c.to_array, str(dhat))
    survives(diffipc.Collisions, dhat, dmin)
    try:
        B = diffipc.BarrierPotential(dhat)
    except (ValueError, OverflowError):
        return
    survives(diffipc.BarrierPotential, 1.0, dhat)
    for fn in (B, B.gradient, B.hessian):
        survives(fn, collisions, collision_mesh, v0)
        survives(fn, collisions, collision_mesh, rest)


@SETTINGS
@given(counts, counts, st.lists(st.integers(-2, 12), max_size=5), numbers)
def test_collision_and_candidate_elements(a, b, ids, weight):
    for cls in (diffipc.VertexVertexCandidate, diffipc.EdgeVertexCandidate, diffipc.EdgeEdgeCandidate,
                diffipc.FaceVertexCandidate):
        survives(cls, a, b)
    for cls in (diffipc.VertexVertexCollision, diffipc.EdgeVertexCollision, diffipc.FaceVertexCollision,
                diffipc.PlaneVertexCollision):
        survives(cls, a, b, ids, weight)
    survives(diffipc.EdgeEdgeCollision, a, b, weight, diffipc.EdgeEdgeDistanceType.EA_EB, ids, weight)
    survives(diffipc.EdgeEdgeCollision, a, b, weight, a, ids, weight)


# --------------------------------------------------------------------- distances, barriers

@SETTINGS
@given(st.lists(point | positions, min_size=2, max_size=5), st.integers(-1, 12) | numbers)
def test_distance_functions(points, dtype):
    for name, arity in [("point_point_distance", 2), ("point_edge_distance", 3), ("point_line_distance", 3),
                        ("point_triangle_distance", 4), ("edge_edge_distance", 4), ("line_line_distance", 4),
                        ("edge_edge_cross_squarednorm", 4), ("point_plane_distance_from_normal", 3)]:
        if len(points) >= arity:
            for suffix in ("", "_gradient", "_hessian"):
                survives(getattr(diffipc, name + suffix), *points[:arity])
    for name, arity in [("point_edge_distance", 3), ("point_triangle_distance", 4), ("edge_edge_distance", 4)]:
        if len(points) >= arity:
            for suffix in ("", "_gradient", "_hessian"):
                survives(getattr(diffipc, name + suffix), *points[:arity], dtype)
    for name, arity in [("point_edge_distance_type", 3), ("point_triangle_distance_type", 4),
                        ("edge_edge_distance_type", 4), ("edge_edge_parallel_distance_type", 4),
                        ("edge_edge_mollifier_threshold", 4)]:
        if len(points) >= arity:
            survives(getattr(diffipc, name), *points[:arity])
    survives(diffipc.point_plane_distance, *points[:4] if len(points) >= 4 else points[:3])
    survives(diffipc.point_plane_distance_gradient, *points[:4] if len(points) >= 4 else points[:3])
    survives(diffipc.point_plane_distance_hessian, *points[:4] if len(points) >= 4 else points[:3])
    survives(diffipc.project_to_psd, points[0])
    survives(diffipc.project_to_psd, points[0], dtype)
    survives(diffipc.project_to_pd, points[0])
    survives(diffipc.project_to_pd, points[0], dtype)


@SETTINGS
@given(st.lists(point, min_size=4, max_size=4), numbers, numbers)
def test_mollifiers_and_barriers(points, x, eps):
    survives(diffipc.mollifier, x, eps)
    survives(diffipc.edge_edge_mollifier, x, eps)
    for fn in (diffipc.edge_edge_mollifier, diffipc.edge_edge_mollifier_gradient, diffipc.edge_edge_mollifier_hessian):
        survives(fn, *points, eps)
    survives(diffipc.edge_edge_mollifier, *points[:3])
    for fn in (diffipc.barrier, diffipc.barrier_first_derivative, diffipc.barrier_second_derivative):
        survives(fn, x, eps)
    for cls in (diffipc.ClampedLogBarrier, diffipc.ClampedLogSqBarrier, diffipc.CubicBarrier,
                diffipc.NormalizedClampedLogBarrier, diffipc.TwoStageBarrier):
        b = cls()
        for fn in (b, b.first_derivative, b.second_derivative):
            survives(fn, x, eps)
        survives(b.units, x)
    survives(diffipc.BarrierPotential, x, eps)
    survives(diffipc.BarrierPotential, 1.0, 1.0, barrier=x)
    survives(diffipc.BarrierPotential, 1.0, 1.0, derivatives=x)


@SETTINGS
@given(numbers, numbers, numbers, numbers, positions, positions, numbers, numbers)
def test_stiffness_functions(bbox, dhat, mass, scale, grad_energy, grad_barrier, dmin, kappa):
    survives(diffipc.initial_barrier_stiffness, bbox, diffipc.ClampedLogBarrier(), dhat, mass, grad_energy,
             grad_barrier, scale, dmin)
    survives(diffipc.initial_barrier_stiffness, bbox, dhat, dhat, mass, grad_energy, grad_barrier)
    survives(diffipc.initial_barrier_stiffness, 1.0, diffipc.ClampedLogBarrier(), 0.1, 1.0, grad_energy,
             np.ones(3))
    survives(diffipc.update_barrier_stiffness, bbox, dhat, mass, kappa, scale, dmin)
    survives(diffipc.update_barrier_stiffness, bbox, dhat, mass, kappa, scale, dmin, dmin)


# ------------------------------------------------------------------------------------- CCD

CCD_ARITY = {"point_point_ccd": 4, "point_edge_ccd": 6, "edge_edge_ccd": 8, "point_triangle_ccd": 8}
# Bounded iteration counts: a valid cap of 10^9 with a tolerance of 1e-300 is a long search
# that was asked for, not malformed input.
ccd_counts = st.integers(-3, 200) | st.sampled_from([2**64, -2**70, 1.5, None])


@SETTINGS
@given(st.lists(point, min_size=8, max_size=8), numbers, numbers, numbers, ccd_counts)
def test_free_ccd_functions(points, min_distance, tmax, tolerance, max_iterations):
    for name, k in CCD_ARITY.items():
        fn = getattr(diffipc, name)
        survives(fn, *points[:k], min_distance=min_distance, tmax=tmax, tolerance=tolerance,
                 max_iterations=max_iterations)
        survives(fn, *points[:k - 1])


@SETTINGS
@given(st.lists(point, min_size=8, max_size=8), numbers, numbers, numbers, ccd_counts)
def test_ccd_objects(points, min_distance, tmax, rescaling, max_iterations):
    survives(diffipc.TightInclusionCCD, tmax, max_iterations, rescaling)
    survives(diffipc.AdditiveCCD, max_iterations, rescaling)
    tight = diffipc.TightInclusionCCD(max_iterations=1000)
    additive = diffipc.AdditiveCCD(max_iterations=1000)
    for ccd in (tight, additive):
        for name, k in CCD_ARITY.items():
            survives(getattr(ccd, name), *points[:k], min_distance=min_distance, tmax=tmax)
        survives(setattr, ccd, "conservative_rescaling", rescaling)
        survives(setattr, ccd, "max_iterations", max_iterations)
    survives(setattr, tight, "tolerance", tmax)


@FEW
@given(positions, positions, numbers, st.sampled_from([None, 1, "HashGrid", diffipc.HashGrid(),
                                                        diffipc.BroadPhaseMethod.BVH]))
def test_step_size_functions(scene, v0, v1, min_distance, broad_phase):
    mesh, v = scene["mesh"], scene["v"]
    for a, b in ((v0, v1), (v, v0), (v, v + 0.01), (v0, v)):
        survives(diffipc.compute_collision_free_stepsize, mesh, a, b, min_distance, broad_phase)
        survives(diffipc.compute_collision_free_stepsize, mesh, a, b, min_distance, check_intersections=False,
                 narrow_phase_ccd=diffipc.AdditiveCCD(max_iterations=100))
        survives(diffipc.is_step_collision_free, mesh, a, b, min_distance, broad_phase)
        survives(diffipc.has_intersections, mesh, a, broad_phase)
    survives(diffipc.compute_collision_free_stepsize, mesh, v, v, narrow_phase_ccd=min_distance)
    candidates = diffipc.Candidates()
    candidates.build(mesh, v, v + 0.01, inflation_radius=0.01)
    survives(candidates.compute_collision_free_stepsize, mesh, v0, v1, min_distance)
    survives(candidates.is_step_collision_free, mesh, v0, v1, min_distance)
    survives(candidates.compute_collision_free_stepsize, mesh, v, v + 0.01, min_distance)


@FEW
@given(positions, positions, st.one_of(st.none(), indices), st.one_of(st.none(), indices), numbers, numbers)
def test_candidate_ccd(v0, v1, edges, faces, min_distance, tmax):
    for candidate in (diffipc.VertexVertexCandidate(0, 1), diffipc.EdgeVertexCandidate(0, 2),
                      diffipc.EdgeEdgeCandidate(0, 1), diffipc.FaceVertexCandidate(0, 3)):
        survives(candidate.ccd, v0, v1, edges, faces, min_distance, tmax)
        survives(candidate.ccd, v0, v1, min_distance=min_distance, tmax=tmax)
        survives(candidate.ccd, np.zeros((4, 3)), np.ones((4, 3)), edges, faces, min_distance, tmax)


# -------------------------------------------------------------------------------- friction

@FEW
@given(positions, numbers, numbers, st.one_of(numbers, positions), st.one_of(numbers, positions))
def test_friction_collisions_build(scene, v, dhat, kappa, mu_s, mu_k):
    mesh, rest, collisions = scene["mesh"], scene["v"], scene["collisions"]
    f = diffipc.FrictionCollisions()
    survives(f.build, mesh, v, collisions, dhat, kappa, mu_s)
    survives(f.build, mesh, rest, collisions, dhat, kappa, mu_s, mu_k)
    survives(f.build, mesh, rest, collisions, scene["barrier"], mu_s, mu_k)
    survives(f.build, mesh, rest, collisions, scene["barrier"], mu_s)
    survives(f.build, mesh, rest, collisions)


@FEW
@given(positions, positions, positions, numbers,
       st.sampled_from([diffipc.DiffWRT.REST_POSITIONS, diffipc.DiffWRT.LAGGED_DISPLACEMENTS,
                        diffipc.DiffWRT.VELOCITIES]) | numbers)
def test_friction_potential(scene, x, u, v, eps_v, wrt):
    mesh, rest, friction, barrier = scene["mesh"], scene["v"], scene["friction"], scene["barrier"]
    survives(diffipc.FrictionPotential, eps_v)
    D = diffipc.FrictionPotential(1e-3)
    zeros = np.zeros_like(rest)
    for fn in (D, D.gradient, D.hessian):
        survives(fn, friction, mesh, v)
    for args in ((x, u, v), (rest, zeros, v), (rest, u, zeros), (x, zeros, zeros)):
        survives(D.force, friction, mesh, *args, barrier, dmin=eps_v)
        survives(D.force_jacobian, friction, mesh, *args, barrier, wrt, dmin=eps_v)


# -------------------------------------------------------- mismatched meshes, empty meshes

def test_collisions_used_with_another_mesh(scene):
    """A collision set (or friction set, candidate set) built on one mesh, used with another
    mesh: ValueError, not an index out of range inside."""
    collisions, friction, other, ov = scene["collisions"], scene["friction"], scene["other"], scene["other_v"]
    barrier = scene["barrier"]
    for fn in (barrier, barrier.gradient, barrier.hessian):
        with pytest.raises(ValueError):
            fn(collisions, other, ov)
    with pytest.raises(ValueError):
        collisions.compute_minimum_distance(other, ov)
    D = diffipc.FrictionPotential(1e-3)
    for fn in (D, D.gradient, D.hessian):
        with pytest.raises(ValueError):
            fn(friction, other, ov)
    zeros = np.zeros_like(ov)
    with pytest.raises(ValueError):
        D.force(friction, other, ov, zeros, zeros, barrier)
    with pytest.raises(ValueError):
        D.force_jacobian(friction, other, ov, zeros, zeros, barrier, diffipc.DiffWRT.VELOCITIES)
    with pytest.raises(ValueError):
        diffipc.FrictionCollisions().build(other, ov, collisions, barrier, 0.5)
    candidates = diffipc.Candidates()
    candidates.build(scene["mesh"], scene["v"], scene["v"] + 0.01, inflation_radius=0.01)
    with pytest.raises(ValueError):
        diffipc.Collisions().build(candidates, other, ov, 0.1)
    with pytest.raises(ValueError):
        candidates.compute_collision_free_stepsize(other, ov, ov)
    with pytest.raises(ValueError):
        candidates.is_step_collision_free(other, ov, ov)


def test_empty_mesh_everywhere(scene):
    """A mesh of no vertices works (empty sets, full steps) or raises ValueError."""
    empty, v = scene["empty"], np.zeros((0, 3))
    c = diffipc.Collisions()
    survives(c.build, empty, v, 0.1)
    assert len(c) == 0
    barrier = scene["barrier"]
    assert survives(barrier, c, empty, v) in (None, 0.0)
    survives(barrier.gradient, c, empty, v)
    survives(barrier.hessian, c, empty, v)
    survives(c.compute_minimum_distance, empty, v)
    survives(diffipc.Candidates().build, empty, v, v)
    assert survives(diffipc.compute_collision_free_stepsize, empty, v, v) in (None, 1.0)
    survives(diffipc.is_step_collision_free, empty, v, v)
    survives(diffipc.has_intersections, empty, v)
    f = diffipc.FrictionCollisions()
    survives(f.build, empty, v, c, barrier, 0.5)
    D = diffipc.FrictionPotential(1e-3)
    for fn in (D, D.gradient, D.hessian):
        survives(fn, f, empty, v)
    survives(D.force, f, empty, v, v, v, barrier)
    survives(diffipc.world_bbox_diagonal_length, v)
    survives(TetrahedralMesh, v, np.zeros((0, 4), dtype=int))
    survives(diffipc.CollisionMesh.from_tetrahedra, v, np.zeros((0, 4), dtype=int))
    survives(TetrahedralMesh.from_surface, v, np.zeros((0, 3), dtype=int), 4)


# --------------------------------------------------------------- tetrahedral meshes, files

@SETTINGS
@given(positions, indices, counts, numbers)
def test_tetrahedral_mesh(v, t, resolution, size):
    survives(TetrahedralMesh, v, t)
    survives(TetrahedralMesh.create_cube, resolution, size)
    survives(TetrahedralMesh.create_box, [resolution, 1, 1], [size, 1.0, 1.0])
    survives(TetrahedralMesh.create_box, resolution, size)
    survives(TetrahedralMesh.create_beam, resolution, resolution, size, size)
    survives(TetrahedralMesh.from_surface, v, t, resolution)
    survives(diffipc.mesh.from_surface, v, t, resolution)
    survives(diffipc.icosphere, resolution, size)
    survives(diffipc.torus, resolution, resolution, size, size)


@FEW
@given(positions, st.one_of(numbers, positions), st.text(max_size=4))
def test_tetrahedral_mesh_methods(tets, x, density, version):
    mesh, rest = tets
    survives(mesh.compute_deformation_gradient, x)
    survives(mesh.lumped_masses, density)
    survives(mesh.to_msh_string, version)
    survives(diffipc.mesh.TetrahedralMesh.from_meshio, x)
    survives(diffipc.mesh.from_meshio, density)


def test_files(tmp_path, tets):
    mesh, _ = tets
    missing = os.fspath(tmp_path / "missing.msh")
    for fn in (TetrahedralMesh.from_msh, TetrahedralMesh.read_msh, TetrahedralMesh.from_file, diffipc.mesh.read,
               diffipc.mesh.read_msh, diffipc.read_mesh):
        survives_io(fn, missing)
    garbage = tmp_path / "garbage.msh"
    garbage.write_text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 3\n")
    for fn in (TetrahedralMesh.from_msh, diffipc.mesh.read, diffipc.read_mesh):
        survives_io(fn, os.fspath(garbage))
    survives_io(mesh.write_msh, os.fspath(tmp_path / "x.msh"), "9.9")
    survives_io(mesh.write_msh, os.fspath(tmp_path), "4.1")
    survives_io(diffipc.write_surface, os.fspath(tmp_path / "s.ply"), np.full((3, 3), np.nan), [[0, 1, 2]])
    survives_io(diffipc.mesh.write_surface, os.fspath(tmp_path / "s.obj"), np.zeros((3, 3)), [[0, 1, 5]])
    survives_io(diffipc.mesh.write_surface, os.fspath(tmp_path / "s.txt"), np.zeros((3, 3)), [[0, 1, 2]])


# --------------------------------------------------------------------------------- materials

MATERIALS = (NeoHookean, StableNeoHookean, FixedCorotated)


@SETTINGS
@given(st.one_of(numbers, positions), st.one_of(numbers, positions), st.text(max_size=5) | numbers)
def test_material_constructors(E, nu, model):
    for cls in MATERIALS:
        survives(cls, E, nu)
        survives(cls, 1e5, 0.3, derivatives=model)
    survives(Material, model, E, nu)
    survives(Material, "NeoHookean", E, nu)


@FEW
@given(positions, positions, positions, positions)
def test_material_methods(tets, F, Dm_inv, volume, x):
    mesh, rest = tets
    for cls in MATERIALS:
        m = cls(1e5, 0.3)
        survives(m.energy_density, F)
        survives(m.first_piola_kirchhoff_stress, F)
        survives(m.first_piola_kirchhoff_stress_analytic, F)
        survives(m.compute_elastic_forces, F, Dm_inv, volume)
        survives(m.compute_elastic_forces, np.tile(np.eye(3), (2, 1, 1)), Dm_inv, volume)
        for fn in (m.energy, m.gradient, m.hessian, m.parameter_gradient, m.gradient_parameter_jacobian):
            survives(fn, mesh, x)
            survives(fn, mesh, rest[:-1])
        survives(m.hessian, mesh, rest, F)
    per_element = NeoHookean(np.full(mesh.num_elements + 1, 1e5), 0.3)
    for fn in (per_element.energy, per_element.gradient, per_element.hessian):
        with pytest.raises(ValueError):
            fn(mesh, rest)


# ------------------------------------------------------------------------ collision handlers

@SETTINGS
@given(numbers, numbers, numbers, numbers, counts)
def test_collision_handler_constructors(kappa, dhat, mu, epsv, count):
    survives(IPCCollisionHandler, kappa, dhat, mu, epsv)
    survives(IPCCollisionHandler, broad_phase_method=count)
    survives(SimplifiedCollisionHandler, dhat, kappa, count)
    survives(diffipc.VertexRepulsion, dhat, kappa, count)


@FEW
@given(positions, st.one_of(st.none(), positions), st.lists(positions, min_size=4, max_size=4))
def test_collision_handler_methods(tets, x, velocities, pt):
    mesh, rest = tets
    ipc = IPCCollisionHandler(barrier_stiffness=10.0, dhat=0.1)
    simple = SimplifiedCollisionHandler()
    repulsion = diffipc.VertexRepulsion()
    for xx in (x, rest):
        survives(ipc.collisions, mesh, xx)
        survives(ipc.barrier_potential, mesh, xx)
        survives(ipc.compute_self_collision_forces, mesh, xx, velocities)
        survives(simple.colliding_pairs, mesh, xx)
        survives(simple.potential, mesh, xx)
        survives(simple.compute_self_collision_forces, mesh, xx)
        survives(repulsion.pairs, mesh, xx)
        survives(repulsion.energy, mesh, xx)
        survives(repulsion.forces, mesh, xx)
        survives(ipc.collisions, rest, xx)
    survives(ipc.barrier_function, x)
    survives(ipc.barrier_gradient, x)
    survives(ipc.point_triangle_distance, *pt)
    survives(diffipc.point_triangle_distances, *pt)


# ------------------------------------------------------------------------ solver, simulator

SOLVER_SETTINGS = ["dt", "gravity", "dhat", "barrier_stiffness", "friction_mu", "epsv", "ground_height",
                   "newton_tolerance", "max_newton_iterations", "dmin", "lagged_iterations", "derivatives",
                   "planes", "broad_phase_method", "max_line_search_steps", "polish_steps"]


@SETTINGS
@given(st.sampled_from(SOLVER_SETTINGS), st.one_of(numbers, counts, st.integers(-3, 6), positions, st.text(max_size=3)))
def test_solver_settings(name, value):
    survives(diffipc.IPCImplicitEulerSolver, **{name: value})


@pytest.fixture(scope="module")
def simulator():
    mesh = TetrahedralMesh.create_cube(1, 0.1)
    return diffipc.Simulator(mesh, NeoHookean(1e5, 0.4), diffipc.IPCImplicitEulerSolver())


@FEW
@given(positions, positions, indices, numbers, st.sampled_from([-1, 1.5, float("nan"), "3", None]))
def test_simulator_inputs(simulator, x, v, fixed, density, bad_steps):
    mesh = simulator.mesh
    survives(diffipc.Simulator, mesh, NeoHookean(1e5, 0.4), diffipc.IPCImplicitEulerSolver(), density)
    survives(diffipc.Simulator, x, NeoHookean(1e5, 0.4), diffipc.IPCImplicitEulerSolver())
    survives(diffipc.Simulator, mesh, density, diffipc.IPCImplicitEulerSolver())
    survives(diffipc.Simulator, mesh, NeoHookean(np.ones(mesh.num_elements + 2) * 1e5, 0.4),
             diffipc.IPCImplicitEulerSolver())
    before = (simulator.positions.copy(), simulator.velocities.copy())
    survives(simulator.set_state, x, v)
    survives(setattr, simulator, "positions", x)
    survives(setattr, simulator, "velocities", v)
    survives(setattr, simulator, "external_forces", x)
    survives(simulator.fix_vertices, fixed)
    survives(simulator.fix_vertices, [density])
    survives(simulator.rollout, bad_steps)
    np.testing.assert_array_equal(simulator.positions, before[0])
    simulator.set_state(*before)


@pytest.fixture(scope="module")
def rollout(simulator):
    sim = diffipc.Simulator(simulator.mesh, NeoHookean(1e5, 0.4), diffipc.IPCImplicitEulerSolver(ground_height=-0.0502))
    return sim, sim.rollout(2)


@FEW
@given(dx=positions, dv=positions,
       frames=hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=4, max_side=9), elements=floats))
def test_rollout_inputs(rollout, dx, dv, frames):
    sim, r = rollout
    for args in ((dx, dv), (frames, None), (None, frames), (frames, frames)):
        survives(r.backward, *args)
    before = (sim.positions.copy(), sim.velocities.copy())
    for steps, forces in ((2, frames), (1, dx)):
        try:
            sim.rollout(steps, forces=forces)
        except (ValueError, TypeError) as error:  # refused before any step: nothing changed
            assert str(error)
            np.testing.assert_array_equal(sim.positions, before[0])
        sim.set_state(*before)


@FEW
@given(frames=hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=4, max_side=9), elements=floats),
       steps=counts, junk=st.sampled_from([None, 3, "x", [None], [1.5], [[]]]))
def test_batched_rollouts(rollout, frames, steps, junk):
    sim, r = rollout
    before = (sim.positions.copy(), sim.velocities.copy())
    for args in (([sim, sim], 1), ([sim], steps), (junk, 1), ([sim, junk], 1)):
        try:
            diffipc.rollout_many(*args)
        except (ValueError, TypeError) as error:
            assert str(error)
            np.testing.assert_array_equal(sim.positions, before[0])
        sim.set_state(*before)
    try:
        diffipc.rollout_many([sim], 2, forces=[frames])
    except (ValueError, TypeError) as error:
        assert str(error)
    sim.set_state(*before)
    for args in ((junk,), ([r], [frames]), ([r], None, [frames]), ([r, r], [frames]), ([r], junk)):
        survives(diffipc.backward_many, *args)
    for args in ((lambda p: sim, junk, 1), (lambda p: sim, [1], steps)):
        survives(diffipc.distributed.sweep, *args, executor="local")
    survives(diffipc.distributed.evaluate, junk, 1, executor="local")
    survives(diffipc.distributed.evaluate, [sim], steps, executor="local")
    sim.set_state(*before)


# ---------------------------------------------------------------------- losses and optimisation

@SETTINGS
@given(positions, positions, indices, st.sampled_from([-1, 0, 5, -9, 1.5, "x", None]))
def test_losses(x, target, vertices, frame):
    for loss in (diffipc.losses.final_position_mse, diffipc.losses.centroid_distance,
                 diffipc.losses.chamfer_distance):
        survives(loss, x, target)
        survives(loss, x[None] if x.ndim == 2 else x, target, frame=frame)
    survives(diffipc.losses.chamfer_distance, x, target, vertices=vertices)
    survives(diffipc.losses.centroid_distance, x, target, masses=target)
    survives(diffipc.losses.trajectory_positions, x)


@FEW
@given(x0=positions, bounds=indices, number=numbers, method=st.sampled_from(["L-BFGS-B", "adam", "newton", 3]))
def test_optimisation_loops(rollout, x0, bounds, number, method):
    sim, _ = rollout
    quadratic = lambda x: (float(np.sum(np.asarray(x) ** 2)), 2 * np.asarray(x))  # noqa: E731
    survives(diffipc.optim.minimize, quadratic, x0, method=method, max_iterations=3)
    survives(diffipc.optim.minimize, quadratic, np.zeros(2), bounds=bounds, max_iterations=3)
    survives(diffipc.optim.minimize, quadratic, np.zeros(2), max_iterations=number, learning_rate=number)
    survives(diffipc.optim.face_adjacent_tetrahedra, bounds)
    # Malformed observations, parameters and controls are refused before any rollout.
    survives(diffipc.optim.fit_material, sim, x0, max_iterations=1)
    survives(diffipc.optim.fit_material, sim, np.zeros((3, 8, 3)), params=("density",), max_iterations=1)
    survives(diffipc.optim.fit_material, sim, np.zeros((3, 8, 3)), smoothness=number, max_iterations=1)
    survives(diffipc.optim.optimize_trajectory, sim, lambda r: (0.0, np.zeros_like(r.positions)), 2,
             controls=method, max_iterations=1)
    if x0.shape != (3,) or not np.all(np.isfinite(x0)):  # a finite 3-vector is a valid start
        survives(diffipc.optim.optimize_trajectory, sim, lambda r: (0.0, np.zeros_like(r.positions)), 2,
                 initial=x0, max_iterations=1)


# ------------------------------------------------------------------------------ verification

@FEW
@given(positions, numbers)
def test_verify_helpers(x, step):
    f = lambda y: float(np.sum(np.asarray(y) ** 2))  # noqa: E731
    g = lambda y: 2 * np.asarray(y, dtype=float).ravel()  # noqa: E731
    h = lambda y: 2 * np.eye(np.asarray(y).size)  # noqa: E731
    survives(diffipc.verify.check_gradient, f, g, x)
    survives(diffipc.verify.check_hessian, g, h, x)
    survives(diffipc.verify.finite_difference_gradient, f, x)
    survives(diffipc.verify.finite_difference_jacobian, g, x)
    survives(diffipc.verify.check_gradient, f, g, np.ones(3), step)
    survives(diffipc.verify.check_hessian, g, h, np.ones(3), 1e-6, step)
    survives(diffipc.verify.check_gradient, f, g, np.ones(3), floor=step)
    survives(diffipc.verify.finite_difference_gradient, f, np.ones(3), step)
    survives(diffipc.verify.check_gradient, step, g, np.ones(3))
    if not (isinstance(step, (int, float)) and 0 < step < math.inf):
        with pytest.raises((ValueError, TypeError, OverflowError)):
            diffipc.verify.check_gradient(f, g, np.ones(3), step)  # a bad tolerance is not a silent False


# --------------------------------------------------------------------------------- coverage

# Every public callable this file throws malformed input at.
COVERED = {
    # free functions
    "edges", "world_bbox_diagonal_length", "icosphere", "torus", "read_mesh", "write_surface",
    "point_point_distance", "point_point_distance_gradient", "point_point_distance_hessian",
    "point_edge_distance", "point_edge_distance_gradient", "point_edge_distance_hessian",
    "point_line_distance", "point_line_distance_gradient", "point_line_distance_hessian",
    "point_triangle_distance", "point_triangle_distance_gradient", "point_triangle_distance_hessian",
    "edge_edge_distance", "edge_edge_distance_gradient", "edge_edge_distance_hessian",
    "line_line_distance", "line_line_distance_gradient", "line_line_distance_hessian",
    "edge_edge_cross_squarednorm", "edge_edge_cross_squarednorm_gradient", "edge_edge_cross_squarednorm_hessian",
    "point_plane_distance", "point_plane_distance_gradient", "point_plane_distance_hessian",
    "point_plane_distance_from_normal", "point_plane_distance_from_normal_gradient",
    "point_plane_distance_from_normal_hessian",
    "point_edge_distance_type", "point_triangle_distance_type", "edge_edge_distance_type",
    "edge_edge_parallel_distance_type", "edge_edge_mollifier_threshold",
    "edge_edge_mollifier", "edge_edge_mollifier_gradient", "edge_edge_mollifier_hessian", "mollifier",
    "barrier", "barrier_first_derivative", "barrier_second_derivative",
    "project_to_psd", "project_to_pd", "initial_barrier_stiffness", "update_barrier_stiffness",
    "point_point_ccd", "point_edge_ccd", "edge_edge_ccd", "point_triangle_ccd",
    "compute_collision_free_stepsize", "is_step_collision_free", "has_intersections",
    "point_triangle_distances",
    # classes and their methods
    "CollisionMesh", "CollisionMesh.build_from_full_mesh", "CollisionMesh.from_tetrahedra",
    "CollisionMesh.vertices", "CollisionMesh.map_displacements", "CollisionMesh.with_planes",
    "Candidates", "Candidates.build", "Candidates.compute_collision_free_stepsize",
    "Candidates.is_step_collision_free", "Candidates.to_array",
    "VertexVertexCandidate", "EdgeVertexCandidate", "EdgeEdgeCandidate", "FaceVertexCandidate",
    "VertexVertexCandidate.ccd", "EdgeVertexCandidate.ccd", "EdgeEdgeCandidate.ccd", "FaceVertexCandidate.ccd",
    "Collisions", "Collisions.build", "Collisions.compute_minimum_distance", "Collisions.to_array",
    "VertexVertexCollision", "EdgeVertexCollision", "EdgeEdgeCollision",
    "FaceVertexCollision", "PlaneVertexCollision",
    "BarrierPotential", "ClampedLogBarrier", "ClampedLogSqBarrier", "CubicBarrier",
    "NormalizedClampedLogBarrier", "TwoStageBarrier",
    "ClampedLogBarrier.first_derivative", "ClampedLogBarrier.second_derivative", "ClampedLogBarrier.units",
    "ClampedLogSqBarrier.first_derivative", "ClampedLogSqBarrier.second_derivative", "ClampedLogSqBarrier.units",
    "CubicBarrier.first_derivative", "CubicBarrier.second_derivative", "CubicBarrier.units",
    "NormalizedClampedLogBarrier.first_derivative", "NormalizedClampedLogBarrier.second_derivative",
    "NormalizedClampedLogBarrier.units",
    "TwoStageBarrier.first_derivative", "TwoStageBarrier.second_derivative", "TwoStageBarrier.units",
    "BarrierPotential.gradient", "BarrierPotential.hessian",
    "TightInclusionCCD", "TightInclusionCCD.point_point_ccd", "TightInclusionCCD.point_edge_ccd",
    "TightInclusionCCD.edge_edge_ccd", "TightInclusionCCD.point_triangle_ccd",
    "AdditiveCCD", "AdditiveCCD.point_point_ccd", "AdditiveCCD.point_edge_ccd", "AdditiveCCD.edge_edge_ccd",
    "AdditiveCCD.point_triangle_ccd",
    "FrictionCollisions", "FrictionCollisions.build",
    "FrictionPotential", "FrictionPotential.gradient", "FrictionPotential.hessian", "FrictionPotential.force",
    "FrictionPotential.force_jacobian",
    "VertexRepulsion", "VertexRepulsion.pairs", "VertexRepulsion.energy", "VertexRepulsion.forces",
    "IPCImplicitEulerSolver", "Simulator", "Simulator.set_state", "Simulator.fix_vertices", "Simulator.rollout",
    "Rollout", "Rollout.backward",
    # diffipc.mesh
    "mesh.TetrahedralMesh", "mesh.TetrahedralMesh.create_cube", "mesh.TetrahedralMesh.create_box",
    "mesh.TetrahedralMesh.create_beam", "mesh.TetrahedralMesh.from_surface",
    "mesh.TetrahedralMesh.compute_deformation_gradient", "mesh.TetrahedralMesh.lumped_masses",
    "mesh.TetrahedralMesh.to_msh_string", "mesh.TetrahedralMesh.write_msh", "mesh.TetrahedralMesh.from_msh",
    "mesh.TetrahedralMesh.read_msh", "mesh.TetrahedralMesh.from_file", "mesh.TetrahedralMesh.from_meshio",
    "mesh.from_surface", "mesh.read", "mesh.read_msh", "mesh.from_meshio", "mesh.write_surface",
    # diffipc.material
    "material.Material", "material.NeoHookean", "material.StableNeoHookean", "material.FixedCorotated",
    "material.Material.energy_density", "material.Material.first_piola_kirchhoff_stress",
    "material.Material.first_piola_kirchhoff_stress_analytic", "material.Material.compute_elastic_forces",
    "material.Material.energy", "material.Material.gradient", "material.Material.hessian",
    "material.Material.parameter_gradient", "material.Material.gradient_parameter_jacobian",
    # diffipc.collision
    "collision.IPCCollisionHandler", "collision.IPCCollisionHandler.collisions",
    "collision.IPCCollisionHandler.barrier_potential", "collision.IPCCollisionHandler.compute_self_collision_forces",
    "collision.IPCCollisionHandler.barrier_function", "collision.IPCCollisionHandler.barrier_gradient",
    "collision.IPCCollisionHandler.point_triangle_distance",
    "collision.SimplifiedCollisionHandler", "collision.SimplifiedCollisionHandler.colliding_pairs",
    "collision.SimplifiedCollisionHandler.potential", "collision.SimplifiedCollisionHandler.compute_self_collision_forces",
    "rollout_many", "backward_many",
    # diffipc.distributed (init_local starts a cluster: python/tests/test_distributed.py)
    "distributed.sweep", "distributed.evaluate",
    # diffipc.losses, diffipc.optim
    "losses.final_position_mse", "losses.centroid_distance", "losses.chamfer_distance",
    "losses.trajectory_positions", "optim.minimize", "optim.fit_material", "optim.optimize_trajectory",
    "optim.face_adjacent_tetrahedra",
    # diffipc.verify
    "verify.check_gradient", "verify.check_hessian", "verify.finite_difference_gradient",
    "verify.finite_difference_jacobian",
}

# Public callables that take no arrays or numbers from the user, with the reason.
EXEMPT = {
    "verify.Check": "a result record, built by the check functions",
    "optim.History": "a result record, built by optim.minimize",
    "distributed.Result": "a result record, built by distributed.sweep and evaluate",
    "distributed.init_local": "starts a Ray cluster; its arguments are Ray's (python/tests/test_distributed.py)",
    "optim.OptimizeResult": "a result record, built by optim.minimize",
    "optim.MaterialFit": "a result record, built by optim.fit_material",
    "optim.TrajectoryResult": "a result record, built by optim.optimize_trajectory",
}
# Kinds of names exempt as a whole: enums (their members are fixed objects) and the
# IPC Toolkit broad-phase names (no arguments).
ENUMS = {"BroadPhaseMethod", "Derivatives", "DiffWRT", "PSDProjectionMethod", "EdgeEdgeDistanceType",
         "PointEdgeDistanceType", "PointTriangleDistanceType"}
BROAD_PHASES = {"BruteForce", "HashGrid", "SpatialHash", "BVH", "LBVH", "SweepAndPrune", "SweepAndTiniestQueue"}


def takes_no_arguments(obj):
    """Whether a callable takes nothing beyond self (from its signature when it has one)."""
    try:
        parameters = list(inspect.signature(obj).parameters.values())
    except (TypeError, ValueError):
        return False
    return all(p.name in ("self", "cls") for p in parameters)


def public_callables():
    """Public callables of diffipc and its public submodules: 'name' for diffipc's,
    'module.name' for a submodule's, 'Class.method' for methods (inherited ones under the
    class that defines them)."""
    found, seen = set(), set()
    modules = []
    for sub in (diffipc.mesh, diffipc.material, diffipc.collision, diffipc.verify, diffipc.losses, diffipc.optim,
                diffipc.distributed):
        prefix = sub.__name__.split(".")[-1] + "."
        modules.append((prefix, sub, list(getattr(sub, "__all__", []))))
    # diffipc's own names last, so that a class re-exported from a submodule keeps the
    # submodule's name; aliases (NormalCollisions, TangentialCollisions, ...) count once.
    modules.append(("", diffipc, [n for n in dir(diffipc) if not n.startswith("_")]))
    for prefix, module, names in modules:
        for name in names:
            obj = getattr(module, name)
            if inspect.ismodule(obj) or not callable(obj) or id(obj) in seen:
                continue
            seen.add(id(obj))
            if name in ENUMS or name in BROAD_PHASES:
                continue
            found.add(prefix + name)
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if attr.startswith("_") or isinstance(member, (property,)) or inspect.isclass(member):
                        continue
                    if type(member).__name__ == "getset_descriptor" or type(member).__name__ == "member_descriptor":
                        continue
                    target = getattr(obj, attr)
                    if not callable(target) or takes_no_arguments(target):
                        continue
                    found.add(f"{prefix}{name}.{attr}")
    return found


def test_every_public_callable_is_covered():
    found = public_callables()
    missing = sorted(found - COVERED - set(EXEMPT))
    assert not missing, f"public callables without malformed-input tests: {missing}"
    stale = sorted((COVERED | set(EXEMPT)) - found)
    assert not stale, f"COVERED/EXEMPT names that are no longer public callables: {stale}"
