"""Global fault tolerance by Monte Carlo: reachable volume ``V_r`` and fault-tolerant fraction ``W_K``.

Section 6.4 of the reference, for spatial positioning arms with a one-dimensional null space
(``n = 4``, the arms of Chapter 6):

1. A *cloud* of random joint configurations (``RobotModel.random_angles``) and their tool
   positions (:func:`~fault_tolerant_design.analysis.manifold_search.seed_cloud`).
2. The *maximum reach* ``R_max``: the farthest cloud points are driven radially outwards by
   damped least squares until the Jacobian is singular (the workspace boundary).
3. ``N`` points uniform in the ball of radius ``1.1 R_max`` about the base origin. A point is
   *reachable* if the IK projection converges from at least one of its seeds.
   ``V_r = (n_r / N) 4/3 pi (1.1 R_max)^3`` (eq 83), with the binomial standard error.
4. At each reachable point the best ``K`` over all self-motion manifolds comes from the
   converged search of :mod:`~fault_tolerant_design.analysis.manifold_search` (seeds within a
   density-scaled radius, restarts until consecutive seeds confirm known manifolds, stop at
   ``K >= gamma K_max``, footnote 5). ``W_K = n_f / n_r`` with its binomial standard error;
   the run reports the mean number of manifolds per point and the fraction of points whose
   search stopped on the effort cap.

**Other local measures** (issue 17): with ``measure="relative-manipulability"`` (or a callable
on a Jacobian stack, :mod:`~fault_tolerant_design.core.local_measures`) the search maximises
that measure over the manifolds instead of ``K`` and the same rule counts a point as fault
tolerant: its best value over all manifolds is ``>= gamma k_max``. ``k_max`` is the reference
value of the measure: for ``K`` it stays the reference's ``K_max = 1/2`` (the ``K`` of the
optimal positioning Jacobians of Chapter 6, e.g. the Table 8 arm at its design point) unless
given; for another measure it defaults to that measure's value at the robot's design
configuration (so ``W`` is the share of the reachable workspace where some manifold is at
least ``gamma`` times as good as the design point, by that measure). ``max_K`` then holds the
measure's values; ``WorkspaceResult.measure`` names it.

The Monte Carlo loop is a pure function of the chunk (:func:`evaluate_chunk`) plus a combine
step (:func:`combine_chunks`): the points are drawn once from the seed, each chunk evaluates a
slice of them, so results do not depend on the chunking. :func:`workspace_job` hands the chunks
to the execution layer (:mod:`fault_tolerant_design.analysis.execution`: in-process, on Dask,
checkpointed and resumable, the same result everywhere). :func:`iter_workspace` yields the running
estimate after every chunk (an interrupted run still reports a partial estimate);
:func:`effort_check` repeats a run at 1x, 2x and 4x search effort on the same points.
"""

from __future__ import annotations

import functools
import hashlib
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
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
from fault_tolerant_design.analysis.manifold_search import (
    ManifoldSearch,
    SearchOptions,
    SeedCloud,
    search_manifolds,
    seed_cloud,
    seed_configurations,
)
from fault_tolerant_design.analysis.objective import design_value, failure_objective, measure_name
from fault_tolerant_design.analysis.tasks import EngineTask, TaskKinematics, as_task, task_limits
from fault_tolerant_design.analysis.trace_types import TraceOptions
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction, check_measure
from fault_tolerant_design.design.reach import maximize_distance
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.seeds import DEFAULT_SEED, make_rng

__all__ = [
    "WorkspaceChunk",
    "WorkspaceCloud",
    "WorkspaceResult",
    "WorkspaceSetup",
    "combine_chunks",
    "effort_check",
    "estimate_workspace",
    "evaluate_chunk",
    "evaluate_points",
    "iter_workspace",
    "max_reach",
    "uniform_ball",
    "workspace_cloud",
    "workspace_job",
    "workspace_setup",
    "workspace_task",
]

FloatArray = NDArray[np.float64]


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
        n_starts: Seed cap per point (``effort * seeds_per_effort``).
        effort: Search effort multiplier.
        manifolds_per_point: Mean number of distinct manifolds found per reachable point.
        capped_fraction: Fraction of reachable points whose search stopped on the effort cap.
        gamma: Threshold fraction.
        k_max: ``K_max`` (the threshold is ``gamma k_max``).
        seed: The seed used.
        seconds: Wall time so far [s].
        complete: Whether all requested points were evaluated.
        points: The evaluated points ``(n_points, 3)`` [m].
        reachable: ``(n_points,)`` bool.
        max_K: Largest ``K`` found at each point ``(n_points,)`` (``nan`` if unreachable).
        manifolds: Distinct manifolds found per point ``(n_points,)``.
        capped: Per point, whether its search stopped on the cap ``(n_points,)``.
        timings: How the run went (backend, workers, chunks computed / loaded from a
            checkpoint / found corrupt, set-up, start-up and execution seconds); with
            ``seconds`` the only part of :meth:`to_dict` that varies between runs of a job.
        measure: The local measure (``"k"``, ``"relative-manipulability"`` or
            ``callable:<name>``); ``W_K``, ``k_max`` and ``max_K`` are in its terms.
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
    effort: int
    manifolds_per_point: float
    capped_fraction: float
    gamma: float
    k_max: float
    seed: int
    seconds: float
    complete: bool
    points: FloatArray = field(repr=False)
    reachable: NDArray[np.bool_] = field(repr=False)
    max_K: FloatArray = field(repr=False)
    manifolds: NDArray[np.int64] = field(repr=False)
    capped: NDArray[np.bool_] = field(repr=False)
    timings: dict[str, Any] = field(default_factory=dict, repr=False)
    measure: str = "k"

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
            "effort": self.effort,
            "manifolds_per_point": self.manifolds_per_point,
            "capped_fraction": self.capped_fraction,
            "gamma": self.gamma,
            "k_max": self.k_max,
            "measure": self.measure,
            "radius": self.radius,
            "seed": self.seed,
            "complete": self.complete,
            "timings": {**self.timings, "seconds": self.seconds},
        }


def _check_count(name: str, v: object) -> int:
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


def workspace_task(robot: Any) -> TaskKinematics:
    """The validated positional task of ``robot`` for the workspace estimate.

    Args:
        robot: Anything :func:`~fault_tolerant_design.analysis.tasks.as_task` accepts.

    Returns:
        The task (``task_dim == 3``, ``dof == 4``).

    Raises:
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute chain, not a 3-D positioning arm
            with 4 joints (a 1-D null space), or a 7-joint arm (a six-dimensional task).
    """
    task = as_task(robot, None if isinstance(robot, TaskKinematics) else "position")
    if task.dof == 7 and task.task_dim in (3, 6):
        raise ModelError(
            f"{_name(robot)} has 7 joints: its fault-tolerant workspace is six-dimensional "
            "(position and orientation); use `ftd volumes`",
            task.dof,
        )
    if task.task_dim != 3 or task.dof != 4:
        raise ModelError(
            f"the workspace estimate needs a 3-D positioning arm with 4 joints (a 1-D null "
            f"space); got task dimension {task.task_dim} with {task.dof} joints",
            (task.task_dim, task.dof),
        )
    return task


def _name(robot: object) -> str:
    return robot if isinstance(robot, str) else str(getattr(robot, "name", type(robot).__name__))


def max_reach(
    task: TaskKinematics,
    cloud_q: FloatArray,
    cloud_x: FloatArray,
    *,
    candidates: int = 32,
    iterations: int = 400,
) -> tuple[float, FloatArray]:
    """Maximum reach: the farthest cloud points driven to a local maximum of ``|p|``.

    The ``candidates`` farthest cloud configurations are refined by the package's one local
    maximiser of the tool distance (:func:`~fault_tolerant_design.design.reach.maximize_distance`,
    a saddle-free Newton iteration on ``|p|^2 / 2`` with the analytic Hessian), fed by the
    engine's full geometric Jacobian at the tool point. Joint limits
    (:func:`~fault_tolerant_design.analysis.tasks.task_limits`): the arm function reports
    distance 0 outside the box, so a step leaving it decreases ``|p|`` and is rejected.

    Args:
        task: A positional engine task (:class:`~fault_tolerant_design.analysis.tasks.EngineTask`).
        cloud_q: Cloud configurations ``(M, n)`` [rad].
        cloud_x: Their positions ``(M, 3)`` [m].
        candidates: How many of the farthest cloud points to refine.
        iterations: Iteration limit of the refinement.

    Returns:
        ``(R_max [m], q_at_R_max (n,) [rad])``.

    Raises:
        InvalidArgumentError: If ``task`` is not an engine task.
    """
    if not isinstance(task, EngineTask):
        raise InvalidArgumentError(
            f"max_reach needs an engine task (analysis.tasks.as_task); got {type(task).__name__}",
            task,
        )
    full = Kinematics(task.kinematics.robot, task="full")
    box = task_limits(task)

    def arm(Q: FloatArray, _rows: NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
        pos, J = full.position_and_jacobian(Q)
        pos = np.array(pos, dtype=np.float64)
        if box is not None:
            pos[~np.all((Q >= box[0]) & (Q <= box[1]), axis=1)] = 0.0
        return pos, np.asarray(J, dtype=np.float64)

    r = np.linalg.norm(cloud_x, axis=1)
    k = min(candidates, len(r))
    idx = np.argpartition(-r, k - 1)[:k]
    R, Q = maximize_distance(arm, cloud_q[idx], iterations=iterations)
    i = int(np.argmax(R))
    return float(R[i]), Q[i].copy()


@dataclass(frozen=True)
class WorkspaceCloud:
    """A seed cloud of an arm and its maximum reach.

    Attributes:
        task: The arm's positional task.
        seeds: The indexed cloud (configurations, positions, KD-tree).
        R_max: Maximum reach [m] (:func:`max_reach`).
        seed: The seed the cloud was drawn with.
    """

    task: TaskKinematics
    seeds: SeedCloud = field(repr=False)
    R_max: float
    seed: int

    @property
    def configurations(self) -> FloatArray:
        """Cloud configurations ``(M, n)`` [rad]."""
        return self.seeds.configurations

    @property
    def positions(self) -> FloatArray:
        """Their tool positions ``(M, 3)`` [m]."""
        return self.seeds.points


def workspace_cloud(
    robot: Any, *, n_cloud: int = 200_000, seed: int | None = None
) -> WorkspaceCloud:
    """Draw a configuration cloud and find the maximum reach (steps 1-2 of Section 6.4.1).

    Args:
        robot: Anything :func:`workspace_task` accepts (a 4-joint positioning arm).
        n_cloud: Number of configurations.
        seed: Random seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).

    Returns:
        The cloud.

    Raises:
        InvalidArgumentError: If ``n_cloud`` is not a positive integer or the seed is bad.
        ModelError: If the robot is not a 3-D positioning arm with 4 joints.
    """
    n_cloud = _check_count("n_cloud", n_cloud)
    seed_used = int(DEFAULT_SEED if seed is None else seed)
    make_rng(seed_used)  # validates the seed
    task = workspace_task(robot)
    sc = seed_cloud(task, max(2, n_cloud), seed=seed_used)
    R_max, _ = max_reach(task, sc.configurations, sc.points)
    return WorkspaceCloud(task, sc, R_max, seed_used)


def _options(step: float, tol: float, effort: int) -> SearchOptions:
    return SearchOptions(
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


def evaluate_points(
    cloud: WorkspaceCloud,
    points: ArrayLike,
    *,
    threshold: float | None = None,
    effort: int = 1,
    step: float = 0.05,
    point_ids: ArrayLike | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
) -> ManifoldSearch:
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

    Returns:
        The :class:`~fault_tolerant_design.analysis.manifold_search.ManifoldSearch`
        (``reachable``, ``K_max``, ``manifolds``, ``capped``, ... per point).

    Raises:
        InvalidArgumentError: If ``points`` is not ``(P, 3)``, ``effort`` not positive or
            ``measure`` unknown.
    """
    X = np.array(points, dtype=np.float64, ndmin=2)
    if X.ndim != 2 or X.shape[1] != 3:
        raise InvalidArgumentError(f"points must have shape (P, 3); got {X.shape}", X.shape)
    tol = 1e-9 * max(1.0, cloud.R_max)
    opt = _options(step, tol, _check_count("effort", effort))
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

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return -(-len(self.points) // self.chunk_size)


@dataclass(frozen=True)
class WorkspaceChunk:
    """Per-point results of one chunk (summable: :func:`combine_chunks` concatenates them).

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
    robot: Any,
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

    Raises:
        InvalidArgumentError: On non-positive counts, ``gamma`` outside ``(0, 1]``,
            ``k_max <= 0``, a bad seed, an unknown ``measure`` (the message lists the valid
            names), or ``k_max=None`` for a measure other than ``K`` on a robot without a
            design configuration (or whose design value is not positive).
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute 3-D positioning arm with 4 joints.
    """
    n_points = _check_count("n_points", n_points)
    n_cloud = _check_count("n_cloud", n_cloud)
    effort = _check_count("effort", effort)
    chunk_size = _check_count("chunk_size", chunk_size)
    if not (isinstance(gamma, (int, float)) and 0.0 < gamma <= 1.0):
        raise InvalidArgumentError(f"gamma must be in (0, 1]; got {gamma!r}", gamma)
    fn = check_measure(measure)
    if k_max is not None and not (
        isinstance(k_max, (int, float)) and k_max > 0 and math.isfinite(k_max)
    ):
        raise InvalidArgumentError(f"k_max must be a positive number; got {k_max!r}", k_max)
    seed_used = int(DEFAULT_SEED if seed is None else seed)
    rng = make_rng(seed_used)
    if k_max is None and fn != "k":
        k_max = design_value(workspace_task(robot), fn)  # before the (slow) cloud
    ref = 0.5 if k_max is None else float(k_max)
    cloud = workspace_cloud(robot, n_cloud=n_cloud, seed=seed_used)
    radius = 1.1 * cloud.R_max
    points = _uniform_ball(rng, n_points, radius)
    return WorkspaceSetup(
        cloud, points, radius, gamma * ref, gamma, ref, effort, step, chunk_size, seed_used, fn
    )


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
    )
    return WorkspaceChunk(index, s.reachable, s.K_max, s.manifolds, s.capped)


def _concat(chunks: Sequence[WorkspaceChunk], name: str, dtype: Any) -> NDArray[Any]:
    if not chunks:
        return np.zeros(0, dtype=dtype)
    return np.concatenate([getattr(c, name) for c in chunks]).astype(dtype)


def combine_chunks(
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
    N, nr = len(reach), int(reach.sum())
    nf = int((reach & (np.nan_to_num(maxk, nan=-np.inf) >= setup.threshold * (1 - 1e-12))).sum())
    ball = 4.0 / 3.0 * math.pi * setup.radius**3
    f = nr / N if N else float("nan")
    W = nf / nr if nr else float("nan")
    return WorkspaceResult(
        R_max=setup.cloud.R_max,
        radius=setup.radius,
        V_r=f * ball,
        V_r_stderr=ball * math.sqrt(f * (1 - f) / N) if N else float("nan"),
        W_K=W,
        W_K_stderr=math.sqrt(W * (1 - W) / nr) if nr else float("nan"),
        n_points=N,
        n_points_requested=len(setup.points),
        n_reachable=nr,
        n_fault_tolerant=nf,
        n_cloud=len(setup.cloud.configurations),
        n_starts=_options(setup.step, 1.0, setup.effort).max_seeds,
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
    )


def workspace_job(setup: WorkspaceSetup) -> ChunkedJob:
    """The estimate as a job of the execution layer: chunk ``i`` is :func:`evaluate_chunk`.

    Its parameters (recorded in checkpoints) fingerprint the setup: the counts and settings
    plus a SHA-256 of the cloud positions and the Monte Carlo points, which fixes the arm, the
    seed and ``n_cloud`` as well.

    Args:
        setup: From :func:`workspace_setup`.

    Returns:
        The :class:`~fault_tolerant_design.analysis.execution.ChunkedJob`.
    """
    h = hashlib.sha256(np.ascontiguousarray(setup.cloud.positions).tobytes())
    h.update(np.ascontiguousarray(setup.points).tobytes())
    n, size = len(setup.points), setup.chunk_size
    extra = {} if setup.measure == "k" else {"measure": measure_name(setup.measure)}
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
            "setup_sha256": h.hexdigest(),
            **extra,
        },
        context=setup,
        chunk=_chunk_partial,
        estimate=functools.partial(_running_W_K, setup.threshold),
        warmup=_warmup,
    )


def _chunk_partial(setup: WorkspaceSetup, index: int, rng: np.random.Generator) -> Partial:
    c = evaluate_chunk(setup, index, rng)
    return {
        "index": np.array([c.index]),
        "reachable": np.asarray(c.reachable, dtype=bool),
        "max_K": np.asarray(c.max_K, dtype=np.float64),
        "manifolds": np.asarray(c.manifolds, dtype=np.int64),
        "capped": np.asarray(c.capped, dtype=bool),
    }


def _from_partial(p: Partial) -> WorkspaceChunk:
    return WorkspaceChunk(
        int(p["index"][0]), p["reachable"], p["max_K"], p["manifolds"], p["capped"]
    )


def _warmup(setup: WorkspaceSetup) -> None:
    """Compile (or load) the kernels on a worker: evaluate two points."""
    evaluate_points(
        setup.cloud, setup.points[:2], threshold=setup.threshold, effort=1, step=setup.step,
        measure=setup.measure,
    )  # fmt: skip


def _running_W_K(threshold: float, parts: Sequence[Partial]) -> RunningEstimate:
    """Running ``W_K`` [%] and its 95 % interval over finished chunks (any order)."""
    nr = nf = 0
    for p in parts:
        r = p["reachable"]
        nr += int(r.sum())
        nf += int((r & (np.nan_to_num(p["max_K"], nan=-np.inf) >= threshold * (1 - 1e-12))).sum())
    if nr == 0:
        return RunningEstimate("W_K %", math.nan, math.nan, math.nan)
    w = nf / nr
    h = 1.96 * math.sqrt(w * (1 - w) / nr)
    return RunningEstimate("W_K %", 100 * w, 100 * (w - h), 100 * (w + h))


def iter_workspace(
    robot: Any,
    *,
    progress: Callable[[int], None] | None = None,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
    **kwargs: Any,
) -> Iterator[WorkspaceResult]:
    """Run the Monte Carlo estimate chunk by chunk, yielding the running result after each.

    The chunks run through :mod:`fault_tolerant_design.analysis.execution` (in-process by
    default; on Dask, checkpointed, resumable); the result does not depend on where or in
    which order they run.

    Args:
        robot: Anything :func:`workspace_task` accepts (a 4-joint positioning arm).
        progress: Called with the number of points finished after each chunk.
        execution: Backend and checkpointing (default: in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.analysis.execution.ProgressUpdate` (running ``W_K``
            and its 95 % interval).
        **kwargs: The keyword arguments of :func:`workspace_setup` (``n_points``, ``n_cloud``,
            ``gamma``, ``k_max``, ``effort``, ``seed``, ``chunk_size``, ``step``, ``measure``).

    Yields:
        :class:`WorkspaceResult` over the chunks ``0 .. k`` finished so far, whenever that
        prefix grows; the last has ``complete=True``.

    Raises:
        InvalidArgumentError: See :func:`workspace_setup`; also a checkpoint that cannot be
            resumed or an unreachable scheduler
            (:func:`~fault_tolerant_design.analysis.execution.iter_chunks`).
        UnknownNameError: See :func:`workspace_setup`.
        InputFileError: See :func:`workspace_setup`; also an unwritable checkpoint.
        ModelError: See :func:`workspace_setup`.
    """
    t0 = time.perf_counter()
    setup = workspace_setup(robot, **kwargs)
    job = workspace_job(setup)
    t_setup = time.perf_counter() - t0
    done: dict[int, WorkspaceChunk] = {}
    for ev in iter_chunks(job, execution, progress=monitor):
        done[ev.index] = _from_partial(ev.partial)
        if progress is not None:
            progress(job.units[ev.index])
        prefix = 0
        while prefix in done:
            prefix += 1
        if ev.index >= prefix:
            continue  # beyond a gap: reported once the gap is filled
        res = combine_chunks(setup, [done[i] for i in range(prefix)], time.perf_counter() - t0)
        yield replace(res, timings={**ev.timings.to_dict(), "seconds_setup": t_setup})


def estimate_workspace(robot: Any, **kwargs: Any) -> WorkspaceResult:
    """Run :func:`iter_workspace` to completion and return the final estimate.

    Args:
        robot: See :func:`iter_workspace`.
        **kwargs: The keyword arguments of :func:`workspace_setup` and ``progress``.

    Returns:
        The complete :class:`WorkspaceResult`.

    Raises:
        InvalidArgumentError: See :func:`workspace_setup`.
        UnknownNameError: See :func:`workspace_setup`.
        InputFileError: See :func:`workspace_setup`.
        ModelError: See :func:`workspace_setup`.
    """
    results = list(iter_workspace(robot, **kwargs))
    return results[-1]  # n_points >= 1 guarantees one chunk


def effort_check(
    robot: Any, efforts: Sequence[int] = (1, 2, 4), **kwargs: Any
) -> list[WorkspaceResult]:
    """The same estimate (same cloud, points and seed) at several search efforts.

    A figure resting on a search must not move when the effort doubles: ``W_K`` at 1x, 2x and
    4x should agree within a standard error.

    Args:
        robot: See :func:`iter_workspace`.
        efforts: Effort multipliers.
        **kwargs: The keyword arguments of :func:`workspace_setup` (not ``effort``) and
            ``progress``.

    Returns:
        One complete :class:`WorkspaceResult` per effort.

    Raises:
        InvalidArgumentError: See :func:`workspace_setup`.
        ModelError: See :func:`workspace_setup`.
    """
    progress = kwargs.pop("progress", None)
    t0 = time.perf_counter()
    base = workspace_setup(robot, **kwargs)
    out = []
    for e in efforts:
        setup = replace(base, effort=_check_count("effort", e))
        job = workspace_job(setup)
        chunks = []
        for ev in iter_chunks(job):
            chunks.append(_from_partial(ev.partial))
            if progress is not None:
                progress(job.units[ev.index])
        out.append(combine_chunks(setup, chunks, time.perf_counter() - t0))
    return out
