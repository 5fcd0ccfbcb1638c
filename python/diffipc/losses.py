"""Losses over a rollout, with their gradients, for :meth:`diffipc.Rollout.backward`.

Each loss takes the rollout's positions — a :class:`diffipc.Rollout`, a dict with a
``"positions"`` entry, or an array (T+1, N, 3) whose entry 0 is the start state — and returns
``(value, dloss_dpositions)``, the gradient shaped like the positions (T+1, N, 3) and zero
away from the frame the loss reads (the last one by default; ``frame`` picks another, negative
indices counting from the end). Pass it on as
``rollout.backward(dloss_dpositions=dloss_dpositions)``.

- :func:`final_position_mse`: the mean over vertices *and* coordinates of the squared
  difference to target positions (N, 3).
- :func:`centroid_distance`: :math:`\\frac12\\|c - t\\|^2`, :math:`c` the centroid of the frame
  (uniform weights by default, or the vertex masses), :math:`t` a target point.
- :func:`chamfer_distance`: the symmetric Chamfer distance to a target point set (mean squared
  distance to the nearest target plus mean squared distance from each target to its nearest
  vertex), optionally over a subset of the vertices (e.g. ``mesh.boundary_vertices``).

Invalid input raises ValueError naming the argument.
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["final_position_mse", "centroid_distance", "chamfer_distance", "trajectory_positions"]


def trajectory_positions(positions: Any) -> np.ndarray:
    """The positions (T+1, N, 3) of ``positions``: a :class:`diffipc.Rollout` (its
    ``positions``), a dict with ``"positions"`` (what ``Simulator.rollout`` returned before
    rollouts were objects) or an array. ValueError if it is not finite of shape (T+1, N, 3)."""
    if isinstance(positions, dict):
        if "positions" not in positions:
            raise ValueError("positions: a dict without a 'positions' entry")
        positions = positions["positions"]
    elif hasattr(positions, "positions") and not isinstance(positions, np.ndarray):
        positions = positions.positions
    try:
        x = np.asarray(positions, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"positions: expected an array (T+1, N, 3) or a Rollout ({error})") from None
    if x.ndim != 3 or x.shape[2] != 3 or x.shape[0] < 1 or x.shape[1] < 1:
        raise ValueError(f"positions: expected shape (T+1, N, 3) with N >= 1, got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("positions: contains NaN or infinity")
    return x


def _frame_index(frame: int, num_frames: int) -> int:
    try:
        k = int(frame)
    except (TypeError, ValueError):
        raise ValueError(f"frame: expected an integer, got {frame!r}") from None
    if k != frame or not -num_frames <= k < num_frames:
        raise ValueError(f"frame: {frame!r} is out of range for {num_frames} frames")
    return k % num_frames


def _points(name: str, value: ArrayLike, rows: Optional[int] = None) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name}: expected an array of 3-D points ({error})") from None
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 1:
        raise ValueError(f"{name}: expected shape (M, 3) with M >= 1, got {p.shape}")
    if rows is not None and p.shape[0] != rows:
        raise ValueError(f"{name}: expected {rows} points (one per vertex), got {p.shape[0]}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return p


def final_position_mse(positions: Any, target: ArrayLike, frame: int = -1) -> Tuple[float, np.ndarray]:
    """Mean squared error of one frame (the last by default) to ``target`` (N, 3):
    :math:`L = \\frac{1}{3N} \\sum_{i,c} (x_{ic} - t_{ic})^2` (m²), the mean over vertices and
    coordinates. Returns ``(L, dL/dx)`` with dL/dx (T+1, N, 3), nonzero only at ``frame``."""
    x = trajectory_positions(positions)
    k = _frame_index(frame, x.shape[0])
    t = _points("target", target, rows=x.shape[1])
    diff = x[k] - t
    grad = np.zeros_like(x)
    grad[k] = 2.0 * diff / diff.size
    return float(np.mean(diff * diff)), grad


def centroid_distance(
    positions: Any, target: ArrayLike, frame: int = -1, masses: Optional[ArrayLike] = None
) -> Tuple[float, np.ndarray]:
    """Half the squared distance of a frame's centroid to the point ``target`` (3,):
    :math:`L = \\frac12 \\|c - t\\|^2` (m²), :math:`c = \\sum_i w_i x_i / \\sum_i w_i` with uniform
    weights, or ``masses`` (N,) (e.g. ``sim.masses``: the centre of mass). Returns
    ``(L, dL/dx)``, :math:`\\partial L / \\partial x_i = (w_i / \\sum w) (c - t)` at ``frame``."""
    x = trajectory_positions(positions)
    k = _frame_index(frame, x.shape[0])
    t = np.asarray(target, dtype=float)
    if t.shape != (3,) or not np.all(np.isfinite(t)):
        raise ValueError(f"target: expected 3 finite coordinates, got shape {t.shape}")
    n = x.shape[1]
    if masses is None:
        w = np.full(n, 1.0 / n)
    else:
        m = np.asarray(masses, dtype=float)
        if m.shape != (n,) or not np.all(np.isfinite(m)) or np.any(m < 0) or not m.sum() > 0:
            raise ValueError(f"masses: expected {n} finite non-negative weights with a positive sum, got shape {m.shape}")
        w = m / m.sum()
    c = w @ x[k]
    diff = c - t
    grad = np.zeros_like(x)
    grad[k] = np.outer(w, diff)
    return 0.5 * float(diff @ diff), grad


def chamfer_distance(
    positions: Any, target: ArrayLike, frame: int = -1, vertices: Optional[ArrayLike] = None
) -> Tuple[float, np.ndarray]:
    """Symmetric Chamfer distance of a frame's vertices P (all, or the ids ``vertices``, e.g.
    ``mesh.boundary_vertices``) to the point set ``target`` Q (M, 3):

    :math:`L = \\frac{1}{|P|} \\sum_{p} \\min_q \\|p - q\\|^2 + \\frac{1}{|Q|} \\sum_{q} \\min_p \\|p - q\\|^2` (m²),

    nearest neighbours by ``scipy.spatial.cKDTree``. Returns ``(L, dL/dx)``: each vertex gets
    :math:`\\frac{2}{|P|}(p - q^*(p))` plus :math:`\\frac{2}{|Q|}(p - q)` for every target q whose
    nearest vertex it is. The nearest-neighbour assignment is held fixed, so the gradient is
    exact only away from ties (two equally near points), where L is not differentiable."""
    from scipy.spatial import cKDTree

    x = trajectory_positions(positions)
    k = _frame_index(frame, x.shape[0])
    q = _points("target", target)
    n = x.shape[1]
    if vertices is None:
        ids = np.arange(n)
    else:
        ids = np.asarray(vertices)
        if ids.ndim != 1 or ids.size == 0 or not np.issubdtype(ids.dtype, np.integer):
            raise ValueError(f"vertices: expected a non-empty 1-D array of vertex ids, got {ids.dtype} shape {ids.shape}")
        if ids.min() < 0 or ids.max() >= n:
            raise ValueError(f"vertices: ids must be in [0, {n}), got range [{ids.min()}, {ids.max()}]")
    p = x[k][ids]
    # P -> Q: each vertex to its nearest target.
    d_pq, j = cKDTree(q).query(p)
    # Q -> P: each target to its nearest vertex.
    d_qp, i = cKDTree(p).query(q)
    value = float(np.mean(d_pq**2) + np.mean(d_qp**2))
    grad_p = 2.0 * (p - q[j]) / len(p)
    np.add.at(grad_p, i, 2.0 * (p[i] - q) / len(q))
    grad = np.zeros_like(x)
    np.add.at(grad[k], ids, grad_p)
    return value, grad
