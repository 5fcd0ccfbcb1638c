"""Rollouts and their gradients fanned out over Ray workers.

:func:`sweep` builds one simulation per parameter value with ``make_sim(param)`` inside a Ray
task, rolls it out, evaluates ``loss`` and, when the loss gives its derivatives, the backward
pass; :func:`evaluate` does the same for simulations you already built (they travel to the
workers by pickle). Results come back in the order of the input, as :class:`Result`.

Each Ray task runs ``batch_size`` points with :func:`diffipc.rollout_many` and
:func:`diffipc.backward_many` (in-process batching on the worker's rayon threads, see
:func:`init_local`), so the per-task overhead of Ray is paid once per batch. ``executor="local"`` runs the same
batches in this process, without Ray: the reference the distributed results equal, bit for bit.

A loss is a callable ``loss(rollout)`` returning a float (no gradient is computed), or
``(value, dloss_dpositions)``, or ``(value, dloss_dpositions, dloss_dvelocities)``: the partial
derivatives of the loss with respect to every state's positions and velocities, arrays shaped
like ``rollout.positions`` (None for zero). ``make_sim`` and ``loss`` must pickle (Ray uses
cloudpickle, so lambdas and closures do). Functions of a script run as ``__main__`` travel by
value; those of a module the workers cannot import (a test file, a notebook's helper module)
need ``ray.cloudpickle.register_pickle_by_value(module)`` first.

Ray is imported only when needed: ``import diffipc`` does not start or require it. With Ray
not yet initialised, :func:`sweep` and :func:`evaluate` call :func:`init_local`.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import time
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from ._core import Rollout, Simulator, backward_many, rollout_many

__all__ = ["Result", "evaluate", "init_local", "sweep"]


@dataclasses.dataclass
class Result:
    """One point of a sweep or evaluation.

    ``param``: the parameter value (None for :func:`evaluate`); ``loss``: the loss's value
    (None without a loss); ``gradients``: the dict of :meth:`diffipc.Rollout.backward` (None
    when the loss gives no derivatives); ``rollout``: the :class:`diffipc.Rollout` (None with
    ``keep_rollouts=False``); ``error``: None, or the message of the exception this point
    raised (only with ``errors="keep"``); ``seconds``: the wall time of the point's batch in
    its worker divided by the batch's size (s)."""

    param: Any
    loss: float | None
    gradients: dict | None
    rollout: Rollout | None
    error: str | None = None
    seconds: float = 0.0


def init_local(num_cpus: int | None = None, threads_per_worker: int = 1, **kwargs):
    """Starts a Ray cluster on this machine only: every address on the loopback, no dashboard,
    usage statistics off; ``num_cpus`` None for all cores; each worker process runs its
    simulations on ``threads_per_worker`` rayon threads (RAYON_NUM_THREADS of the workers; this
    process keeps its own setting), so ``num_cpus`` one-CPU tasks use the cores once; ``kwargs``
    go to ``ray.init``. Returns what ``ray.init`` returns. Shut it down with ``ray.shutdown()``.

    With a cluster started otherwise, set RAYON_NUM_THREADS in the workers' environment
    yourself: else every worker starts one rayon thread per core."""
    if threads_per_worker < 1:
        raise ValueError(f"threads_per_worker: must be at least 1, got {threads_per_worker}")
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    # Ray takes its node address from the network unless "clusters" are off (its setting for
    # desktops), in which case every server of the node binds 127.0.0.1. Read once at import by
    # this process and by every process Ray starts (they inherit the environment).
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"
    import ray

    try:  # ray may have been imported before the line above (a private constant of Ray 2.x)
        from ray._private import ray_constants

        ray_constants.ENABLE_RAY_CLUSTER = False
    except (ImportError, AttributeError):
        pass
    kwargs.setdefault("include_dashboard", False)
    kwargs.setdefault("_node_ip_address", "127.0.0.1")
    kwargs.setdefault("log_to_driver", False)
    # The workers inherit the environment of the processes ray.init starts; this process's
    # rayon pool reads RAYON_NUM_THREADS when it is first used, so it is put back after.
    previous = os.environ.get("RAYON_NUM_THREADS")
    os.environ["RAYON_NUM_THREADS"] = str(threads_per_worker)
    try:
        return ray.init(num_cpus=num_cpus, **kwargs)
    finally:
        if previous is None:
            del os.environ["RAYON_NUM_THREADS"]
        else:
            os.environ["RAYON_NUM_THREADS"] = previous


def _read_loss(output, rollout):
    """(value, dloss_dpositions, dloss_dvelocities, has_gradient) of a loss's output."""
    if isinstance(output, tuple):
        if len(output) not in (2, 3):
            raise ValueError(f"loss: expected a float or a tuple (value, dL/dx[, dL/dv]), got {len(output)} items")
        value, dx, dv = (*output, None) if len(output) == 2 else output
        return float(value), dx, dv, True
    return float(output), None, None, False


def _run_batch(jobs, num_steps, loss, keep_rollouts, errors):
    """Runs a batch in this process: ``jobs`` a list of (param, make_sim or None, sim or
    None, forces or None). Returns a list of :class:`Result`."""
    start = time.perf_counter()
    results = [None] * len(jobs)
    sims = []
    for k, (param, make_sim, sim, _) in enumerate(jobs):
        try:
            sim = make_sim(param) if make_sim is not None else sim
            if not isinstance(sim, Simulator):
                raise TypeError(f"make_sim: expected a diffipc.Simulator, got {type(sim).__name__}")
        except Exception as error:
            if errors == "raise":
                raise
            results[k] = Result(param, None, None, None, f"{type(error).__name__}: {error}")
            continue
        # The same object twice (pickle keeps shared references) runs as two simulations.
        sims.append(copy.deepcopy(sim) if any(s is sim for s in sims) else sim)
    live = [k for k in range(len(jobs)) if results[k] is None]
    forces = [jobs[k][3] for k in live]
    try:
        rollouts = rollout_many(sims, num_steps, forces=forces, progress=False)
    except Exception as error:
        if errors == "raise" or not hasattr(error, "rollouts"):
            raise
        rollouts = error.rollouts
    values, dxs, dvs, with_grad = {}, [], [], []
    for k, rollout in zip(live, rollouts):
        param = jobs[k][0]
        if rollout.num_steps < num_steps:
            results[k] = Result(param, None, None, rollout if keep_rollouts else None,
                                f"RuntimeError: the rollout failed at step {rollout.num_steps} of {num_steps}")
            continue
        if loss is None:
            results[k] = Result(param, None, None, rollout if keep_rollouts else None)
            continue
        try:
            value, dx, dv, has_gradient = _read_loss(loss(rollout), rollout)
        except Exception as error:
            if errors == "raise":
                raise
            results[k] = Result(param, None, None, rollout if keep_rollouts else None,
                                f"{type(error).__name__}: {error}")
            continue
        values[k] = value
        if has_gradient:
            with_grad.append((k, rollout))
            dxs.append(dx)
            dvs.append(dv)
        results[k] = Result(param, value, None, rollout if keep_rollouts else None)
    if with_grad:
        try:
            grads = backward_many([r for _, r in with_grad], dxs, dvs)
        except Exception as error:
            if errors == "raise":
                raise
            # One failed: redo them one by one so the others keep their gradients.
            grads = []
            for (k, r), dx, dv in zip(with_grad, dxs, dvs):
                try:
                    grads.append(r.backward(dx, dv))
                except Exception as single:
                    results[k].error = f"{type(single).__name__}: {single}"
                    grads.append(None)
        for (k, _), g in zip(with_grad, grads):
            results[k].gradients = g
    seconds = (time.perf_counter() - start) / max(len(jobs), 1)
    for r in results:
        r.seconds = seconds
    return results


def _batches(jobs, batch_size):
    return [jobs[i:i + batch_size] for i in range(0, len(jobs), batch_size)]


def _dispatch(jobs, num_steps, loss, *, batch_size, cpus_per_task, keep_rollouts, errors, executor):
    if batch_size < 1:
        raise ValueError(f"batch_size: must be at least 1, got {batch_size}")
    if cpus_per_task <= 0:
        raise ValueError(f"cpus_per_task: must be positive, got {cpus_per_task}")
    if errors not in ("raise", "keep"):
        raise ValueError(f'errors: expected "raise" or "keep", got {errors!r}')
    batches = _batches(jobs, batch_size)
    if executor == "local":
        out = [_run_batch(b, num_steps, loss, keep_rollouts, errors) for b in batches]
    elif executor == "ray":
        import ray

        if not ray.is_initialized():
            init_local()
        task = ray.remote(_run_batch).options(num_cpus=cpus_per_task)
        out = ray.get([task.remote(b, num_steps, loss, keep_rollouts, errors) for b in batches])
    else:
        raise ValueError(f'executor: expected "ray" or "local", got {executor!r}')
    return [r for batch in out for r in batch]


def sweep(make_sim: Callable[[Any], Simulator], params: Iterable[Any], num_steps: int,
          loss: Callable[[Rollout], Any] | None = None, *, batch_size: int = 1, cpus_per_task: float = 1,
          keep_rollouts: bool = True, errors: str = "raise", executor: str = "ray") -> list[Result]:
    """A parameter sweep: for every ``param`` of ``params``, ``sim = make_sim(param)`` (in the
    worker), ``rollout = sim.rollout(num_steps)``, then ``loss(rollout)`` and, when the loss
    gives derivatives, ``rollout.backward(...)``. Returns one :class:`Result` per param, in
    order.

    ``batch_size`` points run per Ray task (with :func:`diffipc.rollout_many`, in parallel on
    the worker's rayon threads); Ray reserves ``cpus_per_task`` CPUs for each task; ``keep_rollouts=False`` sends
    back only losses and gradients (less to pickle); ``errors="raise"`` re-raises the first
    point's exception, ``"keep"`` records it in :attr:`Result.error` and goes on;
    ``executor="local"`` runs the batches in this process instead of on Ray."""
    jobs = [(p, make_sim, None, None) for p in params]
    return _dispatch(jobs, num_steps, loss, batch_size=batch_size, cpus_per_task=cpus_per_task,
                     keep_rollouts=keep_rollouts, errors=errors, executor=executor)


def evaluate(sims: Sequence[Simulator], num_steps: int, loss: Callable[[Rollout], Any] | None = None,
             forces: Sequence[np.ndarray | None] | None = None, *, batch_size: int = 1, cpus_per_task: float = 1,
             keep_rollouts: bool = True, errors: str = "raise", executor: str = "ray") -> list[Result]:
    """A batched gradient evaluation: the simulations ``sims`` (pickled to the workers; the
    objects here are not advanced) each rolled out ``num_steps`` steps under ``forces[i]``
    (None or one (num_steps, N, 3) array or None per simulation, as
    :func:`diffipc.rollout_many`), then ``loss`` and its backward pass as in :func:`sweep`.
    Returns one :class:`Result` per simulation (``param`` is its index), in order."""
    sims = list(sims)
    if forces is None:
        forces = [None] * len(sims)
    forces = list(forces)
    if len(forces) != len(sims):
        raise ValueError(f"forces: expected None or one entry per simulation, {len(sims)}, got {len(forces)}")
    if executor == "local":
        # Ray works on pickled copies; so does the local executor, leaving `sims` as they are.
        sims = [copy.deepcopy(s) for s in sims]
    jobs = [(i, None, s, f) for i, (s, f) in enumerate(zip(sims, forces))]
    return _dispatch(jobs, num_steps, loss, batch_size=batch_size, cpus_per_task=cpus_per_task,
                     keep_rollouts=keep_rollouts, errors=errors, executor=executor)
