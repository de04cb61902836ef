"""All self-motion manifolds at many task points, and the best K over them (Section 6.4.2, 7.3.4.4).

The best fault tolerance at a task point is the maximum of ``K`` over *every* self-motion
manifold through it; manifolds are easily missed (Section 7.3.4.4). The search here says how
converged it is:

1. **Seeds** (:func:`seed_configurations`): the cloud configurations whose task points are
   nearest the target (those within a radius scaled to the cloud density -- a multiple of its
   median nearest-neighbour spacing -- are reported as in the ball), alternating with restarts
   drawn at random from the whole cloud, up to ``effort * seeds_per_effort`` per point; each is
   driven onto the target by :func:`~fault_tolerant_design.analysis.ik.project`.
2. **Every seed explained** (:func:`search_manifolds`): seeds are taken in order; a seed is
   traced (:func:`~fault_tolerant_design.analysis.manifolds.trace`) unless it already lies on a
   manifold found at that point. A traced manifold is identified by the configurations it
   passes (its samples hit a known manifold's start, or pending seeds): manifolds are
   deduplicated by identity, not by seed. A seed landing on a known manifold is a
   *confirmation*. The search of a point ends when every seed is explained (or ``K`` reached
   the threshold, footnote 5); its *confirmations* are the seeds after the one that found the
   last new manifold, and a point with fewer than ``effort * confirmations`` of them is
   *capped*: its seeds ran out before the search had converged. Open manifolds (joint limits,
   singular points) are traced end to end and count as found.
3. The best sample of each manifold is polished by
   :func:`~fault_tolerant_design.analysis.manifold_max.maximize_on_manifold`.

:func:`max_k_on_manifolds` is the whole pipeline for many targets (positions or full poses).

The maximised function is ``K`` by default; ``measure="relative-manipulability"`` or a callable
on a Jacobian stack (issue 17, :mod:`~fault_tolerant_design.core.local_measures`) swaps in
another local measure everywhere -- the traced samples, the threshold, the polish (closed-form
null-space gradients where the measure has them, finite differences otherwise) -- and the
fields named ``K`` then hold that measure.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.ik import project
from fault_tolerant_design.analysis.manifold_traces import ManifoldTrace, refine_maxima
from fault_tolerant_design.analysis.manifolds import trace
from fault_tolerant_design.analysis.objective import (
    KObjective,
    failure_objective,
    measure_name,
    resolve_objective,
)
from fault_tolerant_design.analysis.tasks import TaskKinematics, task_limits
from fault_tolerant_design.analysis.trace_types import END_REASONS, TraceBatch, TraceOptions
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import DEFAULT_SEED

__all__ = [
    "ManifoldSearch",
    "ManifoldSet",
    "SearchOptions",
    "SeedCloud",
    "find_all_manifolds",
    "max_k_on_manifolds",
    "search_manifolds",
    "seed_cloud",
    "seed_configurations",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SearchOptions:
    """Effort and stopping rule of the manifold search.

    Attributes:
        effort: Effort multiplier (1, 2, 4, ...): scales the seeds and the confirmations.
        seeds_per_effort: Seeds per point per unit of effort.
        confirmations: Confirming seeds after the last new manifold, per unit of effort, below
            which a point counts as capped.
        radius_factor: Seed radius in units of the cloud's median nearest-neighbour spacing.
        refine_margin: Only manifolds whose sampled ``K`` is within this fraction below the
            threshold are polished (all, without a threshold).
        trace: Step control of the tracer.
    """

    effort: int = 1
    seeds_per_effort: int = 12
    confirmations: int = 3
    radius_factor: float = 2.0
    refine_margin: float = 0.25
    trace: TraceOptions = field(default_factory=TraceOptions)

    def check(self) -> None:
        """Raise :class:`InvalidArgumentError` on a non-positive count."""
        for name in ("effort", "seeds_per_effort", "confirmations"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise InvalidArgumentError(f"{name} must be a positive integer; got {v!r}", v)
        self.trace.check()

    @property
    def max_seeds(self) -> int:
        """Seed cap per point."""
        return int(self.effort * self.seeds_per_effort)

    @property
    def needed(self) -> int:
        """Confirmations a converged point needs."""
        return int(self.effort * self.confirmations)


@dataclass(frozen=True)
class ManifoldSearch:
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
        measure: The maximised local measure (:func:`~fault_tolerant_design.analysis.objective.measure_name`;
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
    objective: KObjective | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
    threshold: float | None = None,
    options: SearchOptions | None = None,
    refine: bool = True,
    record: bool = False,
    probe_radius: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> ManifoldSearch:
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
        record: Keep every distinct manifold's samples (``ManifoldSearch.found``).
        probe_radius: Joint-space radius identifying a seed with a manifold [rad]
            (default ``2 step``).
        progress: Called with the number of traces of each round.

    Returns:
        A :class:`ManifoldSearch` (``seed`` is ``None``: the caller's cloud seed applies).

    Raises:
        InvalidArgumentError: On inconsistent shapes or options, an unknown ``measure`` (the
            message lists the valid names), or both ``objective`` and a ``measure`` other
            than ``"k"``.
    """
    obj = resolve_objective(task, objective, measure)
    opt = SearchOptions() if options is None else options
    opt.check()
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
    P, S, _ = Sq.shape
    radius = 2 * opt.trace.step if probe_radius is None else float(probe_radius)
    st = _Points(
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
    found: list[list[ManifoldTrace]] = [[] for _ in range(P)]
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
    reach = np.asarray(V.any(axis=1), dtype=bool)
    K = np.where(reach, st.kbest, np.nan)
    conf = V.sum(axis=1) - st.last_new
    below = ~(np.nan_to_num(K, nan=-np.inf) >= _thr(threshold))
    return ManifoldSearch(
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
        found=tuple(tuple(f) for f in found) if record else (),
        measure=measure_name(measure),
    )


def _thr(threshold: float | None) -> float:
    return np.inf if threshold is None else float(threshold)


def _round(
    task: TaskKinematics,
    obj: KObjective,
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
    if refine:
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
    obj: KObjective,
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


# --------------------------------------------------------------------------- seeds from a cloud


@dataclass(frozen=True)
class SeedCloud:
    """Random configurations of an arm and their task points, indexed for seed look-ups.

    Attributes:
        configurations: ``(C, n)`` [rad] (``RobotModel.random_angles`` of the task's robot).
        points: Task points ``(C, point_dim)``.
        features: Look-up coordinates ``(C, point_dim)``: the task point, rotation entries
            scaled by ``length_scale`` for the full pose.
        length_scale: [m] per unit of rotation-matrix entry (1 for positional tasks).
        spacing: Median distance from a cloud point to its nearest neighbour (features).
        seed: The seed the cloud was drawn with.
        tree: :class:`scipy.spatial.cKDTree` over ``features``.
    """

    configurations: FloatArray = field(repr=False)
    points: FloatArray = field(repr=False)
    features: FloatArray = field(repr=False)
    length_scale: float
    spacing: float
    seed: int
    tree: object = field(repr=False)

    def feature(self, X: FloatArray) -> FloatArray:
        """Look-up coordinates of task points ``(P, point_dim)``."""
        F = np.array(X, dtype=np.float64, ndmin=2)
        if F.shape[1] == 12:
            F[:, 3:] *= self.length_scale
        return F


def seed_cloud(task: TaskKinematics, count: int, *, seed: int | None = None) -> SeedCloud:
    """Draw ``count`` random configurations and index their task points.

    Raises:
        InvalidArgumentError: If ``count < 2`` or the seed is bad.
    """
    from scipy.spatial import cKDTree

    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 2:
        raise InvalidArgumentError(f"cloud size must be an integer >= 2; got {count!r}", count)
    seed_used = int(DEFAULT_SEED if seed is None else seed)
    Q = task.random_angles(int(count), seed_used)
    X = np.concatenate([task.point(Q[i : i + 8192]) for i in range(0, len(Q), 8192)])
    scale = float(np.sqrt(np.mean(np.sum(X[:, :3] ** 2, axis=1)))) if X.shape[1] == 12 else 1.0
    F = X.copy()
    if F.shape[1] == 12:
        F[:, 3:] *= scale
    tree = cKDTree(F)
    probe = F[:: max(1, len(F) // 2000)]
    d, _ = tree.query(probe, k=2)
    return SeedCloud(Q, X, F, scale, float(np.median(d[:, 1])), seed_used, tree)


def seed_configurations(
    task: TaskKinematics,
    cloud: SeedCloud,
    targets: ArrayLike,
    options: SearchOptions,
    *,
    point_ids: ArrayLike | None = None,
    ik_iterations: int = 40,
    tolerance: float = 1e-9,
    max_error: float | None = None,
) -> tuple[FloatArray, NDArray[np.bool_], NDArray[np.int64]]:
    """Seeds of each target, driven onto it (step 1 of the module docstring), within the task's
    joint limits (:func:`~fault_tolerant_design.analysis.tasks.task_limits`; the IK clamps).

    Half of the ``options.max_seeds`` seeds are the cloud configurations nearest the target in
    task space (those within ``radius_factor * spacing`` count as *in the ball*); the other half
    are restarts: cloud members drawn at random for each point (from
    ``SeedSequence([cloud.seed, point_id])``, so a point's seeds do not depend on the chunk it is
    evaluated in). Nearest neighbours alone are biased: the cloud is densest in task space
    where the arm is near-singular, i.e. on low-``K`` manifolds. The two kinds alternate.

    Args:
        task: Task kinematics.
        cloud: From :func:`seed_cloud`.
        targets: Task points ``(P, point_dim)``.
        options: Effort (seed cap).
        point_ids: Global index of each point ``(P,)`` (default ``0 .. P-1``).
        ik_iterations: IK iterations per seed.
        tolerance: Task error of a seed on its target.
        max_error: Largest task error fed back per IK iteration (``None``: unlimited).

    Returns:
        ``(seeds (P, S, n), valid (P, S), in_ball (P,))``: the projected seeds in the order to
        try, which reached their target, and how many nearest seeds lay within the radius.
    """
    X = np.array(targets, dtype=np.float64, ndmin=2)
    P, C, n = len(X), len(cloud.configurations), task.dof
    ids = np.arange(P) if point_ids is None else np.asarray(point_ids, dtype=np.int64)
    k_near = min(-(-options.max_seeds // 2), C)
    k_rand = options.max_seeds - k_near
    dist, nn = cloud.tree.query(cloud.feature(X), k=k_near)  # type: ignore[attr-defined]
    dist = np.asarray(dist).reshape(P, k_near)
    nn = np.asarray(nn).reshape(P, k_near)
    rnd = np.array(
        [np.random.default_rng([cloud.seed, int(i)]).integers(0, C, k_rand) for i in ids],
        dtype=np.int64,
    ).reshape(P, k_rand)
    idx = np.empty((P, k_near + k_rand), dtype=np.int64)
    both = min(k_near, k_rand)
    idx[:, 0 : 2 * both : 2], idx[:, 1 : 2 * both : 2] = nn[:, :both], rnd[:, :both]
    idx[:, 2 * both :] = np.concatenate([nn[:, both:], rnd[:, both:]], axis=1)
    in_ball = np.sum(dist <= options.radius_factor * cloud.spacing, axis=1)
    S = idx.shape[1]
    pr = project(
        task,
        cloud.configurations[idx].reshape(-1, n),
        np.repeat(X, S, axis=0),
        tolerance=tolerance,
        max_iterations=ik_iterations,
        damping=1e-6,
        max_step=None,
        max_error=max_error,
        limits=task_limits(task),
    )
    return (
        pr.configurations.reshape(P, S, n),
        pr.converged.reshape(P, S),
        in_ball.astype(np.int64),
    )


def max_k_on_manifolds(
    task: TaskKinematics,
    targets: ArrayLike,
    *,
    cloud: SeedCloud | None = None,
    cloud_size: int = 50_000,
    objective: KObjective | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
    threshold: float | None = None,
    options: SearchOptions | None = None,
    seed: int | None = None,
    tolerance: float = 1e-9,
) -> ManifoldSearch:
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
        A :class:`ManifoldSearch` recording the cloud's seed.

    Raises:
        InvalidArgumentError: On bad shapes, counts or options, an unknown ``measure`` (the
            message lists the valid names), or both ``objective`` and a ``measure`` other
            than ``"k"``.
    """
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


# --------------------------------------------------------------------------- every manifold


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
    n = task.dof
    P = np.array(targets, dtype=np.float64, ndmin=2)
    if P.shape[1] != task.point_dim:
        raise InvalidArgumentError(
            f"targets must have shape (P, {task.point_dim}); got {P.shape}", P.shape
        )
    if starts < 1:
        raise InvalidArgumentError(f"starts must be >= 1; got {starts}", starts)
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
    opt = SearchOptions(
        trace=TraceOptions(
            step=step,
            lower=None if lower is None else np.asarray(lower, dtype=np.float64),
            upper=None if upper is None else np.asarray(upper, dtype=np.float64),
        ),
        refine_margin=1.0,
    )
    res = search_manifolds(
        task,
        P,
        pr.configurations.reshape(len(P), starts, n),
        pr.converged.reshape(len(P), starts),
        objective=failure_objective(task, failures, only),
        threshold=threshold,
        options=opt,
        record=True,
        progress=progress,
    )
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
