"""Fault-tolerance maps of any arm: set-up, the run on the execution layer, the assembled map.

:func:`fault_tolerance_map` is the one call (a ``RobotModel``, a name the loader resolves, or a
``pin.Model`` with its tool frame): :func:`prepare_map` loads the arm, picks the evaluation
(:data:`~fault_tolerant_design.analysis.maps.evaluate.MAP_METHODS`), refuses a grid too large
before any cloud is drawn, draws the clouds and finds the reach ``R_max``; :func:`map_job` hands
the voxel chunks to :mod:`fault_tolerant_design.execution` (in-process or on Dask,
checkpointed and resumable, the same map at any worker count); :func:`iter_map` yields the map
of the chunks finished so far.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from fault_tolerant_design.analysis.maps.evaluate import (
    MapContext,
    check_failures,
    map_chunk,
    map_method,
)
from fault_tolerant_design.analysis.maps.grid import (
    MAP_TASKS,
    check_map_work,
    check_resolution,
    reach_bound,
    reach_grid,
)
from fault_tolerant_design.analysis.maps.result import FaultToleranceMap
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution import (
    ChunkedJob,
    ExecutionConfig,
    Partial,
    ProgressUpdate,
    RunningEstimate,
    arrays_sha256,
    iter_prefixes,
)
from fault_tolerant_design.execution.checkpoint import code_version
from fault_tolerant_design.execution.job import chunk_rng
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import finite_float, positive_count

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "DEFAULT_K_THRESHOLD",
    "fault_tolerance_map",
    "iter_map",
    "load_map_robot",
    "map_from_chunks",
    "map_job",
    "prepare_map",
]

#: Default ``G`` per task: ``gamma K_max = 0.9 x 1/2`` of ``ftd workspace`` for the position task,
#: the reference's ``0.2`` of ``ftd volumes`` for the full pose.
DEFAULT_K_THRESHOLD = {"position": 0.45, "full": 0.2}
_CHUNK = {"manifolds": 256, "volumes": 32, "no-redundancy": 256, "fiber": 128}
_SEEDS = {"manifolds": 12, "volumes": 8, "no-redundancy": 16, "fiber": 16}


def load_map_robot(robot: Any, tool_frame: str | None = None) -> RobotModel:
    """A ``RobotModel`` from a model, a name or path the loader resolves, or a ``pin.Model``.

    Raises:
        UnknownNameError: If a name cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the arm is not a serial chain.
    """
    from fault_tolerant_design.engine.loading import load_robot
    from fault_tolerant_design.engine.model import RobotModel

    if type(robot).__name__ == "Model" and hasattr(robot, "njoints"):  # a pin.Model
        return RobotModel.from_pinocchio(robot, tool_frame)
    return load_robot(robot if isinstance(robot, RobotModel) else str(robot), tool_frame)


def prepare_map(
    robot: Any,
    *,
    task: str = "position",
    resolution: float = 0.05,
    n_orientations: int = 8,
    failures: int = 1,
    k_threshold: float | None = None,
    effort: int = 1,
    n_cloud: int = 200_000,
    fiber_cloud: int = 1_000_000,
    fiber_starts: int = 128,
    chunk_size: int | None = None,
    seed: int | None = None,
    tool_frame: str | None = None,
) -> MapContext:
    """Check everything, refuse a too-large grid, draw the clouds and find ``R_max``.

    Args:
        robot: ``RobotModel``, catalog name, URDF path, example-robot-data name, or a
            ``pin.Model`` (with ``tool_frame``).
        task: ``"position"`` or ``"full"``.
        resolution: Voxel edge [m].
        n_orientations: Orientations sampled per voxel (full task).
        failures: Simultaneously locked joints ``k`` (at most the redundancy).
        k_threshold: ``G`` (default :data:`DEFAULT_K_THRESHOLD` of the task).
        effort: Effort multiplier of the manifold and fiber searches.
        n_cloud: Seed-cloud configurations (and ``R_max``).
        fiber_cloud: Fiber-cloud configurations of the fiber search (full task of 7 joints,
            position task of 5 or more).
        fiber_starts: Fiber-search seeds per voxel (times ``effort``).
        chunk_size: Voxels per chunk (default by method).
        seed: Seed (``None``: the package seed).
        tool_frame: Tool frame override.

    Raises:
        InvalidArgumentError: On a bad setting, ``failures`` beyond the redundancy, or a grid
            too large for memory or time (naming its size).
        ModelError: If the arm has fewer joints than the task rows or a joint count no
            evaluation supports.
        UnknownNameError: If ``robot`` cannot be resolved.
        InputFileError: If a URDF file cannot be read.
    """
    if task not in MAP_TASKS:
        raise InvalidArgumentError(f"unknown task {task!r}; valid: {', '.join(MAP_TASKS)}", task)
    resolution = check_resolution(resolution)
    n_orientations = positive_count(n_orientations, "n_orientations")
    effort = positive_count(effort, "effort")
    G = DEFAULT_K_THRESHOLD[task] if k_threshold is None else k_threshold
    G = finite_float(G, "k_threshold", minimum=0.0)
    model = load_map_robot(robot, tool_frame)
    method = map_method(model.name, model.nv, task)
    failures = check_failures(failures, model.nv, task)
    if method == "fiber" and failures != 1:
        raise InvalidArgumentError(
            f"--failures {failures}: the fiber search of a position-task map of a "
            f"{model.nv}-joint arm climbs K of one locked joint only; use --failures 1",
            failures,
        )
    fs = fiber_starts * effort if method in ("volumes", "fiber") else 0
    work = {"task": task, "n_orientations": n_orientations, "n_joints": model.nv,
            "seeds_per_pose": _SEEDS[method] * effort, "fiber_seeds": fs}  # fmt: skip
    check_map_work(reach_bound(model), resolution, **work)  # type: ignore[arg-type]
    seed_used = resolve_seed(seed)
    size = positive_count(_CHUNK[method] if chunk_size is None else chunk_size, "chunk_size")
    parts = _build(model, method, task, G, n_orientations, effort, n_cloud, fiber_cloud,
                   fiber_starts, seed_used)  # fmt: skip
    R_max = float(parts["R_max"])
    check_map_work(R_max, resolution, **work)  # type: ignore[arg-type]
    grid = reach_grid(R_max, resolution)
    return MapContext(
        robot_name=model.name, tool_frame=model.tool_frame, task=task, method=method, grid=grid,
        candidates=grid.within(R_max), chunk_size=size, k_threshold=G, failures=failures,
        n_orientations=n_orientations if task == "full" else 0, effort=effort, seed=seed_used,
        joint_names=model.joint_names, lower=np.asarray(model.lower, dtype=np.float64),
        upper=np.asarray(model.upper, dtype=np.float64), fiber_starts=fs, **parts,
    )  # fmt: skip


def _build(
    model: RobotModel, method: str, task: str, G: float, n_o: int, effort: int, n_cloud: int,
    fiber_cloud: int, fiber_starts: int, seed: int,
) -> dict[str, Any]:  # fmt: skip
    """The method's clouds, ``R_max`` and the task naming the worst joints."""
    from fault_tolerant_design.analysis.selfmotion.task import as_task
    from fault_tolerant_design.analysis.volumes.fiber import FiberCloud
    from fault_tolerant_design.analysis.volumes.setup import prepare_volumes
    from fault_tolerant_design.analysis.workspace.setup import task_max_reach, workspace_cloud
    from fault_tolerant_design.engine.kinematics import Kinematics

    full = Kinematics(model, task="full")
    if method == "manifolds":
        cloud = workspace_cloud(model, n_cloud=n_cloud, seed=seed)
        return {"R_max": cloud.R_max, "cloud": cloud, "objective_task": cloud.task,
                "full_kinematics": full}  # fmt: skip
    if method == "volumes":
        v = prepare_volumes(model, n_orientations=n_o, k_threshold=G, n_cloud=n_cloud,
                            effort=effort, fiber_starts=fiber_starts, fiber_cloud=fiber_cloud,
                            seed=seed)  # fmt: skip
        return {"R_max": v.R_max, "volume": v, "objective_task": v.task, "full_kinematics": full}
    pos = Kinematics(model, task="position")
    if method == "fiber":  # K of the 3 x n position Jacobian, on the fiber of the position
        fib = FiberCloud.draw(pos, pos, positive_count(fiber_cloud, "fiber_cloud"), seed)
    else:
        fib = FiberCloud.draw(full, pos, positive_count(n_cloud, "n_cloud"), seed)
    R_max, _ = task_max_reach(as_task(pos), fib.q, np.asarray(fib.tree.data))  # type: ignore[attr-defined]
    return {"R_max": R_max, "fiber": fib, "objective_task": as_task(full if task == "full" else pos),
            "full_kinematics": full}  # fmt: skip


def _fingerprint(ctx: MapContext) -> str:
    if ctx.cloud is not None:
        return arrays_sha256(ctx.cloud.positions)
    if ctx.volume is not None:
        return arrays_sha256(ctx.volume.cloud.configurations, ctx.volume.fiber.q)
    return arrays_sha256(ctx.fiber.q) if ctx.fiber is not None else ""


def map_job(ctx: MapContext) -> ChunkedJob[MapContext]:
    """The map as a job of the execution layer: chunk ``i`` is :func:`~.evaluate.map_chunk`.

    Its parameters (recorded in checkpoints; a resume with others is refused) are the settings
    and a SHA-256 of the clouds (which fixes the arm, the seed and the cloud sizes).
    """
    return ChunkedJob(
        name="map",
        seed=ctx.seed,
        units=ctx.units,
        params={
            "robot": ctx.robot_name,
            "tool_frame": ctx.tool_frame,
            "task": ctx.task,
            "method": ctx.method,
            "resolution": ctx.grid.resolution,
            "grid_shape": list(ctx.grid.shape),
            "k_threshold": ctx.k_threshold,
            "failures": ctx.failures,
            "n_orientations": ctx.n_orientations,
            "effort": ctx.effort,
            "chunk_size": ctx.chunk_size,
            "fiber_starts": ctx.fiber_starts,
            "clouds_sha256": _fingerprint(ctx),
        },
        context=ctx,
        chunk=map_chunk,
        estimate=_running_fraction,
        warmup=_warmup,
    )


def _running_fraction(parts: Sequence[Partial]) -> RunningEstimate:
    """Running fault-tolerant share [%] of the reachable voxels finished so far."""
    r = np.concatenate([p["reachable"] for p in parts])
    f = np.concatenate([p["fault_tolerant"] for p in parts])
    n = int(r.sum())
    v = 100.0 * float((r & f).sum()) / n if n else float("nan")
    return RunningEstimate("fault tolerant %", v, v, v)


def _warmup(ctx: MapContext) -> None:
    """Compile (or load) the kernels on a worker: one voxel."""
    map_chunk(replace(ctx, chunk_size=1, candidates=ctx.candidates[:1]), 0, chunk_rng(0, 0))


def map_from_chunks(
    ctx: MapContext,
    parts: Sequence[Partial],
    *,
    seconds: float = 0.0,
    timings: dict[str, Any] | None = None,
) -> FaultToleranceMap:
    """The map from the chunks evaluated so far (voxels of missing chunks stay unevaluated)."""
    from fault_tolerant_design.core.measures import failure_sets

    N, n = ctx.grid.n_voxels, len(ctx.joint_names)
    No = max(ctx.n_orientations, 1)
    a: dict[str, Any] = {
        "evaluated": np.zeros(N, dtype=bool), "reachable": np.zeros(N, dtype=bool),
        "K": np.full(N, np.nan), "fault_tolerant": np.zeros(N, dtype=bool),
        "worst_set": np.full(N, -1, dtype=np.int16), "witness": np.full((N, n), np.nan),
        "reach_index": np.zeros(N), "ft_index": np.zeros(N),
        "quaternions": np.full((N, No, 4), np.nan), "pose_reached": np.zeros((N, No), dtype=bool),
        "pose_K": np.full((N, No), -1.0),
    }  # fmt: skip
    for p in parts:
        idx = np.asarray(p["index"], dtype=np.intp)
        a["evaluated"][idx] = True
        for k in a:
            if k != "evaluated":
                a[k][idx] = p[k]
    done = len(parts) == ctx.n_chunks
    return FaultToleranceMap(
        robot=ctx.robot_name, tool_frame=ctx.tool_frame, task=ctx.task,
        joint_names=ctx.joint_names, lower=ctx.lower, upper=ctx.upper, grid=ctx.grid,
        R_max=ctx.R_max, k_threshold=ctx.k_threshold, failures=ctx.failures,
        failure_sets=np.asarray(failure_sets(n, ctx.failures), dtype=np.intp),
        n_orientations=ctx.n_orientations, seed=ctx.seed, version=code_version(),
        method=ctx.method, complete=done, seconds=seconds, timings=dict(timings or {}), **a,
    )  # fmt: skip


def iter_map(
    ctx: MapContext,
    *,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[FaultToleranceMap]:
    """Run the chunks and yield the map of chunks ``0 .. k`` whenever that prefix grows.

    Raises:
        InvalidArgumentError: A checkpoint that cannot be resumed; an unreachable scheduler.
        InputFileError: If a checkpoint cannot be written or read.
    """
    t0 = time.perf_counter()
    for parts, ev in iter_prefixes(map_job(ctx), execution, progress=monitor):
        yield map_from_chunks(
            ctx, parts, seconds=time.perf_counter() - t0, timings=ev.timings.to_dict()
        )


def fault_tolerance_map(
    robot: Any,
    *,
    execution: ExecutionConfig | None = None,
    monitor: Callable[[ProgressUpdate], None] | None = None,
    **options: Any,
) -> FaultToleranceMap:
    """The fault-tolerance map of ``robot`` (:func:`prepare_map`'s keywords in ``options``).

    Example:
        ``m = fault_tolerance_map("panda", task="full", resolution=0.2, n_orientations=4)``;
        ``m.totals().fault_tolerant_fraction``, ``m.to_hdf5("panda.h5")``.

    Raises:
        InvalidArgumentError: See :func:`prepare_map` and :func:`iter_map`.
        ModelError: See :func:`prepare_map`.
        UnknownNameError: See :func:`prepare_map`.
        InputFileError: See :func:`prepare_map` and :func:`iter_map`.
    """
    ctx = prepare_map(robot, **options)
    last: FaultToleranceMap | None = None
    for last in iter_map(ctx, execution=execution, monitor=monitor):  # noqa: B007
        pass
    if last is None:  # pragma: no cover (a job has at least one chunk)
        raise InvalidArgumentError("the map has no chunks", ctx.n_chunks)
    return last
