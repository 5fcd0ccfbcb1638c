"""Adaptive barrier stiffness equal to IPC Toolkit 1.6.1's, including the tutorial's loop."""

import pathlib

import numpy as np
import pytest

import diffipc

ipctk = pytest.importorskip("ipctk")
meshio = pytest.importorskip("meshio")

BARRIERS = ["ClampedLogBarrier", "NormalizedClampedLogBarrier", "ClampedLogSqBarrier", "CubicBarrier", "TwoStageBarrier"]


@pytest.mark.parametrize("name", BARRIERS)
def test_initial_barrier_stiffness_equals_ipctk(rng, name):
    for trial in range(300):
        diag, dhat, mass = 10 ** rng.uniform(-1, 1), 10 ** rng.uniform(-4, -2), 10 ** rng.uniform(-2, 2)
        dmin = [0.0, 1e-5, 1e-3][trial % 3]
        ge = rng.normal(size=30) * 10 ** rng.uniform(-3, 3)
        gb = rng.normal(size=30) * 10 ** rng.uniform(-10, -3) if trial % 5 else np.zeros(30)
        ours = diffipc.initial_barrier_stiffness(diag, getattr(diffipc, name)(), dhat, mass, ge, gb, dmin=dmin)
        theirs = ipctk.initial_barrier_stiffness(diag, getattr(ipctk, name)(), dhat, mass, ge, gb, dmin=dmin)
        assert ours == pytest.approx(theirs, rel=1e-12), (name, trial)


def test_update_barrier_stiffness_equals_ipctk(rng):
    for i in range(5000):
        diag, dmin = 10 ** rng.uniform(-1, 1), [0.0, 1e-9, 1e-4][i % 3]
        eps = (1e-9 * (diag + dmin)) ** 2
        prev, cur = eps * 10 ** rng.uniform(-2, 1), eps * 10 ** rng.uniform(-2, 1)
        k = 10 ** rng.uniform(0, 5)
        kmax = k * [1.5, 3.0, 100.0][i % 3]
        assert diffipc.update_barrier_stiffness(prev, cur, kmax, k, diag, dmin=dmin) == \
            ipctk.update_barrier_stiffness(prev, cur, kmax, k, diag, dmin=dmin)


def test_tutorial_stiffness_loop_equals_ipctk():
    """The tutorial: B on the squashed bunny, kappa from it, then updates as it is squashed further."""
    data = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"
    m = meshio.read(data / "bunny.ply")
    V, F = np.asarray(m.points, dtype=float), m.cells_dict["triangle"]
    E = ipctk.edges(F)
    dhat = 1e-3
    meshes = diffipc.CollisionMesh(V, E, F), ipctk.CollisionMesh(V, E, F)
    results = []
    for lib, mesh, collisions, B in [(diffipc, meshes[0], diffipc.Collisions(), diffipc.BarrierPotential(dhat)),
                                     (ipctk, meshes[1], ipctk.NormalCollisions(), ipctk.BarrierPotential(dhat, 1.0))]:
        vertices = V.copy()
        vertices[:, 1] *= 0.01
        collisions.build(mesh, vertices, dhat)
        grad_barrier = B.gradient(collisions, mesh, vertices)
        grad_energy = np.ones_like(grad_barrier)  # a stand-in for the elastic gradient
        diag = lib.world_bbox_diagonal_length(vertices)
        kappa, kappa_max = lib.initial_barrier_stiffness(diag, B.barrier, dhat, 1.0, grad_energy, grad_barrier)
        trace = [kappa, kappa_max]
        prev = collisions.compute_minimum_distance(mesh, vertices)
        for _ in range(4):
            vertices[:, 1] *= 0.5
            collisions.build(mesh, vertices, dhat)
            cur = collisions.compute_minimum_distance(mesh, vertices)
            kappa = lib.update_barrier_stiffness(prev, cur, kappa_max, kappa, diag)
            trace += [cur, kappa]
            prev = cur
        results.append(trace)
    assert results[0] == pytest.approx(results[1], rel=1e-10)


def test_bad_arguments_raise():
    g = np.ones(3)
    b = diffipc.ClampedLogBarrier()
    with pytest.raises(ValueError, match="bbox_diagonal"):
        diffipc.initial_barrier_stiffness(0.0, b, 1e-3, 1.0, g, g)
    with pytest.raises(ValueError, match="average_mass"):
        diffipc.initial_barrier_stiffness(1.0, b, 1e-3, -1.0, g, g)
    with pytest.raises(ValueError, match="grad_barrier"):
        diffipc.initial_barrier_stiffness(1.0, b, 1e-3, 1.0, g, np.ones(4))
    with pytest.raises(TypeError, match="barrier"):
        diffipc.initial_barrier_stiffness(1.0, "clamped log", 1e-3, 1.0, g, g)
    with pytest.raises(ValueError, match="min_distance"):
        diffipc.update_barrier_stiffness(1.0, np.nan, 1.0, 1.0, 1.0)
