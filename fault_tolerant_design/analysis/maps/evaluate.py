"""What a map evaluates at a batch of voxel centres: one chunk of the map (pure).

The per-point evaluations are the package's existing ones, called on voxel centres:

* **position task, 4 joints** (a 1-D null space): the converged search over every self-motion
  manifold of :func:`~fault_tolerant_design.analysis.workspace.chunks.evaluate_points` (the
  ``W_K`` estimate's, Section 6.4), seeded per voxel by its flat index;
* **full task, 7 joints**: :func:`~fault_tolerant_design.analysis.volumes.chunks.evaluate_positions`
  of the 6-D volumes (Section 7.3.4): ``N_o`` orientations per voxel drawn uniformly (eqs
  105-106) from the chunk's generator, each searched over all its self-motion manifolds, plus
  the 4-D fiber search at the centre (eq 110);
* **position task, 5 or more joints** (a null space of 2 or more dimensions, e.g. the Panda's
  4-D fiber): the multi-start ascent of ``K`` inside the null space of the position Jacobian of
  :func:`~fault_tolerant_design.analysis.volumes.fiber.fiber_search` (eq 110's search, here on
  the ``3 x n`` Jacobian), seeded by the largest-``K`` configurations of a fiber cloud near the
  centre; one locked joint;
* **no redundancy** (3 joints for the position task, 6 for the full pose, e.g. UR5): ``K = 0``
  by structure (a locked joint leaves fewer columns than task rows); only reachability is
  evaluated, by damped-least-squares IK from the nearest configurations of a random cloud.

Per voxel the worst joint is the failure set whose ``sigma_m`` is ``K`` at the witness
configuration (``-1`` where every set gives the same value).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.maps.grid import VoxelGrid
from fault_tolerant_design.analysis.workspace.result import meets_threshold
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError, ModelError

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
    from fault_tolerant_design.analysis.volumes.chunks import VolumeContext
    from fault_tolerant_design.analysis.volumes.fiber import FiberCloud
    from fault_tolerant_design.analysis.workspace.setup import WorkspaceCloud
    from fault_tolerant_design.engine.kinematics import Kinematics

__all__ = ["MAP_METHODS", "MapContext", "check_failures", "map_chunk", "map_method", "worst_sets"]

#: How ``K`` is maximised at a voxel, by task and number of joints (see the module docstring);
#: the position task of an arm with more than 4 joints uses ``"fiber"``.
MAP_METHODS: dict[tuple[str, int], str] = {
    ("position", 4): "manifolds",
    ("position", 3): "no-redundancy",
    ("full", 7): "volumes",
    ("full", 6): "no-redundancy",
}
_FIBER_MIN_JOINTS = 5
_ROWS = {"position": 3, "full": 6}
_IK_STARTS = 16
_IK_TOL = 1e-6  # [m] and [rad]: reached below this error (as the volume estimate)


def map_method(name: str, n_joints: int, task: str) -> str:
    """The evaluation used for an arm of ``n_joints`` and ``task`` (:data:`MAP_METHODS`).

    Raises:
        InvalidArgumentError: If ``task`` is not ``"position"`` or ``"full"``.
        ModelError: If the arm has fewer joints than the task has rows, or a number of joints
            no evaluation supports (naming the supported ones).
    """
    if task not in _ROWS:
        raise InvalidArgumentError(f"unknown task {task!r}; valid: position, full", task)
    m = _ROWS[task]
    if n_joints < m:
        raise ModelError(
            f"{name} has {n_joints} joints, fewer than the {m} rows of the {task} task; "
            + ("use --task position" if task == "full" and n_joints >= 3 else "no map")
            , n_joints,
        )  # fmt: skip
    if task == "position" and n_joints >= _FIBER_MIN_JOINTS:
        return "fiber"
    if (task, n_joints) not in MAP_METHODS:
        ok = sorted(n for t, n in MAP_METHODS if t == task)
        raise ModelError(
            f"{name} has {n_joints} joints: a {task}-task map supports {' or '.join(map(str, ok))} "
            "joints (the manifold search needs a 1-D null space; the position task also any arm "
            f"of {_FIBER_MIN_JOINTS} or more)",
            n_joints,
        )
    return MAP_METHODS[(task, n_joints)]


def check_failures(failures: object, n_joints: int, task: str) -> int:
    """``failures`` as an int within the redundancy ``n - m`` (``1`` is always accepted).

    Raises:
        InvalidArgumentError: If it is not an integer ``>= 1`` or exceeds the redundancy.
    """
    if isinstance(failures, bool) or not isinstance(failures, (int, np.integer)) or failures < 1:
        raise InvalidArgumentError(f"failures must be an integer >= 1; got {failures!r}", failures)
    r = n_joints - _ROWS.get(task, 3)
    if failures > max(r, 1):
        raise InvalidArgumentError(
            f"--failures {failures} exceeds the redundancy of a {n_joints}-joint arm for the "
            f"{task} task ({n_joints} - {_ROWS.get(task, 3)} = {r}): with more locked joints than "
            "redundant ones K is 0 everywhere; use --failures 1",
            failures,
        )
    return int(failures)


@dataclass(frozen=True)
class MapContext:
    """Everything a chunk of the map reads (picklable; fixed by the seed).

    Attributes:
        robot_name: Name of the arm.
        tool_frame: The tool frame.
        task: ``"position"`` or ``"full"``.
        method: :data:`MAP_METHODS` value.
        grid: The voxel grid.
        candidates: Flat indices of the voxels evaluated (centre within ``R_max``) ``(V,)``.
        chunk_size: Voxels per chunk.
        k_threshold: ``G``.
        failures: ``k``.
        n_orientations: ``N_o`` (full task).
        effort: Search effort multiplier.
        seed: The seed.
        R_max: Maximum reach [m].
        joint_names: Joint names ``(n,)``.
        lower: Joint lower limits ``(n,)`` [rad].
        upper: Joint upper limits ``(n,)`` [rad].
        objective_task: The task whose failure sets name the worst joint.
        full_kinematics: Engine kinematics of the full pose (witness orientations).
        cloud: The position task's seed cloud (``"manifolds"``).
        volume: The volume estimate's context (``"volumes"``).
        fiber: A random cloud for IK seeds (``"no-redundancy"``) or the fiber search's cloud
            of the position task (``"fiber"``).
        fiber_starts: Fiber-search seeds per voxel (``"fiber"``).
    """

    robot_name: str
    tool_frame: str
    task: str
    method: str
    grid: VoxelGrid = field(repr=False)
    candidates: NDArray[np.intp] = field(repr=False)
    chunk_size: int
    k_threshold: float
    failures: int
    n_orientations: int
    effort: int
    seed: int
    R_max: float
    joint_names: tuple[str, ...]
    lower: FloatArray = field(repr=False)
    upper: FloatArray = field(repr=False)
    objective_task: TaskKinematics = field(repr=False)
    full_kinematics: Kinematics = field(repr=False)
    cloud: WorkspaceCloud | None = field(default=None, repr=False)
    volume: VolumeContext | None = field(default=None, repr=False)
    fiber: FiberCloud | None = field(default=None, repr=False)
    fiber_starts: int = 0

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return max(1, -(-len(self.candidates) // self.chunk_size))

    @property
    def units(self) -> tuple[int, ...]:
        """Voxels of each chunk."""
        V, s = len(self.candidates), self.chunk_size
        return tuple(min(s, V - lo) for lo in range(0, V, s)) or (0,)


def worst_sets(
    task: TaskKinematics, Q: FloatArray, failures: int = 1
) -> tuple[FloatArray, NDArray[np.int16]]:
    """``K`` and the failure set (index into ``failure_sets(n, k)``) that sets it at ``Q``.

    Rows of ``Q`` with NaN give ``K = nan`` and set ``-1``; so do rows where every set gives the
    same ``sigma_m`` (to ``1e-12``): no single lock is the worst.
    """
    from fault_tolerant_design.analysis.selfmotion.objective import failure_objective

    P = Q.shape[0]
    K = np.full(P, np.nan)
    w = np.full(P, -1, dtype=np.int16)
    ok = np.flatnonzero(np.all(np.isfinite(Q), axis=1))
    if ok.size == 0:
        return K, w
    obj = failure_objective(task, failures)
    s = np.asarray(obj.sigma(Q[ok], task.jacobian(Q[ok])))[:, obj.keep]
    j = np.argmin(s, axis=1)
    K[ok] = s[np.arange(ok.size), j]
    distinct = (s.max(axis=1) - s.min(axis=1)) > 1e-12
    w[ok[distinct]] = np.asarray(obj.keep)[j[distinct]].astype(np.int16)
    return K, w


def _quaternions_of(kin: Kinematics, Q: FloatArray) -> FloatArray:
    """Tool orientations ``(P, 4)`` (scalar first) at ``Q``; NaN rows stay NaN."""
    from scipy.spatial.transform import Rotation

    out = np.full((Q.shape[0], 4), np.nan)
    ok = np.flatnonzero(np.all(np.isfinite(Q), axis=1))
    if ok.size:
        _, R = kin.forward(Q[ok])
        xyzw = Rotation.from_matrix(np.asarray(R).reshape(-1, 3, 3)).as_quat()
        out[ok] = np.column_stack([xyzw[:, 3], xyzw[:, :3]])
    return out


T = TypeVar("T")


def _need(value: T | None, what: str) -> T:
    """``value``, which :func:`~fault_tolerant_design.analysis.maps.run.prepare_map` set for
    the context's method."""
    if value is None:
        raise InvalidArgumentError(f"the map context has no {what} for its method", what)
    return value


def _manifolds(ctx: MapContext, idx: NDArray[np.intp], X: FloatArray) -> dict[str, Any]:
    from fault_tolerant_design.analysis.workspace.chunks import evaluate_points

    s = evaluate_points(
        _need(ctx.cloud, "cloud"), X, threshold=ctx.k_threshold, effort=ctx.effort, point_ids=idx
    )
    reach = np.asarray(s.reachable, dtype=bool)
    q = np.where(reach[:, None], s.q_max, np.nan)
    K = np.where(reach, s.K_max, np.nan)
    ft = reach & meets_threshold(K, ctx.k_threshold)
    return {"reachable": reach, "K": K, "fault_tolerant": ft, "witness": q,
            "quaternions": _quaternions_of(ctx.full_kinematics, q)[:, None, :],
            "pose_reached": reach[:, None], "pose_K": np.where(reach, K, -1.0)[:, None]}  # fmt: skip


def _volumes(ctx: MapContext, X: FloatArray, rng: np.random.Generator) -> dict[str, Any]:
    from fault_tolerant_design.analysis.volumes.chunks import evaluate_positions
    from fault_tolerant_design.analysis.volumes.orientations import uniform_quaternions

    v = _need(ctx.volume, "volume")
    P, No = X.shape[0], ctx.n_orientations
    quat = uniform_quaternions(rng, P * No).reshape(P, No, 4)
    ev = evaluate_positions(v, X, quat)
    reach = np.asarray(ev.position_reached, dtype=bool)
    pose_ft = v.passes(ev.pose_K) & ev.pose_reached
    ft = reach & (v.passes(ev.position_K) | pose_ft.any(axis=1))
    q = np.full((P, len(ctx.joint_names)), np.nan) if ev.position_q is None else ev.position_q
    q = np.where((reach & (ev.position_K >= 0))[:, None], q, np.nan)
    K = np.where(reach & (ev.position_K >= 0), ev.position_K, np.nan)
    return {"reachable": reach, "K": K, "fault_tolerant": ft, "witness": q,
        "quaternions": quat, "pose_reached": ev.pose_reached, "pose_K": ev.pose_K,
        "ft_index": 100.0 * pose_ft.mean(axis=1)}  # fmt: skip


def _fiber(ctx: MapContext, X: FloatArray) -> dict[str, Any]:
    from fault_tolerant_design.analysis.volumes.fiber import fiber_search, reach_position

    fib = _need(ctx.fiber, "fiber")
    P, n = X.shape[0], len(ctx.joint_names)
    reach = np.asarray(reach_position(fib, X), dtype=bool)
    K, q = np.full(P, np.nan), np.full((P, n), np.nan)
    idx = np.flatnonzero(reach)
    if idx.size:
        k, Q = fiber_search(
            fib,
            X[idx],
            starts=ctx.fiber_starts,
            passes=lambda v: meets_threshold(v, ctx.k_threshold),
        )
        ok = k >= 0
        K[idx[ok]], q[idx[ok]] = k[ok], Q[ok]
    ft = reach & meets_threshold(K, ctx.k_threshold)
    return {"reachable": reach, "K": K, "fault_tolerant": ft, "witness": q,
            "quaternions": _quaternions_of(ctx.full_kinematics, q)[:, None, :],
            "pose_reached": reach[:, None], "pose_K": np.where(reach, np.nan_to_num(K, nan=-1.0),
                                                              -1.0)[:, None]}  # fmt: skip


def _no_redundancy(ctx: MapContext, X: FloatArray, rng: np.random.Generator) -> dict[str, Any]:
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik
    from fault_tolerant_design.analysis.volumes.orientations import (
        quaternion_to_matrix,
        uniform_quaternions,
    )

    fib = _need(ctx.fiber, "fiber")
    P, n = X.shape[0], len(ctx.joint_names)
    No = ctx.n_orientations if ctx.task == "full" else 1
    near = fib.nearest(X, _IK_STARTS)
    S = near.shape[1]
    seeds = fib.q[near].reshape(P * S, n)
    if ctx.task == "full":
        quat = uniform_quaternions(rng, P * No).reshape(P, No, 4)
        R = quaternion_to_matrix(quat.reshape(P * No, 4))
        tgt_x = np.repeat(np.repeat(X, No, axis=0), S, axis=0)
        ik = solve_ik(fib.kinematics, np.tile(seeds.reshape(P, 1, S, n), (1, No, 1, 1)).reshape(-1, n),
                      tgt_x, np.repeat(R, S, axis=0), max_iterations=100, tolerance=_IK_TOL)  # fmt: skip
        ok = np.asarray(ik.converged, dtype=bool).reshape(P, No, S)
        pose_reached = np.asarray(ok.any(axis=2), dtype=bool)
        qs = ik.q.reshape(P, No, S, n)
    else:
        ik = solve_ik(fib.position_kinematics, seeds, np.repeat(X, S, axis=0),
                      max_iterations=100, tolerance=_IK_TOL)  # fmt: skip
        ok = np.asarray(ik.converged, dtype=bool).reshape(P, 1, S)
        pose_reached = np.asarray(ok.any(axis=2), dtype=bool)
        qs = ik.q.reshape(P, 1, S, n)
    reach = np.asarray(pose_reached.any(axis=1), dtype=bool)
    flat = ok.reshape(P, No * S)
    first = np.argmax(flat, axis=1)
    q = np.where(reach[:, None], qs.reshape(P, No * S, n)[np.arange(P), first], np.nan)
    if ctx.task != "full":
        quat = _quaternions_of(ctx.full_kinematics, q)[:, None, :]
    K = np.where(reach, 0.0, np.nan)
    return {"reachable": reach, "K": K, "fault_tolerant": np.zeros(P, dtype=bool),
            "witness": q, "quaternions": quat, "pose_reached": pose_reached,
            "pose_K": np.where(pose_reached, 0.0, -1.0)}  # fmt: skip


def map_chunk(ctx: MapContext, index: int, rng: np.random.Generator) -> dict[str, Any]:
    """Evaluate chunk ``index`` of the candidate voxels (a pure function of its arguments).

    Args:
        ctx: The context (:func:`~fault_tolerant_design.analysis.maps.run.prepare_map`).
        index: Chunk index in ``[0, ctx.n_chunks)``.
        rng: The chunk's generator (``execution.job.chunk_rng(ctx.seed, index)``): the sampled
            orientations of the full task.

    Returns:
        Per-voxel arrays of the chunk: ``index`` (flat voxel indices), ``reachable``, ``K``,
        ``fault_tolerant``, ``worst_set``, ``witness`` ``(P, n)``, ``reach_index``,
        ``ft_index`` [%], ``quaternions`` ``(P, N_o, 4)``, ``pose_reached``, ``pose_K``.

    Raises:
        InvalidArgumentError: If ``index`` is out of range.
    """
    if not 0 <= index < ctx.n_chunks:
        raise InvalidArgumentError(
            f"chunk index must be in [0, {ctx.n_chunks}); got {index!r}", index
        )
    idx = ctx.candidates[index * ctx.chunk_size : (index + 1) * ctx.chunk_size]
    X = ctx.grid.centres(idx)
    if ctx.method == "manifolds":
        out = _manifolds(ctx, idx, X)
    elif ctx.method == "volumes":
        out = _volumes(ctx, X, rng)
    elif ctx.method == "fiber":
        out = _fiber(ctx, X)
    else:
        out = _no_redundancy(ctx, X, rng)
    _, worst = worst_sets(ctx.objective_task, out["witness"], ctx.failures)
    if ctx.method == "no-redundancy":
        worst[:] = -1
    out["worst_set"] = np.where(out["reachable"], worst, -1).astype(np.int16)
    out["reach_index"] = 100.0 * np.asarray(out["pose_reached"], dtype=float).mean(axis=1)
    out.setdefault("ft_index", 100.0 * np.asarray(out["fault_tolerant"], dtype=float))
    return {"index": np.asarray(idx, dtype=np.int64), **{k: np.asarray(v) for k, v in out.items()}}
