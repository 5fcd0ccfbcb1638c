"""diffipc.Simulator and diffipc.IPCImplicitEulerSolver (issue 8) from Python: free fall is
exact, a cube dropped on the ground settles without penetrating or intersecting, rollouts
have the documented shapes and write readable frames, bad input raises ValueError before
any step, a step that does not converge raises RuntimeError and keeps the state, settings
and simulations pickle, and stepping releases the GIL. Small scenes (a cube of 2^3 cells)
keep the whole file to seconds in the dev build."""

import importlib.util
import pickle
import sys
import threading
import time

import numpy as np
import pytest

import diffipc
from diffipc.material import NeoHookean, StableNeoHookean
from diffipc.mesh import TetrahedralMesh

SIZE = 0.1
GROUND = -0.052  # 2 mm below the cube centred at the origin
DIAGNOSTICS = {"newton_iterations", "line_search_steps", "min_distance", "energy", "barrier_stiffness",
               "num_collisions", "symbolic_factorizations", "time", "seconds"}


def cube(resolution=2):
    return TetrahedralMesh.create_cube(resolution, SIZE)


def material():
    return NeoHookean(1e5, 0.4)


def dropped_cube(**settings):
    solver = diffipc.IPCImplicitEulerSolver(ground_height=GROUND, **settings)
    return diffipc.Simulator(cube(), material(), solver)


def test_free_fall_velocity_is_exact():
    # A rigid translation leaves the elastic gradient zero, so x_{t+1} = x_hat exactly:
    # v_t = g t, x_t = X + g h^2 t (t + 1) / 2 in steps of h.
    sim = diffipc.Simulator(cube(), material(), diffipc.IPCImplicitEulerSolver(dt=0.01, gravity=-9.8))
    rest = sim.positions.copy()
    result = sim.rollout(10)
    n, h = 10, 0.01
    np.testing.assert_allclose(result["velocities"][-1][:, 1], -9.8 * n * h, rtol=1e-9)
    np.testing.assert_allclose(result["velocities"][-1][:, [0, 2]], 0.0, atol=1e-12)
    np.testing.assert_allclose(result["positions"][-1] - rest, [[0, -9.8 * h * h * n * (n + 1) / 2, 0]] * len(rest),
                               rtol=1e-9, atol=1e-12)
    assert sim.num_steps == n and sim.time == pytest.approx(n * h)
    assert all(d["min_distance"] == np.inf and d["num_collisions"] == 0 for d in result["diagnostics"])


def test_gravity_as_a_vector():
    solver = diffipc.IPCImplicitEulerSolver(gravity=[1.0, 0.0, -2.0])
    assert solver.gravity == (1.0, 0.0, -2.0) and solver.gravity_vector == (1.0, 0.0, -2.0)
    sim = diffipc.Simulator(cube(), material(), solver)
    sim.step()
    np.testing.assert_allclose(sim.velocities, [[0.01, 0.0, -0.02]] * sim.mesh.num_vertices, atol=1e-12)
    assert diffipc.IPCImplicitEulerSolver().gravity == -9.8


def test_cube_settles_on_the_ground_without_penetration():
    sim = dropped_cube()
    mesh = sim.mesh
    collision_mesh = mesh.collision_mesh()
    boundary = mesh.boundary_vertices
    result = sim.rollout(40)
    positions = result["positions"]
    assert positions.shape == (41, 27, 3) and result["velocities"].shape == (41, 27, 3)
    assert len(result["diagnostics"]) == 40
    assert positions[:, :, 1].min() > GROUND
    for x in positions:
        assert not diffipc.has_intersections(collision_mesh, x[boundary])
    last = result["diagnostics"][-1]
    assert set(last) == DIAGNOSTICS
    assert last["num_collisions"] > 0 and 0 < last["min_distance"] < 1e-3
    assert last["barrier_stiffness"] > 0 and sim.barrier_stiffness == last["barrier_stiffness"]
    assert last["time"] == pytest.approx(0.4) and last["seconds"] > 0
    # At rest on the ground: slow, and about 2 mm lower than it started (the gap it fell).
    assert np.abs(result["velocities"][-1]).max() < 0.05
    assert positions[-1][:, 1].min() - GROUND < 1e-3
    energy = sim.mechanical_energy()
    assert np.isfinite(energy)


def test_step_returns_diagnostics_and_state_setters():
    sim = dropped_cube()
    d = sim.step()
    assert set(d) == DIAGNOSTICS and d["newton_iterations"] >= 1 and sim.num_steps == 1
    x = sim.positions + [0.0, 0.01, 0.0]
    v = np.zeros_like(x)
    v[:, 0] = 0.5
    sim.positions = x
    sim.velocities = v
    np.testing.assert_array_equal(sim.positions, x)
    np.testing.assert_array_equal(sim.velocities, v)
    sim.set_state(x, np.zeros_like(x))
    assert not sim.velocities.any()
    forces = np.zeros_like(x)
    forces[:, 1] = 1.0
    sim.external_forces = forces
    np.testing.assert_array_equal(sim.external_forces, forces)
    sim.fix_vertices([0, 3])
    assert sim.fixed_vertices.tolist() == [0, 3]
    before = sim.positions[[0, 3]].copy()
    sim.step()
    np.testing.assert_array_equal(sim.positions[[0, 3]], before)
    assert sim.masses.sum() == pytest.approx(1000.0 * SIZE**3)
    assert sim.density == 1000.0 and isinstance(sim.material, NeoHookean) and sim.mesh == cube()


def test_rollout_writes_frames_meshio_reads(tmp_path):
    meshio = pytest.importorskip("meshio")
    sim = dropped_cube()
    mesh = sim.mesh
    for suffix in ("ply", "obj"):
        pattern = str(tmp_path / suffix / ("frame_{:04d}." + suffix))
        result = sim.rollout(2, progress=False, frames=pattern)
        for t in range(3):
            read = meshio.read(pattern.format(t))
            np.testing.assert_allclose(read.points, result["positions"][t][mesh.boundary_vertices], rtol=1e-15)
            np.testing.assert_array_equal(read.cells_dict["triangle"], mesh.surface_faces)
    with pytest.raises(ValueError, match="frames"):
        sim.rollout(1, frames=str(tmp_path / "frame_{:04d}.vtk"))
    with pytest.raises(ValueError, match="frames"):
        sim.rollout(1, frames=str(tmp_path / "frame.ply"))


def test_progress_bar_is_optional(monkeypatch, capsys):
    sim = dropped_cube()
    if importlib.util.find_spec("tqdm") is not None:
        sim.rollout(2, progress=True)
        assert "2/2" in capsys.readouterr().err
    # Short rollouts show no bar by default; without tqdm a bar asked for is no error.
    sim.rollout(1)
    assert "1/1" not in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    result = sim.rollout(1, progress=True)
    assert len(result["diagnostics"]) == 1 and "1/1" not in capsys.readouterr().err
    result = sim.rollout(0)
    assert result["positions"].shape == (1, 27, 3) and result["diagnostics"] == []


@pytest.mark.parametrize("settings, name", [
    (dict(dt=0.0), "dt"), (dict(dt=-0.01), "dt"), (dict(dt=float("nan")), "dt"), (dict(dhat=0.0), "dhat"),
    (dict(friction_mu=-0.1), "friction_mu"), (dict(epsv=0.0), "epsv"), (dict(dmin=-1e-4), "dmin"),
    (dict(newton_tolerance=0.0), "newton_tolerance"), (dict(max_newton_iterations=0), "max_newton_iterations"),
    (dict(lagged_iterations=-1), "lagged_iterations"), (dict(barrier_stiffness=-1.0), "barrier_stiffness"),
    (dict(gravity=[0.0, 1.0]), "gravity"), (dict(gravity=float("inf")), "gravity"),
    (dict(ground_height=float("nan")), "ground_height"), (dict(derivatives="numeric"), "derivatives"),
    (dict(planes=[([0, 0, 0], [0, 0, 0])]), "planes"), (dict(planes=[([0, 0], [0, 1])]), "planes"),
])
def test_bad_settings_raise_value_error_naming_them(settings, name):
    with pytest.raises(ValueError, match=name):
        diffipc.IPCImplicitEulerSolver(**settings)


def test_bad_scenes_raise_value_error_before_any_step():
    solver = diffipc.IPCImplicitEulerSolver()
    with pytest.raises(ValueError, match="density"):
        diffipc.Simulator(cube(), material(), solver, density=-1.0)
    with pytest.raises(ValueError, match="oisson"):
        NeoHookean(1e5, 0.5)
    with pytest.raises(ValueError, match="oisson"):
        NeoHookean(1e5, -1.0)
    with pytest.raises(ValueError, match="ground_height"):
        diffipc.Simulator(cube(), material(), diffipc.IPCImplicitEulerSolver(ground_height=0.0))
    with pytest.raises(ValueError, match="planes"):
        diffipc.Simulator(cube(), material(), diffipc.IPCImplicitEulerSolver(planes=[([0.04, 0, 0], [-1, 0, 0])]))
    with pytest.raises(ValueError, match="per-element"):
        diffipc.Simulator(cube(), NeoHookean(np.full(5, 1e5), 0.4), solver)
    with pytest.raises(TypeError, match="material"):
        diffipc.Simulator(cube(), "rubber", solver)
    # Two overlapping cubes.
    a = cube()
    vertices = np.vstack([a.vertices, a.vertices + [0.05, 0.0, 0.0]])
    tets = np.vstack([a.tetrahedra, a.tetrahedra + a.num_vertices])
    with pytest.raises(ValueError, match="intersect"):
        diffipc.Simulator(TetrahedralMesh(vertices, tets), material(), solver)
    # Apart they simulate.
    apart = TetrahedralMesh(np.vstack([a.vertices, a.vertices + [0.15, 0.0, 0.0]]), tets)
    diffipc.Simulator(apart, material(), solver)


def test_bad_state_raises_and_keeps_the_state():
    sim = dropped_cube()
    x, v = sim.positions.copy(), sim.velocities.copy()
    bad = x.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="positions"):
        sim.positions = bad
    with pytest.raises(ValueError, match="velocities"):
        sim.velocities = np.full_like(x, np.inf)
    with pytest.raises(ValueError, match="positions"):
        sim.positions = x[:-1]
    with pytest.raises(ValueError, match="positions"):
        sim.positions = x - [0.0, 0.01, 0.0]  # below the ground
    with pytest.raises(ValueError, match="external_forces"):
        sim.external_forces = np.zeros((3, 3))
    with pytest.raises(ValueError):
        sim.fix_vertices([27])
    with pytest.raises(ValueError, match="indices"):
        sim.fix_vertices([-1])
    with pytest.raises(ValueError, match="num_steps"):
        sim.rollout(-1)
    np.testing.assert_array_equal(sim.positions, x)
    np.testing.assert_array_equal(sim.velocities, v)
    assert sim.num_steps == 0 and sim.time == 0.0 and sim.fixed_vertices.size == 0


def test_a_step_that_does_not_converge_raises_runtime_error_and_keeps_the_state():
    sim = dropped_cube(max_newton_iterations=1)
    x = sim.positions.copy()
    v = np.zeros_like(x)
    v[:, 1] = -1.0  # fast into the ground, 2 mm away: one Newton step cannot resolve the contact
    sim.velocities = v
    with pytest.raises(RuntimeError):
        sim.step()
    np.testing.assert_array_equal(sim.positions, x)
    np.testing.assert_array_equal(sim.velocities, v)
    assert sim.num_steps == 0 and sim.time == 0.0
    with pytest.raises(RuntimeError):
        sim.rollout(3)
    assert sim.num_steps == 0


def test_solver_settings_are_readable_and_pickle():
    solver = diffipc.IPCImplicitEulerSolver(
        dt=0.005, gravity=-3.0, dhat=2e-3, barrier_stiffness=1e4, friction_mu=0.3, epsv=1e-4,
        ground_height=-1.0, newton_tolerance=1e-6, max_newton_iterations=20, dmin=1e-4, lagged_iterations=2,
        derivatives="autodiff", planes=[([1.0, 0.0, 0.0], [-2.0, 0.0, 0.0])],
        broad_phase_method=diffipc.BroadPhaseMethod.BVH)
    assert (solver.dt, solver.gravity, solver.dhat, solver.barrier_stiffness) == (0.005, -3.0, 2e-3, 1e4)
    assert (solver.friction_mu, solver.epsv, solver.ground_height) == (0.3, 1e-4, -1.0)
    assert (solver.newton_tolerance, solver.max_newton_iterations, solver.dmin) == (1e-6, 20, 1e-4)
    assert solver.lagged_iterations == 2 and solver.derivatives == "autodiff"
    assert solver.planes == [([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0])]
    assert solver.broad_phase_method == diffipc.BroadPhaseMethod.BVH
    for s in (solver, diffipc.IPCImplicitEulerSolver()):
        copy = pickle.loads(pickle.dumps(s))
        assert copy == s and repr(copy) == repr(s)
    assert solver != diffipc.IPCImplicitEulerSolver()
    assert diffipc.IPCImplicitEulerSolver(derivatives=diffipc.Derivatives.AUTODIFF).derivatives == "autodiff"


def test_a_pickled_simulation_resumes_bit_for_bit():
    sim = dropped_cube()
    sim.fix_vertices([1])
    sim.rollout(3)
    copy = pickle.loads(pickle.dumps(sim))
    assert copy == sim and copy.num_steps == 3 and copy.barrier_stiffness == sim.barrier_stiffness
    a, b = sim.rollout(2), copy.rollout(2)
    np.testing.assert_array_equal(a["positions"], b["positions"])
    np.testing.assert_array_equal(a["velocities"], b["velocities"])


def test_handwritten_and_autodiff_derivatives_agree():
    results = []
    for derivatives in ("handwritten", "autodiff"):
        solver = diffipc.IPCImplicitEulerSolver(ground_height=GROUND, derivatives=derivatives)
        results.append(diffipc.Simulator(cube(), StableNeoHookean(1e5, 0.4), solver).rollout(5)["positions"])
    np.testing.assert_allclose(results[0], results[1], rtol=0, atol=1e-7)


def test_rollout_releases_the_gil():
    # While one thread steps, the main thread keeps running Python: the longest pause between
    # its ticks stays far below the longest step (a step holding the GIL would pause it for
    # the whole step). The cube's resolution grows until a step is long enough to tell (the
    # dev build needs a coarse one, the release build a finer one).
    for resolution in (2, 4, 8, 12):
        solver = diffipc.IPCImplicitEulerSolver(ground_height=GROUND)
        sim = diffipc.Simulator(cube(resolution), material(), solver)
        if sim.step()["seconds"] > 0.05:
            break
    result = {}
    worker = threading.Thread(target=lambda: result.setdefault("rollout", sim.rollout(6)))
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        sum(range(100))
    worker.join()
    longest_step = max(d["seconds"] for d in result["rollout"]["diagnostics"])
    longest_pause = np.diff(ticks).max()
    print(f"\nlongest step {longest_step:.3f} s, longest main-thread pause {longest_pause:.3f} s")
    assert longest_step > 0.05, "the scene is too fast to tell"
    assert longest_pause < 0.5 * longest_step
