"""Check derivatives of functions written in Python against central finite differences.

``check_gradient(fun, grad, x)`` and ``check_hessian(grad, hess, x)`` return a
:class:`Check` (truthy when within tolerance) so a user can verify their own energies the
way diffipc's kernels are verified in Rust. ``python -m diffipc.verify`` prints the report of
:func:`report`: the material energies' assembled derivatives and the rollout gradients of
``Rollout.backward``, each against central differences.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

__all__ = ["STEP_LADDER", "Check", "check_gradient", "check_hessian", "finite_difference_gradient", "finite_difference_jacobian"]


@dataclass(frozen=True)
class Check:
    """Result of a derivative check.

    ``error`` is the relative error ``max|analytic - fd| / max(max|fd|, floor)``.
    """

    error: float
    tolerance: float
    analytic: np.ndarray
    finite_difference: np.ndarray

    @property
    def ok(self) -> bool:
        """Whether the error is within tolerance."""
        return bool(self.error <= self.tolerance)

    def __bool__(self) -> bool:
        return self.ok

    def __repr__(self) -> str:
        return f"Check(ok={self.ok}, error={self.error:.3e}, tolerance={self.tolerance:.1e})"


def _as_point(x) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"x: expected a 1-D array, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x: every entry must be finite")
    return x.copy()


def _step(x: np.ndarray, relative_step: float) -> float:
    if not relative_step > 0:
        raise ValueError(f"relative_step: must be positive, got {relative_step}")
    return relative_step * max(1.0, float(np.max(np.abs(x), initial=0.0)))


def finite_difference_gradient(fun: Callable, x, relative_step: float = 1e-6) -> np.ndarray:
    """Central differences ``(f(x + h e_i) - f(x - h e_i)) / 2h`` with ``h = relative_step * max(1, |x|_inf)``."""
    x = _as_point(x)
    h = _step(x, relative_step)
    g = np.empty_like(x)
    for i in range(x.size):
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        g[i] = (float(fun(xp)) - float(fun(xm))) / (2 * h)
    return g


def finite_difference_jacobian(fun: Callable, x, relative_step: float = 1e-6) -> np.ndarray:
    """Central-difference Jacobian of a vector function; column i is ``d fun / d x_i``."""
    x = _as_point(x)
    h = _step(x, relative_step)
    columns = []
    for i in range(x.size):
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        columns.append((np.ravel(_dense(fun(xp))) - np.ravel(_dense(fun(xm)))) / (2 * h))
    return np.stack(columns, axis=1)


def _dense(a) -> np.ndarray:
    if hasattr(a, "toarray"):
        a = a.toarray()
    return np.asarray(a, dtype=np.float64)


def _relative_error(analytic: np.ndarray, reference: np.ndarray, floor: float) -> float:
    diff = float(np.max(np.abs(analytic - reference), initial=0.0))
    if diff == 0.0:
        return 0.0
    return diff / max(float(np.max(np.abs(reference), initial=0.0)), floor)


#: Relative steps tried when none is given: no single step suits every function (near a
#: barrier's pole the step must be far below the distance), so the best of a decade ladder
#: is kept. A wrong derivative is wrong at every step and still fails.
STEP_LADDER = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)


def _best(analytic: np.ndarray, differences, steps, floor: float, tolerance: float) -> Check:
    best = None
    for step in steps:
        fd = differences(step)
        check = Check(_relative_error(analytic, fd, floor), tolerance, analytic, fd)
        if best is None or check.error < best.error:
            best = check
    return best


def _steps(relative_step):
    return STEP_LADDER if relative_step is None else (relative_step,)


def check_gradient(fun: Callable, grad: Callable, x, tolerance: float = 1e-6,
                   relative_step: float | None = None, floor: float = 1e-10) -> Check:
    """Compare ``grad(x)`` with central differences of ``fun`` at ``x``.

    With ``relative_step=None`` the best step of :data:`STEP_LADDER` is used.
    """
    x = _as_point(x)
    analytic = np.ravel(_dense(grad(x)))
    if analytic.shape != x.shape:
        raise ValueError(f"grad: returned shape {analytic.shape}, expected {x.shape}")
    return _best(analytic, lambda h: finite_difference_gradient(fun, x, h), _steps(relative_step), floor, tolerance)


def check_hessian(grad: Callable, hess: Callable, x, tolerance: float = 1e-6,
                  relative_step: float | None = None, floor: float = 1e-10) -> Check:
    """Compare ``hess(x)`` (dense or scipy.sparse) with central differences of ``grad`` at ``x``.

    With ``relative_step=None`` the best step of :data:`STEP_LADDER` is used.
    """
    x = _as_point(x)
    analytic = _dense(hess(x))
    if analytic.shape != (x.size, x.size):
        raise ValueError(f"hess: returned shape {analytic.shape}, expected {(x.size, x.size)}")

    def differences(h):
        fd = finite_difference_jacobian(grad, x, h)
        return 0.5 * (fd + fd.T)

    return _best(analytic, differences, _steps(relative_step), floor, tolerance)


def _material_rows(rng):
    """Each material's assembled energy, gradient and Hessian on a stretched, sheared cube."""
    from ..material import FixedCorotated, NeoHookean, StableNeoHookean
    from ..mesh import TetrahedralMesh

    mesh = TetrahedralMesh.create_cube(2, 0.1)
    rest = np.asarray(mesh.vertices, dtype=float)
    deformation = np.eye(3) + 0.15 * rng.uniform(-1, 1, (3, 3))
    x = (rest @ deformation.T + 1e-3 * rng.uniform(-1, 1, rest.shape)).ravel()
    shape = rest.shape
    rows = []
    for material in (NeoHookean(1e5, 0.4), StableNeoHookean(1e5, 0.4), FixedCorotated(1e5, 0.4)):
        energy = lambda y: material.energy(mesh, y.reshape(shape))  # noqa: E731
        gradient = lambda y: np.ravel(material.gradient(mesh, y.reshape(shape)))  # noqa: E731
        hessian = lambda y: material.hessian(mesh, y.reshape(shape))  # noqa: E731
        rows.append((f"{type(material).__name__} energy gradient", check_gradient(energy, gradient, x).error, 1e-6))
        rows.append((f"{type(material).__name__} energy Hessian", check_hessian(gradient, hessian, x).error, 1e-6))
    return rows


def _rollout_rows(rng, steps=3):
    """Rollout.backward against central differences of whole rollouts, per parameter kind: a
    cube sliding on the ground with friction (fixed barrier stiffness, solves polished)."""
    from .. import IPCImplicitEulerSolver, Simulator
    from ..material import NeoHookean
    from ..mesh import TetrahedralMesh

    mesh = TetrahedralMesh.create_cube(2, 0.1)
    n = mesh.num_vertices
    v0 = np.tile([0.5, 0.0, 0.2], (n, 1))
    forces = rng.uniform(-1, 1, (steps, n, 3))
    weights = rng.uniform(-1, 1, (steps + 1, n, 3))

    def run(E=1e5, nu=0.4, density=1000.0, mu=0.3, x0=None, v=v0, f=forces):
        solver = IPCImplicitEulerSolver(ground_height=-0.0504, friction_mu=mu, barrier_stiffness=30.0,
                                        newton_tolerance=1e-14, max_newton_iterations=200, polish_steps=3)
        sim = Simulator(mesh, NeoHookean(E, nu), solver, density=density)
        sim.set_state(sim.positions if x0 is None else x0, v)
        return sim.rollout(steps, forces=f, progress=False)

    base = run()
    grads = base.backward(weights)
    x0 = base.positions[0]
    dx, dv, df = (rng.uniform(-1, 1, a.shape) for a in (x0, v0, forces))
    loss = lambda r: float(np.sum(r.positions * weights))  # noqa: E731
    cases = [
        ("initial positions", lambda e: run(x0=x0 + e * dx), 1e-7, np.sum(grads["initial_positions"] * dx)),
        ("initial velocities", lambda e: run(v=v0 + e * dv), 1e-6, np.sum(grads["initial_velocities"] * dv)),
        ("external forces", lambda e: run(f=forces + e * df), 1e-5, np.sum(grads["external_forces"] * df)),
        ("Young's modulus", lambda e: run(E=1e5 + e), 0.1, grads["youngs_modulus"]),
        ("Poisson's ratio", lambda e: run(nu=0.4 + e), 1e-6, grads["poissons_ratio"]),
        ("density", lambda e: run(density=1000.0 + e), 1e-2, grads["density"]),
        ("friction coefficient", lambda e: run(mu=0.3 + e), 1e-6, grads["friction_mu"]),
    ]
    rows = []
    for name, rollout_at, eps, adjoint in cases:
        fd = (loss(rollout_at(eps)) - loss(rollout_at(-eps))) / (2 * eps)
        error = abs(fd - adjoint) / max(abs(fd), abs(adjoint), 1e-300)
        rows.append((f"rollout gradient: {name}", error, 1e-4))
    return rows


def report(seed: int = 0):
    """The rows of ``python -m diffipc.verify``: (name, worst relative error, tolerance) for the
    material energies' assembled gradient and Hessian (central differences, best step) and for
    rollout gradients by the adjoint (central differences of whole rollouts)."""
    rng = np.random.default_rng(seed)
    return _material_rows(rng) + _rollout_rows(rng)


def main() -> int:
    rows = report()
    width = max(len(name) for name, _, _ in rows)
    print(f"{'check':<{width}}  {'relative error':>14}  {'tolerance':>9}  ok")
    for name, error, tolerance in rows:
        print(f"{name:<{width}}  {error:>14.2e}  {tolerance:>9.0e}  {'yes' if error <= tolerance else 'NO'}")
    failing = [name for name, error, tolerance in rows if not error <= tolerance]
    print("all within tolerance" if not failing else f"out of tolerance: {', '.join(failing)}")
    return 1 if failing else 0
