"""``--limits FILE`` and ``--ignore-limits``: the joint-limit options of the analysis commands.

Shared by ``ftd analyze``, ``ftd workspace`` and ``ftd volumes`` (one contract, docs/engine.md). Limits are
read from the URDF by default (:mod:`fault_tolerant_design.engine.limits`); ``--limits`` replaces
named joints' ranges (JSON ``{"joint": [lower, upper]}`` [rad]); ``--ignore-limits`` lets every
bounded joint turn freely, which reproduces the figures computed before limits were enforced.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from fault_tolerant_design.errors import InvalidArgumentError

if TYPE_CHECKING:
    from fault_tolerant_design.engine.model import RobotModel

__all__ = ["add_limit_options", "apply_limit_options", "limits_summary"]


def add_limit_options(p: argparse.ArgumentParser) -> None:
    """Add ``--limits FILE`` and ``--ignore-limits`` to a command's parser."""
    p.add_argument(
        "--limits",
        metavar="FILE",
        default=None,
        help='JSON {"joint name": [lower, upper]} in rad overriding the URDF joint limits',
    )
    p.add_argument(
        "--ignore-limits",
        action="store_true",
        help="let every joint turn freely (the reference's assumption; the figures before limits)",
    )


def apply_limit_options(robot: RobotModel, args: argparse.Namespace) -> RobotModel:
    """The robot with the command line's limit options applied.

    Raises:
        InvalidArgumentError: If both options are given.
        InputFileError: If the limits file is unreadable or malformed.
        UnknownNameError: If it names a joint the robot does not have.
    """
    from fault_tolerant_design.engine.limits import read_limits, with_limits, without_limits

    path = getattr(args, "limits", None)
    ignore = bool(getattr(args, "ignore_limits", False))
    if path is not None and ignore:
        raise InvalidArgumentError("give --limits FILE or --ignore-limits, not both", path)
    if ignore:
        return without_limits(robot)
    if path is not None:
        return with_limits(robot, read_limits(path))
    return robot


def limits_summary(robot: RobotModel) -> dict[str, list[float] | None]:
    """Joint name -> enforced ``[lower, upper]`` [rad], ``None`` for a free (full-turn) joint."""
    from fault_tolerant_design.engine.limits import robot_limits

    lo, hi = robot_limits(robot)
    return {
        name: None if not (abs(a) < float("inf")) else [float(a), float(b)]
        for name, a, b in zip(robot.joint_names, lo, hi, strict=True)
    }
