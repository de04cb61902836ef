"""Denavit-Hartenberg (DH) chains: the :class:`DHTable` type, forward kinematics and Jacobians.

Standard (distal) DH as in Table 1 of the reference: link ``i`` is

    T_i(q_i) = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)      (revolute joint: q_i is theta_i)
    T_i(q_i) = Rz(theta_i) Tz(q_i) Tx(a_i) Rx(alpha_i)  (prismatic joint: q_i is d_i),

frame ``0`` is the base frame, joint ``i`` rotates about (or slides along) ``z_{i-1}``, and the
*tool frame* is DH
frame ``n`` (the hand frame of Chapter 3; footnote 3 gives its ``alpha_n = 0`` for designs made by
:func:`fault_tolerant_design.design.dh_from_jacobian.dh_from_jacobian`). **Joint values.** ``q`` is the DH joint angle itself, one meaning throughout the toolkit: the
URDF joint values of :func:`fault_tolerant_design.design.urdf.dh_to_urdf`, the joint angles of
:meth:`RobotModel.from_dh <fault_tolerant_design.engine.model.RobotModel.from_dh>` and of a catalog
arm. ``theta`` holds the *design* joint angles: ``q = theta`` (the default, ``q=None``) is the
design configuration (``tests/test_dh.py`` checks the DH, URDF and engine kinematics agree at
the same ``q``). **Joint types.** ``DHTable.joint_types`` holds ``"revolute"`` (the default) or
``"prismatic"`` per joint (Section 8.2's extension); a prismatic joint's variable is its offset
``d_i`` [m], so the design configuration is :attr:`DHTable.design_q` (``theta_i`` of revolute
joints, ``d_i`` of prismatic ones), and its Jacobian column is ``[z_{i-1}; 0]``.

Every routine is batched over leading dimensions of ``q``: ``q`` of shape ``(..., n)`` gives
results of shape ``(..., ...)``; no Python loop runs over configurations (only over the ``n``
links).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.errors import DHError, InvalidArgumentError
from fault_tolerant_design.validation import MAX_JOINT_ANGLE, finite_array

__all__ = [
    "DHTable",
    "dh_jacobian",
    "dh_joint_frames",
    "dh_link_transform",
    "dh_tool_pose",
]

Frame = Literal["base", "tool"]

#: The joint types of a :class:`DHTable` (not in ``__all__``: ruff's and the test's orders of a
#: constant beside ``DHTable`` disagree).
JOINT_TYPES: tuple[str, ...] = ("revolute", "prismatic")


def _as_types(value: Any, n: int) -> tuple[str, ...]:
    if value is None:
        return ("revolute",) * n
    if isinstance(value, str):
        value = (value,)
    try:
        types = tuple(value)
    except TypeError:
        raise DHError(f"joint_types must be a sequence of strings; got {value!r}", value) from None
    bad = [t for t in types if t not in JOINT_TYPES]
    if bad:
        raise DHError(f"unknown joint type {bad[0]!r}; valid: {', '.join(JOINT_TYPES)}", bad[0])
    if len(types) != n:
        raise DHError(f"joint_types has {len(types)} entries; expected {n} (one per joint)", value)
    return types


def _as_vector(name: str, value: ArrayLike, n: int | None = None) -> NDArray[np.float64]:
    try:
        arr = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise DHError(f"DH parameter {name} is not a numeric vector: {value!r}", value) from None
    if n is not None and arr.shape[0] != n:
        raise DHError(
            f"DH parameter {name} has {arr.shape[0]} entries; expected {n} (one per joint)", value
        )
    if not np.all(np.isfinite(arr)):
        raise DHError(f"DH parameter {name} has a non-finite entry: {arr.tolist()}", value)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class DHTable:
    """The standard DH parameters of a serial arm, with its design configuration.

    Attributes:
        alpha: Link twists ``alpha_i``, shape ``(n,)`` [rad].
        a: Link lengths ``a_i``, shape ``(n,)`` [m].
        d: Link offsets ``d_i``, shape ``(n,)`` [m]; for a prismatic joint its design value.
        theta: Joint angles ``theta_i``, shape ``(n,)`` [rad]: the design angles of revolute
            joints (used when no ``q`` is given), the fixed angles of prismatic ones.
        joint_types: ``"revolute"`` or ``"prismatic"`` per joint (default all revolute).
    """

    alpha: NDArray[np.float64]
    a: NDArray[np.float64]
    d: NDArray[np.float64]
    theta: NDArray[np.float64] = field(default=None)  # type: ignore[arg-type]
    joint_types: tuple[str, ...] = field(default=None)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        alpha = _as_vector("alpha", self.alpha)
        n = alpha.shape[0]
        if n < 1:
            raise DHError("a DH table needs at least one joint", n)
        object.__setattr__(self, "alpha", alpha)
        object.__setattr__(self, "a", _as_vector("a", self.a, n))
        object.__setattr__(self, "d", _as_vector("d", self.d, n))
        theta = np.zeros(n) if self.theta is None else self.theta
        object.__setattr__(self, "theta", _as_vector("theta", theta, n))
        object.__setattr__(self, "joint_types", _as_types(self.joint_types, n))

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.alpha.shape[0])

    @property
    def prismatic(self) -> NDArray[np.bool_]:
        """Which joints are prismatic, shape ``(n,)``."""
        return np.array([t == "prismatic" for t in self.joint_types], dtype=bool)

    @property
    def design_q(self) -> NDArray[np.float64]:
        """Design joint values ``(n,)``: ``theta_i`` [rad] (revolute), ``d_i`` [m] (prismatic)."""
        return np.where(self.prismatic, self.d, self.theta)

    @classmethod
    def from_degrees(
        cls,
        alpha_deg: ArrayLike,
        a: ArrayLike,
        d: ArrayLike,
        theta_deg: ArrayLike | None = None,
        joint_types: str | Sequence[str] | None = None,
    ) -> DHTable:
        """Build a table from angles in degrees (as the reference prints them).

        Args:
            alpha_deg: Link twists [deg], shape ``(n,)``.
            a: Link lengths [m], shape ``(n,)``.
            d: Link offsets [m], shape ``(n,)``.
            theta_deg: Design joint angles [deg], shape ``(n,)``; default zeros.
            joint_types: ``"revolute"`` / ``"prismatic"`` per joint; default all revolute.

        Returns:
            The table.

        Raises:
            DHError: If the vectors are not finite or have different lengths, or a joint type
                is unknown.
        """
        alpha = np.deg2rad(_as_vector("alpha_deg", alpha_deg))
        theta = None if theta_deg is None else np.deg2rad(_as_vector("theta_deg", theta_deg))
        return cls(
            alpha=alpha,
            a=np.asarray(a, dtype=float),
            d=np.asarray(d, dtype=float),
            theta=theta,  # type: ignore[arg-type]
            joint_types=joint_types,  # type: ignore[arg-type]  # __post_init__ makes it a tuple
        )

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DHTable:
        """Inverse of :meth:`to_dict` (keys ``alpha_deg``, ``a``, ``d``, ``theta_deg``, and
        ``joint_types`` when some joint is prismatic).

        Args:
            data: Mapping with the four keys.

        Returns:
            The table.

        Raises:
            DHError: If a key is missing or a vector is invalid.
        """
        missing = [k for k in ("alpha_deg", "a", "d", "theta_deg") if k not in data]
        if missing:
            raise DHError(f"DH dictionary lacks the key(s) {', '.join(missing)}", data)
        return cls.from_degrees(
            data["alpha_deg"], data["a"], data["d"], data["theta_deg"], data.get("joint_types")
        )

    def to_dict(self) -> dict[str, list[Any]]:
        """The table as plain lists: ``alpha_deg``, ``a``, ``d``, ``theta_deg`` ([deg], [m]),
        plus ``joint_types`` only when some joint is prismatic (all-revolute tables keep the
        original four keys)."""
        out: dict[str, list[Any]] = {
            "alpha_deg": np.rad2deg(self.alpha).tolist(),
            "a": self.a.tolist(),
            "d": self.d.tolist(),
            "theta_deg": np.rad2deg(self.theta).tolist(),
        }
        if self.prismatic.any():
            out["joint_types"] = list(self.joint_types)
        return out

    def with_theta(self, theta: ArrayLike) -> DHTable:
        """The same arm with other design joint angles.

        Args:
            theta: New design joint angles [rad], shape ``(n,)``.

        Returns:
            A new table.

        Raises:
            DHError: If ``theta`` does not have ``n`` finite entries.
        """
        return DHTable(
            self.alpha, self.a, self.d, _as_vector("theta", theta, self.n), self.joint_types
        )

    def reach(self) -> float:
        """Upper bound on the distance from the base origin to the tool: ``sum(|a_i| + |d_i|)`` [m].

        Not the exact maximum reach (that needs a search over configurations); used to scale
        drawings.
        """
        return float(np.sum(np.abs(self.a)) + np.sum(np.abs(self.d)))

    def __repr__(self) -> str:
        rows = ", ".join(
            f"({np.rad2deg(al):.6g}, {a:.6g}, {d:.6g}, {np.rad2deg(th):.6g})"
            for al, a, d, th in zip(self.alpha, self.a, self.d, self.theta, strict=True)
        )
        types = f"; joint_types: {', '.join(self.joint_types)}" if self.prismatic.any() else ""
        return f"DHTable[n={self.n}; (alpha_deg, a, d, theta_deg): {rows}{types}]"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, DHTable):
            return NotImplemented
        return self.joint_types == other.joint_types and all(
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("alpha", "a", "d", "theta")
        )

    def __hash__(self) -> int:
        values = tuple(np.concatenate([self.alpha, self.a, self.d, self.theta]).tolist())
        return hash(values + self.joint_types)


def _joint_angles(dh: DHTable, q: ArrayLike | None) -> NDArray[np.float64]:
    if not isinstance(dh, DHTable):
        raise DHError(f"expected a DHTable; got {type(dh).__name__}", dh)
    if q is None:
        return dh.design_q
    Q = finite_array(q, "joint values")
    if Q.size and float(np.max(np.abs(Q))) > MAX_JOINT_ANGLE:
        raise InvalidArgumentError(
            f"joint values must lie within +-{MAX_JOINT_ANGLE:g} rad; got {float(np.max(np.abs(Q))):g}",
            q,
        )
    if Q.ndim < 1 or Q.shape[-1] != dh.n:
        raise InvalidArgumentError(
            f"joint values must have shape (..., {dh.n}); got {Q.shape}", Q.shape
        )
    return Q


def dh_link_transform(
    alpha: ArrayLike, a: ArrayLike, d: ArrayLike, theta: ArrayLike
) -> NDArray[np.float64]:
    """``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as homogeneous matrices, broadcast over the inputs.

    Args:
        alpha: Link twist(s) [rad].
        a: Link length(s) [m].
        d: Link offset(s) [m].
        theta: Joint angle(s) [rad].

    Returns:
        Shape ``(..., 4, 4)`` (the broadcast shape of the inputs, then ``4 x 4``).
    """
    al, aa, dd, th = np.broadcast_arrays(
        *(
            finite_array(x, n)
            for x, n in zip((alpha, a, d, theta), ("alpha", "a", "d", "theta"), strict=True)
        )
    )
    ct, st = np.cos(th), np.sin(th)
    ca, sa = np.cos(al), np.sin(al)
    T = np.zeros((*th.shape, 4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st * ca
    T[..., 0, 2] = st * sa
    T[..., 0, 3] = aa * ct
    T[..., 1, 0] = st
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -ct * sa
    T[..., 1, 3] = aa * st
    T[..., 2, 1] = sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = dd
    T[..., 3, 3] = 1.0
    return T


def dh_joint_frames(dh: DHTable, q: ArrayLike | None = None) -> NDArray[np.float64]:
    """Poses of DH frames ``0..n`` in the base frame.

    Args:
        dh: The arm.
        q: Joint values, shape ``(..., n)``: angles [rad] of revolute joints, offsets [m] of
            prismatic ones; ``None`` means the design configuration ``dh.design_q``.

    Returns:
        ``transform_frame_to_base`` of shape ``(..., n + 1, 4, 4)``; entry ``[..., 0]`` is the
        identity (the base frame), entry ``[..., n]`` the tool frame.

    Raises:
        InvalidArgumentError: If ``q`` does not have shape ``(..., n)``.
    """
    Q = _joint_angles(dh, q)
    batch = Q.shape[:-1]
    prism = dh.prismatic
    theta = np.where(prism, dh.theta, Q)
    offset = np.where(prism, Q, dh.d)
    links = dh_link_transform(dh.alpha, dh.a, offset, theta)  # (..., n, 4, 4)
    frames = np.empty((*batch, dh.n + 1, 4, 4))
    frames[..., 0, :, :] = np.eye(4)
    for i in range(dh.n):
        frames[..., i + 1, :, :] = frames[..., i, :, :] @ links[..., i, :, :]
    return frames


def dh_tool_pose(dh: DHTable, q: ArrayLike | None = None) -> NDArray[np.float64]:
    """Pose of the tool frame (DH frame ``n``) in the base frame.

    Args:
        dh: The arm.
        q: Joint angles [rad], shape ``(..., n)``; ``None``: the design configuration.

    Returns:
        ``transform_tool_to_base``, shape ``(..., 4, 4)``.

    Raises:
        InvalidArgumentError: If ``q`` does not have shape ``(..., n)``.
    """
    return dh_joint_frames(dh, q)[..., -1, :, :]


def dh_jacobian(
    dh: DHTable, q: ArrayLike | None = None, *, frame: Frame = "base"
) -> NDArray[np.float64]:
    """Geometric Jacobian at the tool point: columns ``[v_i; w_i]`` (eq 18).

    Revolute joint: ``w_i = z_{i-1}`` and ``v_i = z_{i-1} x (p_tool - o_{i-1})``; prismatic
    joint: ``v_i = z_{i-1}``, ``w_i = 0``.

    Args:
        dh: The arm.
        q: Joint angles [rad], shape ``(..., n)``; ``None``: the design configuration.
        frame: ``"base"``: both blocks in base coordinates (Pinocchio's
            ``LOCAL_WORLD_ALIGNED`` for a fixed base); ``"tool"``: in tool-frame coordinates
            (Pinocchio's ``LOCAL``).

    Returns:
        Shape ``(..., 6, n)``; rows ``vx, vy, vz`` [m/rad] then ``wx, wy, wz`` [1].

    Raises:
        InvalidArgumentError: If ``q`` has the wrong shape or ``frame`` is unknown.
    """
    if frame not in ("base", "tool"):
        raise InvalidArgumentError(f"frame must be 'base' or 'tool'; got {frame!r}", frame)
    F = dh_joint_frames(dh, q)
    z = F[..., :-1, :3, 2]  # (..., n, 3)
    o = F[..., :-1, :3, 3]
    p = F[..., -1:, :3, 3]
    prism = dh.prismatic[:, None]
    v = np.where(prism, z, np.cross(z, p - o))
    z = np.where(prism, 0.0, z)
    J = np.concatenate([np.swapaxes(v, -1, -2), np.swapaxes(z, -1, -2)], axis=-2)
    if frame == "tool":
        Rt = np.swapaxes(F[..., -1, :3, :3], -1, -2)
        J = np.concatenate([Rt @ J[..., :3, :], Rt @ J[..., 3:, :]], axis=-2)
    return J
