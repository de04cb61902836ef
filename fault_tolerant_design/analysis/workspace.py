"""Global fault tolerance by Monte Carlo: reachable volume ``V_r`` and fault-tolerant fraction ``W_K``.

Section 6.4 of the reference, for positioning arms with a one-dimensional null space
(``n = m + 1``, e.g. the 4R spatial positioning arms of Chapter 6):

1. A *cloud* of uniformly random joint configurations (every joint in ``[-pi, pi)``) and their
   tool positions.
2. The *maximum reach* ``R_max``: the farthest cloud points are driven radially outwards by
   damped least squares until the Jacobian is singular (the workspace boundary).
3. ``N`` points uniform in the ball of radius ``1.1 R_max`` about the base origin. A point is
   *reachable* if iterative position IK (damped least squares with a clipped error, eqs 126-128)
   converges from at least one of its ``n_starts`` nearest cloud configurations
   (nearest-neighbour lookup by :class:`scipy.spatial.cKDTree`). ``V_r = (n_r / N) 4/3 pi
   (1.1 R_max)^3`` (eq 83), with the binomial standard error.
4. For each reachable point the self-motion manifolds through the converged starts are traced
   (Appendix B.1: predictor along the null vector, Newton corrector, closure detection) and the
   largest ``K`` on them kept; a start lying on a manifold already traced for that point is
   skipped, and a point stops as soon as ``K >= gamma K_max`` (footnote 5). ``W_K = n_f / n_r``
   with its binomial standard error.

Everything runs in lockstep over arrays: the IK iterates ``(P, n)`` arrays, the tracer advances
every active manifold of a chunk of points at once. Results are seeded and record their seed
and sample counts. The Monte Carlo loop is a pure chunk function (``_workspace_chunk``) run by
the shared execution layer (:mod:`fault_tolerant_design.analysis.execution`: in-process, on a
Dask cluster, checkpointed and resumable); :func:`iter_workspace` yields the running estimate
after every chunk so an interrupted run still reports a (partial) estimate.
"""

from __future__ import annotations

import functools
import hashlib
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.execution import (
    ChunkedJob,
    ExecutionConfig,
    Partial,
    ProgressUpdate,
    RunningEstimate,
    iter_chunks,
)
from fault_tolerant_design.analysis.workspace_kernels import (
    as_position_task,
    max_fault_tolerance,
    max_reach,
    position_ik,
    random_configurations,
)
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.seeds import DEFAULT_SEED, make_rng

__all__ = [
    "Group8Search",
    "WorkspaceCloud",
    "WorkspaceResult",
    "estimate_workspace",
    "evaluate_design",
    "evaluate_points",
    "iter_workspace",
    "search_group8",
    "uniform_ball",
    "workspace_cloud",
    "workspace_task",
]

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------- the estimate


@dataclass(frozen=True)
class WorkspaceResult:
    """Monte Carlo estimate of the reachable volume and the fault-tolerant fraction.

    Attributes:
        R_max: Maximum reach [m].
        radius: Radius of the sampling ball, ``1.1 R_max`` [m].
        V_r: Reachable volume (eq 83) [m^3].
        V_r_stderr: Its standard error [m^3].
        W_K: Fault-tolerant fraction ``n_f / n_r`` (``nan`` if nothing is reachable).
        W_K_stderr: Its standard error.
        n_points: Monte Carlo points evaluated.
        n_points_requested: Points asked for (``> n_points`` for an interrupted run).
        n_reachable: ``n_r``.
        n_fault_tolerant: ``n_f``.
        n_cloud: Size of the configuration cloud.
        n_starts: Nearest cloud configurations tried per point.
        gamma: Threshold fraction.
        k_max: ``K_max`` (the threshold is ``gamma k_max``).
        seed: The seed used.
        seconds: Wall time so far [s].
        complete: Whether all requested points were evaluated.
        points: The evaluated points ``(n_points, 3)`` [m].
        reachable: ``(n_points,)`` bool.
        max_K: Largest ``K`` found at each point ``(n_points,)`` (``nan`` if unreachable).
        timings: How the run went (backend, workers, chunks computed / loaded from a
            checkpoint, ``seconds_setup`` of the cloud, start-up and execution seconds
            [s]); with ``seconds`` the only part of :meth:`to_dict` that varies between
            runs of the same job.
    """

    R_max: float
    radius: float
    V_r: float
    V_r_stderr: float
    W_K: float
    W_K_stderr: float
    n_points: int
    n_points_requested: int
    n_reachable: int
    n_fault_tolerant: int
    n_cloud: int
    n_starts: int
    gamma: float
    k_max: float
    seed: int
    seconds: float
    complete: bool
    points: FloatArray = field(repr=False)
    reachable: NDArray[np.bool_] = field(repr=False)
    max_K: FloatArray = field(repr=False)
    timings: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def W_K_pct(self) -> float:
        """``W_K`` in percent."""
        return 100.0 * self.W_K

    @property
    def W_K_stderr_pct(self) -> float:
        """Standard error of ``W_K`` in percent points."""
        return 100.0 * self.W_K_stderr

    @property
    def W_K_ci95_pct(self) -> tuple[float, float]:
        """Normal-approximation 95 % interval of ``W_K`` in percent."""
        return (
            self.W_K_pct - 1.96 * self.W_K_stderr_pct,
            self.W_K_pct + 1.96 * self.W_K_stderr_pct,
        )

    @property
    def V_r_ci95(self) -> tuple[float, float]:
        """95 % interval of ``V_r`` [m^3]."""
        return (self.V_r - 1.96 * self.V_r_stderr, self.V_r + 1.96 * self.V_r_stderr)

    def to_dict(self) -> dict[str, Any]:
        """The summary of ``ftd workspace --json`` (no per-point arrays; wall time under
        ``timings``)."""
        return {
            "R_max": self.R_max,
            "V_r": self.V_r,
            "V_r_stderr": self.V_r_stderr,
            "V_r_ci95": list(self.V_r_ci95),
            "W_K_pct": self.W_K_pct,
            "W_K_stderr_pct": self.W_K_stderr_pct,
            "W_K_ci95_pct": list(self.W_K_ci95_pct),
            "n_points": self.n_points,
            "n_points_requested": self.n_points_requested,
            "n_reachable": self.n_reachable,
            "n_fault_tolerant": self.n_fault_tolerant,
            "n_cloud": self.n_cloud,
            "n_starts": self.n_starts,
            "gamma": self.gamma,
            "k_max": self.k_max,
            "radius": self.radius,
            "seed": self.seed,
            "complete": self.complete,
            "timings": {**self.timings, "seconds": self.seconds},
        }


def _check_count(name: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise InvalidArgumentError(f"{name} must be a positive integer; got {v!r}", v)
    return int(v)


def uniform_ball(count: int, radius: float, *, seed: int | None = None) -> FloatArray:
    """``count`` points uniform in the ball of ``radius`` [m] about the origin, ``(count, 3)``.

    Raises:
        InvalidArgumentError: If ``count`` is not a positive integer or ``radius <= 0``.
    """
    count = _check_count("count", count)
    if not (isinstance(radius, (int, float)) and radius > 0 and math.isfinite(radius)):
        raise InvalidArgumentError(f"radius must be a positive number; got {radius!r}", radius)
    return _uniform_ball(make_rng(seed), count, float(radius))


def _uniform_ball(rng: np.random.Generator, count: int, radius: float) -> FloatArray:
    d = rng.standard_normal((count, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = radius * rng.random(count) ** (1.0 / 3.0)
    return np.asarray(d * r[:, None])


@dataclass(frozen=True)
class WorkspaceCloud:
    """A cloud of random configurations of an arm, its positions and the maximum reach.

    Attributes:
        task: The arm's :class:`PositionTask`.
        configurations: ``(M, n)`` [rad], uniform in ``[-pi, pi)^n``.
        positions: ``(M, 3)`` tool positions [m].
        R_max: Maximum reach [m] (:func:`max_reach`).
        seed: The seed the cloud was drawn with.
        tree: :class:`scipy.spatial.cKDTree` over ``positions``.
    """

    task: Any
    configurations: FloatArray = field(repr=False)
    positions: FloatArray = field(repr=False)
    R_max: float
    seed: int
    tree: Any = field(repr=False)


def workspace_task(robot: Any) -> Any:
    """The validated positional task of ``robot`` for the workspace estimate.

    Args:
        robot: Anything :func:`~fault_tolerant_design.analysis.workspace_kernels.as_position_task`
            accepts.

    Returns:
        The task (``task_dim == 3``, ``dof == 4``).

    Raises:
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute chain, or not a 3-D positioning arm
            with 4 joints (a 1-D null space).
    """
    task = as_position_task(robot)
    if task.task_dim != 3 or task.dof != 4:
        raise ModelError(
            f"the workspace estimate needs a 3-D positioning arm with 4 joints (a 1-D null "
            f"space); got task dimension {task.task_dim} with {task.dof} joints",
            (task.task_dim, task.dof),
        )
    return task


def _build_cloud(task: Any, n_cloud: int, rng: np.random.Generator, seed: int) -> WorkspaceCloud:
    task = workspace_task(task)
    from scipy.spatial import cKDTree

    cq_parts, cx_parts = [], []
    for lo in range(0, n_cloud, 8192):  # small blocks: FK of large arrays is memory-bound
        Qc = random_configurations(task.dof, min(8192, n_cloud - lo), rng)
        cq_parts.append(Qc)
        cx_parts.append(np.asarray(task.position(Qc)))
    cloud_q = np.concatenate(cq_parts)
    cloud_x = np.concatenate(cx_parts)
    R_max, _ = max_reach(task, cloud_q, cloud_x)
    return WorkspaceCloud(task, cloud_q, cloud_x, R_max, seed, cKDTree(cloud_x))


def workspace_cloud(
    robot: Any, *, n_cloud: int = 200_000, seed: int | None = None
) -> WorkspaceCloud:
    """Draw a configuration cloud and find the maximum reach (steps 1-2 of Section 6.4.1).

    Args:
        robot: Anything :func:`as_position_task` accepts (a 4-joint positioning arm).
        n_cloud: Number of configurations.
        seed: Random seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).

    Returns:
        The cloud.

    Raises:
        InvalidArgumentError: If ``n_cloud`` is not a positive integer or the seed is bad.
        ModelError: If the robot is not a 3-D positioning arm with 4 joints.
    """
    n_cloud = _check_count("n_cloud", n_cloud)
    seed_used = DEFAULT_SEED if seed is None else seed
    return _build_cloud(as_position_task(robot), n_cloud, make_rng(seed_used), int(seed_used))


def evaluate_points(
    cloud: WorkspaceCloud,
    points: ArrayLike,
    *,
    threshold: float | None = None,
    n_starts: int = 5,
    step: float = 0.05,
) -> tuple[NDArray[np.bool_], FloatArray]:
    """Reachability and the largest ``K`` over all self-motion manifolds at given points.

    Position IK from the ``n_starts`` nearest cloud configurations (reachable if any
    converges), then :func:`max_fault_tolerance` from the converged ones.

    Args:
        cloud: From :func:`workspace_cloud`.
        points: Task points ``(P, 3)`` [m].
        threshold: Stop a point once ``K >= threshold`` (``None``: trace all its manifolds).
        n_starts: Nearest cloud configurations per point.
        step: Tracing step [rad].

    Returns:
        ``(reachable (P,), max_K (P,))`` (``max_K`` is ``nan`` where unreachable).

    Raises:
        InvalidArgumentError: If ``points`` is not ``(P, 3)`` or ``n_starts`` not positive.
    """
    X = np.array(points, dtype=np.float64, ndmin=2)
    if X.ndim != 2 or X.shape[1] != 3:
        raise InvalidArgumentError(f"points must have shape (P, 3); got {X.shape}", X.shape)
    k = min(_check_count("n_starts", n_starts), len(cloud.configurations))
    task = cloud.task
    n = task.dof
    tol = 1e-9 * max(1.0, cloud.R_max)
    _, nn = cloud.tree.query(X, k=k)
    nn = np.asarray(nn).reshape(len(X), k)
    Q0 = cloud.configurations[nn].reshape(-1, n)
    Qs, err = position_ik(
        task,
        Q0,
        np.repeat(X, k, axis=0),
        iterations=40,
        tolerance=tol,
        max_error_step=0.1 * cloud.R_max + 0.1,  # fixed: results independent of the chunking
    )
    valid = (err <= tol).reshape(len(X), k)
    reach = valid.any(axis=1)
    kbest = np.full(len(X), np.nan)
    if reach.any():
        kb, _ = max_fault_tolerance(
            task,
            Qs.reshape(len(X), k, n)[reach],
            X[reach],
            valid[reach],
            threshold=threshold,
            step=step,
            tolerance=tol,
        )
        kbest[reach] = kb
    return np.asarray(reach, dtype=bool), kbest


def iter_workspace(
    robot: Any,
    *,
    n_points: int = 10_000,
    n_cloud: int = 200_000,
    gamma: float = 0.9,
    k_max: float = 0.5,
    n_starts: int = 5,
    seed: int | None = None,
    chunk_size: int = 1000,
    step: float = 0.05,
    progress: Callable[[int], None] | None = None,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[WorkspaceResult]:
    """Run the Monte Carlo estimate chunk by chunk, yielding the running result after each.

    See the module docstring for the method. The cloud is drawn from ``make_rng(seed)``; the
    points of chunk ``i`` (``chunk_size`` points) from
    :func:`~fault_tolerant_design.analysis.execution.chunk_rng` ``(seed, i)``, so the result
    depends on ``(seed, chunk_size)`` only, not on the backend, the worker count or the order
    in which chunks finish. The last result yielded has ``complete=True``.

    Args:
        robot: Anything :func:`as_position_task` accepts (a 4-joint positioning arm).
        n_points: Monte Carlo points ``N``.
        n_cloud: Cloud size ``M``.
        gamma: Threshold fraction in ``(0, 1]``.
        k_max: ``K_max`` (``1/2`` for the arms of Chapter 6), > 0.
        n_starts: Nearest cloud configurations per point (the reference used 5).
        seed: Random seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        chunk_size: Points per chunk (part of the result's identity).
        step: Manifold tracing step [rad].
        progress: Called with the number of points finished after each chunk.
        execution: Backend and checkpointing
            (:class:`~fault_tolerant_design.analysis.execution.ExecutionConfig`; default
            in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.analysis.execution.ProgressUpdate` (running ``W_K``
            and its 95 % interval).

    Yields:
        :class:`WorkspaceResult` after every chunk, over the chunks finished so far.

    Raises:
        InvalidArgumentError: On non-positive counts, ``gamma`` outside ``(0, 1]``,
            ``k_max <= 0``, a bad seed, or a checkpoint that cannot be resumed (see
            :func:`~fault_tolerant_design.analysis.execution.iter_chunks`).
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file or a checkpoint cannot be read or written.
        ModelError: If the robot is not a serial revolute 3-D positioning arm with 4 joints.
    """
    n_points = _check_count("n_points", n_points)
    n_cloud = _check_count("n_cloud", n_cloud)
    n_starts = _check_count("n_starts", n_starts)
    chunk_size = _check_count("chunk_size", chunk_size)
    if not (isinstance(gamma, (int, float)) and 0.0 < gamma <= 1.0):
        raise InvalidArgumentError(f"gamma must be in (0, 1]; got {gamma!r}", gamma)
    if not (isinstance(k_max, (int, float)) and k_max > 0 and math.isfinite(k_max)):
        raise InvalidArgumentError(f"k_max must be a positive number; got {k_max!r}", k_max)
    seed_used = int(DEFAULT_SEED if seed is None else seed)
    t_start = time.perf_counter()
    cloud = _build_cloud(as_position_task(robot), n_cloud, make_rng(seed_used), seed_used)
    ctx = _WorkspaceChunks(
        cloud=cloud,
        radius=1.1 * cloud.R_max,
        n_points=n_points,
        chunk_size=chunk_size,
        threshold=gamma * k_max,
        n_starts=min(n_starts, n_cloud),
        step=float(step),
    )
    job = _workspace_job(ctx, seed_used, gamma=float(gamma), k_max=float(k_max))
    t_setup = time.perf_counter() - t_start
    ball = 4.0 / 3.0 * math.pi * ctx.radius**3
    done: dict[int, Partial] = {}
    for ev in iter_chunks(job, execution, progress=monitor):
        done[ev.index] = ev.partial
        if progress is not None:
            progress(job.units[ev.index])
        parts = [done[i] for i in sorted(done)]
        yield _result(
            cloud.R_max,
            ctx.radius,
            ball,
            np.concatenate([p["points"] for p in parts]),
            np.concatenate([p["reachable"] for p in parts]),
            np.concatenate([p["max_K"] for p in parts]),
            ctx.threshold,
            n_points,
            n_cloud,
            ctx.n_starts,
            gamma,
            k_max,
            seed_used,
            time.perf_counter() - t_start,
            {**ev.timings.to_dict(), "seconds_setup": t_setup},
        )


@dataclass(frozen=True)
class _WorkspaceChunks:
    """What every chunk of a workspace estimate reads (shipped by value to Dask workers)."""

    cloud: WorkspaceCloud
    radius: float
    n_points: int
    chunk_size: int
    threshold: float
    n_starts: int
    step: float


def _workspace_chunk(ctx: _WorkspaceChunks, index: int, rng: np.random.Generator) -> Partial:
    """Chunk ``index``: its points, drawn from ``rng``, evaluated (pure in its arguments)."""
    count = min(ctx.chunk_size, ctx.n_points - index * ctx.chunk_size)
    X = _uniform_ball(rng, count, ctx.radius)
    reach, kbest = evaluate_points(
        ctx.cloud, X, threshold=ctx.threshold, n_starts=ctx.n_starts, step=ctx.step
    )
    return {"points": X, "reachable": reach, "max_K": kbest}


def _workspace_warmup(ctx: _WorkspaceChunks) -> None:
    """Compile (or load) the numba kernels on a worker: evaluate two cloud positions."""
    evaluate_points(
        ctx.cloud, ctx.cloud.positions[:2], threshold=ctx.threshold, n_starts=1, step=ctx.step
    )


def _workspace_estimate(threshold: float, parts: Sequence[Partial]) -> RunningEstimate:
    """Running ``W_K`` [%] and its 95 % interval over finished chunks."""
    nr = sum(int(p["reachable"].sum()) for p in parts)
    nf = sum(int(_fault_tolerant(p["reachable"], p["max_K"], threshold).sum()) for p in parts)
    if nr == 0:
        return RunningEstimate("W_K %", math.nan, math.nan, math.nan)
    w = nf / nr
    h = 1.96 * math.sqrt(w * (1 - w) / nr)
    return RunningEstimate("W_K %", 100 * w, 100 * (w - h), 100 * (w + h))


def _workspace_job(ctx: _WorkspaceChunks, seed: int, *, gamma: float, k_max: float) -> ChunkedJob:
    cloud = ctx.cloud
    digest = hashlib.sha256(np.ascontiguousarray(cloud.positions).tobytes()).hexdigest()
    n, size = ctx.n_points, ctx.chunk_size
    return ChunkedJob(
        name="workspace",
        seed=seed,
        units=tuple(min(size, n - lo) for lo in range(0, n, size)),
        params={
            "n_points": n,
            "chunk_size": size,
            "n_cloud": len(cloud.configurations),
            "n_starts": ctx.n_starts,
            "gamma": gamma,
            "k_max": k_max,
            "step": ctx.step,
            "robot_cloud_sha256": digest,  # the arm's geometry, seen through its seeded cloud
        },
        context=ctx,
        chunk=_workspace_chunk,
        estimate=functools.partial(_workspace_estimate, ctx.threshold),
        warmup=_workspace_warmup,
    )


def _fault_tolerant(
    reach: NDArray[np.bool_], maxk: FloatArray, threshold: float
) -> NDArray[np.bool_]:
    return np.asarray(reach & (np.nan_to_num(maxk, nan=-np.inf) >= threshold * (1 - 1e-12)))


def _result(
    R_max: float,
    radius: float,
    ball: float,
    points: FloatArray,
    reach: NDArray[np.bool_],
    maxk: FloatArray,
    threshold: float,
    n_req: int,
    n_cloud: int,
    n_starts: int,
    gamma: float,
    k_max: float,
    seed: int,
    seconds: float,
    timings: dict[str, Any],
) -> WorkspaceResult:
    N = len(reach)
    nr = int(reach.sum())
    ft = _fault_tolerant(reach, maxk, threshold)
    nf = int(ft.sum())
    f = nr / N if N else float("nan")
    V = f * ball
    V_se = ball * math.sqrt(f * (1 - f) / N) if N else float("nan")
    W = nf / nr if nr else float("nan")
    W_se = math.sqrt(W * (1 - W) / nr) if nr else float("nan")
    return WorkspaceResult(
        R_max=R_max,
        radius=radius,
        V_r=V,
        V_r_stderr=V_se,
        W_K=W,
        W_K_stderr=W_se,
        n_points=N,
        n_points_requested=n_req,
        n_reachable=nr,
        n_fault_tolerant=nf,
        n_cloud=n_cloud,
        n_starts=n_starts,
        gamma=gamma,
        k_max=k_max,
        seed=seed,
        seconds=seconds,
        complete=N == n_req,
        points=points.copy(),
        reachable=reach.copy(),
        max_K=maxk.copy(),
        timings=timings,
    )


def estimate_workspace(robot: Any, **kwargs: Any) -> WorkspaceResult:
    """Run :func:`iter_workspace` to completion and return the final estimate.

    Args:
        robot: See :func:`iter_workspace`.
        **kwargs: The keyword arguments of :func:`iter_workspace`.

    Returns:
        The complete :class:`WorkspaceResult`.

    Raises:
        InvalidArgumentError: See :func:`iter_workspace`.
        UnknownNameError: See :func:`iter_workspace`.
        InputFileError: See :func:`iter_workspace`.
        ModelError: See :func:`iter_workspace`.
    """
    results = list(iter_workspace(robot, **kwargs))
    return results[-1]  # n_points >= 1 guarantees one chunk


# --------------------------------------------------------------------------- the beta family


def evaluate_design(beta: ArrayLike, **kwargs: Any) -> WorkspaceResult:
    """:func:`estimate_workspace` of the Chapter 6 family member ``beta``.

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad].
        **kwargs: The keyword arguments of :func:`iter_workspace`.

    Returns:
        The estimate for the arm of :func:`~fault_tolerant_design.design.positioning.positioning_design`.

    Raises:
        InvalidArgumentError: On a bad ``beta`` or bad keyword arguments.
    """
    from fault_tolerant_design.design.positioning import positioning_design

    return estimate_workspace(positioning_design(beta).dh, **kwargs)


@dataclass(frozen=True)
class Group8Search:
    """The search for the best group-8 arm (all twists ``+-90`` degrees) over ``beta_1``.

    Attributes:
        beta_deg: The best arm's ``(beta_1, ..., beta_4)`` [deg].
        branch: Its ``(k_2, k_3, k_4)`` of eqs 84-86.
        result: Its final estimate (``n_points`` points).
        grid: Every coarse and refined evaluation: ``(beta_1 [deg], branch, W_K)``.
        seed: The seed (common random numbers: every arm uses it).
    """

    beta_deg: tuple[float, float, float, float]
    branch: tuple[int, int, int]
    result: WorkspaceResult
    grid: tuple[tuple[float, tuple[int, int, int], float], ...]
    seed: int


def search_group8(
    *,
    beta1_step_deg: float = 10.0,
    n_points_coarse: int = 600,
    n_points: int = 2000,
    n_cloud: int = 50_000,
    refine_top: int = 3,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> Group8Search:
    """Maximise ``W_K`` over group 8: ``beta_1`` in ``[0, 180)`` and the eight branches.

    A coarse grid (``beta_1_step_deg``) with ``n_points_coarse`` points per arm, then the
    ``refine_top`` best (``beta_1``, branch) pairs are re-searched along ``beta_1`` at a quarter
    of the step within one coarse step on either side, and the winner is evaluated with ``n_points`` points. Every evaluation uses the same seed
    (common random numbers), which makes the comparisons between arms less noisy.

    Args:
        beta1_step_deg: Coarse grid step [deg], in ``(0, 180]``.
        n_points_coarse: Points per arm in the search.
        n_points: Points of the final estimate.
        n_cloud: Cloud size per arm.
        refine_top: Arms refined after the coarse grid.
        seed: Random seed (``None``: the default seed).
        progress: Called with 1 after every evaluated arm.

    Returns:
        The search result.

    Raises:
        InvalidArgumentError: On a bad step, count or seed.
    """
    from fault_tolerant_design.design.positioning import group8_arms

    if not (isinstance(beta1_step_deg, (int, float)) and 0 < beta1_step_deg <= 180):
        raise InvalidArgumentError(
            f"beta1_step_deg must be in (0, 180]; got {beta1_step_deg!r}", beta1_step_deg
        )
    refine_top = _check_count("refine_top", refine_top)
    seed_used = int(DEFAULT_SEED if seed is None else seed)
    kw = {"n_cloud": n_cloud, "seed": seed_used}
    grid: list[tuple[float, tuple[int, int, int], float]] = []
    cache: dict[tuple[float, tuple[int, int, int]], float] = {}

    def run(b1: float, only: tuple[int, int, int] | None = None) -> None:
        b1 = round(b1 % 180.0, 9)
        for arm in group8_arms(math.radians(b1)):
            assert arm.branch is not None
            key = (b1, arm.branch)
            if only is not None and arm.branch != only:
                continue
            if key in cache:
                continue
            r = evaluate_design(arm.beta, n_points=n_points_coarse, **kw)
            w = -1.0 if math.isnan(r.W_K) else r.W_K
            cache[key] = w
            grid.append((b1, arm.branch, w))
            if progress is not None:
                progress(1)

    for b1 in np.arange(0.0, 180.0, beta1_step_deg):
        run(float(b1))
    top = sorted(cache.items(), key=lambda kv: -kv[1])[:refine_top]
    fine = beta1_step_deg / 4.0
    for (b1, branch), _w in top:
        for off in (-3, -2, -1, 1, 2, 3):
            run(b1 + off * fine, branch)
    (b1, branch), _ = max(cache.items(), key=lambda kv: kv[1])
    arm = next(a for a in group8_arms(math.radians(b1)) if a.branch == branch)
    final = evaluate_design(arm.beta, n_points=n_points, **kw)
    return Group8Search(arm.beta_deg, branch, final, tuple(grid), seed_used)
