"""The one task adapter of the analysis layer: task points, task errors and task Jacobians.

Every manifold, IK and workspace routine of :mod:`fault_tolerant_design.analysis` works on an
object following :class:`TaskKinematics`; :class:`EngineTask` is the adapter over the engine's
:class:`~fault_tolerant_design.engine.kinematics.Kinematics`, and :func:`as_task` builds it from
anything the engine loads. The task kind is the engine's :data:`~fault_tolerant_design.engine.forward.Task`:

* ``"planar"``: task point ``(x, y)`` [m], 2 rows;
* ``"position"``: task point ``(x, y, z)`` [m], 3 rows;
* ``"full"``: task point = tool position [m] followed by the 9 entries of the tool rotation
  (row-major, base frame): 12 coordinates, 6 rows. The task error is the position error
  followed by the rotation vector ``log(R_D R_A^T)`` [rad] in the base frame (the SO(3)
  logarithm, as ``pin.log3``), which matches the base-aligned angular rows of the Jacobian.

Angles in [rad], positions in [m]; Jacobians are base-aligned at the tool point, ``(N, m, n)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, TypeAlias, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.engine.forward import Task
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.design.dh import DHTable
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "EngineTask",
    "Task",
    "TaskKinematics",
    "TaskSource",
    "as_task",
    "rotation_log",
    "task_limits",
]


#: Task-point coordinates per task kind.
_POINT_DIM: dict[str, int] = {"planar": 2, "position": 3, "full": 12}


def rotation_log(R: ArrayLike) -> FloatArray:
    """Rotation vectors ``(N, 3)`` [rad] of rotation matrices ``(N, 3, 3)`` (``pin.log3``, batched).

    Robust near ``pi`` (quaternion route of :class:`scipy.spatial.transform.Rotation`);
    ``tests/test_tasks.py`` checks it against ``pin.log3``.
    """
    from scipy.spatial.transform import Rotation

    A = np.asarray(R, dtype=np.float64).reshape(-1, 3, 3)
    return np.asarray(Rotation.from_matrix(A).as_rotvec(), dtype=np.float64)


@runtime_checkable
class TaskKinematics(Protocol):
    """Batched task kinematics: what the manifold stack needs from an arm.

    Attributes:
        task: The task kind (``"planar"``, ``"position"`` or ``"full"``).
        task_dim: Task rows ``m`` (2, 3 or 6).
        point_dim: Task-point coordinates (2, 3 or 12, see the module docstring).
        dof: Number of joints ``n``.
    """

    task: Task
    task_dim: int
    point_dim: int
    dof: int

    def point(self, Q: FloatArray) -> FloatArray:
        """Task points ``(N, point_dim)`` of configurations ``(N, n)`` [rad]."""
        ...

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Task Jacobian ``(N, m, n)``, base-aligned at the tool point."""
        ...

    def residual(self, Q: FloatArray, targets: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Task error ``(N, m)`` (target minus current; [m], and [rad] for orientation rows)
        and the task Jacobian ``(N, m, n)`` at ``Q``, from one kinematics pass."""
        ...

    def random_angles(self, count: int, seed: int | None = None) -> FloatArray:
        """``count`` random configurations ``(count, n)`` [rad] (uniform within the limits)."""
        ...


class EngineTask:
    """:class:`TaskKinematics` over the engine's batched :class:`Kinematics`.

    Args:
        kinematics: ``Kinematics(robot, task=...)``; its task decides the rows.

    Raises:
        InvalidArgumentError: If ``kinematics`` is not an engine ``Kinematics``.
    """

    def __init__(self, kinematics: Kinematics) -> None:
        if not isinstance(kinematics, Kinematics):
            raise InvalidArgumentError(
                f"EngineTask needs an engine Kinematics; got {type(kinematics).__name__}",
                kinematics,
            )
        self.kinematics = kinematics
        self.task: Task = kinematics.task
        self.task_dim = kinematics.m
        self.point_dim = _POINT_DIM[kinematics.task]
        self.dof = kinematics.n

    def __repr__(self) -> str:
        return f"EngineTask({self.kinematics!r})"

    @property
    def lower(self) -> FloatArray:
        """Lower joint limits ``(n,)`` [rad]."""
        return np.asarray(self.kinematics.robot.lower, dtype=np.float64)

    @property
    def upper(self) -> FloatArray:
        """Upper joint limits ``(n,)`` [rad]."""
        return np.asarray(self.kinematics.robot.upper, dtype=np.float64)

    def point(self, Q: FloatArray) -> FloatArray:
        """Task points ``(N, point_dim)``: position [m] (and the row-major rotation for ``"full"``)."""
        pos, rot = self.kinematics.forward(np.atleast_2d(Q))
        if self.task == "full":
            return np.concatenate([pos, rot.reshape(-1, 9)], axis=1)
        return np.asarray(pos[:, : self.task_dim], dtype=np.float64)

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Task Jacobian ``(N, m, n)``."""
        return np.asarray(self.kinematics.jacobian(np.atleast_2d(Q)), dtype=np.float64)

    def residual(self, Q: FloatArray, targets: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Task error ``(N, m)`` and Jacobian ``(N, m, n)`` (see :class:`TaskKinematics`)."""
        Q = np.atleast_2d(Q)
        X = np.asarray(targets, dtype=np.float64)
        if self.task != "full":
            pos, J = self.kinematics.position_and_jacobian(Q)
            return X - pos[:, : self.task_dim], np.asarray(J)
        pos, rot = self.kinematics.forward(Q)
        J = self.kinematics.jacobian(Q)
        Rd = X[:, 3:].reshape(-1, 3, 3)
        w = rotation_log(Rd @ np.swapaxes(rot, -1, -2))
        return np.concatenate([X[:, :3] - pos, w], axis=1), np.asarray(J)

    def random_angles(self, count: int, seed: int | None = None) -> FloatArray:
        """Uniform random configurations within the robot's limits (``RobotModel.random_angles``)."""
        return self.kinematics.robot.random_angles(count, seed)


def task_limits(task: object) -> tuple[FloatArray, FloatArray] | None:
    """The joint-limit box ``(lower (n,), upper (n,))`` [rad] a task's analyses enforce.

    Read from the task's ``lower`` / ``upper`` (an :class:`EngineTask`: the robot's limits);
    full-turn joints are unbounded (:func:`~fault_tolerant_design.engine.limits.bounded_limits`).

    Returns:
        The box, or ``None`` when no joint is bounded (or the task has no limits).
    """
    from fault_tolerant_design.engine.limits import bounded_limits

    lo, hi = getattr(task, "lower", None), getattr(task, "upper", None)
    if lo is None or hi is None:
        return None
    prismatic = None
    if isinstance(task, EngineTask):
        prismatic = getattr(task.kinematics.robot, "prismatic", None)
    blo, bhi = bounded_limits(lo, hi, prismatic)
    if not (np.any(np.isfinite(blo)) or np.any(np.isfinite(bhi))):
        return None
    return blo, bhi


#: What :func:`as_task` builds a task from: kinematics, a robot, a DH table or a robot name.
TaskSource: TypeAlias = "TaskKinematics | Kinematics | RobotModel | DHTable | str"


def as_task(robot: TaskSource, task: Task | None = None) -> TaskKinematics:
    """The :class:`TaskKinematics` of ``robot``.

    Args:
        robot: A :class:`TaskKinematics` (returned as is); an engine ``Kinematics`` (its task is
            used); a ``RobotModel``; a ``DHTable`` (its joint values are the full DH joint
            variables ``theta + q``, see ``RobotModel.from_dh``); or anything
            :func:`~fault_tolerant_design.engine.loading.load_robot` accepts.
        task: The task kind for a robot that is not yet kinematics (default ``"position"``);
            must match ``robot.task`` when ``robot`` already has one.

    Returns:
        The task kinematics.

    Raises:
        InvalidArgumentError: If ``task`` is unknown or contradicts ``robot``'s task.
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute chain.
    """
    if task is not None and task not in _POINT_DIM:
        raise InvalidArgumentError(f"unknown task {task!r}; valid: {', '.join(_POINT_DIM)}", task)
    if isinstance(robot, Kinematics):
        robot = EngineTask(robot)
    if isinstance(robot, TaskKinematics):
        if task is not None and robot.task != task:
            raise InvalidArgumentError(
                f"task {task!r} requested for kinematics of task {robot.task!r}", task
            )
        return robot
    from fault_tolerant_design.engine.loading import load_robot
    from fault_tolerant_design.engine.model import RobotModel

    kind: Task = "position" if task is None else task
    if isinstance(robot, RobotModel):
        return EngineTask(Kinematics(robot, task=kind))
    if all(hasattr(robot, a) for a in ("alpha", "a", "d", "theta")):
        return EngineTask(Kinematics(RobotModel.from_dh(robot), task=kind))  # type: ignore[arg-type]
    return EngineTask(Kinematics(load_robot(robot), task=kind))  # type: ignore[arg-type]
