"""``ftd permutations`` on the execution layer: a column-order sweep as a chunked job.

The sweep of :mod:`fault_tolerant_design.design.column_orders` (every column order of a
Jacobian through the DH solver and the maximum-reach search) split into its chunks of designs:
:func:`column_order_job` wraps :func:`~fault_tolerant_design.design.column_orders.plan_chunk`
as the chunk function, so the sweep runs in-process, on a Dask cluster, checkpointed and
resumable, with the result of
:func:`~fault_tolerant_design.design.column_orders.sweep_column_orders`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypedDict, Unpack

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.design.column_orders import (
    DEFAULT_TIE_TOLERANCE,
    ColumnOrderPlan,
    ColumnOrderSweep,
    finish_sweep,
    plan_chunk,
    plan_column_orders,
)
from fault_tolerant_design.execution import (
    ChunkedJob,
    ExecutionConfig,
    ExecutionTimings,
    Partial,
    ProgressUpdate,
    RunningEstimate,
    arrays_sha256,
    run_chunked,
)
from fault_tolerant_design.validation import finite_float

__all__ = ["ColumnOrderOptions", "column_order_job", "run_column_order_sweep"]


class ColumnOrderOptions(TypedDict, total=False):
    """The keyword arguments of
    :func:`~fault_tolerant_design.design.column_orders.plan_column_orders`."""

    limit: int | None
    cloud: int
    candidates: int
    seed: int | None
    tolerance: float
    chunk: int


def _largest_reach(parts: Sequence[Partial]) -> RunningEstimate:
    r = max(float(np.max(p["R_max"])) for p in parts)
    return RunningEstimate("max R_max [m]", r, r, r)


def column_order_job(plan: ColumnOrderPlan) -> ChunkedJob[ColumnOrderPlan]:
    """The sweep as a :class:`~fault_tolerant_design.execution.ChunkedJob`.

    Its parameters fingerprint the plan: the solved Jacobian, the orders and the reach cloud
    (SHA-256), the chunk size, candidates, seed and cloud size.

    Args:
        plan: From :func:`~fault_tolerant_design.design.column_orders.plan_column_orders`.

    Returns:
        The job (units: designs per chunk).
    """
    return ChunkedJob(
        name="permutations",
        seed=plan.seed,
        units=plan.chunk_sizes,
        params={
            "n_designs": len(plan.orders),
            "chunk": plan.chunk,
            "candidates": plan.candidates,
            "cloud": plan.cloud,
            "plan_sha256": arrays_sha256(plan.Jrev, plan.orders, plan.cloud_q),
        },
        context=plan,
        chunk=plan_chunk,
        estimate=_largest_reach,
    )


def run_column_order_sweep(
    J: ArrayLike,
    *,
    tie_tolerance: float = DEFAULT_TIE_TOLERANCE,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
    **plan_kwargs: Unpack[ColumnOrderOptions],
) -> tuple[ColumnOrderSweep, ExecutionTimings]:
    """:func:`~fault_tolerant_design.design.column_orders.sweep_column_orders` on the execution
    layer: the same sweep, with its timings.

    Args:
        J: Revolute Jacobian ``(6, n)``.
        tie_tolerance: ``|dR|`` [m] counted as a tie.
        execution: Backend and checkpointing (default: in-process).
        monitor: Progress callback (designs done, largest ``R_max`` so far).
        **plan_kwargs: ``limit``, ``cloud``, ``candidates``, ``seed``, ``tolerance``, ``chunk``
            of :func:`~fault_tolerant_design.design.column_orders.plan_column_orders`.

    Returns:
        ``(sweep, timings)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        NotRevoluteError: If a column is not revolute.
        InvalidArgumentError: On invalid settings, a checkpoint that cannot be resumed or an
            unreachable scheduler.
        InputFileError: If a checkpoint cannot be written or read.
    """
    finite_float(tie_tolerance, "tie_tolerance", minimum=0.0)
    plan = plan_column_orders(J, **plan_kwargs)
    parts, timings = run_chunked(column_order_job(plan), execution, progress=monitor)
    return finish_sweep(plan, parts, tie_tolerance=tie_tolerance), timings
