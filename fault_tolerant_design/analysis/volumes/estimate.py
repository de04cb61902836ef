"""Six-dimensional workspace volumes of 7R arms by Monte Carlo (Section 7.3.4, eqs 100-112).

Four volumes of an arm with ``n = 7`` joints and the full 6-D task (position x orientation):

* ``V_r`` [m^3] -- reachable positions (eq 107);
* ``V_FT3d`` [m^3] -- positions where *some* configuration has ``K >= threshold`` (eq 110);
* ``V_6d`` [m^3 rad^3] -- reachable poses (eqs 101, 108);
* ``V_FT`` [m^3 rad^3] -- poses whose best ``K`` over all self-motion manifolds reaches the
  threshold (eqs 109, 111-112).

``K`` is the fault tolerance of the full ``6 x 7`` Jacobian for one locked joint. Percentages are
of the maxima ``4/3 pi R_max^3`` and ``4/3 pi R_max^3 pi^2`` (Table 15), while the positions are
drawn in the ball of radius ``1.1 R_max`` (Figure 27); ``R_max`` comes from the package's one
implementation (:func:`fault_tolerant_design.analysis.workspace.setup.task_max_reach`).

Algorithms. **B** draws ``N_p`` positions and ``N_o`` orientations at each (uniform half
3-sphere, eqs 105-106); **A** is the same estimator with one orientation per position (direct
6-D sampling, eqs 107-110). Per position ``i`` the estimator uses the indicators ``r_i`` (reached)
and ``t_i`` (fault tolerant position) and the fractions ``o_i = N_oi / N_o`` and ``f_i =
N_FToi / N_o``; every volume is ``V_ball`` (times ``pi^2`` for 6-D) times the sample mean, with
the standard error of that mean (a cluster sample for B) and a normal 95 % interval.

How a point is evaluated (:func:`~.volume_points.evaluate_positions`): every pose goes to the manifold stack's
converged search over all self-motion manifolds (:func:`~.volume_points.max_k_search`, seeded from its cloud
in position and orientation, early stop at the threshold); a position none of
whose poses is reached is tried by position-only IK (full pose first, then position, as the
reference does). The four-dimensional set of configurations at a position (``7 - 3``) is
explored for ``V_FT3d`` two ways: through the sampled orientations (each a 1-D self-motion
manifold searched in full) and by a staged multi-start ascent of ``K`` inside the 4-D null space
of the position Jacobian (:mod:`.fiber_search`); a position counts as fault tolerant if either
finds ``K >= threshold``. Both are lower bounds of the same maximum, so their union is one too.
The fiber search draws its seeds from a separate, larger *fiber cloud* whose ``K`` is computed
once: of the cloud configurations nearest the position, those with the largest ``K`` are
projected onto it and ascended first, in rounds, and a position leaves the search as soon as it
passes. Seeding by ``K`` rather than at random among the neighbours is what makes the estimate
converge (the reference explores the 4-D set only through its ``N_o = 1000`` sampled
orientations, eq 110 and Figure 28, a lower bound that rises with ``N_o``).

Techniques (Table 12): ``"manifolds"`` (the search above), ``"gradient"`` (IK from the design
configuration, then ascent of ``K`` in the null space, eq 115) and ``"pseudoinverse"`` (IK from
the design configuration, ``K`` there). For ``V_FT3d`` the gradient and pseudoinverse
techniques act on the position task (4-D null space) from the design configuration.

The Monte Carlo loop is a pure function of ``(context, chunk index, numpy Generator)``
(:func:`volume_chunk`) returning summable arrays; :mod:`.volume_estimate` turns partials into a
:class:`~.volume_estimate.VolumeResult`; the context (:mod:`.volume_context`) is built by
:func:`~.volume_setup.prepare_volumes`; :func:`volumes_job` hands the chunks to the execution
layer (:mod:`fault_tolerant_design.execution`: in-process, on Dask, checkpointed, the
same result everywhere) and :func:`iter_volumes` yields the running estimate (and stops at a
target interval, checked on the chunks ``0 .. k`` in order wherever they ran).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from fault_tolerant_design.analysis.volumes.chunks import (
    PointEvaluation,
    VolumeContext,
    evaluate_positions,
)
from fault_tolerant_design.analysis.volumes.orientations import (
    uniform_quaternions,
)
from fault_tolerant_design.analysis.volumes.result import (
    VolumeResult,
    measure_name,
    result_from,
    sum_partials,
)
from fault_tolerant_design.analysis.volumes.setup import (
    MAX_ADAPTIVE_POINTS,
    check_target_ci,
    check_volume_work,
)
from fault_tolerant_design.analysis.workspace.setup import ball_points
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution import (
    ChunkedJob,
    ExecutionConfig,
    ProgressUpdate,
    RunningEstimate,
    arrays_sha256,
    iter_prefixes,
)
from fault_tolerant_design.execution.job import chunk_rng
from fault_tolerant_design.validation import integer

__all__ = [
    "iter_volumes",
    "volume_chunk",
    "volumes_job",
]


def _per_position(ctx: VolumeContext, ev: PointEvaluation) -> FloatArray:
    """Per-position values ``(P, 4)``: ``r_i``, ``t_i``, ``o_i``, ``f_i``."""
    ft = ctx.passes(ev.pose_K) & ev.pose_reached
    t = ev.position_reached & (ctx.passes(ev.position_K) | ft.any(axis=1))
    return np.column_stack(
        [ev.position_reached, t, ev.pose_reached.mean(axis=1), ft.mean(axis=1)]
    ).astype(np.float64)


def volume_chunk(ctx: VolumeContext, index: int, rng: np.random.Generator) -> dict[str, Any]:
    """One Monte Carlo chunk: ``chunk_points`` positions x ``N_o`` orientations (pure).

    Args:
        ctx: The shared context.
        index: Chunk index (recorded; the randomness comes from ``rng``).
        rng: This chunk's generator (``execution.job.chunk_rng(ctx.seed, index)``).

    Returns:
        Summable arrays: ``n`` (positions), ``sum`` and ``sumsq`` of the per-position values
        ``(r, t, o, f)`` (shape ``(4,)``), plus the raw ``positions`` ``(P, 3)`` [m], ``values``
        ``(P, 4)`` for figures.
    """
    P = ctx.chunk_points
    pos = ball_points(rng, P, ctx.radius)
    quat = uniform_quaternions(rng, P * ctx.n_orientations).reshape(P, ctx.n_orientations, 4)
    vals = _per_position(ctx, evaluate_positions(ctx, pos, quat))
    return {
        "index": np.array([index]),
        "n": np.array([P]),
        "sum": vals.sum(axis=0),
        "sumsq": (vals**2).sum(axis=0),
        "positions": pos,
        "values": vals,
    }


def volumes_job(ctx: VolumeContext, n_chunks: int) -> ChunkedJob[VolumeContext]:
    """The estimate as a job of the execution layer: chunk ``i`` is :func:`volume_chunk`.

    Its parameters (recorded in checkpoints) are the settings plus a SHA-256 of the cloud
    configurations and positions (which fixes the arm, the seed and the cloud size).

    Args:
        ctx: From :func:`prepare_volumes`.
        n_chunks: Number of chunks of ``ctx.chunk_points`` positions.

    Returns:
        The :class:`~fault_tolerant_design.execution.ChunkedJob`.
    """
    return ChunkedJob(
        name="volumes",
        seed=ctx.seed,
        units=(ctx.chunk_points,) * n_chunks,
        params={
            "robot": ctx.robot_name,
            "algorithm": ctx.algorithm,
            "technique": ctx.technique,
            "k_threshold": ctx.k_threshold,
            "n_orientations": ctx.n_orientations,
            "chunk_points": ctx.chunk_points,
            "n_starts": ctx.n_starts,
            "fiber_starts": ctx.fiber_starts,
            "fiber_cloud": ctx.fiber.size,
            "measure": measure_name(ctx.measure),
            "effort": ctx.effort,
            "search": f"{ctx.search.__module__}.{ctx.search.__qualname__}",
            "cloud_sha256": arrays_sha256(ctx.cloud.configurations, ctx.cloud.points),
        },
        context=ctx,
        chunk=volume_chunk,
        estimate=lambda parts: _running_v_ft(ctx, parts),
        warmup=_warmup,
    )


def _running_v_ft(ctx: VolumeContext, parts: Sequence[dict[str, Any]]) -> RunningEstimate:
    """Running ``V_FT`` [%] and its 95 % interval over finished chunks (any order)."""
    r = result_from(ctx, sum_partials(parts))
    v, h = r.pct["V_FT"], r.ci95_pct["V_FT"]
    return RunningEstimate("V_FT %", v, v - h, v + h)


def _warmup(ctx: VolumeContext) -> None:
    """Compile (or load) the kernels on a worker: one position, one orientation."""
    volume_chunk(replace(ctx, chunk_points=1, n_orientations=1), 0, chunk_rng(0, 0))


def iter_volumes(
    ctx: VolumeContext,
    *,
    points: int | None = None,
    target_ci: float | None = None,
    max_points: int = 200_000,
    min_points: int = 128,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[VolumeResult]:
    """Run the chunks and yield the running :class:`VolumeResult` over chunks ``0 .. k``.

    The chunks run through :func:`~fault_tolerant_design.execution.iter_prefixes`
    (in-process by default; on Dask, checkpointed, resumable); results and the adaptive stop
    are evaluated on the chunks ``0 .. k`` in index order, so they do not depend on where or in
    which order the chunks ran.

    Args:
        ctx: The context.
        points: Fixed number of positions (rounded up to whole chunks).
        target_ci: Stop when every 95 % half-width (percentage points) is ``<= target_ci``
            (after at least ``min_points`` positions).
        max_points: Cap for the adaptive mode (at most
            :data:`~fault_tolerant_design.analysis.volumes.setup.MAX_ADAPTIVE_POINTS`); the
            run stops there, its result's ``target_reached`` False if the target was missed.
        min_points: Smallest sample for the adaptive stop.
        execution: Backend and checkpointing (default: in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.execution.ProgressUpdate` (running
            ``V_FT`` and its 95 % interval).

    Raises:
        InvalidArgumentError: If neither or both of ``points`` / ``target_ci`` are given,
            either is not positive, ``target_ci`` is below what ``max_points`` can reach
            (:func:`~fault_tolerant_design.analysis.volumes.setup.check_target_ci`), the work
            is too large (:func:`~fault_tolerant_design.analysis.volumes.setup.check_volume_work`); a checkpoint that cannot be resumed; an unreachable
            scheduler.
        InputFileError: If a checkpoint cannot be written or read.
    """
    if (points is None) == (target_ci is None):
        raise InvalidArgumentError("give exactly one of points or target_ci", (points, target_ci))
    if points is not None:
        points = integer(points, "points", minimum=1)
    max_points = integer(max_points, "max_points", minimum=1, maximum=MAX_ADAPTIVE_POINTS)
    if target_ci is not None:
        target_ci = check_target_ci(target_ci, max_points)
    limit = points if points is not None else max_points
    check_volume_work(
        limit, n_orientations=ctx.n_orientations, n_cloud=0, n_starts=ctx.n_starts,
        effort=ctx.effort, fiber_starts=ctx.fiber_starts, fiber_cloud=0,
        chunk_points=ctx.chunk_points,
    )  # fmt: skip
    n_chunks = -(-limit // ctx.chunk_points)
    job = volumes_job(ctx, n_chunks)
    t0 = time.perf_counter()
    # every prefix in order: the adaptive stop is where in-process's is
    for parts, ev in iter_prefixes(job, execution, progress=monitor):
        res = result_from(
            ctx,
            sum_partials(parts),
            seconds=time.perf_counter() - t0,
            complete=len(parts) == n_chunks,
        )
        res = replace(res, timings=ev.timings.to_dict())
        if target_ci is not None:
            reached = res.points >= min_points and res.max_ci95_pct <= target_ci
            res = replace(res, target_ci=target_ci, target_reached=reached)
            if reached:
                yield replace(res, complete=True)
                return  # closing iter_prefixes cancels the chunks still running
        yield res
