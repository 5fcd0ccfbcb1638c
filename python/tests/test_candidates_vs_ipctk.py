"""Candidates from every broad-phase method equal IPC Toolkit 1.6.1's (as sets)."""

import pathlib

import numpy as np
import pytest

import diffipc

ipctk = pytest.importorskip("ipctk")
meshio = pytest.importorskip("meshio")

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"


def load(name):
    m = meshio.read(DATA / name)
    V, F = np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])
    return V, ipctk.edges(F), F


def pair_set(candidates, kind):
    if kind == "vv":
        return {tuple(sorted((c.vertex0_id, c.vertex1_id))) for c in candidates.vv_candidates}
    if kind == "ev":
        return {(c.edge_id, c.vertex_id) for c in candidates.ev_candidates}
    if kind == "ee":
        return {tuple(sorted((c.edge0_id, c.edge1_id))) for c in candidates.ee_candidates}
    return {(c.face_id, c.vertex_id) for c in candidates.fv_candidates}


def scenes():
    V, E, F = load("bunny.ply")
    squashed = V.copy()
    squashed[:, 1] *= 0.01
    yield "bunny squashed", V, E, F, squashed, None, 1e-3
    V, E, F = load("two-cubes-close.ply")
    yield "two cubes close", V, E, F, V, None, 1e-2
    V0, E, F = load("thick-cloth/t0.ply")
    V1, _, _ = load("thick-cloth/t1.ply")
    yield "cloth swept t0 to t1", V0, E, F, V0, V1, 1e-3


@pytest.mark.parametrize("scene", list(scenes()), ids=lambda s: s[0])
def test_every_method_equals_ipctk(scene):
    _, rest, E, F, V0, V1, inflation = scene
    theirs_mesh = ipctk.CollisionMesh(rest, E, F)
    theirs = ipctk.Candidates()
    if V1 is None:
        theirs.build(theirs_mesh, V0, inflation_radius=inflation)
    else:
        theirs.build(theirs_mesh, V0, V1, inflation_radius=inflation)
    mesh = diffipc.CollisionMesh(rest, E, F)
    for method in diffipc.BroadPhaseMethod.ALL:
        ours = diffipc.Candidates()
        ours.build(mesh, V0, V1, inflation_radius=inflation, broad_phase_method=method)
        for kind in ("vv", "ev", "ee", "fv"):
            assert pair_set(ours, kind) == pair_set(theirs, kind), (method, kind)
        assert len(ours) == len(theirs.vv_candidates) + len(theirs.ev_candidates) + len(theirs.ee_candidates) + len(theirs.fv_candidates)


def test_2d_mesh_candidates_equal_ipctk():
    base = DATA / "mesh-2D"
    V0 = np.loadtxt(base / "V_t0.csv", delimiter=",")[:, :2]  # the third column is z = 0
    V1 = np.loadtxt(base / "V_t1.csv", delimiter=",")[:, :2]
    E = np.loadtxt(base / "E.csv", delimiter=",", dtype=np.int64) - 1  # one-based in the file
    theirs = ipctk.Candidates()
    theirs.build(ipctk.CollisionMesh(V0, E), V0, V1, inflation_radius=1e-3)
    mesh = diffipc.CollisionMesh(V0, E)
    for method in diffipc.BroadPhaseMethod.ALL:
        ours = diffipc.Candidates()
        ours.build(mesh, V0, V1, inflation_radius=1e-3, broad_phase_method=method)
        for kind in ("vv", "ev"):
            assert pair_set(ours, kind) == pair_set(theirs, kind), (method, kind)


def test_ipctk_style_broad_phase_objects_are_accepted():
    V, E, F = load("cube.ply")
    mesh = diffipc.CollisionMesh(V, E, F)
    a, b = diffipc.Candidates(), diffipc.Candidates()
    a.build(mesh, V, inflation_radius=0.6, broad_phase=diffipc.BVH())
    b.build(mesh, V, inflation_radius=0.6)
    assert a.to_array("fv").tolist() == b.to_array("fv").tolist() and len(a) > 0


def test_bad_input_raises():
    V, E, F = load("cube.ply")
    mesh = diffipc.CollisionMesh(V, E, F)
    c = diffipc.Candidates()
    with pytest.raises(ValueError, match="vertices_t0"):
        c.build(mesh, V[:5])
    with pytest.raises(ValueError, match="vertices_t1"):
        c.build(mesh, V, V[:, :2])
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="vertices_t0.*finite"):
        c.build(mesh, bad)
    with pytest.raises(ValueError, match="inflation_radius"):
        c.build(mesh, V, inflation_radius=-1.0)


def test_both_broad_phase_arguments_are_refused():
    V, E, F = load("cube.ply")
    mesh = diffipc.CollisionMesh(V, E, F)
    with pytest.raises(ValueError, match="broad_phase, broad_phase_method"):
        diffipc.Candidates().build(
            mesh, V, broad_phase=diffipc.BVH(), broad_phase_method=diffipc.BroadPhaseMethod.HASH_GRID
        )
    with pytest.raises(ValueError, match="broad_phase, broad_phase_method"):
        diffipc.Collisions().build(
            mesh, V, 0.1, broad_phase=diffipc.BVH(), broad_phase_method=diffipc.BroadPhaseMethod.BVH
        )
    # broad_phase=None next to a method is no conflict.
    diffipc.Candidates().build(mesh, V, broad_phase=None, broad_phase_method=diffipc.BroadPhaseMethod.BVH)


def test_a_dhat_whose_barrier_would_overflow_is_refused():
    V, E, F = load("cube.ply")
    mesh = diffipc.CollisionMesh(V, E, F)
    for make in (lambda: diffipc.BarrierPotential(1e150), lambda: diffipc.Collisions().build(mesh, V, 1e150)):
        with pytest.raises(ValueError, match="dhat.*at most 1e75"):
            make()
    with pytest.raises(ValueError, match="dmin.*at most 1e75"):
        diffipc.Collisions().build(mesh, V, 0.1, dmin=1e80)
