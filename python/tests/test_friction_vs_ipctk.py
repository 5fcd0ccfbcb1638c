"""Lagged friction equal to IPC Toolkit 1.6.1's on the tutorial bunny, in the tutorial's form."""

import pathlib

import numpy as np
import pytest
import scipy.sparse

import diffipc

ipctk = pytest.importorskip("ipctk")
meshio = pytest.importorskip("meshio")

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"


@pytest.fixture(scope="module")
def bunny():
    m = meshio.read(DATA / "bunny.ply")
    V, F = np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])
    squashed = V.copy()
    squashed[:, 1] *= 0.01
    return V, ipctk.edges(F), F, squashed


@pytest.mark.parametrize("mu", [(0.5,), (0.5, 0.3)], ids=["mu", "mu_s-mu_k"])
def test_friction_equals_ipctk(bunny, mu):
    rest, E, F, V = bunny
    dhat, kappa, eps_v = 1e-3, 100.0, 1e-3
    velocity = 1e-3 * np.sin(0.7 * np.arange(V.size) + 0.3).reshape(V.shape)
    ours_mesh, theirs_mesh = diffipc.CollisionMesh(rest, E, F), ipctk.CollisionMesh(rest, E, F)
    ours_c, theirs_c = diffipc.Collisions(), ipctk.NormalCollisions()
    ours_c.build(ours_mesh, V, dhat)
    theirs_c.build(theirs_mesh, V, dhat)
    ours, theirs = diffipc.FrictionCollisions(), ipctk.TangentialCollisions()
    ours.build(ours_mesh, V, ours_c, dhat, kappa, *mu)  # the tutorial's form
    theirs.build(theirs_mesh, V, theirs_c, ipctk.BarrierPotential(dhat, kappa), *mu)
    assert len(ours) == len(theirs)
    also = diffipc.FrictionCollisions()
    also.build(ours_mesh, V, ours_c, diffipc.BarrierPotential(dhat, kappa), *mu)  # IPC Toolkit 1.6's form
    assert np.array_equal(also.normal_force_magnitudes, ours.normal_force_magnitudes)
    D, Dt = diffipc.FrictionPotential(eps_v), ipctk.FrictionPotential(eps_v)
    assert D(ours, ours_mesh, velocity) == pytest.approx(Dt(theirs, theirs_mesh, velocity), rel=1e-10)
    g, gt = D.gradient(ours, ours_mesh, velocity), Dt.gradient(theirs, theirs_mesh, velocity)
    assert np.linalg.norm(g - gt) <= 1e-10 * np.linalg.norm(gt)
    for psd, psd_t in [(diffipc.PSDProjectionMethod.NONE, ipctk.PSDProjectionMethod.NONE),
                       (diffipc.PSDProjectionMethod.CLAMP, ipctk.PSDProjectionMethod.CLAMP)]:
        H = D.hessian(ours, ours_mesh, velocity, project_hessian_to_psd=psd)
        Ht = Dt.hessian(theirs, theirs_mesh, velocity, project_hessian_to_psd=psd_t)
        assert scipy.sparse.linalg.norm(H - Ht) <= 1e-10 * scipy.sparse.linalg.norm(Ht)


def test_bad_input_raises(bunny):
    rest, E, F, V = bunny
    mesh = diffipc.CollisionMesh(rest, E, F)
    c = diffipc.Collisions()
    c.build(mesh, V, 1e-3)
    f = diffipc.FrictionCollisions()
    with pytest.raises(ValueError, match="mu"):
        f.build(mesh, V, c, 1e-3, 100.0, -0.5)
    with pytest.raises(ValueError, match="eps_v"):
        diffipc.FrictionPotential(0.0)
    f.build(mesh, V, c, 1e-3, 100.0, 0.5)
    with pytest.raises(ValueError, match="velocities"):
        diffipc.FrictionPotential(1e-3)(f, mesh, V[:-1])
    with pytest.raises(TypeError):
        f.build(mesh, V, c)
