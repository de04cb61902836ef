"""Every self-motion manifold at given task points, with all samples (:func:`find_all_manifolds`).

:func:`~fault_tolerant_design.analysis.selfmotion.search.search_manifolds` with every sample kept
and no confirmation stop, seeded from the nearest members of a random cloud (the reference
used 5 starts per point, Section 7.3.4.4).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.objective import (
    failure_objective,
)
from fault_tolerant_design.analysis.selfmotion.search import search_manifolds
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.analysis.selfmotion.traces import ManifoldTrace
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import positive_count

__all__ = [
    "ManifoldSet",
    "find_all_manifolds",
]


@dataclass(frozen=True)
class ManifoldSet:
    """Every manifold found at one task point.

    Attributes:
        task_point: ``(point_dim,)``.
        traces: The distinct manifolds, duplicates merged.
        K_max: Largest ``K`` over all of them (``-inf`` if no start reached the point).
        q_max: A configuration attaining it ``(n,)`` [rad] (NaN if none).
        reached_threshold: Whether the early-stop threshold was reached.
        seed: The seed of the random cloud.
    """

    task_point: FloatArray
    traces: tuple[ManifoldTrace, ...]
    K_max: float
    q_max: FloatArray
    reached_threshold: bool
    seed: int | None


def find_all_manifolds(
    task: TaskKinematics,
    targets: ArrayLike,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    starts: int = 5,
    cloud: tuple[ArrayLike, ArrayLike] | None = None,
    cloud_size: int = 20000,
    step: float = 0.03,
    threshold: float | None = None,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[ManifoldSet]:
    """Trace every distinct 1-D manifold reached from the ``starts`` nearest cloud members.

    :func:`search_manifolds` with every sample kept and no confirmation stop: each point's
    seeds are all tried, each distinct manifold traced once.

    Args:
        task: Task kinematics with a 1-D null space.
        targets: Task points ``(P, point_dim)``.
        failures: Number ``k`` of simultaneously locked joints.
        only: Restrict ``K`` to these failure sets (1-based).
        starts: Cloud configurations tried per point (the reference used 5).
        cloud: Precomputed ``(Q, X)`` cloud of configurations and their task points; default:
            ``cloud_size`` random configurations drawn with ``seed``.
        cloud_size: Size of the new cloud.
        step: Tracing step [rad].
        threshold: Early-stop ``K`` (footnote 5).
        lower: Lower joint limits ``(n,)`` [rad] for tracing (``None``: none).
        upper: Upper joint limits ``(n,)`` [rad].
        seed: Seed of the new cloud.
        progress: Called with the number of manifolds traced in each round.

    Returns:
        One :class:`ManifoldSet` per task point.

    Raises:
        InvalidArgumentError: On bad shapes or counts.
    """
    starts = positive_count(starts, "starts")
    cloud_size = positive_count(cloud_size, "cloud_size")
    P = np.array(targets, dtype=np.float64, ndmin=2)
    if P.shape[1] != task.point_dim:
        raise InvalidArgumentError(
            f"targets must have shape (P, {task.point_dim}); got {P.shape}", P.shape
        )
    if starts < 1:
        raise InvalidArgumentError(f"starts must be >= 1; got {starts}", starts)
    Sq, V = _nearest_starts(task, P, starts, cloud, cloud_size, seed)
    trace_options = TraceOptions(
        step=step,
        lower=None if lower is None else np.asarray(lower, dtype=np.float64),
        upper=None if upper is None else np.asarray(upper, dtype=np.float64),
    )
    res = search_manifolds(
        task, P, Sq, V, objective=failure_objective(task, failures, only), threshold=threshold,
        options=SearchOptions(trace=trace_options, refine_margin=1.0), record=True,
        progress=progress,
    )  # fmt: skip
    return [
        ManifoldSet(
            task_point=P[p].copy(),
            traces=res.found[p],
            K_max=float(res.K_max[p]) if res.reachable[p] else -np.inf,
            q_max=res.q_max[p].copy(),
            reached_threshold=bool(res.reached_threshold[p]),
            seed=seed,
        )
        for p in range(len(P))
    ]


def _nearest_starts(
    task: TaskKinematics,
    P: FloatArray,
    starts: int,
    cloud: tuple[ArrayLike, ArrayLike] | None,
    cloud_size: int,
    seed: int | None,
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The ``starts`` cloud members nearest each target, projected onto it.

    Returns:
        ``(seeds (P, S, n), converged (P, S))``, nearest first.
    """
    n = task.dof
    if cloud is None:
        CQ = task.random_angles(cloud_size, seed)
        CX = task.point(CQ)
    else:
        CQ, CX = (np.asarray(a, dtype=np.float64) for a in cloud)
    starts = min(starts, len(CQ))
    d2 = ((P[:, None, :] - CX[None, :, :]) ** 2).sum(-1)  # (P, C)
    near = np.argpartition(d2, starts - 1, axis=1)[:, :starts]
    order = np.take_along_axis(d2, near, axis=1).argsort(axis=1)
    near = np.take_along_axis(near, order, axis=1)
    pr = project(task, CQ[near].reshape(-1, n), np.repeat(P, starts, axis=0), max_iterations=100)
    return (
        pr.configurations.reshape(len(P), starts, n),
        pr.converged.reshape(len(P), starts),
    )
