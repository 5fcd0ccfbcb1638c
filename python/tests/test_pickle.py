"""Every class of diffipc._core pickles and unpickles to an equal object with a useful repr;
collision sets and friction collision sets round-trip exactly; a process pool evaluates a
BarrierPotential on pickled objects and gets the same value."""

import multiprocessing
import operator
import pathlib
import pickle

import numpy as np
import pytest

import diffipc
from diffipc import _core

meshio = pytest.importorskip("meshio")

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"
DHAT = 1e-3


@pytest.fixture(scope="module")
def scene():
    m = meshio.read(DATA / "bunny.ply")
    rest, F = np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])
    E = diffipc.edges(F)
    mesh = diffipc.CollisionMesh(rest, E, F)
    V = rest.copy()
    V[:, 1] *= 0.01
    collisions = diffipc.Collisions()
    collisions.build(mesh, V, DHAT)
    return rest, E, F, V, mesh, collisions


def plane_scene():
    """A cube above a ground plane (plane-vertex collisions) with some area weighting."""
    m = meshio.read(DATA / "cube.ply")
    V, F = np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])
    V = V - V.min(axis=0) + [0.0, 1e-4, 0.0]
    mesh = diffipc.CollisionMesh(V, diffipc.edges(F), F).with_planes([([0.0, 0.0, 0.0], [0.0, 2.0, 0.0])])
    c = diffipc.Collisions(use_area_weighting=True)
    c.build(mesh, V, 1e-3)
    return V, mesh, c


def surface_of_full_mesh():
    """A collision mesh that maps to a larger full mesh (vertex 0 is interior)."""
    V = np.array([[0.3, 0.3, 0.3], [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    F = np.array([[1, 3, 2], [1, 2, 4], [1, 4, 3], [2, 3, 4]])
    return diffipc.CollisionMesh.build_from_full_mesh(V, diffipc.edges(F), F)


def rollout():
    """A rollout of a cube onto the ground with friction, one vertex fixed, re-lagged twice."""
    solver = diffipc.IPCImplicitEulerSolver(ground_height=-0.0505, friction_mu=0.3, lagged_iterations=2)
    sim = diffipc.Simulator(_core.TetrahedralMesh.create_cube(2, 0.1), _core.NeoHookean(1e5, 0.4), solver)
    sim.fix_vertices([0])
    return sim.rollout(2, forces=np.ones((2, 27, 3)))


def simulator():
    """A simulation of a small cube above the ground after two steps, one vertex fixed."""
    solver = diffipc.IPCImplicitEulerSolver(ground_height=-0.052)
    sim = diffipc.Simulator(_core.TetrahedralMesh.create_cube(2, 0.1), _core.NeoHookean(1e5, 0.4), solver)
    sim.fix_vertices([0])
    sim.rollout(2)
    return sim


def instances(scene):
    """At least one instance of every class of _core, by class name."""
    rest, E, F, V, mesh, collisions = scene
    candidates = diffipc.Candidates()
    candidates.build(mesh, V, inflation_radius=DHAT)
    friction = diffipc.FrictionCollisions()
    friction.build(mesh, V, collisions, DHAT, 100.0, 0.5, 0.3)
    per_vertex = diffipc.FrictionCollisions()
    mu = np.linspace(0.1, 0.9, mesh.num_vertices)
    per_vertex.build(mesh, V, collisions, diffipc.BarrierPotential(DHAT, 10.0), mu, mu / 2)
    thick = diffipc.Collisions(use_improved_max_approximator=True)
    thick.build(mesh, V, DHAT, 1e-4)
    Vp, plane_mesh, plane_collisions = plane_scene()
    plane_friction = diffipc.FrictionCollisions()
    plane_friction.build(plane_mesh, Vp, plane_collisions, 1e-3, 1.0, 0.2)
    out = {
        "AdditiveCCD": [diffipc.AdditiveCCD(), diffipc.AdditiveCCD(max_iterations=-1, conservative_rescaling=0.5)],
        "TightInclusionCCD": [diffipc.TightInclusionCCD(), diffipc.TightInclusionCCD(1e-4, 100, 0.7)],
        "BarrierPotential": [diffipc.BarrierPotential(DHAT),
                             diffipc.BarrierPotential(2e-3, 5.0, diffipc.CubicBarrier(), diffipc.Derivatives.AUTODIFF)],
        "FrictionPotential": [diffipc.FrictionPotential(1e-3),
                              diffipc.FrictionPotential(1e-2, diffipc.Derivatives.AUTODIFF)],
        "CollisionMesh": [mesh, plane_mesh, surface_of_full_mesh(), diffipc.CollisionMesh(rest[:, :2], E)],
        "Candidates": [candidates, diffipc.Candidates()],
        "Collisions": [collisions, thick, plane_collisions, diffipc.Collisions()],
        "FrictionCollisions": [friction, per_vertex, plane_friction, diffipc.FrictionCollisions()],
        "VertexVertexCandidate": [diffipc.VertexVertexCandidate(1, 2)],
        "EdgeVertexCandidate": [diffipc.EdgeVertexCandidate(3, 4)],
        "EdgeEdgeCandidate": [diffipc.EdgeEdgeCandidate(5, 6)],
        "FaceVertexCandidate": [diffipc.FaceVertexCandidate(7, 8)],
        "EdgeEdgeCollision": collisions.ee_collisions[:3],
        "FaceVertexCollision": collisions.fv_collisions[:3],
        "EdgeVertexCollision": thick.ev_collisions[:3] + collisions.ev_collisions[:3],
        "VertexVertexCollision": thick.vv_collisions[:3] + collisions.vv_collisions[:3],
        "PlaneVertexCollision": plane_collisions.pv_collisions[:3],
        "TetrahedralMesh": [_core.TetrahedralMesh.create_cube(2, 1.5)],
        "Material": [_core.Material("FixedCorotated", 2e5, 0.3),
                     _core.Material("NeoHookean", np.linspace(1e5, 2e5, 48), 0.4, diffipc.Derivatives.AUTODIFF)],
        "NeoHookean": [_core.NeoHookean(1e5, 0.4)],
        "StableNeoHookean": [_core.StableNeoHookean(), _core.StableNeoHookean(3e5, np.full(48, 0.35))],
        "FixedCorotated": [_core.FixedCorotated(4e5, 0.2, diffipc.Derivatives.AUTODIFF)],
        "VertexRepulsion": [_core.VertexRepulsion(0.05, 1e3, 10)],
        "IPCImplicitEulerSolver": [diffipc.IPCImplicitEulerSolver(),
                                   diffipc.IPCImplicitEulerSolver(0.005, [0.0, 0.0, -9.8], 2e-3, 1e4, 0.3,
                                                                  ground_height=-1.0, derivatives="autodiff",
                                                                  planes=[([1, 0, 0], [-1, 0, 0])])],
        "Simulator": [simulator()],
        "Rollout": [rollout()],
    }
    for name in ("ClampedLogBarrier", "NormalizedClampedLogBarrier", "ClampedLogSqBarrier", "CubicBarrier",
                 "TwoStageBarrier"):
        out[name] = [getattr(diffipc, name)()]
    # Enums: every member (a class attribute that is an instance of its class).
    for name in classes():
        cls = getattr(_core, name)
        members = [getattr(cls, m) for m in dir(cls) if m.isupper() and isinstance(getattr(cls, m, None), cls)]
        if name not in out and members:
            out[name] = members
    return out


def classes():
    return sorted(n for n in dir(_core) if isinstance(getattr(_core, n), type) and n == getattr(_core, n).__name__)


def test_every_class_pickles_to_an_equal_object(scene):
    objects = instances(scene)
    missing = [n for n in classes() if not objects.get(n)]
    assert not missing, f"classes without a pickling case (add one, and pickle support): {missing}"
    for name in classes():
        for obj in objects[name]:
            for protocol in (2, pickle.HIGHEST_PROTOCOL):
                copy = pickle.loads(pickle.dumps(obj, protocol=protocol))
                assert type(copy) is type(obj), name
                assert copy == obj, (name, obj)
            text = repr(obj)
            assert " object at 0x" not in text and text, name


def test_collision_sets_round_trip_exactly(scene):
    rest, E, F, V, mesh, collisions = scene
    copy = pickle.loads(pickle.dumps(collisions))
    assert copy is not collisions and len(copy) == len(collisions) > 0
    for kind in ("vv", "ev", "ee", "fv", "pv"):
        assert np.array_equal(copy.to_array(kind), collisions.to_array(kind)), kind
        assert getattr(copy, f"{kind}_collisions") == getattr(collisions, f"{kind}_collisions"), kind
    assert (copy.dhat, copy.dmin) == (collisions.dhat, collisions.dmin)
    assert repr(copy) == repr(collisions)
    B = diffipc.BarrierPotential(DHAT)
    assert B(copy, mesh, V) == B(collisions, mesh, V)
    assert np.array_equal(B.gradient(copy, mesh, V), B.gradient(collisions, mesh, V))
    friction = diffipc.FrictionCollisions()
    friction.build(mesh, V, collisions, DHAT, 100.0, 0.5)
    fcopy = pickle.loads(pickle.dumps(friction))
    assert fcopy == friction and np.array_equal(fcopy.normal_force_magnitudes, friction.normal_force_magnitudes)
    velocity = 1e-3 * np.sin(np.arange(V.size)).reshape(V.shape)
    D = diffipc.FrictionPotential(1e-3)
    assert D(fcopy, mesh, velocity) == D(friction, mesh, velocity)
    # The force recomputes the normal forces from the stored normal collisions.
    force = D.force(friction, mesh, rest, V - rest, velocity, B)
    assert np.array_equal(D.force(fcopy, mesh, rest, V - rest, velocity, B), force)
    # The options of the next build travel too.
    c = diffipc.Collisions(use_area_weighting=True, use_improved_max_approximator=True)
    c2 = pickle.loads(pickle.dumps(c))
    assert c2.use_area_weighting and c2.use_improved_max_approximator


def test_bad_states_raise(scene):
    rest, E, F, V, mesh, collisions = scene
    state = collisions.__getstate__()
    bad = dict(state, fv_ids=state["fv_ids"] + mesh.num_vertices)
    with pytest.raises(ValueError, match="fv"):
        diffipc.Collisions._from_state(bad)
    bad = dict(state, ee_f=np.full_like(state["ee_f"], np.nan))
    with pytest.raises(ValueError, match="ee"):
        diffipc.Collisions._from_state(bad)
    with pytest.raises(ValueError, match="ee_ids"):
        diffipc.Collisions._from_state(dict(state, ee_ids=state["ee_ids"][:, :3]))
    with pytest.raises(ValueError, match="dim"):
        diffipc.Collisions._from_state({k: v for k, v in state.items() if k != "dim"})
    with pytest.raises(ValueError, match="fv weight.*>= 0"):
        diffipc.Collisions._from_state(dict(state, fv_f=-state["fv_f"]))
    with pytest.raises(ValueError, match="ee eps_x.*>= 0"):
        diffipc.Collisions._from_state(dict(state, ee_f=state["ee_f"] * [-1.0, 1.0]))
    with pytest.raises(ValueError, match="version"):
        diffipc.Collisions._from_state(dict(state, version=999))
    friction = diffipc.FrictionCollisions()
    friction.build(mesh, V, collisions, DHAT, 100.0, 0.5)
    fstate = friction.__getstate__()
    with pytest.raises(ValueError, match="ffv"):
        diffipc.FrictionCollisions._from_state(dict(fstate, ffv_f=fstate["ffv_f"][:-1]))
    with pytest.raises(ValueError):
        diffipc.FrictionCollisions._from_state(dict(fstate, normal_fv_ids=fstate["normal_fv_ids"][:-1],
                                                    normal_fv_f=fstate["normal_fv_f"][:-1]))


def test_process_pool_evaluates_pickled_potentials(scene):
    rest, E, F, V, mesh, collisions = scene
    B = diffipc.BarrierPotential(DHAT, 3.0)
    expected = B(collisions, mesh, V)
    # spawn, not fork: a forked child would inherit a rayon pool without its threads.
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        values = pool.starmap(operator.call, [(B, collisions, mesh, V), (B, collisions, mesh, V * 1.0)])
    assert values == [expected, expected]
