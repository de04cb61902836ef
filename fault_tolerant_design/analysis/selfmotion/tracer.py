"""Self-motion manifolds: the one lockstep tracer (Appendix B.1 of the reference).

A redundant arm at a fixed task point ``x_D`` moves inside its *self-motion manifold*
``{q : x(q) = x_D}``. For a one-dimensional null space (``n = m + 1``, any task: planar,
position or the full 6-D pose) :func:`trace` follows the manifold through each of many start
configurations at once, every array operation over all active traces:

* predictor ``q + h t`` along the unit null vector ``t`` (generalised cross product of the
  rows of ``J``, its sign kept continuous);
* corrector :func:`~fault_tolerant_design.analysis.selfmotion.ik.project` (Newton-like DLS, ``K_p = 1``);
* a step is rejected (``h`` halved) when the corrector fails, ``t`` turns by more than
  ``max_turn`` or the corrected point strays by more than ``h / 2``; accepted steps grow ``h``
  by 1.5 up to ``step``;
* the trace is *closed* once a step passes within ``h / 4`` of its start (angles modulo
  ``2 pi``) after at least ``3 step``; when ``h < min_step`` (a singular point: the manifold is
  not smooth there) or a joint limit is reached the end is *open* and the trace restarts from
  its start in the opposite direction, so open manifolds are traced end to end, not dropped;
* joint limits: the box of the task's robot (:func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`,
  full-turn joints free) unless ``TraceOptions.lower`` / ``upper`` are given. A start outside it
  fails; a step that leaves it is rejected like a failed corrector (``h`` halved), so the trace
  ends within ``min_step`` of the limit, as an open end with code ``joint_limit``. Both ends of
  an open trace are recorded (``TraceBatch.end_configurations``);
* ``K`` (any :class:`~fault_tolerant_design.analysis.selfmotion.objective.FailureSetMeasure`) is evaluated at
  every accepted sample and the best kept; ``threshold`` stops a trace early (footnote 5);
* optional *probes* ``(M, S, n)`` per trace (other seeds, known manifolds' points) are marked
  when a sample passes within ``probe_radius``: this is how seeds and manifolds are identified.

Full-pose engine tasks with the one-failure K run as one compiled loop per manifold
(:mod:`~fault_tolerant_design.analysis.selfmotion.tracer`); the options and results are in
:mod:`~fault_tolerant_design.analysis.selfmotion.trace_options`;
:func:`~fault_tolerant_design.analysis.selfmotion.traces.trace_manifolds` keeps every sample.
Angles in [rad]; positions in the task's unit ([m]).

Full-pose engine tasks with the one-failure K or relative manipulability run as one compiled
numba loop per manifold (:func:`trace_compiled`, kernel in ``_tracer_kernel``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.objective import (
    FailureObjective,
    FailureSetMeasure,
    MeasureObjective,
    failure_objective,
    objective_value,
)
from fault_tolerant_design.analysis.selfmotion.task import (
    EngineTask,
    TaskKinematics,
    task_limits,
)
from fault_tolerant_design.analysis.selfmotion.trace_options import (
    END_JOINT_LIMIT,
    END_MAX_STEPS,
    END_SINGULARITY,
    END_THRESHOLD,
    TraceBatch,
    TraceOptions,
)
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "compiled_route",
    "null_vector",
    "task_points",
    "trace",
    "trace_compiled",
]


def null_vector(J: FloatArray) -> FloatArray:
    """Unit null vector ``(N, n)`` of ``(N, n - 1, n)`` Jacobians (generalised cross product).

    Component ``j`` is ``(-1)^j det(J without column j)``; its norm is the product of the
    singular values, so it vanishes at a singularity (then the result is the zero vector).
    """
    _, m, n = J.shape
    if n - m != 1:
        raise InvalidArgumentError(
            f"null_vector needs (N, n-1, n) Jacobians; got {J.shape}", J.shape
        )
    cols = np.array([[c for c in range(n) if c != j] for j in range(n)])
    minors = np.linalg.det(J[:, :, cols].transpose(0, 2, 1, 3))  # (N, n)
    t = minors * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)
    norm = np.linalg.norm(t, axis=1, keepdims=True)
    return np.asarray(np.where(norm > 0, t / np.where(norm > 0, norm, 1.0), 0.0))


@dataclass
class _State:
    """Mutable per-trace state of one :func:`trace` call (arrays over the ``M`` traces)."""

    q0: FloatArray
    t0: FloatArray
    q: FloatArray
    t: FloatArray
    h: FloatArray
    phase: NDArray[np.int8]  # 0 forward, 1 backward, 2 done
    length: FloatArray
    steps: NDArray[np.int64]
    kbest: FloatArray
    qbest: FloatArray
    closed: NDArray[np.bool_]
    ends: NDArray[np.int8]
    max_err: FloatArray
    hit: NDArray[np.bool_]
    qend: FloatArray


def _end(st: _State, idx: NDArray[np.intp], code: int, step: float) -> None:
    """End the current branch of traces ``idx``; forward branches open at a singularity or a
    joint limit restart backwards from the start."""
    if idx.size == 0:
        return
    fwd = st.phase[idx] == 0
    side = np.where(fwd, 0, 1)
    st.ends[idx, side] = code
    st.qend[idx, side] = st.q[idx]
    back = idx[fwd & (code in (END_SINGULARITY, END_JOINT_LIMIT))]
    st.phase[idx] = 2
    st.phase[back] = 1
    st.q[back], st.t[back], st.h[back] = st.q0[back], -st.t0[back], step


def _mark(
    st: _State, idx: NDArray[np.intp], Q: FloatArray, probes: FloatArray | None, r: float
) -> None:
    if probes is not None and probes.shape[1] and idx.size:
        d = np.linalg.norm(wrap_angle(probes[idx] - Q[:, None, :]), axis=2)
        st.hit[idx] |= d <= r


def _closes(
    st: _State, A: NDArray[np.intp], qn: FloatArray, tn: FloatArray, step: float
) -> NDArray[np.bool_]:
    """Whether the step ``q -> qn`` of traces ``A`` passes within ``h / 4`` of the start."""
    a = wrap_angle(st.q[A] - st.q0[A])
    b = wrap_angle(qn - st.q0[A])
    seg = b - a
    s = np.clip(-np.sum(a * seg, 1) / np.maximum(np.sum(seg * seg, 1), 1e-300), 0.0, 1.0)
    near = np.linalg.norm(a + s[:, None] * seg, axis=1) <= 0.25 * st.h[A]
    return np.asarray(
        (st.phase[A] == 0) & (st.length[A] >= 3 * step) & near & (np.sum(tn * st.t0[A], 1) > 0)
    )


def _init(
    task: TaskKinematics,
    Q0: FloatArray,
    X: FloatArray,
    objective: FailureSetMeasure,
    opt: TraceOptions,
    n_probes: int,
    box: tuple[FloatArray, FloatArray] | None,
) -> tuple[_State, FloatArray, NDArray[np.bool_]]:
    pr = project(task, Q0, X, tolerance=opt.tolerance, damping=opt.damping)
    q0 = pr.configurations
    J0 = pr.jacobian
    t0 = null_vector(J0)
    k0 = objective_value(objective, q0, J0)
    M = len(q0)
    ok = pr.converged & _inside(q0, box)
    st = _State(
        q0=q0,
        t0=t0,
        q=q0.copy(),
        t=t0.copy(),
        h=np.full(M, opt.step),
        phase=np.where(ok, 0, 2).astype(np.int8),
        length=np.zeros(M),
        steps=np.zeros(M, dtype=np.int64),
        kbest=np.where(ok, k0, -np.inf),
        qbest=q0.copy(),
        closed=np.zeros(M, dtype=bool),
        ends=np.zeros((M, 2), dtype=np.int8),
        max_err=pr.error.copy(),
        hit=np.zeros((M, n_probes), dtype=bool),
        qend=np.full((M, 2, q0.shape[1]), np.nan),
    )
    return st, k0, ok


def _inside(Q: FloatArray, box: tuple[FloatArray, FloatArray] | None) -> NDArray[np.bool_]:
    if box is None:
        return np.ones(len(Q), dtype=bool)
    return np.asarray(np.all((Q >= box[0]) & (Q <= box[1]), axis=1))


def _box(task: TaskKinematics, opt: TraceOptions) -> tuple[FloatArray, FloatArray] | None:
    """The enforced joint-limit box: the options' explicit limits, else the task's."""
    if opt.lower is None and opt.upper is None:
        return task_limits(task)
    n = task.dof
    lo = np.full(n, -np.inf) if opt.lower is None else np.asarray(opt.lower, dtype=np.float64)
    hi = np.full(n, np.inf) if opt.upper is None else np.asarray(opt.upper, dtype=np.float64)
    return lo, hi


def trace(
    task: TaskKinematics,
    Q0: ArrayLike,
    targets: ArrayLike | None = None,
    *,
    objective: FailureSetMeasure | None = None,
    options: TraceOptions | None = None,
    threshold: ArrayLike | None = None,
    probes: ArrayLike | None = None,
    probe_radius: float | None = None,
    record: bool = False,
) -> TraceBatch:
    """Trace the 1-D self-motion manifold through each start configuration, all in lockstep.

    See the module docstring for the algorithm.

    Args:
        task: Task kinematics with ``n - m = 1`` (any task kind, the full pose included).
        Q0: Start configurations ``(M, n)`` [rad], on (or near) their task points.
        targets: Task points ``(M, point_dim)``; default: the task points of ``Q0``.
        objective: The K function (default: one locked joint, all sets).
        options: Step control (default :class:`TraceOptions`).
        threshold: Stop a trace once ``K >= threshold`` (scalar or ``(M,)``; ``None``: never).
        probes: Configurations ``(M, S, n)`` [rad] to identify along each trace.
        probe_radius: Joint-space radius of a probe hit [rad] (default ``step``).
        record: Keep every sample (``TraceBatch.samples``).

    Returns:
        A :class:`TraceBatch`.

    Raises:
        InvalidArgumentError: If the null space is not 1-D or an option is out of range.
    """
    opt = TraceOptions() if options is None else options
    opt.check()
    n, m = task.dof, task.task_dim
    if n - m != 1:
        raise InvalidArgumentError(
            f"tracing needs a 1-D null space (n - m = 1); got n={n}, m={m}; "
            "use maximize_on_manifold for 2-D null spaces",
            n - m,
        )
    Q0 = np.array(Q0, dtype=np.float64, ndmin=2)
    M = len(Q0)
    X = task_points(task, Q0, targets)
    obj: FailureSetMeasure = failure_objective(task) if objective is None else objective
    thr = None if threshold is None else np.broadcast_to(np.asarray(threshold, float), (M,))
    P = None if probes is None else np.asarray(probes, dtype=np.float64).reshape(M, -1, n)
    radius = opt.step if probe_radius is None else float(probe_radius)
    box = _box(task, opt)
    if not record and compiled_route(task, obj):
        assert isinstance(task, EngineTask)
        return trace_compiled(task, Q0, X, opt, thr, P, radius, box, obj)
    st, k0, ok0 = _init(task, Q0, X, obj, opt, 0 if P is None else P.shape[1], box)
    _mark(st, np.flatnonzero(ok0), st.q0[ok0], P, radius)
    log: list[tuple[NDArray[np.intp], NDArray[np.int8], FloatArray, FloatArray]] = []
    if thr is not None:
        _end(st, np.flatnonzero((st.phase == 0) & (k0 >= thr)), END_THRESHOLD, opt.step)
    while True:
        A = np.flatnonzero(st.phase < 2)
        _end(st, A[st.steps[A] >= opt.max_steps], END_MAX_STEPS, opt.step)
        A = np.flatnonzero(st.phase < 2)
        if A.size == 0:
            break
        _advance(task, obj, opt, box, st, A, X, thr, P, radius, log if record else None)
    samples = _assemble(log, st.q0, np.where(ok0, k0, -np.inf), ok0) if record else ()
    state = (st.q0, ok0, st.kbest, st.qbest, st.closed, st.ends, st.length, st.steps)
    return _batch((*state, st.max_err, st.hit, st.qend), samples)


def task_points(task: TaskKinematics, Q0: FloatArray, targets: ArrayLike | None) -> FloatArray:
    """The task points ``(M, point_dim)`` of a trace: ``targets`` broadcast to the ``M`` starts
    ``Q0``, or the task points of ``Q0`` when ``targets`` is ``None``."""
    if targets is None:
        return task.point(Q0)
    shape = (len(Q0), task.point_dim)
    return np.broadcast_to(np.asarray(targets, dtype=np.float64), shape).copy()


def _batch(
    arrays: tuple[Any, ...], samples: tuple[tuple[FloatArray, FloatArray], ...] = ()
) -> TraceBatch:
    """The :class:`TraceBatch` of finished traces (numpy or compiled): ``arrays`` are the
    start, start_ok, K_max, q_max, closed, end codes, length, steps, max_error, probes_hit and
    end configurations; a closed trace keeps no end code and no end configuration."""
    start, ok, K, Q, closed, ends, length, steps, err, hit, qend = arrays
    codes = np.where(closed[:, None], 0, ends).astype(np.int8)
    qend = np.where(closed[:, None, None], np.nan, qend)
    return TraceBatch(start, ok, K, Q, closed, codes, length, steps, err, hit, samples, qend)


def _advance(
    task: TaskKinematics,
    obj: FailureSetMeasure,
    opt: TraceOptions,
    box: tuple[FloatArray, FloatArray] | None,
    st: _State,
    A: NDArray[np.intp],
    X: FloatArray,
    thr: FloatArray | None,
    P: FloatArray | None,
    radius: float,
    log: list[tuple[NDArray[np.intp], NDArray[np.int8], FloatArray, FloatArray]] | None,
) -> None:
    """One predictor-corrector step of every active trace ``A``."""
    qp = st.q[A] + st.h[A, None] * st.t[A]
    pr = project(
        task,
        qp,
        X[A],
        tolerance=opt.tolerance,
        damping=opt.damping,
        max_iterations=opt.corrector_iterations,
    )
    qn, Jn = pr.configurations, pr.jacobian
    tn = null_vector(Jn)
    sgn = np.where(np.sum(tn * st.t[A], axis=1) < 0, -1.0, 1.0)
    tn *= sgn[:, None]
    turn = np.arccos(np.clip(np.sum(tn * st.t[A], axis=1), -1.0, 1.0))
    stray = np.linalg.norm(qn - qp, axis=1)
    good = pr.converged & (turn <= opt.max_turn) & (stray <= 0.5 * st.h[A])
    good &= np.linalg.norm(tn, axis=1) > 0
    st.steps[A] += 1
    out = good & ~_inside(qn, box)  # a limit crossed: bisect towards it, then end there
    bad = A[~good | out]
    st.h[bad] *= 0.5
    small = st.h[A] < opt.min_step
    _end(st, A[~good & small], END_SINGULARITY, opt.step)
    _end(st, A[out & small], END_JOINT_LIMIT, opt.step)
    go = good & ~out
    shut = go & _closes(st, A, qn, tn, opt.step)
    sa = A[shut]
    st.closed[sa] = True
    st.phase[sa] = 2
    go &= ~shut
    G = A[go]
    if G.size == 0:
        return
    qg, tg = qn[go], tn[go]
    kg = objective_value(obj, qg, Jn[go])
    st.length[G] += np.linalg.norm(qg - st.q[G], axis=1)
    if log is not None:
        log.append((G.copy(), st.phase[G].copy(), qg.copy(), kg.copy()))
    st.q[G], st.t[G] = qg, tg
    st.max_err[G] = np.maximum(st.max_err[G], pr.error[go])
    st.h[G] = np.minimum(opt.step, 1.5 * st.h[G])
    up = kg > st.kbest[G]
    st.kbest[G[up]], st.qbest[G[up]] = kg[up], qg[up]
    _mark(st, G, qg, P, radius)
    if thr is not None:
        _end(st, G[kg >= thr[G]], END_THRESHOLD, opt.step)


def _assemble(
    log: list[tuple[NDArray[np.intp], NDArray[np.int8], FloatArray, FloatArray]],
    q0: FloatArray,
    k0: FloatArray,
    ok0: NDArray[np.bool_],
) -> tuple[tuple[FloatArray, FloatArray], ...]:
    """Samples of each trace in path order: backward branch reversed, start, forward branch."""
    M, n = q0.shape
    if log:
        idx = np.concatenate([e[0] for e in log])
        ph = np.concatenate([e[1] for e in log])
        Qs = np.concatenate([e[2] for e in log])
        Ks = np.concatenate([e[3] for e in log])
        order = np.arange(idx.size)
        # stable sort by trace, backward samples (reversed) first, then forward ones
        key = np.lexsort((np.where(ph == 1, -order, order), -ph, idx))
        idx, Qs, Ks = idx[key], Qs[key], Ks[key]
        ph = ph[key]
        bounds = np.searchsorted(idx, np.arange(M + 1))
    out = []
    for i in range(M):
        if not ok0[i]:
            out.append((np.zeros((0, n)), np.zeros(0)))
            continue
        if not log:
            out.append((q0[i : i + 1].copy(), k0[i : i + 1].copy()))
            continue
        a, b = bounds[i], bounds[i + 1]
        nb = int(np.sum(ph[a:b] == 1))
        Qi = np.concatenate([Qs[a : a + nb], q0[i : i + 1], Qs[a + nb : b]])
        Ki = np.concatenate([Ks[a : a + nb], k0[i : i + 1], Ks[a + nb : b]])
        out.append((Qi, Ki))
    return tuple(out)


def compiled_route(task: TaskKinematics, obj: FailureSetMeasure) -> bool:
    """Whether :func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace` runs as the compiled loop:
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
    obj: FailureSetMeasure,
) -> TraceBatch:
    """:func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace` as one compiled loop per manifold (``analysis.selfmotion._tracer_kernel``)."""
    from fault_tolerant_design.analysis.selfmotion._tracer_kernel import trace_batch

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
    return _batch(tuple(out.values()))
