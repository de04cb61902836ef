"""The serial chain of a Pinocchio model that moves a tool frame.

A robot here is the chain of 1-DoF revolute and prismatic joints supporting its tool frame:
every other joint (fingers, grippers, branches) is locked at the neutral configuration with
``pin.buildReducedModel``. This module finds the chain, its default tool frame, its angle
limits and validates arrays of joint angles against it.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.errors import InvalidArgumentError, ModelError, UnknownNameError
from fault_tolerant_design.validation import MAX_JOINT_ANGLE, finite_array

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = [
    "PRISMATIC_JOINTS",
    "REVOLUTE_JOINTS",
    "angle_array",
    "angle_limits",
    "convert_configurations",
    "default_tool_frame",
    "frame_id",
    "locked_joints",
    "reduced_angles",
    "reduced_visual_model",
    "serial_chain",
    "vector",
]

#: Pinocchio joint models of revolute joints (``shortname()``).
REVOLUTE_JOINTS = frozenset(
    {
        "JointModelRX",
        "JointModelRY",
        "JointModelRZ",
        "JointModelRevoluteUnaligned",
        "JointModelRUBX",
        "JointModelRUBY",
        "JointModelRUBZ",
        "JointModelRevoluteUnboundedUnaligned",
    }
)
#: Pinocchio joint models of prismatic joints (``shortname()``).
PRISMATIC_JOINTS = frozenset(
    {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}
)
_HAND_WORDS = ("finger", "gripper", "hand_joint", "thumb", "knuckle")
_TOOL_WORDS = ("tcp", "tool0", "eef", "end_effector", "tool", "ee_link", "hand")


def frame_id(model: pin.Model, frame: str) -> int:
    """Pinocchio id of ``frame``.

    Raises:
        UnknownNameError: If ``model`` has no frame ``frame`` (the message lists its frames).
    """
    if not model.existFrame(frame):
        names = [f.name for f in model.frames]
        raise UnknownNameError(
            f"no frame {frame!r} in model {model.name!r}; frames: {', '.join(names)}", frame
        )
    return int(model.getFrameId(frame))


def locked_joints(model: pin.Model, tool_frame: str) -> list[int]:
    """The joints of ``model`` that do not support ``tool_frame`` (locked by the reduction)."""
    parent = int(model.frames[frame_id(model, tool_frame)].parentJoint)
    support = {int(j) for j in model.supports[parent]}
    return [j for j in range(1, model.njoints) if j not in support]


def serial_chain(model: pin.Model, tool_frame: str) -> pin.Model:
    """``model`` reduced to the revolute / prismatic joints supporting ``tool_frame``.

    Raises:
        ModelError: If a joint of the chain is not a 1-DoF revolute or prismatic joint, the
            joints do not form a serial chain, or no joint moves ``tool_frame``.
        UnknownNameError: If ``tool_frame`` is not a frame of ``model``.
    """
    import pinocchio as pin

    lock = locked_joints(model, tool_frame)
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = jm.shortname()
        if kind not in REVOLUTE_JOINTS | PRISMATIC_JOINTS or jm.nv != 1:
            raise ModelError(
                f"joint {model.names[j]!r} of type {kind} is not a 1-DoF revolute or prismatic "
                "joint; only serial arms of revolute and prismatic joints are supported",
                model.names[j],
            )
        if int(model.parents[j]) != j - 1:
            raise ModelError(f"joints of {model.name!r} do not form a serial chain", model.name)
    if model.njoints < 2:
        raise ModelError(f"frame {tool_frame!r} is not moved by any joint", tool_frame)
    return model


def default_tool_frame(model: pin.Model) -> str:
    """Deepest non-hand joint's frame whose name says tool/tcp/eef..., else its last body frame.

    Raises:
        ModelError: If every joint of ``model`` belongs to a hand.
    """
    import pinocchio as pin

    arm = [
        j
        for j in range(1, model.njoints)
        if not any(w in model.names[j].lower() for w in _HAND_WORDS)
    ]
    if not arm:
        raise ModelError(f"model {model.name!r} has no arm joints", model.name)
    last = max(arm, key=lambda j: len(model.supports[j]))
    frames = [
        f for f in model.frames if int(f.parentJoint) == last and f.type == pin.FrameType.BODY
    ]
    if not frames:  # pragma: no cover - every joint has a child body frame in URDF models
        return str(model.names[last])
    for word in _TOOL_WORDS:
        for f in reversed(frames):
            name = f.name.lower()
            if word in name and not any(w in name for w in ("finger", "thumb")):
                return str(f.name)
    return str(frames[-1].name)


def angle_limits(model: pin.Model) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Angle limits ``(nv,)`` [rad]; unbounded or unset joints get ``[-pi, pi]``.

    Raises:
        ModelError: If a joint's lower limit is not below its upper limit.
    """
    lo = np.full(model.nv, -math.pi)
    hi = np.full(model.nv, math.pi)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq != 1:
            continue
        a = float(model.lowerPositionLimit[jm.idx_q])
        b = float(model.upperPositionLimit[jm.idx_q])
        if math.isfinite(a) and math.isfinite(b) and b <= a:
            raise ModelError(
                f"joint {model.names[j]!r} has limits lower {a:g} >= upper {b:g}; give "
                "lower < upper",
                model.names[j],
            )
        if math.isfinite(a) and math.isfinite(b) and b - a < 1e3:
            lo[jm.idx_v], hi[jm.idx_v] = a, b
    return lo, hi


def reduced_angles(
    full: pin.Model, reduced: pin.Model, q_full: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Angles ``(reduced.nv,)`` [rad] of the reduced chain's joints taken from a configuration
    ``q_full`` of the full model (continuous joints from their ``(cos, sin)``)."""
    out = np.zeros(reduced.nv)
    for j in range(1, reduced.njoints):
        jm = full.joints[full.getJointId(reduced.names[j])]
        qj = q_full[jm.idx_q : jm.idx_q + jm.nq]
        if jm.nq == 1:
            out[reduced.joints[j].idx_v] = float(qj[0])
        else:
            out[reduced.joints[j].idx_v] = math.atan2(float(qj[1]), float(qj[0]))
    return out


def vector(x: ArrayLike, n: int, what: str) -> NDArray[np.float64]:
    """``x`` as ``n`` finite numbers.

    Raises:
        InvalidArgumentError: If ``x`` is not ``n`` finite numbers (the message names ``what``).
    """
    v = finite_array(x, what).reshape(-1)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise InvalidArgumentError(f"{what} must be {n} finite numbers; got shape {v.shape}", x)
    return v


def angle_array(x: ArrayLike, n: int) -> NDArray[np.float64]:
    """``x`` as an array of joint angles ``(..., n)`` [rad] (float64 arrays are not copied).

    Raises:
        InvalidArgumentError: If the last dimension is not ``n``, an entry is not finite or
            lies beyond ``+-MAX_JOINT_ANGLE``.
    """
    if isinstance(x, np.ndarray) and x.dtype == np.float64:
        A = x
    else:
        A = finite_array(x, "joint angles")
    if A.ndim == 0 or A.shape[-1] != n:
        raise InvalidArgumentError(
            f"expected joint arrays with last dimension {n}; got shape {A.shape}", A.shape
        )
    if A.size and not np.isfinite(A).all():
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(A))[0])
        raise InvalidArgumentError(
            f"joint angles must be finite; entry {bad} is {A[bad]!r}", A[bad]
        )
    if A.size and float(np.max(np.abs(A))) > MAX_JOINT_ANGLE:
        raise InvalidArgumentError(
            f"joint angles must lie within +-{MAX_JOINT_ANGLE:g} rad; got {float(np.max(np.abs(A))):g}",
            float(np.max(np.abs(A))),
        )
    return A


def convert_configurations(
    model: pin.Model, X: NDArray[np.float64], how: Literal["integrate", "difference"]
) -> NDArray[np.float64]:
    """Joint angles ``(..., nv)`` -> Pinocchio configurations ``(..., nq)`` (``"integrate"``
    from ``pin.neutral``) or back (``"difference"``); a copy of ``X`` when ``nq == nv``."""
    if model.nq == model.nv:
        return X.copy()
    import pinocchio as pin

    q0 = pin.neutral(model)
    op, n_out = (pin.integrate, model.nq) if how == "integrate" else (pin.difference, model.nv)
    flat = X.reshape(-1, X.shape[-1])
    out = np.array([op(model, q0, x) for x in flat])
    return out.reshape(*X.shape[:-1], n_out)


def reduced_visual_model(
    urdf: str | os.PathLike[str],
    package_dirs: tuple[str, ...],
    tool_frame: str,
    reduced: pin.Model,
) -> pin.GeometryModel | None:
    """The visual geometry of ``urdf`` reduced exactly as the kinematics ``reduced`` were (every
    joint not supporting ``tool_frame`` locked at the neutral configuration).

    Returns:
        The geometry, or ``None`` when its meshes cannot be loaded or the reduction differs.
    """
    import pinocchio as pin

    try:
        full = pin.buildModelFromUrdf(str(urdf))
        visual = pin.buildGeomFromUrdf(
            full, str(urdf), pin.GeometryType.VISUAL, package_dirs=list(package_dirs)
        )
    except (RuntimeError, ValueError):
        return None  # mesh files that cannot be found
    if not full.existFrame(tool_frame):
        return None
    lock = locked_joints(full, tool_frame)
    if lock:
        full, visual = pin.buildReducedModel(full, visual, lock, pin.neutral(full))
    if list(full.names) != list(reduced.names):  # pragma: no cover - another reduction
        return None
    return visual
