"""Optimisation loops over differentiable rollouts.

- :func:`minimize`: a function of a parameter vector returning ``(value, gradient)``,
  minimised by scipy's L-BFGS-B or a numpy Adam, with optional bounds, a callback, a tqdm
  progress bar and the history of the loss and gradient norm.
- :func:`fit_material`: recovers Young's modulus (global or per tetrahedron, with a
  smoothness term) and Poisson's ratio from an observed trajectory.
- :func:`optimize_trajectory`: finds the initial velocity or per-step external forces that
  minimise a loss of the rollout (e.g. :func:`diffipc.losses.centroid_distance`).

Gradients come from :meth:`diffipc.Rollout.backward` (the adjoint of every step's optimality
condition), which holds the adaptive barrier stiffness and the lagged friction's contact set
fixed: scenes with contact should use a fixed ``barrier_stiffness`` in
:class:`diffipc.IPCImplicitEulerSolver` so that the objective is exactly what is
differentiated. Invalid arguments raise ValueError naming them.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from typing import Any, Callable, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import losses as _losses

__all__ = [
    "History",
    "OptimizeResult",
    "minimize",
    "MaterialFit",
    "fit_material",
    "face_adjacent_tetrahedra",
    "TrajectoryResult",
    "optimize_trajectory",
]

FunAndGrad = Callable[[np.ndarray], Tuple[float, ArrayLike]]


@dataclasses.dataclass
class History:
    """What an optimisation evaluated: ``loss`` and ``grad_norm`` (Euclidean norm of the
    gradient) at every evaluation of the function, in order, and ``iteration_loss`` /
    ``iteration_grad_norm`` at the iterate accepted by every iteration (for Adam, every
    evaluation is an iteration; entry 0 of the iteration arrays is the start point)."""

    loss: np.ndarray
    grad_norm: np.ndarray
    iteration_loss: np.ndarray
    iteration_grad_norm: np.ndarray


@dataclasses.dataclass
class OptimizeResult:
    """The outcome of :func:`minimize`: the best point ``x`` found, its ``fun`` and ``grad``,
    ``nit`` iterations, ``nfev`` evaluations, ``success`` (converged by the tolerance rather
    than stopped by the iteration limit or the callback), scipy's or Adam's ``message``, the
    ``method`` and the :class:`History`."""

    x: np.ndarray
    fun: float
    grad: np.ndarray
    nit: int
    nfev: int
    success: bool
    message: str
    method: str
    history: History


class _StopRequested(Exception):
    """Raised inside scipy's callback when the user's callback asks to stop."""


def _progress_bar(progress: Optional[bool], total: int, desc: str):
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        progress = bool(isatty and isatty())
    if not progress:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=desc, unit="it")


def _read_bounds(bounds: Any, n: int) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """``bounds`` as (lower, upper) arrays of length n with -inf/inf for None, or None."""
    if bounds is None:
        return None
    if hasattr(bounds, "lb") and hasattr(bounds, "ub"):  # scipy.optimize.Bounds
        lower = np.broadcast_to(np.asarray(bounds.lb, dtype=float), (n,)).copy()
        upper = np.broadcast_to(np.asarray(bounds.ub, dtype=float), (n,)).copy()
    else:
        try:
            pairs = list(bounds)
        except TypeError:
            raise ValueError("bounds: expected a sequence of (low, high) pairs or a scipy.optimize.Bounds") from None
        if len(pairs) != n:
            raise ValueError(f"bounds: expected {n} (low, high) pairs (one per entry of x0), got {len(pairs)}")
        lower, upper = np.empty(n), np.empty(n)
        for i, pair in enumerate(pairs):
            try:
                low, high = pair
                lower[i] = -np.inf if low is None else float(low)
                upper[i] = np.inf if high is None else float(high)
            except (TypeError, ValueError):
                raise ValueError(f"bounds: entry {i} is {pair!r}; expected a (low, high) pair of numbers or None") from None
    if np.any(np.isnan(lower)) or np.any(np.isnan(upper)) or np.any(lower > upper):
        bad = int(np.flatnonzero(np.isnan(lower) | np.isnan(upper) | (lower > upper))[0])
        raise ValueError(f"bounds: entry {bad} has low {lower[bad]} > high {upper[bad]} or a NaN")
    return lower, upper


def minimize(
    fun_and_grad: FunAndGrad,
    x0: ArrayLike,
    method: str = "L-BFGS-B",
    bounds: Any = None,
    callback: Optional[Callable[[np.ndarray, float, np.ndarray], Optional[bool]]] = None,
    max_iterations: int = 100,
    tol: Optional[float] = None,
    progress: Optional[bool] = None,
    learning_rate: float = 1e-2,
) -> OptimizeResult:
    """Minimises ``fun_and_grad(x) -> (value, gradient)`` from ``x0`` (a 1-D array).

    ``method``: ``"L-BFGS-B"`` (``scipy.optimize.minimize`` with ``jac=True``; ``tol`` passed
    to it, None: scipy's defaults) or ``"adam"`` (Kingma and Ba 2015 with
    :math:`\\beta_1 = 0.9, \\beta_2 = 0.999, \\epsilon = 10^{-8}` and step ``learning_rate``;
    it stops when the norm of the gradient, without the components that push against an
    active bound, is at most ``tol``; None: it runs ``max_iterations`` iterations).
    ``bounds``: None, a sequence of (low, high) pairs (None for no bound on a side) or a
    ``scipy.optimize.Bounds``; ``x0`` is clipped into them, Adam clips every iterate.
    ``callback(x, fun, grad)`` after every iteration; returning True stops the
    optimisation (``success`` False). ``progress``: a tqdm bar (None: when stderr is a
    terminal). Returns an :class:`OptimizeResult`; its ``x`` is the best point evaluated."""
    if not callable(fun_and_grad):
        raise ValueError(f"fun_and_grad: expected a callable returning (value, gradient), got {type(fun_and_grad).__name__}")
    try:
        x0 = np.array(x0, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"x0: expected a 1-D array of numbers ({error})") from None
    if x0.ndim != 1 or x0.size == 0:
        raise ValueError(f"x0: expected a non-empty 1-D array, got shape {x0.shape}")
    if not np.all(np.isfinite(x0)):
        raise ValueError("x0: contains NaN or infinity")
    if not isinstance(method, str) or method.lower() not in ("l-bfgs-b", "adam"):
        raise ValueError(f"method: expected \"L-BFGS-B\" or \"adam\", got {method!r}")
    method = "L-BFGS-B" if method.lower() == "l-bfgs-b" else "adam"
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)) or max_iterations < 1:
        raise ValueError(f"max_iterations: expected an integer >= 1, got {max_iterations!r}")
    if tol is not None and not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol >= 0):
        raise ValueError(f"tol: expected None or a finite number >= 0, got {tol!r}")
    if not (isinstance(learning_rate, (int, float)) and math.isfinite(learning_rate) and learning_rate > 0):
        raise ValueError(f"learning_rate: expected a finite number > 0, got {learning_rate!r}")
    if callback is not None and not callable(callback):
        raise ValueError(f"callback: expected None or a callable, got {type(callback).__name__}")
    box = _read_bounds(bounds, x0.size)
    if box is not None:
        x0 = np.clip(x0, *box)

    evaluations = []  # (x, value, gradient) in order

    def evaluate(x):
        value, grad = fun_and_grad(np.array(x, dtype=float))
        value = float(value)
        grad = np.asarray(grad, dtype=float)
        if grad.shape != x0.shape:
            raise ValueError(f"fun_and_grad: returned a gradient of shape {np.shape(grad)}, expected {x0.shape}")
        if not math.isfinite(value) or not np.all(np.isfinite(grad)):
            raise ValueError(f"fun_and_grad: returned a non-finite value or gradient at x = {x}")
        evaluations.append((np.array(x, dtype=float), value, grad.copy()))
        return value, grad

    iterations = []  # index into evaluations of every accepted iterate; entry 0 the start
    bar = _progress_bar(progress, max_iterations, f"diffipc {method}")
    stopped = False

    def after_iteration(index):
        nonlocal stopped
        iterations.append(index)
        x, value, grad = evaluations[index]
        if bar is not None:
            bar.update(1)
            bar.set_postfix(loss=f"{value:.4g}", grad=f"{np.linalg.norm(grad):.3g}")
        if callback is not None and callback(x.copy(), value, grad.copy()):
            stopped = True

    try:
        if method == "L-BFGS-B":
            nit, converged, message = _lbfgsb(evaluate, evaluations, after_iteration, x0, box, max_iterations, tol,
                                              lambda: stopped)
        else:
            nit, converged, message = _adam(evaluate, evaluations, after_iteration, x0, box, max_iterations, tol,
                                            learning_rate, lambda: stopped)
    finally:
        if bar is not None:
            bar.close()
    if nit is None:
        nit = len(iterations) - 1
    values = np.array([e[1] for e in evaluations])
    norms = np.array([np.linalg.norm(e[2]) for e in evaluations])
    best = int(np.argmin(values))
    x, value, grad = evaluations[best]
    history = History(loss=values, grad_norm=norms, iteration_loss=values[iterations],
                      iteration_grad_norm=norms[iterations])
    return OptimizeResult(x=x, fun=value, grad=grad, nit=nit, nfev=len(evaluations), success=converged and not stopped,
                          message=message, method=method, history=history)


def _lbfgsb(evaluate, evaluations, after_iteration, x0, box, max_iterations, tol, stopped):
    import scipy.optimize

    evaluate(x0)
    after_iteration(0)
    if stopped():
        return 0, False, "stopped by the callback"
    cache = {}

    def fun(x):
        key = x.tobytes()
        if key not in cache:
            evaluate(x)
            cache[key] = len(evaluations) - 1
        _, value, grad = evaluations[cache[key]]
        return value, grad

    def scipy_callback(xk):
        key = np.asarray(xk, dtype=float).tobytes()
        index = cache.get(key)
        if index is None:  # scipy accepted a point it did not evaluate here: evaluate it
            fun(np.asarray(xk, dtype=float))
            index = cache[key]
        after_iteration(index)
        if stopped():
            raise _StopRequested

    scipy_bounds = None if box is None else list(zip(box[0], box[1]))
    try:
        result = scipy.optimize.minimize(fun, x0, jac=True, method="L-BFGS-B", bounds=scipy_bounds, tol=tol,
                                         callback=scipy_callback, options={"maxiter": max_iterations})
    except _StopRequested:
        return None, False, "stopped by the callback"
    return int(result.nit), bool(result.success), str(result.message)


def _adam(evaluate, evaluations, after_iteration, x0, box, max_iterations, tol, learning_rate, stopped):
    beta1, beta2, eps = 0.9, 0.999, 1e-8
    x = x0.copy()
    m = np.zeros_like(x)
    v = np.zeros_like(x)
    _, grad = evaluate(x)
    after_iteration(0)
    for it in range(1, max_iterations + 1):
        if tol is not None and np.linalg.norm(_free_gradient(x, grad, box)) <= tol:
            return it - 1, True, f"the gradient norm is below tol = {tol}"
        if stopped():
            return it - 1, False, "stopped by the callback"
        m = beta1 * m + (1 - beta1) * grad
        v = beta2 * v + (1 - beta2) * grad * grad
        m_hat = m / (1 - beta1**it)
        v_hat = v / (1 - beta2**it)
        x = x - learning_rate * m_hat / (np.sqrt(v_hat) + eps)
        if box is not None:
            x = np.clip(x, *box)
        _, grad = evaluate(x)
        after_iteration(len(evaluations) - 1)
    if stopped():
        return max_iterations, False, "stopped by the callback"
    if tol is not None and np.linalg.norm(_free_gradient(x, grad, box)) <= tol:
        return max_iterations, True, f"the gradient norm is below tol = {tol}"
    return max_iterations, False, f"reached max_iterations = {max_iterations}" + (" (no tol given)" if tol is None else "")


def _free_gradient(x, grad, box):
    """The gradient without the components that push x out of an active bound."""
    if box is None:
        return grad
    lower, upper = box
    blocked = ((x <= lower) & (grad > 0)) | ((x >= upper) & (grad < 0))
    return np.where(blocked, 0.0, grad)
