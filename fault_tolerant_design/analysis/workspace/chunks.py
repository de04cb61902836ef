"""The Monte Carlo loop of the workspace estimate as pure chunks plus a combine step.

:func:`workspace_setup` fixes everything random (cloud, ``R_max``, points) from the seed;
:func:`evaluate_chunk` evaluates a slice of the points with :func:`evaluate_points` (the
converged manifold search of :mod:`~fault_tolerant_design.analysis.selfmotion.search`);
:func:`result_from_chunks` turns the chunks evaluated so far into a
:class:`~fault_tolerant_design.analysis.workspace.result.WorkspaceResult` (eq 83 and the
binomial standard errors). The results do not depend on the chunking.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.objective import (
    design_value,
    failure_objective,
    measure_name,
)
from fault_tolerant_design.analysis.selfmotion.search import ManifoldSearchResult, search_manifolds
from fault_tolerant_design.analysis.selfmotion.search_options import (
    SearchMode,
    SearchOptions,
    check_search_mode,
    reference_search_options,
)
from fault_tolerant_design.analysis.selfmotion.search_seeds import seed_configurations
from fault_tolerant_design.analysis.selfmotion.task import TaskSource
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult, fault_tolerant_fraction
from fault_tolerant_design.analysis.workspace.setup import (
    WorkspaceCloud,
    ball_points,
    workspace_cloud,
    workspace_task,
)
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction, check_measure
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import make_rng, resolve_seed
from fault_tolerant_design.validation import check_work, finite_float, positive_count

__all__ = [
    "WorkspaceChunk",
    "WorkspaceSetup",
    "check_workspace_work",
    "evaluate_chunk",
    "evaluate_points",
    "result_from_chunks",
    "workspace_setup",
]


def _options(step: float, tol: float, effort: int, search: SearchMode) -> SearchOptions:
    opt = SearchOptions(
        effort=effort,
        trace=TraceOptions(
            step=step,
            min_step=1e-3,
            max_turn=0.5,
            max_steps=3000,
            tolerance=tol,
            corrector_iterations=4,
            damping=1e-18,
        ),
    )
    return reference_search_options(opt) if search == "reference" else opt


#: Bytes per cloud configuration (joints, tool point, measure and the neighbour index) and per
#: seed of a chunk in flight (its trace state), for :func:`check_workspace_work`.
_CLOUD_BYTES = 256
_SEED_BYTES = 1024


def check_workspace_work(
    n_points: int,
    n_cloud: int,
    effort: int,
    chunk_size: int,
    search: SearchMode = "converged",
    *,
    arms: int = 1,
) -> None:
    """Refuse, before the cloud is drawn, an estimate too large to run (every option counted).

    The work is ``arms x n_points x`` the seed cap per point (``effort x`` 12 seeds, 5 for the
    reference search) manifold searches plus ``arms x n_cloud`` cloud configurations; the peak
    memory is one cloud and one chunk of ``chunk_size`` points with all their seeds.

    Raises:
        InvalidArgumentError: If the work exceeds
            :data:`~fault_tolerant_design.validation.MAX_ITEMS` or the memory does not fit
            (:func:`~fault_tolerant_design.validation.check_work`), naming the options.
    """
    seeds = _options(0.05, 1.0, effort, search).max_seeds
    what = f"{n_points} points x {seeds} seeds (effort {effort}) + a cloud of {n_cloud}" + (
        f", for {arms} arms" if arms != 1 else ""
    )
    check_work(
        what,
        arms * (n_points * seeds + n_cloud),
        n_cloud * float(_CLOUD_BYTES) + min(chunk_size, n_points) * seeds * float(_SEED_BYTES),
    )


def evaluate_points(
    cloud: WorkspaceCloud,
    points: ArrayLike,
    *,
    threshold: float | None = None,
    effort: int = 1,
    step: float = 0.05,
    point_ids: ArrayLike | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
    search: SearchMode = "converged",
) -> ManifoldSearchResult:
    """Reachability and the best ``K`` over all self-motion manifolds at given points.

    Args:
        cloud: From :func:`workspace_cloud`.
        points: Task points ``(P, 3)`` [m].
        threshold: Stop a point once ``K >= threshold`` (``None``: search every manifold).
        effort: Search effort multiplier (seed cap and confirmations).
        step: Tracing step [rad].
        point_ids: Global index of each point (seeds its restarts; default ``0 .. P-1``).
        measure: The local measure maximised instead of ``K`` (``"k"``,
            ``"relative-manipulability"`` or a callable ``(B, m, n) -> (B,)``).
        search: ``"converged"`` (default) or ``"reference"``: the reference's five nearest
            cloud seeds per point, no polish
            (:func:`~fault_tolerant_design.analysis.selfmotion.search_options.reference_search_options`).

    Returns:
        The :class:`~fault_tolerant_design.analysis.selfmotion.search.ManifoldSearchResult`
        (``reachable``, ``K_max``, ``manifolds``, ``capped``, ... per point).

    Raises:
        InvalidArgumentError: If ``points`` is not ``(P, 3)``, ``effort`` not positive, or
            ``measure`` or ``search`` unknown.
    """
    X = np.array(points, dtype=np.float64, ndmin=2)
    if X.ndim != 2 or X.shape[1] != 3:
        raise InvalidArgumentError(f"points must have shape (P, 3); got {X.shape}", X.shape)
    tol = 1e-9 * max(1.0, cloud.R_max)
    opt = _options(step, tol, positive_count(effort, "effort"), check_search_mode(search))
    Sq, V, _ = seed_configurations(
        cloud.task,
        cloud.seeds,
        X,
        opt,
        point_ids=point_ids,
        tolerance=tol,
        max_error=0.1 * cloud.R_max + 0.1,
    )
    res = search_manifolds(
        cloud.task, X, Sq, V, objective=failure_objective(cloud.task, measure=measure),
        threshold=threshold, options=opt,
    )  # fmt: skip
    return replace(res, seed=cloud.seed, measure=measure_name(measure))


@dataclass(frozen=True)
class WorkspaceSetup:
    """Everything a chunk of the Monte Carlo loop needs (steps 1-3), fixed by the seed.

    Attributes:
        cloud: The seed cloud and ``R_max``.
        points: All Monte Carlo points ``(N, 3)`` [m], uniform in the ball.
        radius: Sampling-ball radius ``1.1 R_max`` [m].
        threshold: ``gamma k_max``.
        gamma: Threshold fraction.
        k_max: ``K_max``, the reference value of the measure.
        effort: Search effort multiplier.
        step: Tracing step [rad].
        chunk_size: Points per chunk.
        seed: The seed.
        measure: The local measure maximised over the manifolds (default ``"k"``).
        search: The manifold search, ``"converged"`` or ``"reference"``.
    """

    cloud: WorkspaceCloud
    points: FloatArray = field(repr=False)
    radius: float
    threshold: float
    gamma: float
    k_max: float
    effort: int
    step: float
    chunk_size: int
    seed: int
    measure: LocalMeasure | MeasureFunction = "k"
    search: SearchMode = "converged"

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return -(-len(self.points) // self.chunk_size)


@dataclass(frozen=True)
class WorkspaceChunk:
    """Per-point results of one chunk (summable: :func:`result_from_chunks` concatenates them).

    Attributes:
        index: Chunk index.
        reachable: ``(P,)`` bool.
        max_K: ``(P,)`` (``nan`` where unreachable).
        manifolds: Distinct manifolds per point ``(P,)``.
        capped: Search stopped on the effort cap ``(P,)``.
    """

    index: int
    reachable: NDArray[np.bool_]
    max_K: FloatArray
    manifolds: NDArray[np.int64]
    capped: NDArray[np.bool_]


def workspace_setup(
    robot: TaskSource,
    *,
    n_points: int = 10_000,
    n_cloud: int = 200_000,
    gamma: float = 0.9,
    k_max: float | None = None,
    effort: int = 1,
    seed: int | None = None,
    chunk_size: int = 1000,
    step: float = 0.05,
    measure: LocalMeasure | MeasureFunction = "k",
    search: SearchMode = "converged",
    cloud: WorkspaceCloud | None = None,
) -> WorkspaceSetup:
    """Draw the cloud, find ``R_max`` and draw the points (the seeded part of the estimate).

    A point counts as fault tolerant when the best value of ``measure`` over its manifolds is
    ``>= gamma * k_max`` (see the module docstring).

    Args:
        robot: Anything :func:`workspace_task` accepts (a 4-joint positioning arm).
        n_points: Monte Carlo points.
        n_cloud: Configurations of the seed cloud.
        gamma: Threshold fraction in ``(0, 1]``.
        k_max: Reference value of the measure; ``None``: ``1/2`` for ``K`` (the reference's
            ``K_max``), the measure's value at the robot's design configuration otherwise.
        effort: Search effort multiplier.
        seed: Random seed (``None``: the package seed).
        chunk_size: Points per chunk.
        step: Tracing step [rad].
        measure: ``"k"`` (default), ``"relative-manipulability"`` or a callable
            ``(B, m, n) -> (B,)`` (:mod:`~fault_tolerant_design.core.local_measures`).
        search: ``"converged"`` (default) or ``"reference"`` (Section 6.4.2's five nearest
            cloud seeds per point, to reproduce the printed figures; biased low).
        cloud: The cloud of :func:`workspace_cloud` for this ``robot``, ``n_cloud`` and
            ``seed``, when another estimate drew it already (e.g. the same points at another
            effort, measure or search); ``None``: drawn here.

    Raises:
        InvalidArgumentError: On non-positive counts, a ``cloud`` of another seed or size, an
            unknown ``search``, ``gamma``
            outside ``(0, 1]``, ``k_max <= 0``, a bad seed, an unknown ``measure`` (the message
            lists the valid names), or ``k_max=None`` for a measure other than ``K`` on a robot without a
            design configuration (or whose design value is not positive).
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute 3-D positioning arm with 4 joints.
    """
    n_points = positive_count(n_points, "n_points")
    n_cloud = positive_count(n_cloud, "n_cloud")
    effort = positive_count(effort, "effort")
    chunk_size = positive_count(chunk_size, "chunk_size")
    finite_float(gamma, "gamma", minimum=0.0, maximum=1.0, open_minimum=True)
    fn = check_measure(measure)
    mode = check_search_mode(search)
    check_workspace_work(n_points, n_cloud, effort, chunk_size, mode)
    if k_max is not None:
        k_max = finite_float(k_max, "k_max", minimum=0.0, open_minimum=True)
    seed_used = resolve_seed(seed)
    rng = make_rng(seed_used)
    if k_max is None and fn != "k":
        k_max = design_value(workspace_task(robot), fn)  # before the (slow) cloud
    ref = 0.5 if k_max is None else float(k_max)
    if cloud is None:
        cloud = workspace_cloud(robot, n_cloud=n_cloud, seed=seed_used)
    elif cloud.seed != seed_used or len(cloud.configurations) != max(2, n_cloud):
        raise InvalidArgumentError(
            f"the cloud given was drawn with seed {cloud.seed} and {len(cloud.configurations)} "
            f"configurations; this estimate needs seed {seed_used} and n_cloud {n_cloud}",
            cloud.seed,
        )
    radius = 1.1 * cloud.R_max
    points = ball_points(rng, n_points, radius)
    return WorkspaceSetup(
        cloud=cloud, points=points, radius=radius, threshold=gamma * ref, gamma=gamma,
        k_max=ref, effort=effort, step=step, chunk_size=chunk_size, seed=seed_used, measure=fn,
        search=mode,
    )  # fmt: skip


def evaluate_chunk(
    setup: WorkspaceSetup, index: int, rng: np.random.Generator | None = None
) -> WorkspaceChunk:
    """Evaluate chunk ``index`` of the points (a pure function of the setup and the index).

    Args:
        setup: From :func:`workspace_setup`.
        index: Chunk index in ``[0, setup.n_chunks)``.
        rng: Unused (every random draw is in the setup); accepted for the execution layer.

    Returns:
        The chunk's per-point results.

    Raises:
        InvalidArgumentError: If ``index`` is out of range.
    """
    del rng
    if not 0 <= index < setup.n_chunks:
        raise InvalidArgumentError(
            f"chunk index must be in [0, {setup.n_chunks}); got {index!r}", index
        )
    lo = index * setup.chunk_size
    X = setup.points[lo : lo + setup.chunk_size]
    s = evaluate_points(
        setup.cloud,
        X,
        threshold=setup.threshold,
        effort=setup.effort,
        step=setup.step,
        point_ids=np.arange(lo, lo + len(X)),
        measure=setup.measure,
        search=setup.search,
    )
    return WorkspaceChunk(index, s.reachable, s.K_max, s.manifolds, s.capped)


def _concat(chunks: Sequence[WorkspaceChunk], name: str, dtype: Any) -> NDArray[Any]:
    if not chunks:
        return np.zeros(0, dtype=dtype)
    return np.concatenate([getattr(c, name) for c in chunks]).astype(dtype)


def result_from_chunks(
    setup: WorkspaceSetup, chunks: Sequence[WorkspaceChunk], seconds: float = 0.0
) -> WorkspaceResult:
    """The estimate from the chunks evaluated so far (in index order, from chunk 0).

    Raises:
        InvalidArgumentError: If the chunks are not ``0, 1, ..., k``.
    """
    chunks = sorted(chunks, key=lambda c: c.index)
    if [c.index for c in chunks] != list(range(len(chunks))):
        raise InvalidArgumentError("chunks must be 0, 1, ..., k without gaps", len(chunks))
    reach = _concat(chunks, "reachable", bool)
    maxk = _concat(chunks, "max_K", np.float64)
    mans = _concat(chunks, "manifolds", np.int64)
    capped = _concat(chunks, "capped", bool)
    N = len(reach)
    nr, nf, W, W_se = fault_tolerant_fraction(reach, maxk, setup.threshold)
    ball = 4.0 / 3.0 * math.pi * setup.radius**3
    f = nr / N if N else float("nan")
    return WorkspaceResult(
        R_max=setup.cloud.R_max,
        radius=setup.radius,
        V_r=f * ball,
        V_r_stderr=ball * math.sqrt(f * (1 - f) / N) if N else float("nan"),
        W_K=W,
        W_K_stderr=W_se,
        n_points=N,
        n_points_requested=len(setup.points),
        n_reachable=nr,
        n_fault_tolerant=nf,
        n_cloud=len(setup.cloud.configurations),
        n_starts=_options(setup.step, 1.0, setup.effort, setup.search).max_seeds,
        effort=setup.effort,
        manifolds_per_point=float(mans[reach].mean()) if nr else float("nan"),
        capped_fraction=float(capped[reach].mean()) if nr else float("nan"),
        gamma=setup.gamma,
        k_max=setup.k_max,
        seed=setup.seed,
        seconds=seconds,
        complete=N == len(setup.points),
        points=setup.points[:N].copy(),
        reachable=reach,
        max_K=maxk,
        manifolds=mans,
        capped=capped,
        measure=measure_name(setup.measure),
        search=setup.search,
    )
