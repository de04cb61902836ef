"""The compiled route of the self-motion tracer: one numba loop per manifold.

:func:`~fault_tolerant_design.analysis.manifolds.trace` hands full-pose engine tasks with the
one-failure K or relative manipulability to :func:`trace_compiled`, which runs
:func:`fault_tolerant_design.analysis._trace_kernel.trace_batch` (the same algorithm, compiled)
and returns the same :class:`~fault_tolerant_design.analysis.trace_types.TraceBatch`.
"""

from __future__ import annotations

import numpy as np

from fault_tolerant_design.analysis.objective import FailureObjective, KObjective, MeasureObjective
from fault_tolerant_design.analysis.tasks import EngineTask, TaskKinematics
from fault_tolerant_design.analysis.trace_types import FloatArray, TraceBatch, TraceOptions

__all__ = ["compiled_route", "trace_compiled"]


def compiled_route(task: TaskKinematics, obj: KObjective) -> bool:
    """Whether :func:`~fault_tolerant_design.analysis.manifolds.trace` runs as the compiled loop:
    full-pose engine tasks with every one-failure set of ``K`` or of relative manipulability.
    Their manifolds are long (hundreds to thousands of steps) and ragged, so the numpy lockstep
    spends its time in a Python loop over a shrinking batch; positional tasks over many points
    are as fast in the numpy lockstep (``benchmarks/bench_manifolds.py``)."""
    if not (isinstance(task, EngineTask) and task.task == "full" and len(obj.keep) == task.dof):
        return False
    if isinstance(obj, FailureObjective):
        return obj.failures == 1 and obj.kinematics is task.kinematics
    return (
        isinstance(obj, MeasureObjective)
        and obj.measure == "relative-manipulability"
        and obj.failures == 1
    )


def trace_compiled(
    task: EngineTask,
    Q0: FloatArray,
    X: FloatArray,
    opt: TraceOptions,
    thr: FloatArray | None,
    P: FloatArray | None,
    radius: float,
    box: tuple[FloatArray, FloatArray] | None,
    obj: KObjective,
) -> TraceBatch:
    """:func:`~fault_tolerant_design.analysis.manifolds.trace` as one compiled loop per manifold (``analysis._trace_kernel``)."""
    from fault_tolerant_design.analysis._trace_kernel import trace_batch

    M, n = Q0.shape
    kin = task.kinematics
    d = kin.describe()
    full = task.task == "full"
    TP = np.ascontiguousarray(X[:, :3] if full else np.pad(X, ((0, 0), (0, 3 - X.shape[1]))))
    TR = np.ascontiguousarray(X[:, 3:].reshape(M, 3, 3) if full else np.zeros((M, 3, 3)))
    probes = np.zeros((M, 0, n)) if P is None else np.ascontiguousarray(P)
    lims = box is not None
    lo, hi = (np.full(n, -np.inf), np.full(n, np.inf)) if box is None else box
    out = {
        "start": np.empty((M, n)),
        "ok": np.zeros(M, dtype=bool),
        "K": np.empty(M),
        "Q": np.empty((M, n)),
        "closed": np.zeros(M, dtype=bool),
        "ends": np.zeros((M, 2), dtype=np.int8),
        "len": np.zeros(M),
        "steps": np.zeros(M, dtype=np.int64),
        "err": np.zeros(M),
        "hit": np.zeros((M, probes.shape[1]), dtype=bool),
        "qend": np.full((M, 2, n), np.nan),
    }
    options = (float(opt.step), float(opt.min_step), float(opt.max_turn), int(opt.max_steps),
               float(opt.tolerance), int(opt.corrector_iterations), float(opt.damping))  # fmt: skip
    rm = isinstance(obj, MeasureObjective)  # compiled_route admits only relative manipulability
    thresholds = np.full(M, np.inf) if thr is None else np.ascontiguousarray(thr, dtype=np.float64)
    trace_batch(
        np.ascontiguousarray(Q0), TP, TR, full, tuple(kin.rows.tolist()), d["joint_rotations"],
        d["joint_translations"], d["tool_rotation"], d["tool_translation"], options, lo, hi,
        lims, rm, thresholds, probes, float(radius), *out.values(),
    )  # fmt: skip
    return TraceBatch(
        start=out["start"],
        start_ok=out["ok"],
        K_max=out["K"],
        q_max=out["Q"],
        closed=out["closed"],
        end_codes=np.where(out["closed"][:, None], 0, out["ends"]).astype(np.int8),
        length=out["len"],
        steps=out["steps"],
        max_error=out["err"],
        probes_hit=out["hit"],
        end_configurations=np.where(out["closed"][:, None, None], np.nan, out["qend"]),
    )
