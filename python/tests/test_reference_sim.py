"""The ipctk + scipy reference simulator of the issue-8 benchmark (python/benchmarks/
ipctk_reference_sim.py): its own consistency, since it is the baseline diffipc is timed against."""

import pathlib
import sys

import numpy as np
import pytest

ipctk = pytest.importorskip("ipctk")
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))

from ipctk_reference_sim import ReferenceSimulator, boundary_faces, cube_mesh  # noqa: E402

SIZE = 0.1  # a 10 cm cube


def test_boundary_faces_are_the_outward_surface():
    vertices, tets = cube_mesh(3, SIZE)
    faces = boundary_faces(tets)
    assert len(faces) == 12 * 3**2
    # Divergence theorem: sum over outward faces of (p0 . (p1-p0) x (p2-p0)) / 6 = volume.
    p = vertices[faces]
    volume = np.einsum("fi,fi->", p[:, 0], np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])) / 6
    assert volume == pytest.approx(SIZE**3, rel=1e-12)


def test_elastic_gradient_and_hessian_match_finite_differences(rng):
    vertices, tets = cube_mesh(2, SIZE)
    sim = ReferenceSimulator(vertices, tets)
    x = vertices + 1e-3 * rng.normal(size=vertices.shape)
    d = rng.normal(size=vertices.shape)
    eps = 1e-6
    _, grad, _ = sim.elastic_derivatives(x, hessian=False)
    fd = (sim.elastic_energy(x + eps * d) - sim.elastic_energy(x - eps * d)) / (2 * eps)
    assert fd == pytest.approx(np.sum(grad * d), rel=1e-6)
    # Unclamped per-element Hessian of one tetrahedron against differences of the gradient.
    one = ReferenceSimulator(vertices[tets[0]], np.arange(4)[None])
    xe = x[tets[0]]
    h_fd = np.zeros((12, 12))
    for k in range(12):
        e = np.zeros(12)
        e[k] = eps
        gp = one.elastic_derivatives(xe + e.reshape(4, 3), hessian=False)[1].ravel()
        gm = one.elastic_derivatives(xe - e.reshape(4, 3), hessian=False)[1].ravel()
        h_fd[:, k] = (gp - gm) / (2 * eps)
    w, q = np.linalg.eigh(0.5 * (h_fd + h_fd.T))
    clamped = (q * np.maximum(w, 0)) @ q.T
    np.testing.assert_allclose(one.elastic_derivatives(xe)[2][0], clamped, atol=1e-6 * np.abs(h_fd).max())


def test_free_fall_centroid_is_exact():
    # No ground, no contact: sum_i m_i (x_i - xhat_i) = 0 at the solution (elastic forces sum
    # to zero), so the mass-weighted centroid velocity after n steps is exactly g dt n.
    vertices, tets = cube_mesh(2, SIZE)
    sim = ReferenceSimulator(vertices, tets, dt=0.01)
    n = 5
    for _ in range(n):
        info = sim.step()
        assert info["converged"]
    v_centroid = sim.masses @ sim.v / sim.masses.sum()
    np.testing.assert_allclose(v_centroid, [0.0, -9.8 * 0.01 * n, 0.0], rtol=0, atol=1e-8)


def test_cube_dropped_on_ground_settles_without_penetration():
    vertices, tets = cube_mesh(3, SIZE)
    ground = vertices[:, 1].min() - 0.01  # dropped from 1 cm
    sim = ReferenceSimulator(vertices, tets, dt=0.01, ground_height=ground)
    lowest = np.inf
    touched = False
    for _ in range(30):
        info = sim.step()
        assert info["converged"]
        # Projected Newton with backtracking: the energy never increases within a solve.
        for before, after in info["energy_history"]:
            assert after <= before
        lowest = min(lowest, sim.x[:, 1].min() - ground)
        touched |= np.isfinite(info["min_distance"])
        assert not sim.has_intersections()
    assert touched  # the ground barrier was active
    assert 0 < lowest < sim.dhat
    # At rest on the ground: velocities decayed, resting gap inside (0, dhat).
    assert np.abs(sim.v).max() < 1e-3
    assert 0 < sim.x[:, 1].min() - ground < sim.dhat


def test_ground_friction_slows_a_sliding_cube():
    vertices, tets = cube_mesh(2, SIZE)
    ground = vertices[:, 1].min() - 1e-4  # starts inside dhat: in contact from step one
    speeds = {}
    for mu in (0.0, 0.5):
        sim = ReferenceSimulator(vertices, tets, dt=0.01, ground_height=ground, friction_mu=mu)
        sim.v[:, 0] = 1.0
        for _ in range(5):
            assert sim.step()["converged"]
        speeds[mu] = sim.masses @ sim.v[:, 0] / sim.masses.sum()
        assert sim.x[:, 1].min() > ground
    assert speeds[0.0] == pytest.approx(1.0, abs=1e-6)  # no friction: no horizontal force
    # Coulomb: deceleration about mu g = 4.9 m/s^2, so about 0.245 m/s lost in 0.05 s.
    assert 0.6 < speeds[0.5] < 0.9


def test_fixed_vertices_stay_and_the_rest_hangs():
    vertices, tets = cube_mesh(2, SIZE)
    top = np.flatnonzero(vertices[:, 1] == vertices[:, 1].max())
    sim = ReferenceSimulator(vertices, tets, dt=0.01, fixed_vertices=top)
    for _ in range(3):
        assert sim.step()["converged"]
    np.testing.assert_array_equal(sim.x[top], vertices[top])
    np.testing.assert_array_equal(sim.v[top], 0.0)
    bottom = vertices[:, 1] == vertices[:, 1].min()
    assert np.all(sim.x[bottom, 1] < vertices[bottom, 1])  # the free part sags under gravity
