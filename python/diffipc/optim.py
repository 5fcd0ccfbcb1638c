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

    cache = {}  # x's bytes -> index into evaluations: scipy asks for some points twice

    def fun(x):
        key = np.asarray(x, dtype=float).tobytes()
        if key not in cache:
            evaluate(x)
            cache[key] = len(evaluations) - 1
        _, value, grad = evaluations[cache[key]]
        return value, grad

    fun(x0)
    after_iteration(0)
    if stopped():
        return 0, False, "stopped by the callback"
    if box is not None and np.all(box[0] == box[1]):
        # The clipped start is the only feasible point (scipy's own answer for this case carries no nit).
        return 0, True, "all variables are fixed by their bounds"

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


# ---------------------------------------------------------------------------------------------
# Helpers over simulators


def _simulator_parts(sim) -> Tuple[Any, Any, Any, float, dict]:
    """(mesh, material, solver, density, state) of ``sim``, as it pickles: a copy is
    ``Simulator._from_state(*parts)``, with the same fixed vertices, held external forces,
    time and (adaptive) barrier stiffness."""
    from ._core import Simulator

    if not isinstance(sim, Simulator):
        raise ValueError(f"sim: expected a diffipc.Simulator, got {type(sim).__name__}")
    _, (mesh, material, solver, density, state) = sim.__reduce__()
    return mesh, material, solver, float(density), dict(state)


def _with_parameters(material, youngs_modulus, poissons_ratio):
    """A material of ``material``'s class, model and derivatives with other parameters."""
    cls, args = material.__reduce__()
    args = list(args)
    if isinstance(youngs_modulus, np.ndarray):
        youngs_modulus = youngs_modulus.tolist()
    args[-3], args[-2] = youngs_modulus, poissons_ratio
    return cls(*args)


def face_adjacent_tetrahedra(tetrahedra: ArrayLike) -> np.ndarray:
    """The pairs (a, b), a < b, of tetrahedra (T, 4) sharing a triangle face, as (P, 2) int64."""
    tets = np.asarray(tetrahedra, dtype=np.int64)
    if tets.ndim != 2 or tets.shape[1] != 4:
        raise ValueError(f"tetrahedra: expected shape (T, 4), got {tets.shape}")
    faces = np.sort(tets[:, [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]]], axis=2).reshape(-1, 3)
    owner = np.repeat(np.arange(len(tets)), 4)
    order = np.lexsort(faces.T[::-1])
    faces, owner = faces[order], owner[order]
    same = np.all(faces[1:] == faces[:-1], axis=1)
    pairs = np.stack([owner[:-1][same], owner[1:][same]], axis=1)
    return np.sort(pairs, axis=1)


def _rollout_positions_gradient(loss, rollout, shape):
    value, grad = loss(rollout)
    grad = np.asarray(grad, dtype=float)
    if grad.shape != shape:
        raise ValueError(f"loss: returned dloss_dpositions of shape {grad.shape}, expected {shape}")
    return float(value), grad


# ---------------------------------------------------------------------------------------------
# Material fitting


@dataclasses.dataclass
class MaterialFit:
    """The outcome of :func:`fit_material`: the recovered ``youngs_modulus`` (Pa; a float, or
    one per tetrahedron) and ``poissons_ratio``, the ``material`` built from them, the
    ``rollout`` of the best evaluation and the :class:`OptimizeResult` ``result`` (over the
    variables log E and nu)."""

    youngs_modulus: Any
    poissons_ratio: float
    material: Any
    rollout: Any
    result: OptimizeResult


_MATERIAL_PARAMS = ("youngs_modulus", "poissons_ratio")


def fit_material(
    sim,
    observed_positions: ArrayLike,
    params: Sequence[str] = ("youngs_modulus", "poissons_ratio"),
    initial: Optional[dict] = None,
    per_element: bool = False,
    smoothness: float = 0.0,
    loss: Any = "mse",
    method: str = "L-BFGS-B",
    max_iterations: int = 100,
    tol: Optional[float] = None,
    progress: Optional[bool] = None,
    callback: Optional[Callable[[np.ndarray, float, np.ndarray], Optional[bool]]] = None,
    poissons_ratio_bounds: Tuple[float, float] = (-0.9, 0.49),
    learning_rate: float = 0.05,
) -> MaterialFit:
    """Fits Young's modulus E and Poisson's ratio nu of ``sim``'s material so that a rollout
    from ``sim``'s current state (its positions, velocities, fixed vertices, held external
    forces; ``sim`` itself is not advanced) reproduces ``observed_positions`` (T+1, N, 3),
    entry 0 the start state (not fitted).

    ``params``: which of "youngs_modulus" and "poissons_ratio" to fit; the others keep the
    values of ``initial`` or of ``sim.material``. ``initial``: a dict of start values (None:
    the material's). The variables are log E (E > 0 throughout; one per tetrahedron when
    ``per_element``, with the smoothness term
    :math:`s \\sum_{(a, b)} (\\log E_a - \\log E_b)^2` over the tetrahedra sharing a face,
    ``s = smoothness``) and nu, bounded to ``poissons_ratio_bounds`` inside (-1, 0.5).

    ``loss``: "mse", the mean squared error of frames 1..T divided by the observed trajectory's
    mean squared displacement from its start
    :math:`\\sum_{k \\ge 1, i} \\|x_{ik} - o_{ik}\\|^2 / \\sum_{k \\ge 1, i} \\|o_{ik} - o_{i0}\\|^2`
    (dimensionless, 1 for a body that does not move), or a callable
    ``loss(rollout) -> (value, dloss_dpositions)``. ``method``, ``max_iterations``, ``tol``,
    ``progress``, ``callback``, ``learning_rate``: as in :func:`minimize`.

    The barrier stiffness and the lagged friction's contact set are held fixed by the gradient:
    use a fixed ``barrier_stiffness`` for a scene with contact. A rollout that fails
    (RuntimeError) stops the fit with that error."""
    from ._core import Simulator

    mesh, material, solver, density, state = _simulator_parts(sim)
    try:
        observed = np.asarray(observed_positions, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"observed_positions: expected an array (T+1, N, 3) ({error})") from None
    n = mesh.num_vertices
    if observed.ndim != 3 or observed.shape[1:] != (n, 3) or observed.shape[0] < 2:
        raise ValueError(f"observed_positions: expected shape (T+1, {n}, 3) with T >= 1, got {observed.shape}")
    if not np.all(np.isfinite(observed)):
        raise ValueError("observed_positions: contains NaN or infinity")
    num_steps = observed.shape[0] - 1
    if isinstance(params, str):
        params = (params,)
    params = tuple(params)
    if not params or any(p not in _MATERIAL_PARAMS for p in params) or len(set(params)) != len(params):
        raise ValueError(f"params: expected a non-empty subset of {_MATERIAL_PARAMS}, got {params!r}")
    if not (isinstance(smoothness, (int, float)) and math.isfinite(smoothness) and smoothness >= 0):
        raise ValueError(f"smoothness: expected a finite number >= 0, got {smoothness!r}")
    low_nu, high_nu = (float(b) for b in poissons_ratio_bounds)
    if not -1.0 < low_nu <= high_nu < 0.5:
        raise ValueError(f"poissons_ratio_bounds: expected -1 < low <= high < 0.5, got {poissons_ratio_bounds!r}")
    initial = dict(initial or {})
    unknown = set(initial) - set(_MATERIAL_PARAMS)
    if unknown:
        raise ValueError(f"initial: unknown parameters {sorted(unknown)}; expected keys of {_MATERIAL_PARAMS}")
    num_tets = mesh.num_elements
    e0 = np.asarray(initial.get("youngs_modulus", material.youngs_modulus), dtype=float)
    nu0 = np.asarray(initial.get("poissons_ratio", material.poissons_ratio), dtype=float)
    if per_element and "youngs_modulus" not in params:
        raise ValueError("per_element: fits one Young's modulus per tetrahedron; add 'youngs_modulus' to params")
    e_shape = (num_tets,) if per_element else ()
    if not per_element and e0.ndim == 1 and e0.size and np.ptp(e0) == 0:
        e0 = e0[0]  # a per-element material with one value throughout
    if e0.shape not in ((), e_shape) or not np.all(np.isfinite(e0)) or np.any(e0 <= 0):
        raise ValueError(f"initial: youngs_modulus must be positive, a number"
                         f"{' or one per tetrahedron' if per_element else ' (per_element=True fits one per tetrahedron)'}"
                         f", got shape {e0.shape}")
    if nu0.shape != () and np.ptp(nu0) == 0:
        nu0 = nu0.reshape(-1)[0]
    if nu0.shape != () or not low_nu <= float(nu0) <= high_nu:
        raise ValueError(f"initial: poissons_ratio must be one number in poissons_ratio_bounds, got {nu0!r}")
    log_e0 = np.broadcast_to(np.log(e0), e_shape).copy().reshape(-1)
    nu0 = float(nu0)
    fit_e, fit_nu = "youngs_modulus" in params, "poissons_ratio" in params
    pairs = face_adjacent_tetrahedra(mesh.tetrahedra) if per_element and smoothness > 0 else np.zeros((0, 2), int)

    if isinstance(loss, str):
        if loss != "mse":
            raise ValueError(f"loss: expected \"mse\" or a callable loss(rollout) -> (value, dloss_dpositions), got {loss!r}")
        scale = float(np.sum((observed[1:] - observed[0]) ** 2))
        if not scale > 0:
            raise ValueError("observed_positions: the observed body does not move; nothing to fit")

        def loss_fn(rollout):
            diff = np.asarray(rollout.positions) - observed
            diff[0] = 0.0
            return float(np.sum(diff * diff)) / scale, 2.0 * diff / scale
    elif callable(loss):
        loss_fn = loss
    else:
        raise ValueError(f"loss: expected \"mse\" or a callable, got {type(loss).__name__}")

    def unpack(z):
        log_e = z[: log_e0.size] if fit_e else log_e0
        nu = z[-1] if fit_nu else nu0
        e = np.exp(log_e)
        return (e if per_element else float(e[0])), float(nu), log_e

    best = {"value": np.inf, "rollout": None}

    def fun_and_grad(z):
        e, nu, log_e = unpack(z)
        fitted = _with_parameters(material, e, nu)
        simulator = Simulator._from_state(mesh, fitted, solver, density, state)
        rollout = simulator.rollout(num_steps, progress=False)
        value, dloss_dx = _rollout_positions_gradient(loss_fn, rollout, observed.shape)
        grads = rollout.backward(dloss_dpositions=dloss_dx)
        gradient = []
        if fit_e:
            g_e = np.asarray(grads["youngs_modulus"], dtype=float).reshape(-1)
            if not per_element:
                g_e = np.array([g_e.sum()])
            g_log_e = g_e * np.exp(log_e)  # dL/dlog E = E dL/dE
            if len(pairs):
                diff = log_e[pairs[:, 0]] - log_e[pairs[:, 1]]
                value += smoothness * float(diff @ diff)
                np.add.at(g_log_e, pairs[:, 0], 2.0 * smoothness * diff)
                np.add.at(g_log_e, pairs[:, 1], -2.0 * smoothness * diff)
            gradient.append(g_log_e)
        if fit_nu:
            gradient.append([float(np.sum(grads["poissons_ratio"]))])
        if value < best["value"]:
            best.update(value=value, rollout=rollout)
        return value, np.concatenate(gradient)

    z0, bounds = [], []
    if fit_e:
        z0.extend(log_e0)
        bounds.extend([(None, None)] * log_e0.size)
    if fit_nu:
        z0.append(nu0)
        bounds.append((low_nu, high_nu))
    result = minimize(fun_and_grad, np.array(z0), method=method, bounds=bounds, callback=callback,
                      max_iterations=max_iterations, tol=tol, progress=progress, learning_rate=learning_rate)
    e, nu, _ = unpack(result.x)
    return MaterialFit(youngs_modulus=e, poissons_ratio=nu, material=_with_parameters(material, e, nu),
                       rollout=best["rollout"], result=result)


# ---------------------------------------------------------------------------------------------
# Trajectory optimisation


@dataclasses.dataclass
class TrajectoryResult:
    """The outcome of :func:`optimize_trajectory`: ``initial_velocity`` (m/s; (3,) uniform or
    (N, 3) per vertex) or ``forces`` (N; (T, 3) total force per step or (T, N, 3) per vertex
    and step: the control's shape), the ``rollout`` of the best evaluation and the
    :class:`OptimizeResult` ``result``."""

    controls: str
    initial_velocity: Optional[np.ndarray]
    forces: Optional[np.ndarray]
    rollout: Any
    result: OptimizeResult


def optimize_trajectory(
    sim,
    loss: Callable[[Any], Tuple[float, ArrayLike]],
    num_steps: int,
    controls: str = "initial_velocity",
    per_vertex: bool = False,
    initial: Optional[ArrayLike] = None,
    regularization: float = 0.0,
    method: str = "L-BFGS-B",
    bounds: Any = None,
    max_iterations: int = 100,
    tol: Optional[float] = None,
    progress: Optional[bool] = None,
    callback: Optional[Callable[[np.ndarray, float, np.ndarray], Optional[bool]]] = None,
    learning_rate: float = 1e-2,
) -> TrajectoryResult:
    """Finds the controls of a ``num_steps`` rollout from ``sim``'s current state (``sim``
    itself is not advanced) that minimise ``loss(rollout) -> (value, dloss_dpositions)``
    (e.g. ``lambda r: diffipc.losses.centroid_distance(r, target)``) plus
    ``regularization`` :math:`\\cdot \\frac12 \\|u\\|^2` of the control vector u.

    ``controls="initial_velocity"``: the start velocity of the free vertices, one 3-vector for
    the whole body (m/s; ``per_vertex=True``: one per vertex, (N, 3)); the start positions are
    ``sim``'s. ``controls="forces"``: external forces (N) added to ``sim``'s held ones at every
    step: one total force per step (T, 3) spread over the free vertices in proportion to their
    masses (a uniform acceleration), or (``per_vertex=True``) one per vertex and step
    (T, N, 3). ``initial``: the start controls in that shape (None: ``sim``'s velocity of the
    first free vertex, or zero forces). ``bounds`` apply to the flattened controls.
    ``method``, ``max_iterations``, ``tol``, ``progress``, ``callback``, ``learning_rate``:
    as in :func:`minimize`; ``tol`` is absolute for Adam and relative to max(|f|, 1) for
    L-BFGS-B's decrease test, so a loss far below 1 needs a small ``tol`` (or a scaled loss).

    The adjoint holds the barrier stiffness and the lagged friction's contact set fixed: a
    scene with contact should use a fixed ``barrier_stiffness``."""
    from ._core import Simulator

    mesh, material, solver, density, state = _simulator_parts(sim)
    if not callable(loss):
        raise ValueError(f"loss: expected a callable loss(rollout) -> (value, dloss_dpositions), got {type(loss).__name__}")
    if isinstance(num_steps, bool) or not isinstance(num_steps, (int, np.integer)) or num_steps < 1:
        raise ValueError(f"num_steps: expected an integer >= 1, got {num_steps!r}")
    if controls not in ("initial_velocity", "forces"):
        raise ValueError(f"controls: expected \"initial_velocity\" or \"forces\", got {controls!r}")
    if not (isinstance(regularization, (int, float)) and math.isfinite(regularization) and regularization >= 0):
        raise ValueError(f"regularization: expected a finite number >= 0, got {regularization!r}")
    n = mesh.num_vertices
    fixed = np.asarray(state["fixed_vertices"], dtype=np.int64)
    free = np.ones(n, dtype=bool)
    free[fixed] = False
    if controls == "initial_velocity":
        shape = (n, 3) if per_vertex else (3,)
        velocities = np.asarray(state["velocities"], dtype=float)
        default = velocities if per_vertex else (velocities[free][0] if free.any() else np.zeros(3))
    else:
        shape = (num_steps, n, 3) if per_vertex else (num_steps, 3)
        default = np.zeros(shape)
    u0 = default if initial is None else initial
    try:
        u0 = np.array(u0, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"initial: expected an array of shape {shape} ({error})") from None
    if u0.shape != shape or not np.all(np.isfinite(u0)):
        raise ValueError(f"initial: expected finite controls of shape {shape}, got shape {u0.shape}")
    held_forces = np.asarray(state["external_forces"], dtype=float)
    # The fraction of a total force on each vertex: by mass over the free vertices.
    masses = np.where(free, np.asarray(sim.masses, dtype=float), 0.0)
    share = masses / masses.sum() if masses.sum() > 0 else masses
    positions_shape = (num_steps + 1, n, 3)
    best = {"value": np.inf, "rollout": None}

    def fun_and_grad(u):
        controls_u = u.reshape(shape)
        start = dict(state)
        forces = None
        if controls == "initial_velocity":
            v = np.broadcast_to(controls_u, (n, 3)).copy()
            v[~free] = 0.0
            start["velocities"] = v
        elif per_vertex:
            forces = held_forces[None] + controls_u
        else:
            forces = held_forces[None] + controls_u[:, None, :] * share[None, :, None]
        simulator = Simulator._from_state(mesh, material, solver, density, start)
        rollout = simulator.rollout(num_steps, forces=forces, progress=False)
        value, dloss_dx = _rollout_positions_gradient(loss, rollout, positions_shape)
        grads = rollout.backward(dloss_dpositions=dloss_dx)
        if controls == "initial_velocity":
            g = np.asarray(grads["initial_velocities"], dtype=float).copy()
            g[~free] = 0.0
            g = g if per_vertex else g.sum(axis=0)
        else:
            g = np.asarray(grads["external_forces"], dtype=float)
            g = g if per_vertex else np.einsum("tnc,n->tc", g, share)
        g = g.reshape(-1) + regularization * u
        value += 0.5 * regularization * float(u @ u)
        if value < best["value"]:
            best.update(value=value, rollout=rollout)
        return value, g

    result = minimize(fun_and_grad, u0.reshape(-1), method=method, bounds=bounds, callback=callback,
                      max_iterations=max_iterations, tol=tol, progress=progress, learning_rate=learning_rate)
    u = result.x.reshape(shape)
    return TrajectoryResult(controls=controls, initial_velocity=u if controls == "initial_velocity" else None,
                            forces=u if controls == "forces" else None, rollout=best["rollout"], result=result)
