"""diffipc.distributed on a local Ray cluster (2 CPUs, loopback only, no dashboard): a sweep
and a batched gradient evaluation give, bit for bit, the local results; Simulators and
Rollouts pickle compactly (the size of their arrays plus a small constant) to equal objects.
The cluster is started once for the module and shut down at its end."""

import copy
import os
import pickle
import sys

import numpy as np
import pytest

import diffipc
from diffipc import distributed
from diffipc.material import NeoHookean
from diffipc.mesh import TetrahedralMesh

STEPS = 3


def make_sim(param):
    mu, youngs_modulus = param
    mesh = TetrahedralMesh.create_cube(2, 0.1)
    solver = diffipc.IPCImplicitEulerSolver(ground_height=-0.0504, friction_mu=mu, barrier_stiffness=100.0)
    sim = diffipc.Simulator(mesh, NeoHookean(youngs_modulus, 0.4), solver)
    sim.velocities = np.tile([1.0, 0.0, 0.0], (mesh.num_vertices, 1))
    return sim


def loss(rollout):
    """The squared distance of the final centroid to a point 5 cm ahead."""
    offset = rollout.positions[-1].mean(axis=0) - [0.05, 0.0, 0.0]
    dx = np.zeros_like(rollout.positions)
    dx[-1] = 2 * offset / rollout.positions.shape[1]
    return float(offset @ offset), dx


PARAMS = [(0.1, 1e5), (0.3, 1e5), (0.1, 1e6), (0.5, 3e5)]


@pytest.fixture(scope="module")
def cluster():
    ray = pytest.importorskip("ray")
    distributed.init_local(num_cpus=2)
    # This file is not importable by the workers: its functions travel by value.
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    # Nothing off the loopback: the node and its workers are at 127.0.0.1.
    assert [n["NodeManagerAddress"] for n in ray.nodes()] == ["127.0.0.1"]
    worker = ray.remote(lambda: (ray.util.get_node_ip_address(), os.environ.get("RAYON_NUM_THREADS")))
    assert ray.get(worker.remote()) == ("127.0.0.1", "1")
    yield ray
    ray.cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    ray.shutdown()


def assert_same_results(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.param == y.param and x.loss == y.loss and x.error == y.error
        assert (x.gradients is None) == (y.gradients is None)
        for key in x.gradients or {}:
            np.testing.assert_array_equal(x.gradients[key], y.gradients[key], err_msg=key)
        np.testing.assert_array_equal(x.rollout.positions, y.rollout.positions)
        np.testing.assert_array_equal(x.rollout.velocities, y.rollout.velocities)


def test_sweep_on_ray_equals_the_local_sweep(cluster):
    local = distributed.sweep(make_sim, PARAMS, STEPS, loss, executor="local")
    # The local sweep is the plain loop.
    for p, r in zip(PARAMS[:2], local):
        rollout = make_sim(p).rollout(STEPS)
        value, dx = loss(rollout)
        assert r.loss == value and r.gradients["friction_mu"] == rollout.backward(dx)["friction_mu"]
    assert_same_results(distributed.sweep(make_sim, PARAMS, STEPS, loss), local)
    # Several points per task (rollout_many inside each task).
    assert_same_results(distributed.sweep(make_sim, PARAMS, STEPS, loss, batch_size=2), local)
    assert len({r.loss for r in local}) == len(PARAMS) and all(r.gradients["friction_mu"] != 0 for r in local)
    # A loss without derivatives: no backward pass; no rollouts sent back when not asked.
    slim = distributed.sweep(make_sim, PARAMS[:2], STEPS, lambda r: loss(r)[0], keep_rollouts=False)
    assert [r.loss for r in slim] == [r.loss for r in local[:2]]
    assert all(r.gradients is None and r.rollout is None for r in slim)


def test_evaluate_on_ray_equals_local_and_keeps_errors(cluster):
    sims = [make_sim(p) for p in PARAMS[:3]]
    n = sims[0].mesh.num_vertices
    forces = [None, np.full((STEPS, n, 3), 0.1), None]
    before = copy.deepcopy(sims)
    local = distributed.evaluate(sims, STEPS, loss, forces=forces, executor="local")
    remote = distributed.evaluate(sims, STEPS, loss, forces=forces, batch_size=3)
    assert_same_results(remote, local)
    assert all(a == b for a, b in zip(sims, before)), "evaluate must not advance the caller's simulations"
    # The same object twice is two simulations; a failing one is recorded with errors="keep".
    failing = make_sim((0.1, 1e5))
    failing.velocities = np.tile([0.0, -2.0, 0.0], (n, 1))
    hard = diffipc.Simulator(failing.mesh, failing.material,
                             diffipc.IPCImplicitEulerSolver(ground_height=-0.0504, max_newton_iterations=1))
    hard.velocities = failing.velocities
    kept = distributed.evaluate([sims[0], sims[0], hard], STEPS, loss, batch_size=3, errors="keep")
    assert kept[0].loss == kept[1].loss == local[0].loss
    assert kept[2].error and "step" in kept[2].error and kept[2].loss is None
    with pytest.raises(RuntimeError):
        distributed.evaluate([hard], STEPS, loss)


def test_pickles_are_compact_and_equal():
    sim = make_sim((0.3, 1e5))
    rollout = sim.rollout(STEPS)
    mesh = sim.mesh
    n, e = mesh.num_vertices, mesh.num_elements
    # The arrays that define them, as float64/int64: mesh vertices and tetrahedra, the state
    # (positions, velocities, external forces), and for the rollout its states and forces.
    mesh_bytes = 8 * (3 * n + 4 * e)
    sim_bytes = mesh_bytes + 8 * 9 * n
    rollout_bytes = mesh_bytes + 8 * 3 * n * (2 * (STEPS + 1) + STEPS) + 8 * 3 * n * STEPS
    for obj, data in ((sim, sim_bytes), (rollout, rollout_bytes)):
        blob = pickle.dumps(obj)
        assert len(blob) < 1.5 * data + 8192, (type(obj).__name__, len(blob), data)
        assert pickle.loads(blob) == obj
    # An unpickled simulation steps exactly as the original.
    copy_ = pickle.loads(pickle.dumps(sim))
    np.testing.assert_array_equal(copy_.rollout(2).positions, sim.rollout(2).positions)
