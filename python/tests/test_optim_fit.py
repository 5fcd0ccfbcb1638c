"""diffipc.optim.fit_material and optimize_trajectory on small cubes, with gradients from
Rollout.backward: the material of a hanging cube is recovered from its trajectory, and a
thrown cube lands its centroid on a target after touching the ground."""

import numpy as np
import pytest

import diffipc
from diffipc import losses, optim
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh


def hanging_cube(youngs_modulus, poissons_ratio, dt=0.01):
    """A 10 cm cube (resolution 2) hanging from its fixed top vertices, at rest."""
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dt=dt, newton_tolerance=1e-8)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus=youngs_modulus, poissons_ratio=poissons_ratio), solver,
                            density=1000.0)
    y = np.asarray(mesh.vertices)[:, 1]
    sim.fix_vertices(np.flatnonzero(np.isclose(y, y.max())))
    return sim


def test_face_adjacent_tetrahedra_of_two_tets_sharing_a_face():
    tets = np.array([[0, 1, 2, 3], [1, 2, 3, 4], [4, 5, 6, 7]])
    assert optim.face_adjacent_tetrahedra(tets).tolist() == [[0, 1]]
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    pairs = optim.face_adjacent_tetrahedra(mesh.tetrahedra)
    # Every tetrahedron has 4 faces: the ones not on the boundary are shared by exactly two.
    interior_faces = 4 * mesh.num_elements - len(mesh.boundary_faces)
    assert len(pairs) * 2 == interior_faces
    assert len(np.unique(pairs, axis=0)) == len(pairs)


def test_fit_material_recovers_youngs_modulus_and_poissons_ratio():
    steps = 10
    observed = hanging_cube(1e5, 0.4).rollout(steps).positions
    sim = hanging_cube(5e5, 0.3)
    before = sim.positions.copy()
    fit = optim.fit_material(sim, observed, max_iterations=50, tol=1e-14, progress=False)
    assert fit.youngs_modulus == pytest.approx(1e5, rel=1e-2), fit.result
    assert fit.poissons_ratio == pytest.approx(0.4, rel=1e-2), fit.result
    assert np.array_equal(sim.positions, before) and sim.num_steps == 0  # sim itself not advanced
    assert fit.result.history.loss[-1] < 1e-2 * fit.result.history.loss[0]
    assert isinstance(fit.material, NeoHookean)


def test_fit_material_per_element_with_smoothness_recovers_a_uniform_modulus():
    steps = 5
    observed = hanging_cube(1e5, 0.4).rollout(steps).positions
    sim = hanging_cube(5e5, 0.4)
    fit = optim.fit_material(sim, observed, params=("youngs_modulus",), per_element=True, smoothness=1e-2,
                             max_iterations=20, progress=False)
    e = np.asarray(fit.youngs_modulus)
    assert e.shape == (sim.mesh.num_elements,)
    assert np.allclose(e, 1e5, rtol=1e-2), (e.min(), e.max(), fit.result)
    assert fit.poissons_ratio == 0.4  # not fitted: the material's


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"params": ("density",)}, "params"),
        ({"initial": {"youngs_modulus": -1.0}}, "initial"),
        ({"initial": {"shear": 1.0}}, "initial"),
        ({"smoothness": -1.0}, "smoothness"),
        ({"loss": "l1"}, "loss"),
        ({"poissons_ratio_bounds": (0.0, 0.6)}, "poissons_ratio_bounds"),
        ({"observed_positions": np.zeros((1, 27, 3))}, "observed_positions"),
        ({"sim": "cube"}, "sim"),
    ],
)
def test_fit_material_bad_input_raises_value_error_naming_the_argument(kwargs, name):
    sim = hanging_cube(1e5, 0.4)
    args = {"sim": sim, "observed_positions": np.zeros((3, 27, 3)) + sim.positions, **kwargs}
    with pytest.raises(ValueError, match=name):
        optim.fit_material(**args)


def ground_cube():
    """A 10 cm cube (resolution 2) 1 cm above the ground, frictionless, with a fixed barrier
    stiffness (the adjoint holds the stiffness fixed, so the objective is what it differentiates)."""
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dt=0.01, ground_height=-0.06, barrier_stiffness=1e3,
                                            newton_tolerance=1e-6)
    return diffipc.Simulator(mesh, NeoHookean(youngs_modulus=1e5, poissons_ratio=0.4), solver, density=1000.0)


def test_optimize_trajectory_throws_a_cube_onto_a_target_past_a_ground_contact():
    steps = 20
    reference = ground_cube()
    reference.velocities = np.tile([1.0, 0.5, 0.5], (reference.mesh.num_vertices, 1))
    target = reference.rollout(steps).positions[-1].mean(axis=0)
    sim = ground_cube()
    diagonal = np.linalg.norm(np.ptp(np.asarray(sim.mesh.vertices), axis=0))
    result = optim.optimize_trajectory(sim, lambda r: losses.centroid_distance(r, target), steps,
                                       initial=[0.0, 0.5, 0.0], max_iterations=50, tol=1e-10, progress=False)
    centroid = result.rollout.positions[-1].mean(axis=0)
    assert np.linalg.norm(centroid - target) <= 1e-3 * diagonal, (result.initial_velocity, result.result)
    assert any(d["num_collisions"] > 0 for d in result.rollout.diagnostics)
    assert result.initial_velocity.shape == (3,)


def test_optimize_trajectory_with_forces_lowers_the_loss():
    steps = 5
    sim = ground_cube()
    target = sim.positions.mean(axis=0) + [0.01, 0.0, 0.0]
    result = optim.optimize_trajectory(sim, lambda r: losses.centroid_distance(r, target), steps, controls="forces",
                                       max_iterations=10, tol=1e-16, progress=False)
    assert result.forces.shape == (steps, 3)
    assert result.result.fun < 1e-2 * result.result.history.loss[0]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"controls": "torques"}, "controls"),
        ({"num_steps": 0}, "num_steps"),
        ({"initial": [1.0, 2.0]}, "initial"),
        ({"loss": 3}, "loss"),
        ({"regularization": -1.0}, "regularization"),
    ],
)
def test_optimize_trajectory_bad_input_raises_value_error_naming_the_argument(kwargs, name):
    args = {"sim": ground_cube(), "loss": lambda r: losses.centroid_distance(r, [0.0, 0.0, 0.0]), "num_steps": 2,
            **kwargs}
    with pytest.raises(ValueError, match=name):
        optim.optimize_trajectory(**args)


def first_evaluation(run, **kwargs):
    """(value, gradient) of an optimisation's objective at its start point: the callback stops
    it after evaluating x0."""
    result = run(callback=lambda x, f, g: True, progress=False, **kwargs).result
    assert result.nfev == 1
    return result.fun, result.grad


def test_fit_material_objective_gradient_equals_central_differences():
    # Over log E (per element, with the smoothness term) and nu: the chain rule of the fit
    # (dL/dlog E = E dL/dE, nu summed over elements) on top of Rollout.backward.
    steps = 3
    observed = hanging_cube(1e5, 0.4).rollout(steps).positions
    sim = hanging_cube(2e5, 0.35)
    num_tets = sim.mesh.num_elements
    log_e = np.log(2e5) + np.linspace(-0.2, 0.2, num_tets)

    def objective(log_e, nu):
        return first_evaluation(lambda **kw: optim.fit_material(sim, observed, per_element=True, smoothness=0.1,
                                                                initial={"youngs_modulus": np.exp(log_e),
                                                                         "poissons_ratio": nu}, **kw))

    value, grad = objective(log_e, 0.35)
    assert grad.shape == (num_tets + 1,)
    h = 1e-5
    for k in (0, num_tets // 2):
        step = np.zeros(num_tets)
        step[k] = h
        fd = (objective(log_e + step, 0.35)[0] - objective(log_e - step, 0.35)[0]) / (2 * h)
        assert grad[k] == pytest.approx(fd, rel=1e-4, abs=1e-6 * np.abs(grad).max())
    fd = (objective(log_e, 0.35 + h)[0] - objective(log_e, 0.35 - h)[0]) / (2 * h)
    assert grad[-1] == pytest.approx(fd, rel=1e-4)


def test_optimize_trajectory_force_gradient_equals_central_differences():
    # A total force per step shared among the vertices by mass, here without contact.
    steps = 3
    sim = ground_cube()
    target = sim.positions.mean(axis=0) + [0.01, 0.02, 0.0]
    forces = np.random.default_rng(5).normal(scale=0.5, size=(steps, 3))

    def objective(u):
        return first_evaluation(lambda **kw: optim.optimize_trajectory(
            sim, lambda r: losses.centroid_distance(r, target), steps, controls="forces", initial=u,
            regularization=0.1, **kw))

    value, grad = objective(forces)
    h = 1e-5
    for idx in [(0, 0), (1, 1), (2, 2)]:
        step = np.zeros_like(forces)
        step[idx] = h
        fd = (objective(forces + step)[0] - objective(forces - step)[0]) / (2 * h)
        assert grad.reshape(steps, 3)[idx] == pytest.approx(fd, rel=1e-4)
