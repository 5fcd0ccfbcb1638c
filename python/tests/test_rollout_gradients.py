"""Rollout.backward from Python: adjoint gradients against central finite differences of whole
rollouts on a cube sliding on the ground with friction (fixed barrier stiffness, solves polished
to rounding; the rows of ``python -m diffipc.verify``), the shapes of what it returns, and
malformed input. The Rust tests
(tests/rollout_gradients.rs) check every parameter kind on more scenes."""

import numpy as np
import pytest

import diffipc
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

STEPS = 3


def make_sim(youngs_modulus=1e5, poissons_ratio=0.4, density=1000.0, mu=0.3, v0=None, x0=None):
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(dhat=1e-3, ground_height=-0.0504, friction_mu=mu, barrier_stiffness=30.0,
                                            newton_tolerance=1e-14, max_newton_iterations=200, polish_steps=3)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus, poissons_ratio), solver, density=density)
    positions = sim.positions if x0 is None else x0
    velocities = np.tile([0.5, 0.0, 0.2], (mesh.num_vertices, 1)) if v0 is None else v0
    sim.set_state(positions, velocities)
    return sim


def loss_and_grad(rollout, weights):
    """L = sum_t w_t . x_t (a random linear functional): dL/dx_t = w_t."""
    return float(np.sum(rollout.positions * weights)), weights


@pytest.fixture(scope="module")
def base():
    rng = np.random.default_rng(7)
    sim = make_sim()
    weights = rng.uniform(-1, 1, (STEPS + 1, sim.mesh.num_vertices, 3))
    forces = rng.uniform(-1, 1, (STEPS, sim.mesh.num_vertices, 3))
    rollout = sim.rollout(STEPS, forces=forces)
    assert any(d["num_collisions"] > 0 for d in rollout.diagnostics)
    _, dl = loss_and_grad(rollout, weights)
    return sim, weights, forces, rollout, rollout.backward(dl)


def test_gradients_match_central_differences():
    # The rows of `python -m diffipc.verify`: every parameter kind on a cube sliding with friction.
    rows = diffipc.verify._rollout_rows(np.random.default_rng(7))
    assert len(rows) == 7 and all(error <= tolerance for _, error, tolerance in rows), rows


def test_gradient_shapes_and_kinds(base):
    sim, _, forces, rollout, grads = base
    n = sim.mesh.num_vertices
    assert grads["initial_positions"].shape == (n, 3) and grads["initial_velocities"].shape == (n, 3)
    assert grads["external_forces"].shape == (STEPS, n, 3)
    assert all(isinstance(grads[k], float) for k in ("youngs_modulus", "poissons_ratio", "density", "friction_mu"))
    # The rollout reads as before (a mapping of positions, velocities, diagnostics).
    assert rollout["positions"].shape == (STEPS + 1, n, 3) and len(rollout["diagnostics"]) == STEPS
    np.testing.assert_array_equal(rollout.external_forces, forces)
    assert rollout.num_steps == STEPS and "num_steps=3" in repr(rollout)
    # No loss, no gradient; a per-element material gives one entry per tetrahedron.
    zero = rollout.backward()
    assert not np.any(zero["initial_positions"]) and zero["youngs_modulus"] == 0.0
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    per_element = diffipc.Simulator(mesh, NeoHookean(np.full(mesh.num_elements, 1e5), 0.4),
                                    diffipc.IPCImplicitEulerSolver(ground_height=-0.0504)).rollout(2)
    g = per_element.backward(dloss_dvelocities=np.ones((3, mesh.num_vertices, 3)))
    assert g["youngs_modulus"].shape == (mesh.num_elements,) and g["poissons_ratio"].shape == (mesh.num_elements,)


def test_malformed_input_is_a_value_error(base):
    sim, _, _, rollout, _ = base
    n = sim.mesh.num_vertices
    with pytest.raises(ValueError, match="dloss_dpositions"):
        rollout.backward(np.zeros((STEPS, n, 3)))
    with pytest.raises(ValueError, match="dloss_dvelocities"):
        rollout.backward(dloss_dvelocities=np.zeros((STEPS + 1, n, 2)))
    bad = np.zeros((STEPS + 1, n, 3))
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="dloss_dpositions"):
        rollout.backward(bad)
    with pytest.raises(ValueError, match="dloss_dpositions"):
        rollout.backward("not an array")
    with pytest.raises(ValueError, match="forces"):
        make_sim().rollout(2, forces=np.zeros((3, n, 3)))
    with pytest.raises(ValueError, match="polish_steps"):
        diffipc.IPCImplicitEulerSolver(polish_steps=-1)
    with pytest.raises(KeyError):
        rollout["energy"]
