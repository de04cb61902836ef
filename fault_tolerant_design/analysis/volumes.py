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
implementation (:func:`fault_tolerant_design.analysis.workspace_cloud.max_reach`).

Algorithms. **B** draws ``N_p`` positions and ``N_o`` orientations at each (uniform half
3-sphere, eqs 105-106); **A** is the same estimator with one orientation per position (direct
6-D sampling, eqs 107-110). Per position ``i`` the estimator uses the indicators ``r_i`` (reached)
and ``t_i`` (fault tolerant position) and the fractions ``o_i = N_oi / N_o`` and ``f_i =
N_FToi / N_o``; every volume is ``V_ball`` (times ``pi^2`` for 6-D) times the sample mean, with
the standard error of that mean (a cluster sample for B) and a normal 95 % interval.

How a point is evaluated (:func:`evaluate_positions`): every pose goes to the manifold stack's
converged search over all self-motion manifolds (:func:`_max_k_search`, seeded from its cloud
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
:class:`VolumeResult` (re-exported here); :func:`volumes_job` hands the chunks to the execution
layer (:mod:`fault_tolerant_design.analysis.execution`: in-process, on Dask, checkpointed, the
same result everywhere) and :func:`iter_volumes` yields the running estimate (and stops at a
target interval, checked on the chunks ``0 .. k`` in order wherever they ran).
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.chunked_job import chunk_rng
from fault_tolerant_design.analysis.execution import (
    ChunkedJob,
    ExecutionConfig,
    ProgressUpdate,
    RunningEstimate,
    iter_chunks,
)
from fault_tolerant_design.analysis.fiber_search import FiberCloud, fiber_search, reach_position
from fault_tolerant_design.analysis.orientations import (
    quaternion_to_matrix,
    uniform_quaternions,
)
from fault_tolerant_design.analysis.volume_estimate import (
    VOLUME_KEYS,
    VolumeResult,
    combine_chunks,
    measure_name,
    result_from,
)
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction, check_measure
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.seeds import DEFAULT_SEED, make_rng
from fault_tolerant_design.validation import integer

__all__ = [
    "VOLUME_KEYS",
    "PointEvaluation",
    "VolumeContext",
    "VolumeResult",
    "chunk_rng",
    "combine_chunks",
    "evaluate_positions",
    "iter_volumes",
    "prepare_volumes",
    "result_from",
    "volume_chunk",
    "volumes_job",
]

FloatArray = NDArray[np.float64]
Technique = Literal["manifolds", "gradient", "pseudoinverse"]
TECHNIQUES: tuple[str, ...] = ("manifolds", "gradient", "pseudoinverse")
_IK_TOL = 1e-6  # [m] and [rad]: a pose or position counts as reached below this error


# --------------------------------------------------------------------------- context


@dataclass(frozen=True)
class VolumeContext:
    """Everything a chunk reads: the arm, its configuration cloud, ``R_max`` and the settings.

    Attributes:
        robot_name: Name of the arm.
        kinematics: Engine ``Kinematics`` of the full 6-D task.
        position_kinematics: Engine ``Kinematics`` of the position task.
        task: The manifold stack's full-pose task (``analysis.tasks.as_task(robot, "full")``).
        cloud: The manifold stack's seed cloud of that task (``manifold_search.seed_cloud``).
        fiber: The :class:`~fault_tolerant_design.analysis.fiber_search.FiberCloud` of the 4-D
            search (``fiber_cloud x effort`` configurations).
        measure: The local measure thresholded (``"k"`` by default; Section 8.2's pluggable
            measure: ``"relative-manipulability"`` or a callable on Jacobian stacks).
        effort: Effort multiplier of the manifold search (``SearchOptions.effort``).
        R_max: Maximum reach [m].
        radius: Sampling radius ``1.1 R_max`` [m].
        k_threshold: Threshold on ``K``; ``0`` means ``K > 0`` (Appendix F).
        algorithm: ``"A"`` or ``"B"``.
        n_orientations: ``N_o`` per position (1 for Algorithm A).
        chunk_points: Positions per chunk.
        n_starts: Cloud seeds per pose.
        fiber_starts: Seeds per position of the 4-D fiber search (times ``effort``): the
            largest-``K`` members of the ``64 fiber_starts`` nearest fiber-cloud configurations.
        technique: ``"manifolds"``, ``"gradient"`` or ``"pseudoinverse"``.
        design_q: Design configuration ``(7,)`` [rad] (start of the local techniques).
        seed: The run's seed.
        search: ``search(ctx, positions, rotations, threshold) -> (reached, K, q)``.
    """

    robot_name: str
    kinematics: Any = field(repr=False)
    position_kinematics: Any = field(repr=False)
    task: Any = field(repr=False)
    cloud: Any = field(repr=False)
    fiber: FiberCloud = field(repr=False)
    measure: LocalMeasure | MeasureFunction
    effort: int
    R_max: float
    radius: float
    k_threshold: float
    algorithm: str
    n_orientations: int
    chunk_points: int
    n_starts: int
    fiber_starts: int
    technique: str
    design_q: FloatArray = field(repr=False)
    seed: int
    search: Callable[..., tuple[NDArray[np.bool_], FloatArray, FloatArray]] = field(repr=False)

    def passes(self, K: FloatArray) -> NDArray[np.bool_]:
        """Whether ``K`` meets the threshold (``K >= G``, or ``K > 0`` for ``G = 0``)."""
        K = np.nan_to_num(np.asarray(K, dtype=np.float64), nan=-1.0)
        if self.k_threshold <= 0.0:
            return np.asarray(K > 1e-9)
        return np.asarray(K >= self.k_threshold)


def _volume_robot(robot: Any) -> Any:
    """Load ``robot`` and check it is a spatial arm with 7 joints (raises otherwise)."""
    from fault_tolerant_design.engine.loading import load_robot
    from fault_tolerant_design.engine.model import RobotModel

    model = robot if isinstance(robot, RobotModel) else load_robot(robot)
    n = model.nv
    name = getattr(model, "name", str(robot))
    if n < 6:
        raise ModelError(
            f"{name} has {n} joints: 6-D volumes need a spatial arm with 7 joints; use "
            "'ftd workspace' for 4-joint positioning arms and 'ftd planar-analysis' for planar arms",
            n,
        )
    if n == 6:
        raise ModelError(
            f"{name} has 6 joints: K is 0 by structure for the full 6-D task (a locked joint "
            "leaves a 6 x 5 Jacobian), so every fault-tolerant volume is 0; use 'ftd analyze' "
            "for its local measures",
            n,
        )
    if n > 7:
        raise ModelError(f"{name} has {n} joints; 6-D volumes support 7-joint arms", n)
    return model


def prepare_volumes(
    robot: Any,
    *,
    algorithm: str = "B",
    n_orientations: int = 8,
    k_threshold: float = 0.2,
    technique: str = "manifolds",
    n_cloud: int = 200_000,
    n_starts: int = 8,
    effort: int = 1,
    fiber_starts: int = 128,
    fiber_cloud: int = 1_000_000,
    chunk_points: int = 64,
    measure: LocalMeasure | MeasureFunction = "k",
    seed: int | None = None,
    search: Callable[..., tuple[NDArray[np.bool_], FloatArray, FloatArray]] | None = None,
) -> VolumeContext:
    """Build the shared context: load the arm, draw the cloud, find ``R_max``.

    Args:
        robot: Catalog name, URDF path, example-robot-data name or ``RobotModel`` (7 joints).
        algorithm: ``"A"`` (direct 6-D sampling) or ``"B"`` (positions x orientations).
        n_orientations: ``N_o`` per position for Algorithm B (ignored by A).
        k_threshold: Threshold on ``K`` (``0``: ``K > 0``).
        technique: ``"manifolds"``, ``"gradient"`` or ``"pseudoinverse"`` (Table 12).
        n_cloud: Cloud size (seeds and ``R_max``).
        n_starts: Seeds per pose of the local techniques' IK (unused by the manifold search).
        effort: Effort multiplier of the manifold search, the fiber seeds and the fiber cloud
            (doubling it must not move a result).
        fiber_starts: Seeds per position for the 4-D fiber search (times ``effort``); ``0``
            counts a position in ``V_FT3d`` only through its sampled orientations, as the
            reference's Algorithm B does (eq 111; a lower bound that rises with ``N_o``).
        fiber_cloud: Size of the fiber cloud (times ``effort``), drawn with ``seed``; only the
            manifolds technique uses it.
        chunk_points: Positions per chunk.
        measure: The local measure in place of ``K`` (``k_threshold`` then thresholds it): ``"k"``,
            ``"relative-manipulability"`` or a callable ``(B, 6, 7) -> (B,)`` (no gradient: the
            fiber search and the gradient technique evaluate it without ascent).
        seed: Seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`); the cloud
            uses it, chunk ``i`` uses ``analysis.chunked_job.chunk_rng(seed, i)``.
        search: Replacement for :func:`_max_k_search` (same signature).

    Returns:
        The :class:`VolumeContext`.

    Raises:
        InvalidArgumentError: If a setting is out of range.
        ModelError: If the arm does not have 7 joints.
        UnknownNameError: If ``robot`` cannot be resolved.
    """
    from fault_tolerant_design.analysis.manifold_seeds import seed_cloud
    from fault_tolerant_design.analysis.tasks import as_task
    from fault_tolerant_design.analysis.workspace_cloud import max_reach
    from fault_tolerant_design.engine.kinematics import Kinematics

    if algorithm not in ("A", "B"):
        raise InvalidArgumentError(f"unknown algorithm {algorithm!r}; valid: A, B", algorithm)
    if technique not in TECHNIQUES:
        raise InvalidArgumentError(
            f"unknown technique {technique!r}; valid: {', '.join(TECHNIQUES)}", technique
        )
    n_orientations = integer(n_orientations, "the number of orientations", minimum=1)
    n_cloud = integer(n_cloud, "n_cloud", minimum=1)
    n_starts = integer(n_starts, "n_starts", minimum=1)
    effort = integer(effort, "effort", minimum=1)
    fiber_starts = integer(fiber_starts, "fiber_starts", minimum=0)
    fiber_cloud = integer(fiber_cloud, "fiber_cloud", minimum=1)
    chunk_points = integer(chunk_points, "chunk_points", minimum=1)
    measure = check_measure(measure)
    if not (isinstance(k_threshold, (int, float)) and 0.0 <= k_threshold < 1e3):
        raise InvalidArgumentError(f"k_threshold must be >= 0; got {k_threshold!r}", k_threshold)
    model = _volume_robot(robot)
    seed_used = DEFAULT_SEED if seed is None else seed
    make_rng(seed_used)  # validates the seed
    kin = Kinematics(model, task="full")
    kin_p = Kinematics(model, task="position")
    task = as_task(kin)
    cloud = seed_cloud(task, max(n_cloud, 2), seed=int(seed_used))
    cq = np.asarray(cloud.configurations)
    cx = np.asarray(cloud.points)[:, :3]
    R_max, _ = max_reach(as_task(kin_p), cq, cx)
    n_fiber = fiber_cloud * effort if technique == "manifolds" else 2  # only the search uses it
    design = model.design_q if model.design_q is not None else np.zeros(model.nv)
    return VolumeContext(
        robot_name=str(getattr(model, "name", robot)),
        kinematics=kin,
        position_kinematics=kin_p,
        task=task,
        cloud=cloud,
        fiber=FiberCloud.draw(kin, kin_p, n_fiber, int(seed_used), measure),
        measure=measure,
        effort=effort,
        R_max=float(R_max),
        radius=1.1 * float(R_max),
        k_threshold=float(k_threshold),
        algorithm=algorithm,
        n_orientations=1 if algorithm == "A" else n_orientations,
        chunk_points=chunk_points,
        n_starts=n_starts,
        fiber_starts=fiber_starts,
        technique=technique,
        design_q=np.asarray(design, dtype=np.float64),
        seed=int(seed_used),
        search=_max_k_search if search is None else search,
    )


# --------------------------------------------------------------------------- max K searches


def _max_k_search(
    ctx: VolumeContext,
    positions: FloatArray,
    rotations: FloatArray,
    threshold: float | None,
) -> tuple[NDArray[np.bool_], FloatArray, FloatArray]:
    """Best ``K`` over all self-motion manifolds at each pose: ``(reached, K, q)``.

    The one switch point to the manifold stack:
    :func:`fault_tolerant_design.analysis.manifold_search.max_k_on_manifolds` on the full-pose
    task with the context's seed cloud and effort (early stop at ``threshold``, footnote 5).

    Args:
        ctx: The context.
        positions: ``(P, 3)`` [m].
        rotations: ``(P, 3, 3)`` base-frame tool orientations.
        threshold: Early-stop threshold (``None``: search every manifold).

    Returns:
        ``reached (P,)``, ``K (P,)`` (``-1`` where unreachable), ``q (P, 7)`` [rad].
    """
    from fault_tolerant_design.analysis.manifold_search import max_k_on_manifolds
    from fault_tolerant_design.analysis.search_options import SearchOptions

    targets = np.concatenate([positions, rotations.reshape(-1, 9)], axis=1)
    res = max_k_on_manifolds(
        ctx.task,
        targets,
        cloud=ctx.cloud,
        threshold=threshold,
        options=SearchOptions(effort=ctx.effort),
        measure=ctx.measure,
    )
    reached = np.asarray(res.reachable, dtype=bool)
    K = np.where(reached, np.nan_to_num(res.K_max, nan=-1.0), -1.0)
    return reached, K, np.asarray(res.q_max)


def _local_technique(
    ctx: VolumeContext, positions: FloatArray, rotations: FloatArray | None
) -> tuple[NDArray[np.bool_], FloatArray]:
    """IK from the design configuration (+ ascent for "gradient"): ``(reached, K)``."""
    from fault_tolerant_design.analysis.ik import solve_ik
    from fault_tolerant_design.analysis.nullspace_ascent import ascend_in_nullspace

    kin = ctx.kinematics if rotations is not None else ctx.position_kinematics
    Q0 = np.broadcast_to(ctx.design_q, (positions.shape[0], ctx.design_q.size))
    ik = solve_ik(kin, Q0, positions, rotations, max_iterations=200, tolerance=_IK_TOL)
    K = np.full(positions.shape[0], -1.0)
    idx = np.flatnonzero(ik.converged)
    if idx.size == 0:
        return ik.converged, K
    if ctx.technique == "pseudoinverse" or callable(ctx.measure):
        K[idx] = ctx.kinematics.local_measure(ik.q[idx], ctx.measure)
    else:
        K[idx] = ascend_in_nullspace(
            kin, ik.q[idx], ctx.fiber.value_and_gradient, max_iterations=60
        ).best_value
    return ik.converged, K


# --------------------------------------------------------------------------- one batch


@dataclass(frozen=True)
class PointEvaluation:
    """What was found at a batch of positions with ``N_o`` orientations each.

    Attributes:
        positions: ``(P, 3)`` [m].
        quaternions: ``(P, N_o, 4)`` sampled orientations.
        pose_reached: ``(P, N_o)`` pose reachable.
        pose_K: ``(P, N_o)`` best ``K`` found at the pose (``-1`` unreachable).
        position_reached: ``(P,)``.
        position_K: ``(P,)`` best ``K`` found over the 4-D fiber and the sampled poses.
    """

    positions: FloatArray
    quaternions: FloatArray
    pose_reached: NDArray[np.bool_]
    pose_K: FloatArray
    position_reached: NDArray[np.bool_]
    position_K: FloatArray


def _position_pass(
    ctx: VolumeContext,
    X: FloatArray,
    have: NDArray[np.bool_],
    Kpose: FloatArray,
) -> tuple[NDArray[np.bool_], FloatArray]:
    """Position-only reachability and the 4-D fiber search (manifolds technique).

    A position none of whose sampled poses was reached is tried by position IK from its nearest
    fiber-cloud configurations; a reached position that has not yet passed the threshold goes to
    :func:`~fault_tolerant_design.analysis.fiber_search.fiber_search`.
    """
    reached = have.copy()
    miss = np.flatnonzero(~have)
    if miss.size:
        reached[miss] = reach_position(ctx.fiber, X[miss])
    Kpos = np.where(have, Kpose, -1.0)
    todo = np.flatnonzero(reached & ~ctx.passes(Kpos))
    if todo.size:
        K, _ = fiber_search(
            ctx.fiber, X[todo], starts=ctx.fiber_starts * ctx.effort, passes=ctx.passes
        )
        Kpos[todo] = np.maximum(Kpos[todo], K)
    return reached, Kpos


def evaluate_positions(
    ctx: VolumeContext,
    positions: FloatArray,
    quaternions: FloatArray,
) -> PointEvaluation:
    """Evaluate reachability and best ``K`` at positions x orientations (one batch).

    Args:
        ctx: The context.
        positions: ``(P, 3)`` [m].
        quaternions: ``(P, N_o, 4)``.

    Returns:
        The :class:`PointEvaluation`.
    """
    P, No = quaternions.shape[:2]
    X = np.repeat(positions, No, axis=0)
    R = quaternion_to_matrix(quaternions.reshape(P * No, 4))
    if ctx.technique == "manifolds":
        thr = ctx.k_threshold if ctx.k_threshold > 0 else 1e-9
        reached, K, _ = ctx.search(ctx, X, R, thr)
        K = np.where(reached, K, -1.0)
        pr, pk = reached.reshape(P, No), K.reshape(P, No)
        have = np.asarray(pr.any(axis=1))
        best = pk.max(axis=1)
        preach, pK = _position_pass(ctx, positions, have, best)
    else:
        reached, K = _local_technique(ctx, X, R)
        pr, pk = reached.reshape(P, No), np.where(reached, K, -1.0).reshape(P, No)
        preach, pK = _local_technique(ctx, positions, None)
        preach = preach | pr.any(axis=1)
    return PointEvaluation(positions, quaternions, pr, pk, preach, pK)


# --------------------------------------------------------------------------- chunks


def _ball(rng: np.random.Generator, count: int, radius: float) -> FloatArray:
    d = rng.standard_normal((count, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.asarray(d * (radius * rng.random(count) ** (1.0 / 3.0))[:, None])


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
        rng: This chunk's generator (``analysis.chunked_job.chunk_rng(ctx.seed, index)``).

    Returns:
        Summable arrays: ``n`` (positions), ``sum`` and ``sumsq`` of the per-position values
        ``(r, t, o, f)`` (shape ``(4,)``), plus the raw ``positions`` ``(P, 3)`` [m], ``values``
        ``(P, 4)`` for figures.
    """
    P = ctx.chunk_points
    pos = _ball(rng, P, ctx.radius)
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


def volumes_job(ctx: VolumeContext, n_chunks: int) -> ChunkedJob:
    """The estimate as a job of the execution layer: chunk ``i`` is :func:`volume_chunk`.

    Its parameters (recorded in checkpoints) are the settings plus a SHA-256 of the cloud
    configurations and positions (which fixes the arm, the seed and the cloud size).

    Args:
        ctx: From :func:`prepare_volumes`.
        n_chunks: Number of chunks of ``ctx.chunk_points`` positions.

    Returns:
        The :class:`~fault_tolerant_design.analysis.execution.ChunkedJob`.
    """
    h = hashlib.sha256(np.ascontiguousarray(ctx.cloud.configurations).tobytes())
    h.update(np.ascontiguousarray(ctx.cloud.points).tobytes())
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
            "cloud_sha256": h.hexdigest(),
        },
        context=ctx,
        chunk=volume_chunk,
        estimate=lambda parts: _running_v_ft(ctx, parts),
        warmup=_warmup,
    )


def _running_v_ft(ctx: VolumeContext, parts: Sequence[dict[str, Any]]) -> RunningEstimate:
    """Running ``V_FT`` [%] and its 95 % interval over finished chunks (any order)."""
    r = result_from(ctx, combine_chunks(parts))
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

    The chunks run through :func:`~fault_tolerant_design.analysis.execution.iter_chunks`
    (in-process by default; on Dask, checkpointed, resumable); results and the adaptive stop
    are evaluated on the chunks ``0 .. k`` in index order, so they do not depend on where or in
    which order the chunks ran.

    Args:
        ctx: The context.
        points: Fixed number of positions (rounded up to whole chunks).
        target_ci: Stop when every 95 % half-width (percentage points) is ``<= target_ci``
            (after at least ``min_points`` positions).
        max_points: Cap for the adaptive mode.
        min_points: Smallest sample for the adaptive stop.
        execution: Backend and checkpointing (default: in-process).
        monitor: Called after each chunk with a
            :class:`~fault_tolerant_design.analysis.execution.ProgressUpdate` (running
            ``V_FT`` and its 95 % interval).

    Raises:
        InvalidArgumentError: If neither or both of ``points`` / ``target_ci`` are given, or
            either is not positive; a checkpoint that cannot be resumed; an unreachable
            scheduler.
        InputFileError: If a checkpoint cannot be written or read.
    """
    if (points is None) == (target_ci is None):
        raise InvalidArgumentError("give exactly one of points or target_ci", (points, target_ci))
    if points is not None:
        points = integer(points, "points", minimum=1)
    if target_ci is not None and not (
        isinstance(target_ci, (int, float)) and math.isfinite(target_ci) and target_ci > 0
    ):
        raise InvalidArgumentError(f"target_ci must be > 0; got {target_ci!r}", target_ci)
    limit = points if points is not None else max_points
    n_chunks = -(-limit // ctx.chunk_points)
    job = volumes_job(ctx, n_chunks)
    done: dict[int, dict[str, Any]] = {}
    prefix = 0
    t0 = time.perf_counter()
    for ev in iter_chunks(job, execution, progress=monitor):
        done[ev.index] = ev.partial
        while prefix in done:  # every prefix in order: the adaptive stop is where in-process's is
            prefix += 1
            res = result_from(
                ctx,
                combine_chunks([done[i] for i in range(prefix)]),
                seconds=time.perf_counter() - t0,
                complete=prefix == n_chunks,
            )
            res = replace(res, timings=ev.timings.to_dict())
            if target_ci is not None and res.points >= min_points and res.max_ci95_pct <= target_ci:
                yield replace(res, complete=True)
                return  # closing iter_chunks cancels the chunks still running
            yield res
