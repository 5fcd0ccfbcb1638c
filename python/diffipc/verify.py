"""Check derivatives of functions written in Python against central finite differences.

``check_gradient(fun, grad, x)`` and ``check_hessian(grad, hess, x)`` return a
:class:`Check` (truthy when within tolerance) so a user can verify their own energies the
way diffipc's kernels are verified in Rust.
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


def _positive(name: str, value) -> float:
    """``value`` as a positive finite float, or ValueError naming it (a NaN tolerance would
    make every check fail silently, an infinite one pass)."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}") from None
    if not (value > 0 and np.isfinite(value)):
        raise ValueError(f"{name}: must be positive and finite, got {value}")
    return value


def _step(x: np.ndarray, relative_step: float) -> float:
    relative_step = _positive("relative_step", relative_step)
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
    tolerance, floor = _positive("tolerance", tolerance), _positive("floor", floor)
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
    tolerance, floor = _positive("tolerance", tolerance), _positive("floor", floor)
    analytic = _dense(hess(x))
    if analytic.shape != (x.size, x.size):
        raise ValueError(f"hess: returned shape {analytic.shape}, expected {(x.size, x.size)}")

    def differences(h):
        fd = finite_difference_jacobian(grad, x, h)
        return 0.5 * (fd + fd.T)

    return _best(analytic, differences, _steps(relative_step), floor, tolerance)
