"""All self-motion manifolds at many task points, and the best K over them (Section 6.4.2, 7.3.4.4).

The best fault tolerance at a task point is the maximum of ``K`` over *every* self-motion
manifold through it; manifolds are easily missed (Section 7.3.4.4). The search here says how
converged it is:

1. **Seeds** (:func:`seed_configurations`): the cloud configurations whose task points are
   nearest the target (those within a radius scaled to the cloud density -- a multiple of its
   median nearest-neighbour spacing -- are reported as in the ball), alternating with restarts
   drawn at random from the whole cloud, up to ``effort * seeds_per_effort`` per point; each is
   driven onto the target by :func:`~fault_tolerant_design.analysis.selfmotion.ik.project`.
2. **Every seed explained** (:func:`search_manifolds`): seeds are taken in order; a seed is
   traced (:func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace`) unless it already lies on a
   manifold found at that point. A traced manifold is identified by the configurations it
   passes (its samples hit a known manifold's start, or pending seeds): manifolds are
   deduplicated by identity, not by seed. A seed landing on a known manifold is a
   *confirmation*. The search of a point ends when every seed is explained (or ``K`` reached
   the threshold, footnote 5); its *confirmations* are the seeds after the one that found the
   last new manifold, and a point with fewer than ``effort * confirmations`` of them is
   *capped*: its seeds ran out before the search had converged. Open manifolds (joint limits,
   singular points) are traced end to end and count as found.
3. The best sample of each manifold is polished by
   :func:`~fault_tolerant_design.analysis.selfmotion.maximize.maximize_on_manifold`.

:func:`max_k_on_manifolds` is the whole pipeline for many targets (positions or full poses).

The maximised function is ``K`` by default; ``measure="relative-manipulability"`` or a callable
on a Jacobian stack (Chapter 2's remark, :mod:`~fault_tolerant_design.core.local_measures`) swaps in
another local measure everywhere -- the traced samples, the threshold, the polish (closed-form
null-space gradients where the measure has them, finite differences otherwise) -- and the
fields named ``K`` then hold that measure.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.objective import (
    FailureSetMeasure,
    measure_name,
    resolve_objective,
)
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.search_seeds import (
    SeedCloud,
    seed_cloud,
    seed_configurations,
)
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
from fault_tolerant_design.analysis.selfmotion.trace_options import END_REASONS, TraceBatch
from fault_tolerant_design.analysis.selfmotion.tracer import trace
from fault_tolerant_design.analysis.selfmotion.traces import ManifoldTrace, refine_maxima
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import positive_count

__all__ = [
    "ManifoldSearchResult",
    "max_k_on_manifolds",
    "search_manifolds",
]


@dataclass(frozen=True)
class ManifoldSearchResult:
    """Best ``K`` over every manifold found at each of ``P`` task points.

    Attributes:
        targets: Task points ``(P, point_dim)``.
        reachable: Whether any seed reached the point ``(P,)``.
        K_max: Best ``K`` ``(P,)`` (``nan`` where unreachable).
        q_max: A configuration attaining it ``(P, n)`` [rad] (NaN where unreachable).
        manifolds: Distinct manifolds found per point ``(P,)``.
        open_manifolds: Of those, open ones (joint limits or singular ends) ``(P,)``.
        confirmations: Valid seeds after the one that found the last new manifold ``(P,)``.
        traces: Traces run per point ``(P,)`` (duplicates included).
        capped: Reachable, below the threshold, and fewer confirmations than needed ``(P,)``.
        reached_threshold: ``K_max >= threshold`` ``(P,)``.
        effort: The effort multiplier.
        seed: Seed of the cloud the seeds came from.
        found: Per point, the distinct manifolds with all samples (only with ``record=True``).
        measure: The maximised local measure (:func:`~fault_tolerant_design.analysis.selfmotion.objective.measure_name`;
            ``"k"``, or the caller's objective); ``K_max`` holds its values.
    """

    targets: FloatArray
    reachable: NDArray[np.bool_]
    K_max: FloatArray
    q_max: FloatArray
    manifolds: NDArray[np.int64]
    open_manifolds: NDArray[np.int64]
    confirmations: NDArray[np.int64]
    traces: NDArray[np.int64]
    capped: NDArray[np.bool_]
    reached_threshold: NDArray[np.bool_]
    effort: int
    seed: int | None
    found: tuple[tuple[ManifoldTrace, ...], ...] = field(repr=False, default=())
    measure: str = "k"


@dataclass
class _Points:
    """Mutable search state over the ``P`` points."""

    ptr: NDArray[np.int64]
    last_new: NDArray[np.int64]
    n_man: NDArray[np.int64]
    n_open: NDArray[np.int64]
    n_tr: NDArray[np.int64]
    done: NDArray[np.bool_]
    marked: NDArray[np.bool_]
    reps: FloatArray
    kbest: FloatArray
    qbest: FloatArray

    @classmethod
    def start(cls, P: int, S: int, n: int) -> _Points:
        """The state before the first round: ``P`` points with ``S`` seeds each in ``n`` joints."""
        return cls(
            ptr=np.zeros(P, dtype=np.int64),
            last_new=np.zeros(P, dtype=np.int64),
            n_man=np.zeros(P, dtype=np.int64),
            n_open=np.zeros(P, dtype=np.int64),
            n_tr=np.zeros(P, dtype=np.int64),
            done=np.zeros(P, dtype=bool),
            marked=np.zeros((P, S), dtype=bool),
            reps=np.full((P, S, n), np.nan),
            kbest=np.full(P, -np.inf),
            qbest=np.full((P, n), np.nan),
        )


def _skip_known(s: _Points, valid: NDArray[np.bool_]) -> None:
    """Advance every live point past invalid seeds and seeds already on a found manifold;
    points whose seeds are all explained are done."""
    P, S = valid.shape
    rows = np.arange(P)
    while True:
        live = ~s.done & (s.ptr < S)
        j = np.minimum(s.ptr, S - 1)
        skip = live & (~valid[rows, j] | s.marked[rows, j])
        if not skip.any():
            break
        s.ptr[skip] += 1
    s.done |= s.ptr >= S


def search_manifolds(
    task: TaskKinematics,
    targets: ArrayLike,
    seeds: ArrayLike,
    valid: ArrayLike,
    *,
    objective: FailureSetMeasure | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
    threshold: float | None = None,
    options: SearchOptions | None = None,
    refine: bool = True,
    record: bool = False,
    probe_radius: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> ManifoldSearchResult:
    """Best ``K`` over the manifolds through given seeds, many points in lockstep (step 2).

    Args:
        task: Task kinematics with a 1-D null space.
        targets: Task points ``(P, point_dim)``.
        seeds: Seed configurations on their points ``(P, S, n)`` [rad], in the order to try.
        valid: Which seeds reached their point ``(P, S)``.
        objective: The K function (default: one locked joint, all sets, of ``measure``).
        measure: The local measure maximised by the default objective: ``"k"`` (default),
            ``"relative-manipulability"`` or a callable ``(B, m, n) -> (B,)``.
        threshold: Stop a point once ``K >= threshold`` (``None``: never).
        options: Effort and step control (default :class:`SearchOptions`).
        refine: Polish each manifold's best sample.
        record: Keep every distinct manifold's samples (``ManifoldSearchResult.found``).
        probe_radius: Joint-space radius identifying a seed with a manifold [rad]
            (default ``2 step``).
        progress: Called with the number of traces of each round.

    Returns:
        A :class:`ManifoldSearchResult` (``seed`` is ``None``: the caller's cloud seed applies).

    Raises:
        InvalidArgumentError: On inconsistent shapes or options, an unknown ``measure`` (the
            message lists the valid names), or both ``objective`` and a ``measure`` other
            than ``"k"``.
    """
    obj = resolve_objective(task, objective, measure)
    opt = SearchOptions() if options is None else options
    opt.check()
    X, Sq, V = _check_seeds(task, targets, seeds, valid)
    radius = 2 * opt.trace.step if probe_radius is None else float(probe_radius)
    st = _Points.start(*Sq.shape)
    found: list[list[ManifoldTrace]] = [[] for _ in range(len(X))]
    while True:
        _skip_known(st, V)
        act = np.flatnonzero(~st.done)
        if act.size == 0:
            break
        _round(
            task, obj, opt, st, act, X, Sq, V, threshold, refine, radius, found if record else None
        )
        if progress is not None:
            progress(int(act.size))
    return _search_result(st, X, V, opt, threshold, found if record else None, measure)


def _check_seeds(
    task: TaskKinematics, targets: ArrayLike, seeds: ArrayLike, valid: ArrayLike
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """The targets ``(P, point_dim)``, seeds ``(P, S, n)`` and validity ``(P, S)`` as arrays.

    Raises:
        InvalidArgumentError: On inconsistent shapes.
    """
    X = np.array(targets, dtype=np.float64, ndmin=2)
    Sq = np.asarray(seeds, dtype=np.float64)
    V = np.asarray(valid, dtype=bool)
    n = task.dof
    if Sq.ndim != 3 or Sq.shape[0] != len(X) or Sq.shape[2] != n or V.shape != Sq.shape[:2]:
        raise InvalidArgumentError(
            f"seeds must be (P, S, {n}) and valid (P, S) for {len(X)} targets; got "
            f"{Sq.shape}, {V.shape}",
            Sq.shape,
        )
    return X, Sq, V


def _search_result(
    st: _Points,
    X: FloatArray,
    V: NDArray[np.bool_],
    opt: SearchOptions,
    threshold: float | None,
    found: list[list[ManifoldTrace]] | None,
    measure: LocalMeasure | MeasureFunction,
) -> ManifoldSearchResult:
    """The :class:`ManifoldSearchResult` of a finished search state."""
    reach = np.asarray(V.any(axis=1), dtype=bool)
    K = np.where(reach, st.kbest, np.nan)
    conf = V.sum(axis=1) - st.last_new
    below = ~(np.nan_to_num(K, nan=-np.inf) >= _thr(threshold))
    return ManifoldSearchResult(
        targets=X,
        reachable=reach,
        K_max=K,
        q_max=st.qbest,
        manifolds=st.n_man,
        open_manifolds=st.n_open,
        confirmations=conf,
        traces=st.n_tr,
        capped=reach & below & (conf < opt.needed),
        reached_threshold=np.nan_to_num(K, nan=-np.inf) >= _thr(threshold),
        effort=opt.effort,
        seed=None,
        found=tuple(tuple(f) for f in found) if found is not None else (),
        measure=measure_name(measure),
    )


def _thr(threshold: float | None) -> float:
    return np.inf if threshold is None else float(threshold)


def _round(
    task: TaskKinematics,
    obj: FailureSetMeasure,
    opt: SearchOptions,
    st: _Points,
    act: NDArray[np.intp],
    X: FloatArray,
    Sq: FloatArray,
    V: NDArray[np.bool_],
    threshold: float | None,
    refine: bool,
    radius: float,
    found: list[list[ManifoldTrace]] | None,
) -> None:
    """Trace the current seed of every active point and update identities and maxima."""
    j = st.ptr[act]
    probes = np.concatenate([Sq[act], st.reps[act]], axis=1)  # (A, 2S, n); NaN reps never hit
    b = trace(
        task,
        Sq[act, j],
        X[act],
        objective=obj,
        options=opt.trace,
        threshold=threshold,
        probes=probes,
        probe_radius=radius,
        record=found is not None,
    )
    S = Sq.shape[1]
    st.n_tr[act] += 1
    st.marked[act] |= b.probes_hit[:, :S]
    st.marked[act, j] = True
    dup = b.probes_hit[:, S:].any(axis=1) | ~b.start_ok
    new = act[~dup]
    st.last_new[new] = np.cumsum(V[new], axis=1)[np.arange(new.size), st.ptr[new]]
    st.reps[new, st.n_man[new]] = b.start[~dup]
    st.n_man[new] += 1
    opened = ~dup & ~b.closed & np.isin(b.end_codes, (1, 2)).any(axis=1)
    st.n_open[act[opened]] += 1
    st.ptr[act] += 1
    K, Q = b.K_max, b.q_max
    if refine and opt.polish:
        K, Q = _refine(task, obj, opt, b, X[act], threshold, ~dup)
    up = K > st.kbest[act]
    st.kbest[act[up]], st.qbest[act[up]] = K[up], Q[up]
    if threshold is not None:
        st.done[act] |= st.kbest[act] >= threshold
    if found is not None:
        for i in np.flatnonzero(~dup).tolist():
            qs, ks = b.samples[i]
            found[int(act[i])].append(_as_trace(X[act[i]], qs, ks, K[i], Q[i], b, i))


def _refine(
    task: TaskKinematics,
    obj: FailureSetMeasure,
    opt: SearchOptions,
    b: TraceBatch,
    X: FloatArray,
    threshold: float | None,
    new: NDArray[np.bool_],
) -> tuple[FloatArray, FloatArray]:
    """Polish the new manifolds' maxima (those that can still matter for the threshold)."""
    K, Q = b.K_max.copy(), b.q_max.copy()
    sel = new & b.start_ok
    if threshold is not None:
        sel &= (K < threshold) & (K >= (1 - opt.refine_margin) * threshold)
    idx = np.flatnonzero(sel)
    if idx.size:
        sub = replace(b, start_ok=b.start_ok[idx], K_max=b.K_max[idx], q_max=b.q_max[idx])
        kr, qr = refine_maxima(
            task, sub, X[idx], failures=1, only=None, objective=obj, step=opt.trace.step
        )
        K[idx], Q[idx] = kr, qr
    return K, Q


def _as_trace(
    x: FloatArray, qs: FloatArray, ks: FloatArray, K: float, q: FloatArray, b: TraceBatch, i: int
) -> ManifoldTrace:
    return ManifoldTrace(
        task_point=x.copy(),
        configurations=qs,
        K=ks,
        K_max=float(K),
        q_max=q.copy(),
        length=float(b.length[i]),
        closed=bool(b.closed[i]),
        end_reasons=tuple(END_REASONS[c] for c in b.end_codes[i] if c),
        max_position_error=float(b.max_error[i]),
    )


def max_k_on_manifolds(
    task: TaskKinematics,
    targets: ArrayLike,
    *,
    cloud: SeedCloud | None = None,
    cloud_size: int = 50_000,
    objective: FailureSetMeasure | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
    threshold: float | None = None,
    options: SearchOptions | None = None,
    seed: int | None = None,
    tolerance: float = 1e-9,
) -> ManifoldSearchResult:
    """Max ``K`` over all self-motion manifolds at each of many task targets (steps 1-3).

    Args:
        task: Task kinematics with a 1-D null space (planar, position or full pose).
        targets: Task points ``(P, point_dim)`` (full pose: position then row-major rotation).
        cloud: Seed cloud (default: a new one of ``cloud_size`` drawn with ``seed``).
        cloud_size: Size of the new cloud.
        objective: The K function (default: one locked joint, all sets, of ``measure``).
        measure: The local measure maximised by the default objective: ``"k"`` (default),
            ``"relative-manipulability"`` or a callable ``(B, m, n) -> (B,)``; ``K_max`` and
            ``threshold`` are then in its units.
        threshold: Stop a point once ``K >= threshold`` (``None``: search every manifold).
        options: Effort and step control.
        seed: Seed of the new cloud (``None``: the default seed).
        tolerance: Task error of a seed on its target.

    Returns:
        A :class:`ManifoldSearchResult` recording the cloud's seed.

    Raises:
        InvalidArgumentError: On bad shapes, counts or options, an unknown ``measure`` (the
            message lists the valid names), or both ``objective`` and a ``measure`` other
            than ``"k"``.
    """
    cloud_size = positive_count(cloud_size, "cloud_size")
    obj = resolve_objective(task, objective, measure)
    opt = SearchOptions() if options is None else options
    opt.check()
    X = np.array(targets, dtype=np.float64, ndmin=2)
    if X.ndim != 2 or X.shape[1] != task.point_dim:
        raise InvalidArgumentError(
            f"targets must have shape (P, {task.point_dim}); got {X.shape}", X.shape
        )
    c = seed_cloud(task, cloud_size, seed=seed) if cloud is None else cloud
    Sq, V, _ = seed_configurations(task, c, X, opt, tolerance=tolerance)
    res = search_manifolds(task, X, Sq, V, objective=obj, threshold=threshold, options=opt)
    return replace(res, seed=c.seed, measure=measure_name(measure))
