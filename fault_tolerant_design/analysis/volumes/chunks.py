"""One batch of the 6-D volume estimate: reachability and best ``K`` at positions x orientations.

:func:`evaluate_positions` sends every pose to the manifold stack's converged search over all
self-motion manifolds (:func:`max_k_search`, early stop at the threshold), tries unreached
positions by position-only IK and explores the 4-D set of configurations at a position with the
fiber search (:mod:`~fault_tolerant_design.analysis.volumes.fiber`); the ``"gradient"`` and
``"pseudoinverse"`` techniques of Table 12 start IK from the design configuration instead
(eq 115).

The context every chunk reads is :class:`VolumeContext`, built by
:func:`~fault_tolerant_design.analysis.volumes.setup.prepare_volumes`; the techniques of Table 12
are :data:`TECHNIQUES`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.volumes.fiber import FiberCloud, fiber_search, reach_position
from fault_tolerant_design.analysis.volumes.orientations import (
    quaternion_to_matrix,
)
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.selfmotion.search_seeds import SeedCloud
    from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
    from fault_tolerant_design.engine.kinematics import Kinematics

__all__ = [
    "TECHNIQUES",
    "PointEvaluation",
    "VolumeContext",
    "VolumeSearch",
    "evaluate_positions",
    "max_k_search",
]


_IK_TOL = 1e-6  # [m] and [rad]: a pose or position counts as reached below this error
TECHNIQUES: tuple[str, ...] = ("manifolds", "gradient", "pseudoinverse")
#: ``search(ctx, positions, rotations, threshold) -> (reached, K, q)``, as :func:`max_k_search`.
VolumeSearch: TypeAlias = Callable[
    ["VolumeContext", FloatArray, FloatArray, float | None],
    tuple[NDArray[np.bool_], FloatArray, FloatArray],
]


@dataclass(frozen=True)
class VolumeContext:
    """Everything a chunk reads: the arm, its configuration cloud, ``R_max`` and the settings.

    Attributes:
        robot_name: Name of the arm.
        kinematics: Engine ``Kinematics`` of the full 6-D task.
        position_kinematics: Engine ``Kinematics`` of the position task.
        task: The manifold stack's full-pose task (``analysis.selfmotion.task.as_task(robot, "full")``).
        cloud: The manifold stack's seed cloud of that task (``manifold_seeds.seed_cloud``).
        fiber: The :class:`~fault_tolerant_design.analysis.volumes.fiber.FiberCloud` of the 4-D
            search (``fiber_cloud x effort`` configurations).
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
        search: The :data:`VolumeSearch` of every pose (:func:`max_k_search` by default).
    """

    robot_name: str
    kinematics: Kinematics = field(repr=False)
    position_kinematics: Kinematics = field(repr=False)
    task: TaskKinematics = field(repr=False)
    cloud: SeedCloud = field(repr=False)
    fiber: FiberCloud = field(repr=False)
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
    search: VolumeSearch = field(repr=False)

    @property
    def measure(self) -> LocalMeasure | MeasureFunction:
        """The local measure thresholded (``"k"`` by default; Section 8.2's pluggable measure:
        ``"relative-manipulability"`` or a callable on Jacobian stacks); the fiber cloud's."""
        return self.fiber.measure

    @property
    def fiber_seeds(self) -> int:
        """Seeds per position of the 4-D fiber search: ``fiber_starts x effort``."""
        return self.fiber_starts * self.effort

    def passes(self, K: FloatArray) -> NDArray[np.bool_]:
        """Whether ``K`` meets the threshold (``K >= G``, or ``K > 0`` for ``G = 0``)."""
        K = np.nan_to_num(np.asarray(K, dtype=np.float64), nan=-1.0)
        if self.k_threshold <= 0.0:
            return np.asarray(K > 1e-9)
        return np.asarray(K >= self.k_threshold)


def max_k_search(
    ctx: VolumeContext,
    positions: FloatArray,
    rotations: FloatArray,
    threshold: float | None,
) -> tuple[NDArray[np.bool_], FloatArray, FloatArray]:
    """Best ``K`` over all self-motion manifolds at each pose: ``(reached, K, q)``.

    The one switch point to the manifold stack:
    :func:`fault_tolerant_design.analysis.selfmotion.search.max_k_on_manifolds` on the full-pose
    task with the context's seed cloud and effort (early stop at ``threshold``, footnote 5).

    Args:
        ctx: The context.
        positions: ``(P, 3)`` [m].
        rotations: ``(P, 3, 3)`` base-frame tool orientations.
        threshold: Early-stop threshold (``None``: search every manifold).

    Returns:
        ``reached (P,)``, ``K (P,)`` (``-1`` where unreachable), ``q (P, 7)`` [rad].
    """
    from fault_tolerant_design.analysis.selfmotion.search import max_k_on_manifolds
    from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions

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
    from fault_tolerant_design.analysis.selfmotion.ascent import ascend_in_nullspace
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik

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
        position_q: ``(P, n)`` [rad] a configuration at the position with ``position_K`` (its
            witness; NaN where the position was not reached or the technique keeps none).
    """

    positions: FloatArray
    quaternions: FloatArray
    pose_reached: NDArray[np.bool_]
    pose_K: FloatArray
    position_reached: NDArray[np.bool_]
    position_K: FloatArray
    position_q: FloatArray | None = None


def _position_pass(
    ctx: VolumeContext,
    X: FloatArray,
    have: NDArray[np.bool_],
    Kpose: FloatArray,
    qpose: FloatArray,
) -> tuple[NDArray[np.bool_], FloatArray, FloatArray]:
    """Position-only reachability and the 4-D fiber search (manifolds technique).

    A position none of whose sampled poses was reached is tried by position IK from its nearest
    fiber-cloud configurations; a reached position that has not yet passed the threshold goes to
    :func:`~fault_tolerant_design.analysis.volumes.fiber.fiber_search`. Returns ``(reached, K,
    q)``, ``q`` the witness of ``K`` (``qpose``, the best pose's, unless the fiber beat it).
    """
    reached = have.copy()
    miss = np.flatnonzero(~have)
    if miss.size:
        reached[miss] = reach_position(ctx.fiber, X[miss])
    Kpos = np.where(have, Kpose, -1.0)
    qpos = np.where(have[:, None], qpose, np.nan)
    todo = np.flatnonzero(reached & ~ctx.passes(Kpos))
    if todo.size:
        K, Q = fiber_search(ctx.fiber, X[todo], starts=ctx.fiber_seeds, passes=ctx.passes)
        up = K > Kpos[todo]
        Kpos[todo[up]], qpos[todo[up]] = K[up], Q[up]
    return reached, Kpos, qpos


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
        reached, K, Q = ctx.search(ctx, X, R, thr)
        K = np.where(reached, K, -1.0)
        pr, pk = reached.reshape(P, No), K.reshape(P, No)
        have = np.asarray(pr.any(axis=1))
        j = np.argmax(pk, axis=1)
        best = pk[np.arange(P), j]
        qbest = np.asarray(Q).reshape(P, No, -1)[np.arange(P), j]
        preach, pK, pq = _position_pass(ctx, positions, have, best, qbest)
        return PointEvaluation(positions, quaternions, pr, pk, preach, pK, pq)
    else:
        reached, K = _local_technique(ctx, X, R)
        pr, pk = reached.reshape(P, No), np.where(reached, K, -1.0).reshape(P, No)
        preach, pK = _local_technique(ctx, positions, None)
        preach = preach | pr.any(axis=1)
    return PointEvaluation(positions, quaternions, pr, pk, preach, pK)
