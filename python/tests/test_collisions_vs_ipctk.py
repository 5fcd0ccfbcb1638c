"""Collision sets and the barrier potential equal IPC Toolkit 1.6.1's on the same arrays.

Cases: the tutorial (bunny squashed to 1% height, dhat 1e-3), two-cubes-close.ply and a
generated 10,242-vertex icosphere squashed to 1% height; with and without dmin, with and
without area weighting. Value, gradient (norm of the difference) and Hessian (Frobenius
norm of the difference) agree to 1e-10 relative.
"""

import pathlib

import numpy as np
import pytest
import scipy.sparse

import diffipc

ipctk = pytest.importorskip("ipctk")
meshio = pytest.importorskip("meshio")

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"


def load(name):
    m = meshio.read(DATA / name)
    return np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])


def cases():
    V, F = load("bunny.ply")
    squashed = V.copy()
    squashed[:, 1] *= 0.01
    yield "bunny", V, F, squashed, 1e-3, 1e-5
    V, F = load("two-cubes-close.ply")
    yield "two-cubes-close", V, F, V, 1e-2, 1e-3
    # A generated 10,242-vertex sphere squashed like the bunny. (A squashed torus puts
    # vertices exactly on Voronoi boundaries of neighbouring triangles, where ipctk's and
    # diffipc's classifiers break the tie differently: same distance, different type.)
    V, F = diffipc.icosphere(5)
    squashed = V.copy()
    squashed[:, 1] *= 0.01
    yield "icosphere-10k", V, F, squashed, 1e-3, 1e-5


CASES = list(cases())


def counts(c):
    return [len(c.vv_collisions), len(c.ev_collisions), len(c.ee_collisions), len(c.fv_collisions)]


def rel(a, b):
    return np.linalg.norm(np.ravel(a - b)) / max(np.linalg.norm(np.ravel(b)), 1e-300)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("thick", [False, True], ids=["dmin0", "dmin"])
@pytest.mark.parametrize("area", [False, True], ids=["unweighted", "area-weighted"])
def test_collisions_and_barrier_potential_equal_ipctk(case, thick, area):
    _, rest, F, V, dhat, dmin = case
    dmin = dmin if thick else 0.0
    E = ipctk.edges(F)
    ours_mesh, theirs_mesh = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
    ours, theirs = diffipc.Collisions(), ipctk.NormalCollisions()
    ours.use_area_weighting = theirs.use_area_weighting = area
    ours.build(ours_mesh, V, dhat, dmin)
    theirs.build(theirs_mesh, V, dhat, dmin)
    assert counts(ours) == counts(theirs)
    assert sum(counts(ours)) > 0
    ours_w = sorted(c.weight for c in ours.fv_collisions + ours.ee_collisions + ours.ev_collisions + ours.vv_collisions)
    theirs_w = sorted(c.weight for c in theirs.fv_collisions + theirs.ee_collisions + theirs.ev_collisions + theirs.vv_collisions)
    assert np.allclose(ours_w, theirs_w, rtol=1e-12, atol=0)

    B, Bt = diffipc.BarrierPotential(dhat), ipctk.BarrierPotential(dhat, 1.0)
    assert B(ours, ours_mesh, V) == pytest.approx(Bt(theirs, theirs_mesh, V), rel=1e-10)
    assert rel(B.gradient(ours, ours_mesh, V), Bt.gradient(theirs, theirs_mesh, V)) < 1e-10
    for ours_psd, theirs_psd in [(diffipc.PSDProjectionMethod.NONE, ipctk.PSDProjectionMethod.NONE),
                                 (diffipc.PSDProjectionMethod.CLAMP, ipctk.PSDProjectionMethod.CLAMP)]:
        H = B.hessian(ours, ours_mesh, V, project_hessian_to_psd=ours_psd)
        Ht = Bt.hessian(theirs, theirs_mesh, V, project_hessian_to_psd=theirs_psd)
        assert isinstance(H, scipy.sparse.csc_matrix) and H.shape == Ht.shape
        assert scipy.sparse.linalg.norm(H - Ht) <= 1e-10 * scipy.sparse.linalg.norm(Ht)
    assert ours.compute_minimum_distance(ours_mesh, V) == pytest.approx(
        theirs.compute_minimum_distance(theirs_mesh, V), rel=1e-10)


def test_building_from_candidates_equals_building_from_the_mesh():
    _, rest, F, V, dhat, dmin = CASES[0]
    mesh = diffipc.CollisionMesh(rest, diffipc.edges(F), F)
    candidates = diffipc.Candidates()
    candidates.build(mesh, V, inflation_radius=(dhat + dmin) / 2)
    a, b = diffipc.Collisions(), diffipc.Collisions()
    a.build(candidates, mesh, V, dhat, dmin)
    b.build(mesh, V, dhat, dmin=dmin)
    assert counts(a) == counts(b) and a.to_array("fv").tolist() == b.to_array("fv").tolist()


def test_autodiff_path_equals_handwritten_on_the_tutorial():
    _, rest, F, V, dhat, _ = CASES[0]
    mesh = diffipc.CollisionMesh(rest, diffipc.edges(F), F)
    c = diffipc.Collisions()
    c.build(mesh, V, dhat)
    hw = diffipc.BarrierPotential(dhat)
    ad = diffipc.BarrierPotential(dhat, derivatives=diffipc.Derivatives.AUTODIFF)
    assert rel(ad.gradient(c, mesh, V), hw.gradient(c, mesh, V)) < 1e-10
    assert scipy.sparse.linalg.norm(ad.hessian(c, mesh, V) - hw.hessian(c, mesh, V)) <= 1e-9 * scipy.sparse.linalg.norm(hw.hessian(c, mesh, V))


def test_bad_input_raises_value_error():
    _, rest, F, V, dhat, _ = CASES[0]
    mesh = diffipc.CollisionMesh(rest, diffipc.edges(F), F)
    c = diffipc.Collisions()
    with pytest.raises(ValueError, match="dhat"):
        c.build(mesh, V, 0.0)
    with pytest.raises(ValueError, match="dhat"):
        diffipc.BarrierPotential(-1.0)
    with pytest.raises(ValueError, match="dmin"):
        c.build(mesh, V, dhat, -1e-3)
    with pytest.raises(ValueError, match="vertices"):
        c.build(mesh, V[:-1], dhat)
    bad = V.copy()
    bad[10, 2] = np.inf
    with pytest.raises(ValueError, match="vertices.*finite"):
        c.build(mesh, bad, dhat)
    c.build(mesh, V, dhat)
    other_V, other_F = load("cube.ply")
    other = diffipc.CollisionMesh(other_V, diffipc.edges(other_F), other_F)
    with pytest.raises(ValueError):
        diffipc.BarrierPotential(dhat)(c, other, other_V)
    with pytest.raises(TypeError):
        c.build(mesh, V)


@pytest.fixture
def single_threaded_ipctk():
    threads = ipctk.get_num_threads()
    ipctk.set_num_threads(1)
    yield
    ipctk.set_num_threads(threads)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("area", [False, True], ids=["unweighted", "area-weighted"])
def test_improved_max_approximator_equals_ipctk(case, area, single_threaded_ipctk):
    """Against ipctk run single-threaded with its HashGrid: ipctk merges edge-edge correction
    terms by (edge pair, type) without orienting the type, so its multi-threaded result
    depends on insertion order (run to run ~1e-4 on the bunny); single-threaded with a broad
    phase that orders pairs (smaller edge first), like diffipc's, it is deterministic."""
    _, rest, F, V, dhat, dmin = case
    E = ipctk.edges(F)
    ours_mesh, theirs_mesh = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
    ours = diffipc.Collisions(use_area_weighting=area, use_improved_max_approximator=True)
    theirs = ipctk.NormalCollisions()
    theirs.use_area_weighting = area
    theirs.collision_set_type = ipctk.NormalCollisions.CollisionSetType.IMPROVED_MAX_APPROX
    ours.build(ours_mesh, V, dhat, dmin)
    theirs.build(theirs_mesh, V, dhat, dmin, broad_phase=ipctk.HashGrid())
    if area:
        # Area-weighted correction terms that cancel (|w| <= 1e-12 of the weights summed)
        # are dropped by diffipc; ipctk keeps their ~1e-17 residues as collisions.
        assert all(a <= b for a, b in zip(counts(ours), counts(theirs)))
    else:
        assert counts(ours) == counts(theirs)
    B, Bt = diffipc.BarrierPotential(dhat), ipctk.BarrierPotential(dhat, 1.0)
    assert B(ours, ours_mesh, V) == pytest.approx(Bt(theirs, theirs_mesh, V), rel=1e-10)
    assert rel(B.gradient(ours, ours_mesh, V), Bt.gradient(theirs, theirs_mesh, V)) < 1e-10
    H, Ht = B.hessian(ours, ours_mesh, V), Bt.hessian(theirs, theirs_mesh, V)
    assert scipy.sparse.linalg.norm(H - Ht) <= 1e-10 * scipy.sparse.linalg.norm(Ht)
