"""DH parameters of an existing URDF arm (``ftd dh --urdf``).

:func:`dh_from_urdf` reads a serial arm of revolute and prismatic joints, takes its Pinocchio
Jacobian at a given configuration and tool frame, and solves it for DH parameters with
:func:`fault_tolerant_design.design.dh_from_jacobian.dh_from_jacobian` (Chapter 3).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design.dh_from_jacobian import (
    DEFAULT_REVOLUTE_TOLERANCE,
    DHSolution,
    dh_from_jacobian,
)
from fault_tolerant_design.engine.urdf_input import build_model, check_urdf, read_urdf_text
from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError, URDFError
from fault_tolerant_design.validation import MAX_JOINT_ANGLE

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = ["URDFArmDH", "dh_from_urdf"]


@dataclass(frozen=True)
class URDFArmDH:
    """DH parameters of an existing URDF arm at one configuration.

    Attributes:
        solution: The DH solution; its arm's Jacobian at ``q = 0`` equals :attr:`jacobian` up to
            a rotation.
        jacobian: The URDF arm's Jacobian at the tool frame, base-aligned, shape ``(6, n)``.
        joint_names: The ``n`` joints from the root to the tool frame.
        tool_frame: The Pinocchio frame used as the tool.
        q: The joint values, shape ``(n,)``: [rad] for revolute joints, [m] for prismatic ones.
    """

    solution: DHSolution
    jacobian: NDArray[np.float64]
    joint_names: tuple[str, ...]
    tool_frame: str
    q: NDArray[np.float64]


def dh_from_urdf(
    urdf: str | Path,
    q: ArrayLike,
    *,
    tool_frame: str | None = None,
    convention: str = "away",
    tolerance: float = DEFAULT_REVOLUTE_TOLERANCE,
) -> URDFArmDH:
    """DH parameters of an arm with the same Jacobian as a URDF arm at configuration ``q``.

    Args:
        urdf: Path to a URDF file, or the URDF text itself.
        q: Joint values of the ``n`` joints in chain order, shape ``(n,)``: [rad] for revolute
            joints, [m] for prismatic ones.
        tool_frame: Name of a Pinocchio frame (URDF link or joint) to use as the tool; default
            the last link of the chain.
        convention: ``"away"`` or ``"positive"`` (see :func:`dh_from_jacobian`).
        tolerance: Column tolerance passed to :func:`dh_from_jacobian` (prismatic joints give
            columns ``[axis; 0]``, solved as prismatic DH joints).

    Returns:
        The DH solution and the URDF arm's Jacobian.

    Raises:
        InputFileError: If the file cannot be read.
        URDFError: If the URDF is malformed, has floating, planar or mimic joints, or a movable
            joint that is not on the chain from the root to the tool frame (a branching
            tree), or Pinocchio rejects it.
        UnknownNameError: If ``tool_frame`` is not a frame of the model.
        InvalidArgumentError: If ``q`` does not have one value per joint, or
            ``convention`` is unknown.
    """
    import pinocchio as pin

    text, where = read_urdf_text(urdf)
    check_urdf(text, where)  # safe XML, a movable joint, axes, origins, limits, no mimic
    _check_serial_revolute(text, where)
    model = build_model(text, where)
    tool_frame, fid = _tool_frame(model, tool_frame, where)
    _check_single_chain(model, fid, tool_frame, where)
    names = tuple(model.names[j] for j in range(1, model.njoints))
    qv = _joint_values(q, names, where)
    data = model.createData()
    pin.computeJointJacobians(model, data, _pinocchio_q(model, qv))
    pin.updateFramePlacements(model, data)
    J = np.reshape(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED), (6, model.nv))
    sol = dh_from_jacobian(J, convention=convention, tolerance=tolerance)  # type: ignore[arg-type]
    return URDFArmDH(
        solution=sol, jacobian=J, joint_names=names, tool_frame=tool_frame, q=qv.copy()
    )


def _check_serial_revolute(text: str, where: str) -> None:
    """Refuse mimic joints and joint types other than revolute, continuous, prismatic, fixed."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise URDFError(f"URDF {where} is not well-formed XML: {exc}", where) from None
    if root.tag != "robot":
        raise URDFError(f"URDF {where} has root <{root.tag}>, not <robot>", where)
    for j in root.findall("joint"):
        name = j.get("name", "?")
        jtype = j.get("type", "?")
        if j.find("mimic") is not None:
            raise URDFError(
                f"URDF {where}: joint {name!r} is a mimic joint; only independent revolute and "
                "prismatic joints are supported (remove it or make it fixed)",
                name,
            )
        if jtype not in ("revolute", "continuous", "prismatic", "fixed"):
            raise URDFError(
                f"URDF {where}: joint {name!r} is {jtype}; only revolute, continuous, prismatic "
                "and fixed joints are supported",
                name,
            )


def _tool_frame(model: pin.Model, tool_frame: str | None, where: str) -> tuple[str, int]:
    """The tool frame's name and Pinocchio id (default: the last body frame, the chain's leaf)."""
    import pinocchio as pin

    frames = [f.name for f in model.frames]
    if tool_frame is None:
        bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
        tool_frame = bodies[-1]
    if tool_frame not in frames or not model.existFrame(tool_frame):
        raise UnknownNameError(
            f"unknown tool frame {tool_frame!r} in URDF {where}; frames: {', '.join(frames)}",
            tool_frame,
        )
    return tool_frame, int(model.getFrameId(tool_frame))


def _check_single_chain(model: pin.Model, fid: int, tool_frame: str, where: str) -> None:
    """Refuse a movable joint that is not on the chain from the root to the tool frame."""
    chain = set(model.supports[model.frames[fid].parentJoint])
    for jid in range(1, model.njoints):
        if jid not in chain:
            raise URDFError(
                f"URDF {where}: joint {model.names[jid]!r} is not on the chain from the root to "
                f"the tool frame {tool_frame!r} (branching tree); remove it or lock it as fixed",
                model.names[jid],
            )


def _joint_values(q: ArrayLike, names: tuple[str, ...], where: str) -> NDArray[np.float64]:
    """``q`` as ``len(names)`` finite joint values within ``+-MAX_JOINT_ANGLE``."""
    n = len(names)
    try:
        qv = np.asarray(q, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"joint values are not numeric: {q!r}", q) from None
    finite = qv.shape[0] == n and bool(np.all(np.isfinite(qv)))
    if finite and np.max(np.abs(qv), initial=0) > MAX_JOINT_ANGLE:
        raise InvalidArgumentError(
            f"joint values must lie within +-{MAX_JOINT_ANGLE:g} rad; got {qv.tolist()}", q
        )
    if not finite:
        raise InvalidArgumentError(
            f"URDF {where} has {n} joint(s) ({', '.join(names)}); got {qv.shape[0]} "
            "finite joint value(s)",
            q,
        )
    return qv


def _pinocchio_q(model: pin.Model, qv: NDArray[np.float64]) -> NDArray[np.float64]:
    """Pinocchio's configuration vector of joint values ``qv`` (continuous joints as cos, sin)."""
    import pinocchio as pin

    qpin = np.array(pin.neutral(model))
    for k, jid in enumerate(range(1, model.njoints)):
        jm = model.joints[jid]
        if jm.nq == 1:
            qpin[jm.idx_q] = qv[k]
        else:  # continuous joint: (cos, sin)
            qpin[jm.idx_q] = math.cos(qv[k])
            qpin[jm.idx_q + 1] = math.sin(qv[k])
    return qpin
