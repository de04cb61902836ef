"""The sidecar ``NAME.json`` beside a URDF ``NAME.urdf``: the one reader of robot sidecars.

The catalog (:mod:`fault_tolerant_design.design.catalog`) writes a sidecar beside each URDF and
reads its ``dh`` and ``source`` entries back; :class:`~fault_tolerant_design.engine.model.RobotModel`
takes its tool frame, design angles and task from it. Both read the file through
:func:`read_sidecar_json`; :func:`read_sidecar` validates the keys the engine uses.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fault_tolerant_design.errors import InputFileError
from fault_tolerant_design.io import read_input_json
from fault_tolerant_design.validation import MAX_JOINT_ANGLE

__all__ = ["MAX_SIDECAR_BYTES", "SIDECAR_TASKS", "Sidecar", "read_sidecar", "read_sidecar_json"]

#: Largest sidecar read [bytes].
MAX_SIDECAR_BYTES = 1 << 20

#: The task spaces a sidecar's ``task`` may name.
SIDECAR_TASKS = ("full", "position", "planar")


@dataclass(frozen=True)
class Sidecar:
    """The sidecar ``NAME.json`` beside a URDF ``NAME.urdf`` (catalog format), validated.

    Attributes:
        path: The sidecar file, or ``None`` when there is none.
        tool_frame: ``"tool_frame"``: the tool frame name, or ``None``.
        design_q_rad: ``"design_q_rad"``: design joint angles [rad], or ``None``.
        task: ``"task"``: ``"full"``, ``"position"`` or ``"planar"``, or ``None``.
    """

    path: Path | None = None
    tool_frame: str | None = None
    design_q_rad: tuple[float, ...] | None = None
    task: str | None = None


def read_sidecar_json(side: str | os.PathLike[str], hint: str = "") -> dict[str, Any]:
    """The JSON object of a sidecar file.

    Args:
        side: The sidecar ``.json`` file.
        hint: Text appended to the message of a file that cannot be read (what to do about it).

    Returns:
        The parsed JSON object.

    Raises:
        InputFileError: If the file cannot be read (a regular file of at most
            :data:`MAX_SIDECAR_BYTES` bytes, see :func:`fault_tolerant_design.io.read_input_json`),
            is not UTF-8 JSON or not a JSON object.
    """
    side = Path(side)
    try:
        meta = read_input_json(side, "sidecar", MAX_SIDECAR_BYTES)
    except InputFileError as exc:
        raise InputFileError(f"{exc}{hint}", str(side)) from None
    if not isinstance(meta, dict):
        raise InputFileError(
            f"sidecar {str(side)!r} must hold a JSON object; got a {type(meta).__name__}",
            str(side),
        )
    return meta


def read_sidecar(urdf_path: str | os.PathLike[str]) -> Sidecar:
    """Read and validate the sidecar ``NAME.json`` beside ``NAME.urdf``.

    One rule for every command: a sidecar that exists must be a JSON object whose
    ``tool_frame`` (if present and not null) is a non-empty string, ``design_q_rad`` a list of
    finite numbers within ``+-MAX_JOINT_ANGLE`` and ``task`` one of :data:`SIDECAR_TASKS`; anything else is an error, never
    silently ignored. Other keys (``dh``, ``source``, ...) are free.

    Args:
        urdf_path: The URDF file.

    Returns:
        The sidecar (all fields ``None`` when there is no sidecar file).

    Raises:
        InputFileError: If the sidecar cannot be read, is not a JSON object, or has a malformed
            ``tool_frame``, ``design_q_rad`` or ``task``.
    """
    side = Path(urdf_path).with_suffix(".json")
    if not os.path.lexists(side):
        return Sidecar()
    meta = read_sidecar_json(side)
    where = f"sidecar {str(side)!r}"
    frame = meta.get("tool_frame")
    if frame is not None and not (isinstance(frame, str) and frame):
        raise InputFileError(
            f"{where}: tool_frame must be a frame name (string); got {frame!r}", str(side)
        )
    design = _design_angles(meta.get("design_q_rad"), side)
    task = meta.get("task")
    if task is not None and task not in SIDECAR_TASKS:
        raise InputFileError(
            f"{where}: task must be one of {', '.join(SIDECAR_TASKS)}; got {task!r}", str(side)
        )
    return Sidecar(path=side, tool_frame=frame, design_q_rad=design, task=task)


def _design_angles(dq: object, side: Path) -> tuple[float, ...] | None:
    """A sidecar's ``design_q_rad``: ``None`` or a non-empty list of finite numbers [rad]."""
    if dq is None:
        return None
    ok = isinstance(dq, list) and all(
        isinstance(x, (int, float))
        and not isinstance(x, bool)
        and abs(x) <= MAX_JOINT_ANGLE  # also false for NaN; an int is compared exactly
        for x in dq
    )
    if not ok or not isinstance(dq, list) or not dq:
        raise InputFileError(
            f"sidecar {str(side)!r}: design_q_rad must be a list of finite joint angles within "
            f"+-{MAX_JOINT_ANGLE:g} rad; got {str(dq)[:80]}",
            str(side),
        )
    return tuple(float(x) for x in dq)
