"""Global fault tolerance by Monte Carlo: reachable volume ``V_r`` and fault-tolerant fraction ``W_K``.

Section 6.4 of the reference, for spatial positioning arms with a one-dimensional null space
(``n = 4``, the arms of Chapter 6):

1. A *cloud* of random joint configurations (``RobotModel.random_angles``) and their tool
   positions (:func:`~fault_tolerant_design.analysis.selfmotion.search_seeds.seed_cloud`).
2. The *maximum reach* ``R_max``: the farthest cloud points are driven radially outwards by
   damped least squares until the Jacobian is singular (the workspace boundary).
3. ``N`` points uniform in the ball of radius ``1.1 R_max`` about the base origin. A point is
   *reachable* if the IK projection converges from at least one of its seeds.
   ``V_r = (n_r / N) 4/3 pi (1.1 R_max)^3`` (eq 83), with the binomial standard error.
4. At each reachable point the best ``K`` over all self-motion manifolds comes from the
   converged search of :mod:`~fault_tolerant_design.analysis.selfmotion.search` (seeds within a
   density-scaled radius, restarts until consecutive seeds confirm known manifolds, stop at
   ``K >= gamma K_max``, footnote 5). ``W_K = n_f / n_r`` with its binomial standard error;
   the run reports the mean number of manifolds per point and the fraction of points whose
   search stopped on the effort cap.

**Other local measures** (docs/core.md): with ``measure="relative-manipulability"`` (or a callable
on a Jacobian stack, :mod:`~fault_tolerant_design.core.local_measures`) the search maximises
that measure over the manifolds instead of ``K`` and the same rule counts a point as fault
tolerant: its best value over all manifolds is ``>= gamma k_max``. ``k_max`` is the reference
value of the measure: for ``K`` it stays the reference's ``K_max = 1/2`` (the ``K`` of the
optimal positioning Jacobians of Chapter 6, e.g. the Table 8 arm at its design point) unless
given; for another measure it defaults to that measure's value at the robot's design
configuration (so ``W`` is the share of the reachable workspace where some manifold is at
least ``gamma`` times as good as the design point, by that measure). ``max_K`` then holds the
measure's values; ``WorkspaceResult.measure`` names it.

**The reference's search** (``search="reference"``): each point seeded from only the five cloud
configurations nearest it, as Section 6.4.2 did. It misses manifolds and biases ``W_K`` low
(docs/errata.md, Table 7); the report runs it beside the converged search to show that the
printed figures are what that procedure gives.

The Monte Carlo loop is a pure function of the chunk (:func:`~fault_tolerant_design.analysis.workspace.chunks.evaluate_chunk`) plus a combine
step (:func:`~fault_tolerant_design.analysis.workspace.chunks.result_from_chunks`): the points are drawn once from the seed, each chunk evaluates a
slice of them, so results do not depend on the chunking. :func:`workspace_job` hands the chunks
to the execution layer (:mod:`fault_tolerant_design.execution`: in-process, on Dask,
checkpointed and resumable, the same result everywhere). :func:`iter_workspace` yields the running
estimate after every chunk (an interrupted run still reports a partial estimate);
:func:`effort_check` repeats a run at 1x, 2x and 4x search effort on the same points.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from typing import TypedDict, Unpack

import numpy as np

from fault_tolerant_design.analysis.selfmotion.objective import measure_name
from fault_tolerant_design.analysis.selfmotion.search_options import SearchMode
from fault_tolerant_design.analysis.selfmotion.task import TaskSource
from fault_tolerant_design.analysis.workspace.chunks import (
    WorkspaceChunk,
    WorkspaceSetup,
    evaluate_chunk,
    evaluate_points,
    result_from_chunks,
    workspace_setup,
)
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult, fault_tolerant_fraction
from fault_tolerant_design.analysis.workspace.setup import WorkspaceCloud
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction
from fault_tolerant_design.execution import (
    ChunkedJob,
    ExecutionConfig,
    Partial,
    ProgressUpdate,
    RunningEstimate,
    arrays_sha256,
    iter_prefixes,
)
from fault_tolerant_design.validation import positive_count

__all__ = [
    "WorkspaceOptions",
    "effort_check",
    "estimate_workspace",
    "iter_workspace",
    "workspace_job",
]


class WorkspaceOptions(TypedDict, total=False):
    """The keyword arguments of :func:`workspace_setup` (its docstring gives their meaning)."""

    n_points: int
    n_cloud: int
    gamma: float
    k_max: float | None
    effort: int
    seed: int | None
    chunk_size: int
    step: float
    measure: LocalMeasure | MeasureFunction
    search: SearchMode
    cloud: WorkspaceCloud | None


def workspace_job(setup: WorkspaceSetup) -> ChunkedJob[WorkspaceSetup]:
    """The estimate as a job of the execution layer: chunk ``i`` is :func:`evaluate_chunk`.

    Its parameters (recorded in checkpoints) fingerprint the setup: the counts and settings
    plus a SHA-256 of the cloud positions and the Monte Carlo points, which fixes the arm, the
    seed and ``n_cloud`` as well.

    Args:
        setup: From :func:`workspace_setup`.

    Returns:
        The :class:`~fault_tolerant_design.execution.ChunkedJob`.
    """
    n, size = len(setup.points), setup.chunk_size
    extra: dict[str, object] = (
        {} if setup.measure == "k" else {"measure": measure_name(setup.measure)}
    )
    if setup.search != "converged":
        extra["search"] = setup.search
    return ChunkedJob(
        name="workspace",
        seed=setup.seed,
        units=tuple(min(size, n - lo) for lo in range(0, n, size)),
        params={
            "n_points": n,
            "chunk_size": size,
            "n_cloud": len(setup.cloud.configurations),
            "gamma": setup.gamma,
            "k_max": setup.k_max,
            "effort": setup.effort,
            "step": setup.step,
            "setup_sha256": arrays_sha256(setup.cloud.positions, setup.points),
            **extra,
        },
        context=setup,
        chunk=_chunk_partial,
        estimate=functools.partial(_running_W_K, setup.threshold),
        warmup=_warmup,
    )


#: The per-point fields of a :class:`WorkspaceChunk`, as stored in a partial.
_FIELDS = ("reachable", "max_K", "manifolds", "capped")


def _chunk_partial(setup: WorkspaceSetup, index: int, rng: np.random.Generator) -> Partial:
    c = evaluate_chunk(setup, index, rng)
    return {"index": np.array([c.index]), **{k: np.asarray(getattr(c, k)) for k in _FIELDS}}


def _from_partial(p: Partial) -> WorkspaceChunk:
    return WorkspaceChunk(int(p["index"][0]), *(p[k] for k in _FIELDS))


def _warmup(setup: WorkspaceSetup) -> None:
    """Compile (or load) the kernels on a worker: evaluate two points."""
    evaluate_points(
        setup.cloud, setup.points[:2], threshold=setup.threshold, effort=1, step=setup.step,
        measure=setup.measure, search=setup.search,
    )  # fmt: skip


def _running_W_K(threshold: float, parts: Sequence[Partial]) -> RunningEstimate:
    """Running ``W_K`` [%] and its 95 % interval over finished chunks (any order)."""
    cat = {k: np.concatenate([p[k] for p in parts]) for k in ("reachable", "max_K")}
    _, _, w, se = fault_tolerant_fraction(cat["reachable"], cat["max_K"], threshold)
    h = 1.96 * se
    return RunningEstimate("W_K %", 100 * w, 100 * (w - h), 100 * (w + h))


def iter_workspace(
    robot: TaskSource,
    *,
    progress: Callable[[int], None] | None = None,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
    **kwargs: Unpack[WorkspaceOptions],
) -> Iterator[WorkspaceResult]:
    """Run the Monte Carlo estimate chunk by chunk, yielding the running result after each.

    The chunks run through :mod:`fault_tolerant_design.execution` (in-process by
    default; on Dask, checkpointed, resumable); the result does not depend on where or in
    which order they run.

    Args:
        robot: Anything :func:`workspace_task` accepts (a 4-joint positioning arm).
        progress: Called with the number of points finished after each chunk.
        execution: Backend and checkpointing (default: in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.execution.ProgressUpdate` (running ``W_K``
            and its 95 % interval).
        **kwargs: The keyword arguments of :func:`workspace_setup` (:class:`WorkspaceOptions`).

    Yields:
        :class:`WorkspaceResult` over the chunks ``0 .. k`` finished so far, whenever that
        prefix grows; the last has ``complete=True``.

    Raises:
        InvalidArgumentError: See :func:`workspace_setup`; also a checkpoint that cannot be
            resumed or an unreachable scheduler
            (:func:`~fault_tolerant_design.execution.iter_chunks`).
        UnknownNameError: See :func:`workspace_setup`.
        InputFileError: See :func:`workspace_setup`; also an unwritable checkpoint.
        ModelError: See :func:`workspace_setup`.
    """
    t0 = time.perf_counter()
    setup = workspace_setup(robot, **kwargs)
    yield from _results(setup, t0, time.perf_counter() - t0, progress, execution, monitor)


def _results(
    setup: WorkspaceSetup,
    t0: float,
    t_setup: float,
    progress: Callable[[int], None] | None,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[WorkspaceResult]:
    """The results over the chunks ``0 .. k`` of ``setup``'s job, for every ``k``."""

    def update(u: ProgressUpdate) -> None:
        if progress is not None:
            progress(u.units_new)
        if monitor is not None:
            monitor(u)

    for parts, ev in iter_prefixes(workspace_job(setup), execution, progress=update):
        chunks = [_from_partial(p) for p in parts]
        res = result_from_chunks(setup, chunks, time.perf_counter() - t0)
        yield replace(res, timings={**ev.timings.to_dict(), "seconds_setup": t_setup})


def estimate_workspace(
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
    progress: Callable[[int], None] | None = None,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
) -> WorkspaceResult:
    """Run :func:`iter_workspace` to completion and return the final estimate.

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
            cloud seeds per point; biased low).
        cloud: A cloud already drawn for this robot, ``n_cloud`` and ``seed`` (see
            :func:`workspace_setup`); ``None``: drawn here.
        progress: Called with the number of points finished after each chunk.
        execution: Backend and checkpointing (default: in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.execution.ProgressUpdate`.

    Returns:
        The complete :class:`WorkspaceResult`.

    Raises:
        InvalidArgumentError: See :func:`iter_workspace`.
        UnknownNameError: See :func:`workspace_setup`.
        InputFileError: See :func:`iter_workspace`.
        ModelError: See :func:`workspace_setup`.
    """
    results = list(iter_workspace(
        robot, progress=progress, execution=execution, monitor=monitor, n_points=n_points,
        n_cloud=n_cloud, gamma=gamma, k_max=k_max, effort=effort, seed=seed,
        chunk_size=chunk_size, step=step, measure=measure, search=search, cloud=cloud,
    ))  # fmt: skip
    return results[-1]  # n_points >= 1 guarantees one chunk


def effort_check(
    robot: TaskSource,
    efforts: Sequence[int] = (1, 2, 4),
    *,
    progress: Callable[[int], None] | None = None,
    **kwargs: Unpack[WorkspaceOptions],
) -> list[WorkspaceResult]:
    """The same estimate (same cloud, points and seed) at several search efforts.

    A figure resting on a search must not move when the effort doubles: ``W_K`` at 1x, 2x and
    4x should agree within a standard error.

    Args:
        robot: See :func:`iter_workspace`.
        efforts: Effort multipliers.
        progress: Called with the number of points finished after each chunk.
        **kwargs: The keyword arguments of :func:`workspace_setup` (not ``effort``).

    Returns:
        One complete :class:`WorkspaceResult` per effort.

    Raises:
        InvalidArgumentError: See :func:`workspace_setup`.
        ModelError: See :func:`workspace_setup`.
    """
    t0 = time.perf_counter()
    base = workspace_setup(robot, **kwargs)
    out = []
    for e in efforts:
        *_, last = _results(replace(base, effort=positive_count(e, "effort")), t0, 0.0, progress)
        out.append(last)
    return out
