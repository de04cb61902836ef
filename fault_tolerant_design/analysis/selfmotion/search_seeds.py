"""Seeds of the manifold search from a random configuration cloud (step 1 of
:mod:`~fault_tolerant_design.analysis.selfmotion.search`).

:func:`seed_cloud` draws and indexes a cloud of configurations and their task points;
:func:`seed_configurations` picks each target's nearest cloud members alternating with seeded
random restarts and drives them onto the target with
:func:`~fault_tolerant_design.analysis.selfmotion.ik.project`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics, task_limits
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import integer

__all__ = [
    "SeedCloud",
    "seed_cloud",
    "seed_configurations",
]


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

    count = integer(count, "cloud size", minimum=2)
    seed_used = resolve_seed(seed)
    Q = task.random_angles(count, seed_used)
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
    joint limits (:func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`; the IK clamps).

    Half of the ``options.max_seeds`` seeds are the cloud configurations nearest the target in
    task space (those within ``radius_factor * spacing`` count as *in the ball*); the other half
    are restarts: cloud members drawn at random for each point (from
    ``SeedSequence([cloud.seed, point_id])``, so a point's seeds do not depend on the chunk it is
    evaluated in). Nearest neighbours alone are biased: the cloud is densest in task space
    where the arm is near-singular, i.e. on low-``K`` manifolds. The two kinds alternate.
    With ``options.restarts`` off every seed is a nearest one (the reference's seeding).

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
    k_near = min(-(-options.max_seeds // 2) if options.restarts else options.max_seeds, C)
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
