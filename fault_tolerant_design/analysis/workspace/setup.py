"""Steps 1-2 of the workspace estimate (Section 6.4.1): the task, the seed cloud and the maximum reach.

:func:`workspace_task` validates a 4-joint positioning arm, :func:`workspace_cloud` draws the
configuration cloud and finds ``R_max`` with :func:`task_max_reach`; :func:`uniform_ball` draws the
Monte Carlo points of step 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.selfmotion.search_seeds import SeedCloud, seed_cloud
from fault_tolerant_design.analysis.selfmotion.task import (
    EngineTask,
    TaskKinematics,
    TaskSource,
    as_task,
    task_limits,
)
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.design.reach import maximize_distance
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.seeds import make_rng, resolve_seed
from fault_tolerant_design.validation import finite_float, integer, positive_count

__all__ = [
    "WorkspaceCloud",
    "ball_points",
    "task_max_reach",
    "uniform_ball",
    "workspace_cloud",
    "workspace_task",
]


def uniform_ball(count: int, radius: float, *, seed: int | None = None) -> FloatArray:
    """``count`` points uniform in the ball of ``radius`` [m] about the origin, ``(count, 3)``.

    Raises:
        InvalidArgumentError: If ``count`` is not a positive integer or ``radius <= 0``.
    """
    count = positive_count(count, "count")
    radius = finite_float(radius, "radius", minimum=0.0, open_minimum=True)
    return ball_points(make_rng(seed), count, radius)


def ball_points(rng: np.random.Generator, count: int, radius: float) -> FloatArray:
    """``count`` points uniform in the ball of ``radius`` [m] about the origin, drawn from ``rng``
    (unchecked: :func:`uniform_ball` is the checked, seeded form), ``(count, 3)``."""
    d = rng.standard_normal((count, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = radius * rng.random(count) ** (1.0 / 3.0)
    return np.asarray(d * r[:, None])


def workspace_task(robot: TaskSource) -> TaskKinematics:
    """The validated positional task of ``robot`` for the workspace estimate.

    Args:
        robot: Anything :func:`~fault_tolerant_design.analysis.selfmotion.task.as_task` accepts.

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


def task_max_reach(
    task: TaskKinematics,
    cloud_q: FloatArray,
    cloud_x: FloatArray,
    *,
    candidates: int = 32,
    iterations: int = 400,
) -> tuple[float, FloatArray]:
    """Maximum reach of one engine task: its farthest cloud points driven to a maximum of ``|p|``.

    (:func:`~fault_tolerant_design.design.reach.max_reach` is the same for many DH tables at once.)

    The ``candidates`` farthest cloud configurations are refined by the package's one local
    maximiser of the tool distance (:func:`~fault_tolerant_design.design.reach.maximize_distance`,
    a saddle-free Newton iteration on ``|p|^2 / 2`` with the analytic Hessian), fed by the
    engine's full geometric Jacobian at the tool point. Joint limits
    (:func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`): the arm function reports
    distance 0 outside the box, so a step leaving it decreases ``|p|`` and is rejected.

    Args:
        task: A positional engine task (:class:`~fault_tolerant_design.analysis.selfmotion.task.EngineTask`).
        cloud_q: Cloud configurations ``(M, n)`` [rad].
        cloud_x: Their positions ``(M, 3)`` [m].
        candidates: How many of the farthest cloud points to refine.
        iterations: Iteration limit of the refinement.

    Returns:
        ``(R_max [m], q_at_R_max (n,) [rad])``.

    Raises:
        InvalidArgumentError: If ``task`` is not an engine task.
    """
    candidates = positive_count(candidates, "candidates")
    iterations = integer(iterations, "iterations", minimum=0)
    if not isinstance(task, EngineTask):
        raise InvalidArgumentError(
            f"task_max_reach needs an engine task (analysis.selfmotion.task.as_task); got {type(task).__name__}",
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
        R_max: Maximum reach [m] (:func:`task_max_reach`).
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
    robot: TaskSource, *, n_cloud: int = 200_000, seed: int | None = None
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
    n_cloud = positive_count(n_cloud, "n_cloud")
    seed_used = resolve_seed(seed)
    task = workspace_task(robot)
    sc = seed_cloud(task, max(2, n_cloud), seed=seed_used)
    R_max, _ = task_max_reach(task, sc.configurations, sc.points)
    return WorkspaceCloud(task, sc, R_max, seed_used)
