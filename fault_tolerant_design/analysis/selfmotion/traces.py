"""Traced self-motion manifolds with every sample: :func:`trace_manifolds`.

:func:`trace_manifolds` runs :func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace` with every
sample kept and returns one :class:`ManifoldTrace` per start, its best sample polished by
:func:`~fault_tolerant_design.analysis.selfmotion.maximize.maximize_on_manifold`
(:func:`refine_maxima`). Angles in [rad]; positions in the task's unit ([m]).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.analysis.selfmotion.maximize import maximize_on_manifold
from fault_tolerant_design.analysis.selfmotion.objective import FailureSetMeasure, failure_objective
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
from fault_tolerant_design.analysis.selfmotion.trace_options import (
    END_REASONS,
    TraceBatch,
    TraceOptions,
)
from fault_tolerant_design.analysis.selfmotion.tracer import task_points, trace
from fault_tolerant_design.arrays import FloatArray

__all__ = ["ManifoldTrace", "refine_maxima", "trace_manifolds"]


@dataclass(frozen=True)
class ManifoldTrace:
    """One traced self-motion manifold (1-D null space).

    Attributes:
        task_point: The fixed task point ``(point_dim,)``.
        configurations: Samples along the manifold in path order ``(S, n)`` [rad] (unwrapped:
            consecutive samples differ by one step).
        K: ``K`` (restricted to the chosen failure sets) at each sample, ``(S,)``.
        K_max: Largest ``K`` found (samples and the local refinement).
        q_max: A configuration attaining ``K_max`` ``(n,)`` [rad].
        length: Arc length of the trace in joint space [rad].
        closed: Whether the trace returned to its start.
        end_reasons: For open traces, why each end stopped ("singularity", "joint_limit",
            "max_steps", "threshold"); empty when closed.
        max_position_error: Largest task error over all samples [m].
        end_configurations: The last sample of each open end ``(E, n)`` [rad], in the order
            of ``end_reasons`` (forward end first); ``(0, n)`` when closed.
    """

    task_point: FloatArray
    configurations: FloatArray
    K: FloatArray
    K_max: float
    q_max: FloatArray
    length: float
    closed: bool
    end_reasons: tuple[str, ...]
    max_position_error: float
    end_configurations: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))


def refine_maxima(
    task: TaskKinematics,
    batch: TraceBatch,
    targets: FloatArray,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    objective: FailureSetMeasure | None,
    step: float,
) -> tuple[FloatArray, FloatArray]:
    """Polish each trace's best sample by null-space maximisation; ``(K_max (M,), q_max (M, n))``."""
    K, Q = batch.K_max.copy(), batch.q_max.copy()
    ok = np.flatnonzero(batch.start_ok)
    if ok.size:
        res = maximize_on_manifold(
            task,
            Q[ok],
            targets[ok],
            failures=failures,
            only=only,
            initial_radius=0.5 * step,
            objective=objective,
        )
        better = res.K > K[ok]
        K[ok[better]] = res.K[better]
        Q[ok[better]] = res.configurations[better]
    return K, Q


def trace_manifolds(
    task: TaskKinematics,
    Q0: ArrayLike,
    targets: ArrayLike | None = None,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    step: float = 0.03,
    min_step: float = 1e-5,
    max_turn: float = 0.2,
    max_steps: int = 5000,
    tolerance: float = 1e-11,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    threshold: float | None = None,
    refine: bool = True,
) -> list[ManifoldTrace]:
    """Trace the manifold through each start (:func:`trace` with every sample kept).

    Args:
        task: Task kinematics with ``n - m = 1``.
        Q0: Start configurations ``(M, n)`` [rad], on (or near) their task points.
        targets: Task points ``(M, point_dim)``; default: the task points of ``Q0``.
        failures: Number ``k`` of simultaneously locked joints for ``K``.
        only: Restrict ``K`` to these failure sets (1-based joints).
        step: Largest predictor step [rad].
        min_step: Smallest step before an end is declared open [rad].
        max_turn: Largest null-vector turn per step [rad].
        max_steps: Step limit per trace (both directions together).
        tolerance: Task error of every sample.
        lower: Lower joint limits ``(n,)`` [rad] (``None``: none).
        upper: Upper joint limits ``(n,)`` [rad].
        threshold: Stop a trace as soon as ``K >= threshold`` (footnote 5).
        refine: Polish the best sample with
            :func:`~fault_tolerant_design.analysis.selfmotion.maximize.maximize_on_manifold`.

    Returns:
        One :class:`ManifoldTrace` per start configuration.

    Raises:
        InvalidArgumentError: If the null space is not 1-D or a parameter is out of range.
    """
    opt = TraceOptions(
        step=step,
        min_step=min_step,
        max_turn=max_turn,
        max_steps=max_steps,
        tolerance=tolerance,
        lower=None if lower is None else np.asarray(lower, dtype=np.float64),
        upper=None if upper is None else np.asarray(upper, dtype=np.float64),
    )
    Q0 = np.array(Q0, dtype=np.float64, ndmin=2)
    X = task_points(task, Q0, targets)
    obj = failure_objective(task, failures, only)
    b = trace(task, Q0, X, objective=obj, options=opt, threshold=threshold, record=True)
    K, Q = (b.K_max, b.q_max)
    if refine:
        K, Q = refine_maxima(task, b, X, failures=failures, only=only, objective=obj, step=step)
    return [
        ManifoldTrace(
            task_point=X[i].copy(),
            configurations=b.samples[i][0],
            K=b.samples[i][1],
            K_max=float(K[i]),
            q_max=Q[i].copy(),
            length=float(b.length[i]),
            closed=bool(b.closed[i]),
            end_reasons=tuple(END_REASONS[c] for c in b.end_codes[i] if c),
            max_position_error=float(b.max_error[i]),
            end_configurations=b.end_configurations[i][b.end_codes[i] > 0].copy(),
        )
        for i in range(len(Q0))
    ]
