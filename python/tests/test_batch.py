"""diffipc.rollout_many and diffipc.backward_many: results equal, bit for bit, to running the
simulations and backward passes one by one in a Python loop; errors name the simulation; a
failing simulation leaves the others' rollouts on the exception."""

import copy

import numpy as np
import pytest

import diffipc
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

STEPS = 4


def make_sim(youngs_modulus=1e5, mu=0.3, v0=(0.5, 0.0, 0.2), max_newton_iterations=100):
    """A small cube (resolution 2) sliding on the ground with friction."""
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(ground_height=-0.0504, friction_mu=mu,
                                            max_newton_iterations=max_newton_iterations)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus, 0.4), solver)
    sim.velocities = np.tile(v0, (mesh.num_vertices, 1))
    return sim


def scenes():
    return [make_sim(), make_sim(3e5, 0.1), make_sim(1e5, 0.0, (0.0, -0.5, 0.0))]


def without_seconds(diagnostics):
    return [{k: v for k, v in d.items() if k != "seconds"} for d in diagnostics]


def assert_same_rollout(a, b):
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.velocities, b.velocities)
    np.testing.assert_array_equal(a.external_forces, b.external_forces)
    assert without_seconds(a.diagnostics) == without_seconds(b.diagnostics)


def assert_same_gradients(a, b):
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def test_rollout_many_and_backward_many_equal_the_loop_bit_for_bit():
    sims = scenes()
    n = sims[0].mesh.num_vertices
    rng = np.random.default_rng(3)
    forces = [None, rng.uniform(-1, 1, (STEPS, n, 3)), None]
    loop_sims = [copy.deepcopy(s) for s in sims]
    expected = [s.rollout(STEPS, forces=f) for s, f in zip(loop_sims, forces)]
    rollouts = diffipc.rollout_many(sims, STEPS, forces=forces)
    assert len(rollouts) == 3
    for r, e in zip(rollouts, expected):
        assert_same_rollout(r, e)
    # The simulations were advanced like the loop's.
    for s, e in zip(sims, loop_sims):
        assert s == e and s.num_steps == STEPS
    assert any(d["num_collisions"] > 0 for d in rollouts[0].diagnostics)

    dx = [rng.uniform(-1, 1, (STEPS + 1, n, 3)) for _ in sims]
    dv = [None, rng.uniform(-1, 1, (STEPS + 1, n, 3)), None]
    grads = diffipc.backward_many(rollouts, dx, dv)
    for g, r, x, v in zip(grads, expected, dx, dv):
        assert_same_gradients(g, r.backward(x, v))
    # No loss: zero gradients; the same rollout twice is fine (backward only reads it).
    zero = diffipc.backward_many([rollouts[0], rollouts[0]])
    assert not np.any(zero[1]["initial_positions"]) and zero[0]["youngs_modulus"] == 0.0


def test_progress_bar_and_empty_lists():
    pytest.importorskip("tqdm")
    sims = scenes()[:2]
    expected = [copy.deepcopy(s).rollout(2) for s in sims]
    for r, e in zip(diffipc.rollout_many(sims, 2, progress=True), expected):
        assert_same_rollout(r, e)
    assert diffipc.rollout_many([], 3) == [] and diffipc.backward_many([]) == []
    assert [r.num_steps for r in diffipc.rollout_many(sims, 0)] == [0, 0]


def test_bad_arguments_name_the_simulation():
    sims = scenes()[:2]
    n = sims[0].mesh.num_vertices
    with pytest.raises(ValueError, match=r"sims\[0\] and sims\[2\] are the same Simulator"):
        diffipc.rollout_many([sims[0], sims[1], sims[0]], 2)
    with pytest.raises(TypeError, match=r"sims\[1\]: expected a diffipc.Simulator"):
        diffipc.rollout_many([sims[0], "cube"], 2)
    with pytest.raises(TypeError, match="sims: expected a list"):
        diffipc.rollout_many("cube", 2)
    with pytest.raises(ValueError, match="num_steps"):
        diffipc.rollout_many(sims, -1)
    with pytest.raises(ValueError, match="forces: expected None or one entry"):
        diffipc.rollout_many(sims, 2, forces=[None])
    with pytest.raises(ValueError, match=r"forces\[1\]: expected shape \(2, 27, 3\)"):
        diffipc.rollout_many(sims, 2, forces=[None, np.zeros((2, n, 2))])
    # Nothing ran.
    assert [s.num_steps for s in sims] == [0, 0]
    rollouts = diffipc.rollout_many(sims, 2)
    with pytest.raises(TypeError, match=r"rollouts\[1\]"):
        diffipc.backward_many([rollouts[0], sims[0]])
    with pytest.raises(ValueError, match=r"dloss_dpositions\[1\]"):
        diffipc.backward_many(rollouts, [None, np.zeros((2, n, 3))])
    bad = np.zeros((3, n, 3))
    bad[0, 0, 0] = np.inf
    with pytest.raises(ValueError, match=r"dloss_dvelocities\[0\]"):
        diffipc.backward_many(rollouts, dloss_dvelocities=[bad, None])


def test_a_failing_simulation_is_named_and_the_others_are_kept():
    # One Newton iteration cannot solve a step of a cube hitting the ground fast.
    good, bad = make_sim(), make_sim(v0=(0.0, -2.0, 0.0), max_newton_iterations=1)
    with pytest.raises(RuntimeError, match=r"sims\[1\]") as info:
        diffipc.rollout_many([good, bad], STEPS)
    assert "sims[0]" not in str(info.value).split("failed:")[1].split(";")[0]
    partial = info.value.rollouts
    assert partial[0].num_steps == STEPS and partial[1].num_steps < STEPS
    # Each holds what the message says: the good one its final state, the failed one its last good state.
    assert good.num_steps == STEPS and bad.num_steps == partial[1].num_steps
    np.testing.assert_array_equal(bad.positions, partial[1].positions[-1])
