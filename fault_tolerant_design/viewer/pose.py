"""What the viewer draws of an arm: its joints, tool frame and critical joints at one configuration.

Robots are :class:`~fault_tolerant_design.engine.model.RobotModel` objects (names and URDF paths go
through :func:`~fault_tolerant_design.engine.loading.load_robot`, the one reader of sidecars); frame
placements come from :meth:`RobotModel.configuration
<fault_tolerant_design.engine.model.RobotModel.configuration>` and the task rows of the Jacobian
from :class:`~fault_tolerant_design.engine.kinematics.Kinematics`, so "task" means here what it
means in every analysis.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.engine.forward import Task
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import RobotLike, load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError, ModelError

__all__ = [
    "ArmPose",
    "as_robot",
    "grid_offsets",
    "joint_configuration",
    "parse_highlight",
    "pose_arm",
]


def as_robot(robot: RobotLike) -> RobotModel:
    """The robot model of ``robot`` (names and paths through ``load_robot``).

    Raises:
        InvalidArgumentError: If ``robot`` is neither a ``RobotModel`` nor a name or path.
        UnknownNameError: If a name is not a catalog, URDF or example-robot-data name.
        InputFileError: If a URDF file or its sidecar cannot be read.
        ModelError: If the arm is not a serial revolute chain.
    """
    if isinstance(robot, RobotModel):
        return robot
    if isinstance(robot, (str, os.PathLike)):
        return load_robot(os.fspath(robot))
    raise InvalidArgumentError(
        f"cannot show {robot!r}: give a RobotModel, a robot name or a URDF path", robot
    )


@dataclass(frozen=True)
class ArmPose:
    """One arm at one configuration, with what the scene draws of it.

    Attributes:
        robot: The robot.
        q: Pinocchio configuration, shape ``(nq,)`` [rad].
        joint_origins: World positions of the joints (base at the world origin), ``(n, 3)`` [m].
        joint_axes: Unit joint axes in the world frame, ``(n, 3)``.
        tool_transform: Tool frame to base (world) homogeneous transform, ``(4, 4)`` [m].
        reach: Sum of the distances base -> joint 1 -> ... -> joint n -> tool point [m] (a bound
            on the distance of any point of the chain from the base, at any configuration).
        radius: Largest distance of a joint origin or the tool point from the base at ``q`` [m].
        task: The task of ``K`` (the rows of the Jacobian, as in
            :class:`~fault_tolerant_design.engine.kinematics.Kinematics`).
        K: Fault tolerance for one locked joint at ``q`` (eq 5), ``None`` when the arm is not
            redundant for the task.
        critical: The failure sets attaining ``K`` (1-based joint numbers).
        highlight: The highlighted joints (1-based).
    """

    robot: RobotModel
    q: NDArray[np.float64]
    joint_origins: NDArray[np.float64]
    joint_axes: NDArray[np.float64]
    tool_transform: NDArray[np.float64]
    reach: float
    radius: float
    task: Task
    K: float | None
    critical: tuple[tuple[int, ...], ...]
    highlight: tuple[int, ...] = field(default=())

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.joint_origins.shape[0])


def joint_configuration(robot: RobotModel, q: str | ArrayLike = "design") -> NDArray[np.float64]:
    """A configuration of ``robot``: ``"design"``, ``"zero"`` or joint angles.

    Args:
        robot: The robot.
        q: ``"design"`` (the design pose; else the source's reference posture; else all joint
            angles 0), ``"zero"`` (all joint angles 0), or ``nv`` joint angles [rad].

    Returns:
        Pinocchio configuration, shape ``(nq,)``.

    Raises:
        InvalidArgumentError: If ``q`` is another string, has the wrong length or non-finite values.
    """
    angles: ArrayLike
    if isinstance(q, str):
        if q not in ("design", "zero"):
            raise InvalidArgumentError(
                f"configuration {q!r} is not one of design, zero or a list of joint angles", q
            )
        pose = robot.design_q if robot.design_q is not None else robot.reference_q
        angles = pose if q == "design" and pose is not None else np.zeros(robot.nv)
    else:
        angles = q
    try:
        v = np.asarray(angles, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"configuration {q!r} is not a list of numbers", q) from None
    if v.shape[0] != robot.nv or not np.all(np.isfinite(v)):
        raise InvalidArgumentError(
            f"configuration of {robot.name!r} needs {robot.nv} finite joint values [rad]; "
            f"got {v.shape[0]}: {v.tolist()}",
            q,
        )
    return robot.angles_to_q(v)


def parse_highlight(text: str | None) -> str | tuple[int, ...] | None:
    """Parse a highlight option: ``None``/``""``, ``"critical"`` or ``"1,3"`` (1-based joints).

    Args:
        text: The option text.

    Returns:
        ``None``, ``"critical"`` or a tuple of 1-based joint numbers.

    Raises:
        InvalidArgumentError: If ``text`` is neither ``critical`` nor a list of positive integers.
    """
    if text is None or text.strip() == "":
        return None
    if text.strip() == "critical":
        return "critical"
    try:
        joints = tuple(int(t) for t in text.split(","))
    except ValueError:
        raise InvalidArgumentError(
            f"highlight {text!r} is neither 'critical' nor a comma-separated list of joint "
            "numbers (1-based)",
            text,
        ) from None
    if any(j < 1 for j in joints):
        raise InvalidArgumentError(f"highlight {text!r}: joint numbers start at 1", text)
    return joints


def _highlighted(
    highlight: str | Sequence[int] | None,
    robot: RobotModel,
    task: Task,
    m: int,
    critical: tuple[tuple[int, ...], ...] | None,
) -> tuple[int, ...]:
    """The 1-based joints to highlight; ``critical`` is ``None`` when ``K`` is undefined."""
    if isinstance(highlight, str):
        if highlight != "critical":
            raise InvalidArgumentError(
                f"highlight {highlight!r} is neither 'critical' nor joint numbers", highlight
            )
        if critical is None:
            raise ModelError(
                f"--highlight critical needs a redundant arm: {robot.name!r} has {robot.nv} "
                f"joints for a {m}-row {task} task",
                robot.name,
            )
        return tuple(sorted({j for fs in critical for j in fs}))
    if highlight is None:
        return ()
    hl = tuple(sorted({int(j) for j in highlight}))
    bad = [j for j in hl if not 1 <= j <= robot.nv]
    if bad:
        raise InvalidArgumentError(
            f"highlight joint(s) {bad} out of range: {robot.name!r} has joints 1..{robot.nv}", bad
        )
    return hl


def pose_arm(
    robot: RobotLike,
    q: str | ArrayLike = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task | None = None,
) -> ArmPose:
    """Place an arm at ``q`` and find its critical joints.

    The task Jacobian (base-aligned, at the tool point) has the rows of ``task`` (see
    :class:`~fault_tolerant_design.engine.kinematics.Kinematics`: ``"full"`` all six,
    ``"position"`` x, y, z, ``"planar"`` x, y). ``K`` and the critical sets come from
    :func:`fault_tolerant_design.core.measure_report.measure` with one locked joint.

    Args:
        robot: A ``RobotModel``, a robot name or a URDF path.
        q: See :func:`joint_configuration`.
        highlight: ``None``, ``"critical"`` (the joints of the critical failure sets) or 1-based
            joint numbers.
        task: The task of ``K`` (default: the robot's own, :attr:`RobotModel.task
            <fault_tolerant_design.engine.model.RobotModel.task>`).

    Returns:
        The pose.

    Raises:
        InvalidArgumentError: On a bad ``q``, ``task`` or highlight joint number out of range.
        ModelError: If ``highlight="critical"`` and the arm is not redundant for the task.
        UnknownNameError: See :func:`as_robot`.
        InputFileError: See :func:`as_robot`.
    """
    rob = as_robot(robot)
    kin = Kinematics(rob, task=rob.task if task is None else task)  # type: ignore[arg-type]
    qq = joint_configuration(rob, q)
    cfg = rob.configuration(rob.q_to_angles(qq))
    origins, axes = cfg.joint_frames()
    T_tool = np.asarray(cfg.frame_placement(rob.tool_frame).homogeneous, dtype=float)
    chain = np.vstack([np.zeros((1, 3)), origins, T_tool[None, :3, 3]])
    reach = float(np.sum(np.linalg.norm(np.diff(chain, axis=0), axis=1)))
    radius = float(np.max(np.linalg.norm(chain, axis=1)))
    Jt = cfg.frame_jacobian(rob.tool_frame, "local_world_aligned")[kin.rows]
    K: float | None = None
    critical: tuple[tuple[int, ...], ...] | None = None
    if rob.nv > kin.m:
        rep = measure(Jt, 1)
        K, critical = rep.K, rep.critical
    hl = _highlighted(highlight, rob, kin.task, kin.m, critical)
    return ArmPose(
        robot=rob,
        q=qq,
        joint_origins=origins,
        joint_axes=axes,
        tool_transform=T_tool,
        reach=reach,
        radius=radius,
        task=kin.task,
        K=K,
        critical=critical or (),
        highlight=hl,
    )


def grid_offsets(radii: ArrayLike, *, margin: float = 1.25) -> NDArray[np.float64]:
    """Base positions of arms laid out side by side on a grid in the world ``x``/``y`` plane.

    Up to four arms stand in one row; more fill a ``ceil(sqrt(N))``-column grid, row by row
    (first row at the top, ``+y``). Cells are ``2 * margin * max(radii)`` wide, so arms whose
    points lie within ``radii`` of their base (:attr:`ArmPose.radius`) never overlap.

    Args:
        radii: Radius of each arm about its base, shape ``(N,)`` [m].
        margin: Spacing factor, > 1.

    Returns:
        Offsets, shape ``(N, 3)`` [m], centred on the origin.

    Raises:
        InvalidArgumentError: If ``radii`` is empty or not finite, or ``margin <= 1``.
    """
    r = np.asarray(radii, dtype=float).reshape(-1)
    if r.size == 0 or not np.all(np.isfinite(r)) or not margin > 1:
        raise InvalidArgumentError(f"need finite radii and margin > 1; got {r}, {margin}", r)
    N = r.size
    cols = N if N <= 4 else math.ceil(math.sqrt(N))
    rows = math.ceil(N / cols)
    cell = 2.0 * margin * max(float(r.max()), 0.05)
    idx = np.arange(N)
    x = (idx % cols - (cols - 1) / 2.0) * cell
    y = ((rows - 1) / 2.0 - idx // cols) * cell
    return np.stack([x, y, np.zeros(N)], axis=1)
