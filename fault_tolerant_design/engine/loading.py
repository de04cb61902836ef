"""Robots by name: a catalog name, a URDF file (with its sidecar) or XML text, an
example-robot-data name (``ftd COMMAND ROBOT``)."""

from __future__ import annotations

import os
from pathlib import Path

from fault_tolerant_design.design import catalog
from fault_tolerant_design.engine.example_robots import EXAMPLE_ROBOTS
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import UnknownNameError

__all__ = ["RobotLike", "load_robot"]

#: A robot model, or a name / URDF path (or XML text) that :func:`load_robot` accepts.
RobotLike = str | os.PathLike[str] | RobotModel


def load_robot(spec: RobotLike, tool_frame: str | None = None) -> RobotModel:
    """A robot from a catalog name, a URDF path (or XML string) or an example-robot-data name.

    Args:
        spec: Catalog name, path to a ``.urdf``, URDF XML text, example-robot-data name, or an
            existing :class:`RobotModel` (returned as is when ``tool_frame`` is ``None``).
        tool_frame: Tool frame override.

    Returns:
        The robot model.

    Raises:
        UnknownNameError: If ``spec`` is none of the above.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the arm is not a serial revolute chain.
    """
    if isinstance(spec, RobotModel):
        if tool_frame is None:
            return spec
        return RobotModel.from_pinocchio(spec.model, tool_frame, name=spec.name, source=spec.source)
    text = str(spec)
    if text.lstrip().startswith("<"):
        return RobotModel.from_urdf(text, tool_frame)
    if text in catalog.catalog_names():
        return RobotModel.from_catalog(text, tool_frame)
    p = Path(text)
    try:
        is_file = p.is_file()
    except OSError:  # a name too long for the file system: reading it says so, on one line
        is_file = True
    if p.suffix.lower() == ".urdf" or is_file:
        return RobotModel.from_urdf_file(p, tool_frame)
    from example_robot_data.robots_loader import ROBOTS

    if text in ROBOTS:
        return RobotModel.from_example_robot_data(text, tool_frame)
    known = sorted(set(catalog.catalog_names()) | set(EXAMPLE_ROBOTS))
    raise UnknownNameError(
        f"unknown robot {text!r}: not a catalog name, URDF file or example-robot-data name; "
        f"known: {', '.join(known)}",
        text,
    )
