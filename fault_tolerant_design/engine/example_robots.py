"""Arms of example-robot-data (``RobotModel.from_example_robot_data``): kinematics only.

The Python module ``example_robot_data`` comes from the PyPI package
``example-robot-data-loaders``; the URDF files from ``example-robot-data``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.errors import ModelError, UnknownNameError

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = ["EXAMPLE_ROBOTS", "ExampleRobot", "example_robot"]

#: example-robot-data arms this toolkit knows a default tool frame for (others work too).
EXAMPLE_ROBOTS: dict[str, str] = {
    "kinova": "j2s6s200_end_effector",
    "panda": "panda_hand_tcp",
    "talos_arm": "wrist_left_ft_tool_link",
    "ur10": "tool0",
    "ur3": "tool0",
    "ur5": "tool0",
    "xarm7": "link_eef",
    "z1": "gripperStator",
}


@dataclass(frozen=True)
class ExampleRobot:
    """The full (unreduced) model of an example-robot-data arm and where its files are.

    Attributes:
        model: The Pinocchio model of the whole URDF (named after the loader).
        tool_frame: The tool frame asked for or known for the arm (:data:`EXAMPLE_ROBOTS`),
            ``None`` for the heuristic default.
        reference_q: The SRDF reference posture of the full model ``(nq,)``, or ``None``.
        urdf: The URDF file.
        package_dirs: Where its ``package://`` mesh paths are found.
    """

    model: pin.Model
    tool_frame: str | None
    reference_q: NDArray[np.float64] | None
    urdf: Path
    package_dirs: tuple[str, ...]


def example_robot(name: str, tool_frame: str | None = None) -> ExampleRobot:
    """Load an example-robot-data arm's URDF model (no meshes).

    Args:
        name: Loader name, e.g. ``"panda"``, ``"xarm7"``.
        tool_frame: Tool frame (default: see :data:`EXAMPLE_ROBOTS`, else ``None``).

    Returns:
        The model and its files.

    Raises:
        UnknownNameError: If example-robot-data has no robot ``name``.
        ModelError: If the robot is not a fixed-base URDF arm or its files are missing.
    """
    import pinocchio as pin
    from example_robot_data.robots_loader import ROBOTS
    from example_robot_data.utils import getModelPath

    if name not in ROBOTS:
        raise UnknownNameError(
            f"no example-robot-data robot {name!r}; known arms: {', '.join(EXAMPLE_ROBOTS)}",
            name,
        )
    loader = ROBOTS[name]
    if getattr(loader, "free_flyer", False) or not getattr(loader, "urdf_filename", ""):
        raise ModelError(f"example-robot-data {name!r} is not a fixed-base URDF arm", name)
    sub = os.path.join(loader.path, loader.urdf_subpath, loader.urdf_filename)
    try:
        root = getModelPath(sub)
    except OSError:
        raise ModelError(f"example-robot-data files for {name!r} are missing", name) from None
    urdf = Path(root, sub).resolve()
    model = pin.buildModelFromUrdf(str(urdf))
    model.name = name
    tool = tool_frame or EXAMPLE_ROBOTS.get(name)
    if tool is not None and not model.existFrame(tool):
        tool = None if tool_frame is None else tool
    return ExampleRobot(
        model=model,
        tool_frame=tool,
        reference_q=_reference_posture(
            model,
            os.path.join(
                root, loader.path, loader.srdf_subpath, getattr(loader, "srdf_filename", "")
            ),
            getattr(loader, "ref_posture", None) if getattr(loader, "srdf_filename", "") else None,
        ),
        urdf=urdf,
        # example-robot-data resolves package:// paths from two levels above its model path
        package_dirs=(str(Path(root, "..", "..").resolve()),),
    )


def _reference_posture(
    model: pin.Model, srdf_path: str, posture: str | None
) -> NDArray[np.float64] | None:
    """The SRDF reference posture ``posture`` of the full model, or ``None``."""
    import pinocchio as pin

    if not posture:
        return None
    try:
        pin.loadReferenceConfigurations(model, srdf_path, False)
        return np.array(model.referenceConfigurations[posture])
    except (RuntimeError, KeyError, IndexError):
        return None
