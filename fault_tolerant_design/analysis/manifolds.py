"""Self-motion manifolds: the one lockstep tracer (Appendix B.1 of the reference).

A redundant arm at a fixed task point ``x_D`` moves inside its *self-motion manifold*
``{q : x(q) = x_D}``. For a one-dimensional null space (``n = m + 1``, any task: planar,
position or the full 6-D pose) :func:`trace` follows the manifold through each of many start
configurations at once, every array operation over all active traces:

* predictor ``q + h t`` along the unit null vector ``t`` (generalised cross product of the
  rows of ``J``, its sign kept continuous);
* corrector :func:`~fault_tolerant_design.analysis.ik.project` (Newton-like DLS, ``K_p = 1``);
* a step is rejected (``h`` halved) when the corrector fails, ``t`` turns by more than
  ``max_turn`` or the corrected point strays by more than ``h / 2``; accepted steps grow ``h``
  by 1.5 up to ``step``;
* the trace is *closed* once a step passes within ``h / 4`` of its start (angles modulo
  ``2 pi``) after at least ``3 step``; when ``h < min_step`` (a singular point: the manifold is
  not smooth there) or a joint limit is reached the end is *open* and the trace restarts from
  its start in the opposite direction, so open manifolds are traced end to end, not dropped;
* ``K`` (any :class:`~fault_tolerant_design.analysis.objective.KObjective`) is evaluated at
  every accepted sample and the best kept; ``threshold`` stops a trace early (footnote 5);
* optional *probes* ``(M, S, n)`` per trace (other seeds, known manifolds' points) are marked
  when a sample passes within ``probe_radius``: this is how seeds and manifolds are identified.

:func:`trace_manifolds` returns one :class:`ManifoldTrace` (all samples) per start, its best
sample polished by :func:`~fault_tolerant_design.analysis.manifold_max.maximize_on_manifold`.
Angles in [rad]; positions in the task's unit ([m]).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.ik import project
from fault_tolerant_design.analysis.manifold_max import maximize_on_manifold
from fault_tolerant_design.analysis.objective import (
    FailureObjective,
    KObjective,
    failure_objective,
    objective_value,
)
from fault_tolerant_design.analysis.tasks import EngineTask, TaskKinematics, wrap_angle
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "END_REASONS",
    "ManifoldTrace",
    "TraceBatch",
    "TraceOptions",
    "null_vector",
    "trace",
    "trace_manifolds",
]

FloatArray = NDArray[np.float64]

#: Why an open end stopped (``TraceBatch.end_codes``): 0 none (closed / still running).
END_REASONS = ("", "singularity", "joint_limit", "max_steps", "threshold")
_SING, _LIMIT, _MAXSTEPS, _THRESH = 1, 2, 3, 4


@dataclass(frozen=True)
class TraceOptions:
    """Step control of :func:`trace`.

    Attributes:
        step: Largest predictor step [rad].
        min_step: Smallest step before an end is declared open (singular) [rad].
        max_turn: Largest null-vector turn per step [rad].
        max_steps: Step attempts per trace (both directions together).
        tolerance: Task-error norm of every sample ([m]; [m] and [rad] for the full pose).
        corrector_iterations: Newton iterations per corrector.
        damping: DLS ``lambda`` of the corrector (units of ``J J^T``, see
            :mod:`fault_tolerant_design.analysis.ik`).
        lower: Lower joint limits ``(n,)`` [rad] (``None``: none).
        upper: Upper joint limits ``(n,)`` [rad] (``None``: none).
    """

    step: float = 0.03
    min_step: float = 1e-5
    max_turn: float = 0.2
    max_steps: int = 5000
    tolerance: float = 1e-11
    corrector_iterations: int = 8
    damping: float = 1e-10
    lower: FloatArray | None = field(default=None, repr=False)
    upper: FloatArray | None = field(default=None, repr=False)

    def check(self) -> None:
        """Raise :class:`InvalidArgumentError` on inconsistent options."""
        if not (0 < self.min_step < self.step):
            raise InvalidArgumentError(
                f"need 0 < min_step < step; got {self.min_step}, {self.step}", self.step
            )
        if self.max_steps < 1 or self.corrector_iterations < 1:
            raise InvalidArgumentError(
                f"max_steps and corrector_iterations must be >= 1; got {self.max_steps}, "
                f"{self.corrector_iterations}",
                self.max_steps,
            )


@dataclass(frozen=True)
class TraceBatch:
    """Result of :func:`trace` for ``M`` starts.

    Attributes:
        start: Start configurations on their task points ``(M, n)`` [rad].
        start_ok: Whether the start could be driven onto its point ``(M,)``.
        K_max: Best sampled ``K`` per trace ``(M,)`` (``-inf`` if the start failed).
        q_max: A configuration attaining it ``(M, n)`` [rad].
        closed: Whether the trace returned to its start ``(M,)``.
        end_codes: Why each end stopped ``(M, 2)`` (forward, backward), indices into
            :data:`END_REASONS` (0 for a closed trace).
        length: Arc length in joint space ``(M,)`` [rad].
        steps: Step attempts ``(M,)``.
        max_error: Largest task error over the samples ``(M,)``.
        probes_hit: Which probes a sample passed within ``probe_radius`` ``(M, S)`` (``S = 0``
            without probes).
        samples: Per trace, the samples in path order ``(S_i, n)`` and their ``K`` ``(S_i,)``
            (empty unless ``record=True``).
    """

    start: FloatArray
    start_ok: NDArray[np.bool_]
    K_max: FloatArray
    q_max: FloatArray
    closed: NDArray[np.bool_]
    end_codes: NDArray[np.int8]
    length: FloatArray
    steps: NDArray[np.int64]
    max_error: FloatArray
    probes_hit: NDArray[np.bool_]
    samples: tuple[tuple[FloatArray, FloatArray], ...] = field(repr=False, default=())

    @property
    def capped(self) -> NDArray[np.bool_]:
        """Traces stopped by the step limit ``(M,)``."""
        return np.asarray(np.any(self.end_codes == _MAXSTEPS, axis=1))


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


def _end(st: _State, idx: NDArray[np.intp], code: int, step: float) -> None:
    """End the current branch of traces ``idx``; forward branches open at a singularity or a
    joint limit restart backwards from the start."""
    if idx.size == 0:
        return
    fwd = st.phase[idx] == 0
    st.ends[idx, np.where(fwd, 0, 1)] = code
    back = idx[fwd & (code in (_SING, _LIMIT))]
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
    objective: KObjective,
    opt: TraceOptions,
    n_probes: int,
) -> tuple[_State, FloatArray, NDArray[np.bool_]]:
    pr = project(task, Q0, X, tolerance=opt.tolerance, damping=opt.damping)
    q0 = pr.configurations
    J0 = pr.jacobian
    t0 = null_vector(J0)
    k0 = objective_value(objective, q0, J0)
    M = len(q0)
    st = _State(
        q0=q0,
        t0=t0,
        q=q0.copy(),
        t=t0.copy(),
        h=np.full(M, opt.step),
        phase=np.where(pr.converged, 0, 2).astype(np.int8),
        length=np.zeros(M),
        steps=np.zeros(M, dtype=np.int64),
        kbest=np.where(pr.converged, k0, -np.inf),
        qbest=q0.copy(),
        closed=np.zeros(M, dtype=bool),
        ends=np.zeros((M, 2), dtype=np.int8),
        max_err=pr.error.copy(),
        hit=np.zeros((M, n_probes), dtype=bool),
    )
    return st, k0, pr.converged


def trace(
    task: TaskKinematics,
    Q0: ArrayLike,
    targets: ArrayLike | None = None,
    *,
    objective: KObjective | None = None,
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
    X = (
        task.point(Q0)
        if targets is None
        else np.broadcast_to(np.asarray(targets, dtype=np.float64), (M, task.point_dim)).copy()
    )
    obj: KObjective = failure_objective(task) if objective is None else objective
    thr = None if threshold is None else np.broadcast_to(np.asarray(threshold, float), (M,))
    P = None if probes is None else np.asarray(probes, dtype=np.float64).reshape(M, -1, n)
    radius = opt.step if probe_radius is None else float(probe_radius)
    if not record and _compiled_route(task, obj):
        assert isinstance(task, EngineTask)
        return _trace_compiled(task, Q0, X, opt, thr, P, radius)
    st, k0, ok0 = _init(task, Q0, X, obj, opt, 0 if P is None else P.shape[1])
    _mark(st, np.flatnonzero(ok0), st.q0[ok0], P, radius)
    log: list[tuple[NDArray[np.intp], NDArray[np.int8], FloatArray, FloatArray]] = []
    if thr is not None:
        _end(st, np.flatnonzero((st.phase == 0) & (k0 >= thr)), _THRESH, opt.step)
    while True:
        A = np.flatnonzero(st.phase < 2)
        if A.size == 0:
            break
        over = A[st.steps[A] >= opt.max_steps]
        _end(st, over, _MAXSTEPS, opt.step)
        A = np.flatnonzero(st.phase < 2)
        if A.size == 0:
            break
        _advance(task, obj, opt, st, A, X, thr, P, radius, log if record else None)
    samples: tuple[tuple[FloatArray, FloatArray], ...] = ()
    if record:
        samples = _assemble(log, st.q0, np.where(ok0, k0, -np.inf), ok0)
    return TraceBatch(
        start=st.q0,
        start_ok=ok0,
        K_max=st.kbest,
        q_max=st.qbest,
        closed=st.closed,
        end_codes=np.where(st.closed[:, None], 0, st.ends).astype(np.int8),
        length=st.length,
        steps=st.steps,
        max_error=st.max_err,
        probes_hit=st.hit,
        samples=samples,
    )


def _compiled_route(task: TaskKinematics, obj: KObjective) -> bool:
    """Whether :func:`trace` runs as the compiled loop: full-pose engine tasks with the
    one-failure K. Their manifolds are long (hundreds to thousands of steps) and ragged, so the
    numpy lockstep spends its time in a Python loop over a shrinking batch; positional tasks
    over many points are as fast in the numpy lockstep (``benchmarks/bench_manifolds.py``)."""
    return (
        isinstance(task, EngineTask)
        and task.task == "full"
        and isinstance(obj, FailureObjective)
        and obj.failures == 1
        and obj.kinematics is task.kinematics
        and len(obj.keep) == task.dof
    )


def _trace_compiled(
    task: EngineTask,
    Q0: FloatArray,
    X: FloatArray,
    opt: TraceOptions,
    thr: FloatArray | None,
    P: FloatArray | None,
    radius: float,
) -> TraceBatch:
    """:func:`trace` as one compiled loop per manifold (``analysis._trace_kernel``)."""
    from fault_tolerant_design.analysis._trace_kernel import trace_batch

    M, n = Q0.shape
    kin = task.kinematics
    d = kin.describe()
    full = task.task == "full"
    TP = np.ascontiguousarray(X[:, :3] if full else np.pad(X, ((0, 0), (0, 3 - X.shape[1]))))
    TR = np.ascontiguousarray(X[:, 3:].reshape(M, 3, 3) if full else np.zeros((M, 3, 3)))
    probes = np.zeros((M, 0, n)) if P is None else np.ascontiguousarray(P)
    lims = opt.lower is not None or opt.upper is not None
    lo = np.full(n, -np.inf) if opt.lower is None else np.asarray(opt.lower, dtype=np.float64)
    hi = np.full(n, np.inf) if opt.upper is None else np.asarray(opt.upper, dtype=np.float64)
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
    }
    options = (float(opt.step), float(opt.min_step), float(opt.max_turn), int(opt.max_steps),
               float(opt.tolerance), int(opt.corrector_iterations), float(opt.damping))  # fmt: skip
    trace_batch(
        np.ascontiguousarray(Q0), TP, TR, full, tuple(kin.rows.tolist()), d["joint_rotations"],
        d["joint_translations"], d["tool_rotation"], d["tool_translation"], options, lo, hi,
        lims, np.full(M, np.inf) if thr is None else np.ascontiguousarray(thr, dtype=np.float64),
        probes, float(radius), *out.values(),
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
    )


def _advance(
    task: TaskKinematics,
    obj: KObjective,
    opt: TraceOptions,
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
    bad = A[~good]
    st.h[bad] *= 0.5
    _end(st, bad[st.h[bad] < opt.min_step], _SING, opt.step)
    inside = np.ones(A.size, dtype=bool)
    if opt.lower is not None:
        inside &= np.all(qn >= opt.lower, axis=1)
    if opt.upper is not None:
        inside &= np.all(qn <= opt.upper, axis=1)
    _end(st, A[good & ~inside], _LIMIT, opt.step)
    go = good & inside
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
        _end(st, G[kg >= thr[G]], _THRESH, opt.step)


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


def refine_maxima(
    task: TaskKinematics,
    batch: TraceBatch,
    targets: FloatArray,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    objective: KObjective | None,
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
            :func:`~fault_tolerant_design.analysis.manifold_max.maximize_on_manifold`.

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
    X = (
        task.point(Q0)
        if targets is None
        else np.broadcast_to(
            np.asarray(targets, dtype=np.float64), (len(Q0), task.point_dim)
        ).copy()
    )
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
        )
        for i in range(len(Q0))
    ]
