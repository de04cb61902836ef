"""A Pinocchio model of a standard DH table (``RobotModel.from_dh``).

Joint ``i`` is ``T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` (a prismatic joint slides:
``Rz(theta_i) Tz(q_i) Tx(a_i) Rx(alpha_i)``); the frame ``"tool"`` is DH frame ``n``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.urdf import default_prismatic_stroke
from fault_tolerant_design.errors import ModelError

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = ["DHModel", "dh_model"]


@dataclass(frozen=True)
class DHModel:
    """The Pinocchio model of a DH table.

    Attributes:
        model: The model, joints ``joint1..n``, body frames ``link1..n`` and the frame ``"tool"``.
        design_q: The design configuration ``(n,)``: ``theta`` [rad], ``d`` [m] for prismatic
            joints.
        limits: ``(lower, upper)`` joint limits ``(n,)``, or ``None`` for an all-revolute arm
            (then the model's ``[-pi, pi]``); a prismatic joint gets
            ``+-design.urdf.default_prismatic_stroke(dh)`` [m].
    """

    model: pin.Model
    design_q: NDArray[np.float64]
    limits: tuple[NDArray[np.float64], NDArray[np.float64]] | None


def dh_model(dh: DHTable, name: str) -> DHModel:
    """The Pinocchio model of a DH table.

    Args:
        dh: A ``DHTable`` (or any object with ``alpha``, ``a``, ``d``, ``theta`` arrays of
            shape ``(n,)`` in [rad] and [m], and optionally ``joint_types``).
        name: The model's name.

    Returns:
        The model with its design configuration and limits.

    Raises:
        ModelError: If the table's arrays are missing, of unequal length or not finite.
    """
    import pinocchio as pin

    try:
        alpha, a, d, theta = (
            np.asarray(getattr(dh, k), dtype=np.float64).reshape(-1)
            for k in ("alpha", "a", "d", "theta")
        )
    except (AttributeError, TypeError, ValueError) as exc:
        raise ModelError(f"not a DH table: {exc}", dh) from None
    n = alpha.size
    if not (n == a.size == d.size == theta.size) or n == 0:
        raise ModelError("DH arrays alpha, a, d, theta must have the same length >= 1", dh)
    if not all(np.all(np.isfinite(x)) for x in (alpha, a, d, theta)):
        raise ModelError("DH table has non-finite entries", dh)
    prism = np.array([t == "prismatic" for t in getattr(dh, "joint_types", ())] or [False] * n)
    if prism.shape != (n,):
        raise ModelError(f"DH joint_types must have {n} entries", dh)
    model = pin.Model()
    model.name = name
    parent = 0
    placement = pin.SE3.Identity()
    for i in range(n):
        joint = pin.JointModelPZ() if prism[i] else pin.JointModelRZ()
        jid = model.addJoint(parent, joint, placement, f"joint{i + 1}")
        model.appendBodyToJoint(jid, pin.Inertia.Zero(), pin.SE3.Identity())
        model.addJointFrame(jid)
        model.addFrame(pin.Frame(f"link{i + 1}", jid, pin.SE3.Identity(), pin.FrameType.BODY))
        if prism[i]:  # Tz(q) then Rz(theta) Tx(a) Rx(alpha)
            placement = _dh_link(alpha[i], a[i], 0.0, theta[i])
        else:
            placement = _dh_link(alpha[i], a[i], d[i])
        parent = jid
    model.addFrame(pin.Frame("tool", parent, placement, pin.FrameType.OP_FRAME))
    limits = None
    if prism.any():
        stroke = default_prismatic_stroke(DHTable(alpha, a, d, theta, tuple(dh.joint_types)))
        hi = np.where(prism, stroke, math.pi)
        limits = (-hi, hi)
    return DHModel(model=model, design_q=np.where(prism, d, theta), limits=limits)


def _dh_link(alpha: float, a: float, d: float, theta: float = 0.0) -> pin.SE3:
    """``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as a ``pin.SE3``."""
    import pinocchio as pin

    ca, sa = math.cos(alpha), math.sin(alpha)
    R = np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    if theta == 0.0:
        return pin.SE3(R, np.array([a, 0.0, d]))
    ct, st = math.cos(theta), math.sin(theta)
    Rz = np.array([[ct, -st, 0.0], [st, ct, 0.0], [0.0, 0.0, 1.0]])
    return pin.SE3(Rz @ R, Rz @ np.array([a, 0.0, d]))
