"""The spatial positioning family of Chapter 6: one optimal 3 x 4 Jacobian, infinitely many arms.

The linear-velocity part ``J_v`` of eq 46 is the canonical optimally fault-tolerant 3 x 4
positioning Jacobian (``K = 1/2`` for one locked joint). Every revolute arm whose positional
Jacobian at its design configuration equals ``J_v`` has joint axes ``omega_i`` of unit length
orthogonal to the columns ``v_i``: each lies on a circle, parameterised by an angle ``beta_i``
(eqs 52, 66, 73, 74)::

    omega_i(beta_i) = cos(beta_i) u_i + sin(beta_i) w_i,

with ``(u_i, w_i)`` an orthonormal basis of the plane orthogonal to ``v_i``. The full 6 x 4
Jacobian ``J(beta) = [J_v; J_omega(beta)]`` gives the arm's DH parameters through the
DH-from-Jacobian solver (with the tool frame of eqs 77-78: ``alpha_4 = 0``,
``a_4 = sqrt(3)/2``, the distance of the last axis from the tool point).

This module also holds

* the twist constraints: the ``beta`` relations for perpendicular consecutive axes
  (eqs 84-88, solved exactly with ``atan2``) and the discrete pairs for parallel ones (Table 5);
* the robot groups of Table 6 (every combination of ``alpha_1..alpha_3`` in
  ``{+-90, 0, 180}`` degrees, mirror images identified);
* the tetrahedral symmetry of Section 6.6 (Tables 9-10, eq 96): each of the 24 column
  permutations of ``J_v`` is an orthogonal transform of it, and a permuted family is a
  rotated/reflected copy of the original one.

Angles are in radians unless a name ends in ``_deg``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import DHSolution, dh_from_jacobian
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_float

__all__ = [  # noqa: RUF022 - plain sorted() order
    "CATALOG_BETA_DEG",
    "GROUP_AXES",
    "GroupArm",
    "K_MAX",
    "PositioningDesign",
    "RobotGroup",
    "SymmetryOperation",
    "TABLE7_BETA_DEG",
    "TABLE8_BETA_DEG",
    "beta_from_omega",
    "catalog_dh_tables",
    "catalog_entries",
    "family_jacobian",
    "group8_arms",
    "j_omega",
    "j_v",
    "mirror_beta",
    "parallel_beta_pairs",
    "permuted_family_beta",
    "perpendicular_beta",
    "perpendicular_beta_previous",
    "perpendicular_beta_printed",
    "positioning_design",
    "robot_groups",
    "tetrahedral_symmetries",
    "twist_combinations",
    "twist_cosines",
]

_S = math.sqrt

#: ``K`` of eq 46 at the design point for one locked joint (eq 48).
K_MAX = 0.5

#: Table 7: the best arm of each of the robot groups 4-7 (beta in degrees).
TABLE7_BETA_DEG: dict[int, tuple[float, float, float, float]] = {
    4: (90.0, 90.0, 240.0, 240.0),
    5: (90.0, 90.0, 240.0, 330.0),
    6: (150.0, 30.0, 120.0, 180.0),
    7: (0.0, 270.0, 240.0, 240.0),
}

#: Catalog entries (``urdf/NAME.urdf``): the Table 7 arms, beta in degrees.
CATALOG_BETA_DEG: dict[str, tuple[float, float, float, float]] = {
    f"positioning_group{g}_best": b for g, b in sorted(TABLE7_BETA_DEG.items())
}

#: The globally optimal arm of Table 8 / eq 90 (group 8), beta in degrees.
TABLE8_BETA_DEG: tuple[float, float, float, float] = (30.0, 330.0, 0.0, 300.0)

#: Table 6: the axis relations (``"||"`` parallel, ``"⊥"`` perpendicular) of joints
#: ``(i, i+1)`` for ``i = 1, 2, 3`` of each robot group; the fourth relation (joint 4 and the
#: tool frame) is always parallel (eq 77).
GROUP_AXES: dict[int, tuple[str, str, str]] = {
    1: ("||", "||", "||"),
    2: ("||", "||", "⊥"),
    3: ("⊥", "||", "||"),
    4: ("||", "⊥", "||"),
    5: ("||", "⊥", "⊥"),
    6: ("⊥", "||", "⊥"),
    7: ("⊥", "⊥", "||"),
    8: ("⊥", "⊥", "⊥"),
}

# Orthonormal bases (u_i, w_i) of the planes orthogonal to the columns of J_v, chosen so that
# cos(beta) u_i + sin(beta) w_i is literally eqs 52, 66, 73 and 74.
_U = np.array(
    [
        [0.0, 1.0, 0.0],
        [2 * _S(2) / 3, 1 / 3, 0.0],
        [0.0, -_S(3) / 2, -0.5],
        [0.0, -_S(3) / 2, 0.5],
    ]
)
_W = np.array(
    [
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 1.0],
        [2 * _S(2) / 3, -1 / 6, _S(3) / 6],
        [2 * _S(2) / 3, -1 / 6, -_S(3) / 6],
    ]
)

_TOL_DEG = 1e-7  # tolerance for identifying equal beta values [deg]


def j_v() -> NDArray[np.float64]:
    """The canonical optimally fault-tolerant positioning Jacobian ``J_v`` of eq 46.

    Returns:
        Shape ``(3, 4)``; ``J_v J_v^T = I`` and its null vector is ``(1, 1, 1, 1) / 2``.
    """
    return named_jacobian("eq46")


def _as_beta(beta: ArrayLike) -> NDArray[np.float64]:
    try:
        b = np.asarray(beta, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(
            f"beta must be numeric angles [rad], shape (..., 4); got {beta!r}", beta
        ) from None
    if b.ndim < 1 or b.shape[-1] != 4:
        raise InvalidArgumentError(
            f"beta must have shape (..., 4) (beta_1..beta_4 [rad]); got shape {b.shape}", b.shape
        )
    if not np.all(np.isfinite(b)):
        raise InvalidArgumentError("beta must be finite angles [rad]", beta)
    return b


def j_omega(beta: ArrayLike) -> NDArray[np.float64]:
    """The orientational Jacobian ``J_omega(beta)`` (eqs 52, 66, 73, 74).

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad], shape ``(..., 4)``.

    Returns:
        Shape ``(..., 3, 4)``: column ``i`` is the unit joint axis ``omega_i`` (base frame),
        orthogonal to column ``i`` of :func:`j_v`.

    Raises:
        InvalidArgumentError: If ``beta`` is not a finite ``(..., 4)`` array.
    """
    b = _as_beta(beta)
    c = np.cos(b)[..., None, :]
    s = np.sin(b)[..., None, :]
    return c * _U.T + s * _W.T


def family_jacobian(beta: ArrayLike) -> NDArray[np.float64]:
    """The full Jacobian ``J(beta) = [J_v; J_omega(beta)]`` of eq 45 at the design point.

    Rows are ``(v_x, v_y, v_z, omega_x, omega_y, omega_z)``; the linear velocity is that of the
    tool point (the origin of the base frame of eq 46).

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad], shape ``(..., 4)``.

    Returns:
        Shape ``(..., 6, 4)``.

    Raises:
        InvalidArgumentError: If ``beta`` is not a finite ``(..., 4)`` array.
    """
    Jw = j_omega(beta)
    Jv = np.broadcast_to(j_v(), Jw.shape)
    return np.concatenate([Jv, Jw], axis=-2)


def beta_from_omega(omega: ArrayLike, joint: int) -> NDArray[np.float64]:
    """Invert eqs 52/66/73/74: the ``beta_i`` of a unit axis orthogonal to ``v_i``.

    Args:
        omega: Axis direction(s), shape ``(..., 3)``; the component along ``v_i`` is ignored.
        joint: Joint number ``i`` in ``1..4``.

    Returns:
        ``beta_i`` in ``[0, 2 pi)`` [rad], shape ``(...)``.

    Raises:
        InvalidArgumentError: If ``joint`` is not in ``1..4`` or ``omega`` is not ``(..., 3)``.
    """
    if joint not in (1, 2, 3, 4):
        raise InvalidArgumentError(f"joint must be 1, 2, 3 or 4; got {joint!r}", joint)
    w = np.asarray(omega, dtype=float)
    if w.ndim < 1 or w.shape[-1] != 3:
        raise InvalidArgumentError(f"omega must have shape (..., 3); got {w.shape}", w.shape)
    b = np.arctan2(w @ _W[joint - 1], w @ _U[joint - 1])
    return np.mod(b, 2 * np.pi)


def twist_cosines(beta: ArrayLike) -> NDArray[np.float64]:
    """``cos(alpha_i) = omega_i . omega_{i+1}`` for ``i = 1, 2, 3`` (Section 6.5.1).

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad], shape ``(..., 4)``.

    Returns:
        Shape ``(..., 3)``.

    Raises:
        InvalidArgumentError: If ``beta`` is not a finite ``(..., 4)`` array.
    """
    W = j_omega(beta)
    return np.sum(W[..., :, :3] * W[..., :, 1:], axis=-2)


def _check_link(i: int) -> None:
    if i not in (1, 2, 3):
        raise InvalidArgumentError(f"link index i must be 1, 2 or 3; got {i!r}", i)


def perpendicular_beta(i: int, beta_i: ArrayLike) -> NDArray[np.float64]:
    """The two ``beta_{i+1}`` that make axes ``i`` and ``i+1`` perpendicular (eqs 84-86).

    ``omega_i . omega_{i+1} = A cos(beta_{i+1}) + B sin(beta_{i+1}) = 0`` is solved exactly:
    ``beta_{i+1} = atan2(-A, B) + k pi``, ``k = 0, 1`` (the ``k pi`` of eqs 84-86).

    Args:
        i: Link index ``1..3``.
        beta_i: ``beta_i`` [rad], any shape ``S``.

    Returns:
        Shape ``S + (2,)``: the ``k = 0`` and ``k = 1`` solutions in ``[0, 2 pi)``.

    Raises:
        InvalidArgumentError: If ``i`` is not 1, 2 or 3.
    """
    _check_link(i)
    b = np.asarray(beta_i, dtype=float)
    wi = np.cos(b)[..., None] * _U[i - 1] + np.sin(b)[..., None] * _W[i - 1]
    A = wi @ _U[i]
    B = wi @ _W[i]
    b0 = np.arctan2(-A, B)
    return np.mod(np.stack([b0, b0 + np.pi], axis=-1), 2 * np.pi)


def perpendicular_beta_previous(i: int, beta_next: ArrayLike) -> NDArray[np.float64]:
    """The two ``beta_i`` that make axes ``i`` and ``i+1`` perpendicular, given ``beta_{i+1}``.

    The inverse relations of eqs 87-88 (and of eq 86 for ``i = 3``), solved exactly.

    Args:
        i: Link index ``1..3``.
        beta_next: ``beta_{i+1}`` [rad], any shape ``S``.

    Returns:
        Shape ``S + (2,)`` in ``[0, 2 pi)``.

    Raises:
        InvalidArgumentError: If ``i`` is not 1, 2 or 3.
    """
    _check_link(i)
    b = np.asarray(beta_next, dtype=float)
    wn = np.cos(b)[..., None] * _U[i] + np.sin(b)[..., None] * _W[i]
    A = wn @ _U[i - 1]
    B = wn @ _W[i - 1]
    b0 = np.arctan2(-A, B)
    return np.mod(np.stack([b0, b0 + np.pi], axis=-1), 2 * np.pi)


def perpendicular_beta_printed(
    relation: Literal[84, 85, 86, 87, 88], beta: ArrayLike, k: int = 0
) -> NDArray[np.float64]:
    """The closed forms exactly as printed in eqs 84-88 (``arctan`` branch plus ``k pi``).

    ``84``: ``beta_2(beta_1)``; ``85``: ``beta_3(beta_2)``; ``86``: ``beta_4(beta_3)``;
    ``87``: ``beta_1(beta_2)``; ``88``: ``beta_2(beta_3)``. They agree with
    :func:`perpendicular_beta` / :func:`perpendicular_beta_previous` modulo ``pi`` (tested);
    those are preferred because ``atan2`` has no singular ``tan``.

    Args:
        relation: Equation number, 84..88.
        beta: The given angle [rad].
        k: 0 or 1.

    Returns:
        The other angle [rad] in ``[0, 2 pi)``, same shape as ``beta``.

    Raises:
        InvalidArgumentError: If ``relation`` is not 84..88 or ``k`` not 0/1.
    """
    if k not in (0, 1):
        raise InvalidArgumentError(f"k must be 0 or 1; got {k!r}", k)
    t = np.tan(np.asarray(beta, dtype=float))
    r3 = _S(3)
    with np.errstate(divide="ignore", invalid="ignore"):
        if relation == 84 or relation == 87:
            out = -np.arctan(1.0 / (3.0 * t))
        elif relation == 85:
            out = np.arctan((r3 + 3.0 * t) / (5.0 + r3 * t))
        elif relation == 86:
            out = -np.arctan((3.0 + r3 * t) / (5.0 * t + r3))
        elif relation == 88:
            out = -np.arctan((r3 - 5.0 * t) / (3.0 - r3 * t))
        else:
            raise InvalidArgumentError(
                f"relation must be one of 84, 85, 86, 87, 88; got {relation!r}", relation
            )
    return np.asarray(np.mod(out + k * np.pi, 2 * np.pi))


def parallel_beta_pairs(i: int, alpha_deg: float) -> list[tuple[float, float]]:
    """All ``(beta_i, beta_{i+1})`` in degrees making ``alpha_i`` 0 or 180 degrees (Table 5).

    Parallel unit axes ``omega_i = +-omega_{i+1}`` orthogonal to both ``v_i`` and ``v_{i+1}``
    must be ``+-n`` with ``n = v_i x v_{i+1} / |v_i x v_{i+1}|``: two pairs for each twist.
    (Table 5 lists one of the two for ``i = 1``; the other is its mirror image.)

    Args:
        i: Link index ``1..3``.
        alpha_deg: ``0`` (same direction) or ``180`` (opposite).

    Returns:
        The two pairs, sorted, rounded to 1e-9 degrees.

    Raises:
        InvalidArgumentError: If ``i`` is not 1..3 or ``alpha_deg`` not 0/180.
    """
    _check_link(i)
    if alpha_deg not in (0, 180):
        raise InvalidArgumentError(f"alpha_deg must be 0 or 180; got {alpha_deg!r}", alpha_deg)
    V = j_v()
    n = np.cross(V[:, i - 1], V[:, i])
    n /= np.linalg.norm(n)
    sign = 1.0 if alpha_deg == 0 else -1.0
    pairs = []
    for s in (1.0, -1.0):
        b1 = float(np.rad2deg(beta_from_omega(s * n, i)))
        b2 = float(np.rad2deg(beta_from_omega(sign * s * n, i + 1)))
        pairs.append((_round_deg(b1), _round_deg(b2)))
    return sorted(pairs)


def _round_deg(x: float) -> float:
    r = round(float(x) % 360.0, 9)
    return 0.0 if r >= 360.0 - 1e-9 or r == 0.0 else r


def mirror_beta(beta: ArrayLike) -> NDArray[np.float64]:
    """The mirror image of an arm: every ``omega_i`` reversed (``beta_i + pi``).

    ``[J_v; -J_omega]`` is the Jacobian of the point-reflected arm with every joint axis
    reversed (a reflection maps ``v -> -v`` and the axial ``omega -> omega``; reversing each
    axis negates each column), so it describes the mirror image (Section 6.5.2).

    Args:
        beta: [rad], shape ``(..., 4)``.

    Returns:
        ``beta + pi`` wrapped to ``[0, 2 pi)``, shape ``(..., 4)``.

    Raises:
        InvalidArgumentError: If ``beta`` is not a finite ``(..., 4)`` array.
    """
    return np.mod(_as_beta(beta) + np.pi, 2 * np.pi)


# --------------------------------------------------------------------------- DH of a family member


@dataclass(frozen=True)
class PositioningDesign:
    """A member of the family: its Jacobian and DH parameters.

    Attributes:
        beta: ``(beta_1, ..., beta_4)`` [rad], shape ``(4,)``.
        jacobian: ``J(beta)`` of :func:`family_jacobian`, shape ``(6, 4)``.
        solution: The ``fault_tolerant_design.design.dh_from_jacobian.DHSolution`` (``.dh`` the DH table with
            ``theta`` the design configuration, ``.residual``, ``.rotation``, ...).
    """

    beta: NDArray[np.float64]
    jacobian: NDArray[np.float64]
    solution: DHSolution

    @property
    def dh(self) -> DHTable:
        """The DH table (``fault_tolerant_design.design.dh.DHTable``)."""
        return self.solution.dh

    @property
    def j_omega(self) -> NDArray[np.float64]:
        """``J_omega(beta)``, shape ``(3, 4)``."""
        return self.jacobian[3:]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``beta_deg``, ``J_omega`` and the DH fields of ``ftd dh``."""
        out: dict[str, Any] = {
            "beta_deg": np.rad2deg(self.beta).tolist(),
            "J_omega": self.j_omega.tolist(),
        }
        out.update(self.solution.to_dict())
        return out


def positioning_design(
    beta: ArrayLike, *, convention: Literal["away", "positive"] = "away"
) -> PositioningDesign:
    """DH parameters of the family member ``beta`` through the DH-from-Jacobian solver.

    The tool frame follows eqs 77-78: DH frame 4 is parallel to frame 3 (``alpha_4 = 0``) with
    its origin at the tool point, ``a_4 = |v_4| = sqrt(3)/2``; ``theta_1 = d_1 = 0``.

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad], shape ``(4,)``.
        convention: DH sign convention of the solver (``"away"``: ``a_i >= 0``, the
            reference's Table 8).

    Returns:
        The design.

    Raises:
        InvalidArgumentError: If ``beta`` is not four finite angles or ``convention`` unknown.
    """
    b = _as_beta(beta)
    if b.shape != (4,):
        raise InvalidArgumentError(f"beta must have shape (4,); got {b.shape}", b.shape)
    J = family_jacobian(b)
    sol = dh_from_jacobian(J, frame="base", convention=convention)
    return PositioningDesign(beta=b.copy(), jacobian=J, solution=sol)


def catalog_entries() -> list[tuple[str, DHTable, dict[str, Any], NDArray[np.float64]]]:
    """The catalog arms ``positioning_group4_best`` .. ``positioning_group7_best`` (Table 7).

    Returns:
        ``(name, DHTable, source, J)`` per arm: the DH table (``theta`` = design configuration,
        ``K = 1/2`` there), a JSON-ready provenance dict and the 6 x 4 Jacobian ``J(beta)`` it
        reproduces up to a rotation of the base frame.
    """
    out = []
    for name, b in CATALOG_BETA_DEG.items():
        des = positioning_design(np.deg2rad(b))
        group = int(name.removeprefix("positioning_group").removesuffix("_best"))
        source = {
            "reference": f"Table 7, group {group}",
            "beta_deg": list(b),
            "method": "positioning_design: J(beta) of eqs 46, 52, 66, 73, 74 -> dh_from_jacobian",
            "convention": des.solution.convention,
            "residual": des.solution.residual,
        }
        out.append((name, des.dh, source, des.jacobian))
    return out


def catalog_dh_tables() -> dict[str, DHTable]:
    """DH tables of the catalog arms ``positioning_group4_best`` .. ``positioning_group7_best``.

    Returns:
        ``{name: DHTable}`` for the beta of :data:`CATALOG_BETA_DEG` (Table 7); each table's
        ``theta`` is the design configuration (``K = 1/2`` there).
    """
    return {name: dh for name, dh, _, _ in catalog_entries()}


# --------------------------------------------------------------------------- robot groups


@dataclass(frozen=True)
class GroupArm:
    """One physically distinct arm of a robot group (mirror images identified).

    Attributes:
        beta_deg: ``(beta_1, ..., beta_4)`` [deg], each in ``[0, 360)``, ``beta_1 < 180``.
        twist_cos: ``cos(alpha_i) = omega_i . omega_{i+1}``, shape ``(3,)``; exactly
            ``0`` or ``+-1`` for the arms of groups 1-8.
        branch: For group 8, the ``k`` choices ``(k_2, k_3, k_4)`` of eqs 84-86 that produced
            ``beta_2..beta_4`` from ``beta_1``; ``None`` otherwise.
    """

    beta_deg: tuple[float, float, float, float]
    twist_cos: tuple[float, float, float]
    branch: tuple[int, int, int] | None = None

    @property
    def beta(self) -> NDArray[np.float64]:
        """``beta`` [rad], shape ``(4,)``."""
        return np.deg2rad(np.array(self.beta_deg))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        d: dict[str, Any] = {"beta_deg": list(self.beta_deg), "twist_cos": list(self.twist_cos)}
        if self.branch is not None:
            d["branch"] = list(self.branch)
        return d


@dataclass(frozen=True)
class RobotGroup:
    """One of the eight robot groups of Table 6.

    Attributes:
        group: Group number 1..8.
        axes: Relations of joint axes ``(1,2), (2,3), (3,4), (4,tool)``: ``"||"`` or ``"⊥"``.
        size: Number of physically distinct arms; ``None`` means infinitely many (group 8,
            a one-parameter family in ``beta_1``).
        arms: The distinct arms (for group 8: the eight branches at the ``beta_1`` asked for).
    """

    group: int
    axes: tuple[str, str, str, str]
    size: int | None
    arms: tuple[GroupArm, ...] = field(default_factory=tuple)

    @property
    def axes_text(self) -> str:
        """``"(||, ⊥, ||, ||)"``."""
        return "(" + ", ".join(self.axes) + ")"


def _canonical(beta_deg: Sequence[float]) -> tuple[float, float, float, float]:
    """Representative of ``{beta, mirror(beta)}`` with ``beta_1`` in ``[0, 180)``."""
    b = [_round_deg(x) for x in beta_deg]
    if b[0] >= 180.0 - _TOL_DEG:
        b = [_round_deg(x + 180.0) for x in b]
    return (b[0], b[1], b[2], b[3])


def _solve_group(axes: Sequence[str], beta1_deg: float | None) -> list[GroupArm]:
    """Every beta in [0, 360)^4 with the given axis relations, mirror images identified."""
    fixed_choices: list[list[dict[int, float]]] = []
    for i, rel in enumerate(axes, start=1):
        if rel == "||":
            opts = []
            for alpha in (0, 180):
                for b_i, b_n in parallel_beta_pairs(i, alpha):
                    opts.append({i: b_i, i + 1: b_n})
            fixed_choices.append(opts)
    partials: list[dict[int, float]] = []
    for combo in itertools.product(*fixed_choices):
        merged: dict[int, float] = {}
        ok = True
        for d in combo:
            for j, v in d.items():
                if j in merged and abs(((merged[j] - v + 180.0) % 360.0) - 180.0) > _TOL_DEG:
                    ok = False
                merged.setdefault(j, v)
        if ok:
            partials.append(merged)
    if not fixed_choices:
        if beta1_deg is None:
            return []
        partials = [{1: float(beta1_deg) % 360.0}]

    def propagate(assign: dict[int, float], branch: tuple[int, ...]) -> list[tuple[dict, tuple]]:
        for i, rel in enumerate(axes, start=1):
            if rel != "⊥":
                continue
            have_i, have_n = i in assign, (i + 1) in assign
            if have_i and have_n:
                c = twist_cosines(np.deg2rad(_full(assign)))[i - 1]
                if abs(c) > 1e-9:
                    return []
            elif have_i:
                sols = perpendicular_beta(i, np.deg2rad(assign[i]))
                out = []
                for k, s in enumerate(sols):
                    out += propagate({**assign, i + 1: float(np.rad2deg(s))}, (*branch, k))
                return out
            elif have_n:
                sols = perpendicular_beta_previous(i, np.deg2rad(assign[i + 1]))
                out = []
                for k, s in enumerate(sols):
                    out += propagate({**assign, i: float(np.rad2deg(s))}, (*branch, k))
                return out
        return [(assign, branch)]

    arms: dict[tuple[float, ...], GroupArm] = {}
    for p in partials:
        for assign, branch in propagate(p, ()):
            if len(assign) != 4:
                continue
            full = _full(assign)
            canon = _canonical(full)
            if canon in arms:
                continue
            cosines = twist_cosines(np.deg2rad(canon))
            tc = tuple(float(np.round(c, 12)) + 0.0 for c in cosines)
            arms[canon] = GroupArm(
                canon,
                (tc[0], tc[1], tc[2]),
                tuple(branch) if not fixed_choices else None,  # type: ignore[arg-type]
            )
    return sorted(arms.values(), key=lambda a: a.beta_deg)


def _full(assign: dict[int, float]) -> list[float]:
    return [assign.get(j, 0.0) for j in (1, 2, 3, 4)]


def group8_arms(beta1: float) -> list[GroupArm]:
    """The eight group-8 arms (all three twists ``+-90`` degrees) for a given ``beta_1``.

    ``beta_2, beta_3, beta_4`` follow from eqs 84-86 with ``k = 0, 1`` each. ``beta_1`` and
    ``beta_1 + pi`` give mirror images, so ``beta_1`` in ``[0, pi)`` spans the family.

    Args:
        beta1: ``beta_1`` [rad].

    Returns:
        Eight arms, with their branch ``(k_2, k_3, k_4)``.

    Raises:
        InvalidArgumentError: If ``beta1`` is not a finite number.
    """
    try:
        b1 = float(beta1)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"beta1 must be a number [rad]; got {beta1!r}", beta1) from None
    if not math.isfinite(b1):
        raise InvalidArgumentError(f"beta1 must be finite; got {beta1!r}", beta1)
    out = []
    for k2, k3, k4 in itertools.product((0, 1), repeat=3):
        b2 = perpendicular_beta(1, b1)[k2]
        b3 = perpendicular_beta(2, b2)[k3]
        b4 = perpendicular_beta(3, b3)[k4]
        deg = np.rad2deg([b1, b2, b3, b4])
        beta_deg = tuple(_round_deg(x) for x in deg)
        tc = np.round(twist_cosines(np.deg2rad(beta_deg)), 12) + 0.0
        out.append(
            GroupArm(
                (beta_deg[0], beta_deg[1], beta_deg[2], beta_deg[3]),
                (float(tc[0]), float(tc[1]), float(tc[2])),
                (k2, k3, k4),
            )
        )
    return out


def robot_groups(beta1_group8_deg: float = TABLE8_BETA_DEG[0]) -> list[RobotGroup]:
    """The eight robot groups of Table 6 with their physically distinct arms.

    Every assignment of ``alpha_1..alpha_3`` to ``{+-90, 0, 180}`` degrees falls in the group
    of its parallel/perpendicular pattern. Parallel links fix their two ``beta`` to the pairs
    of :func:`parallel_beta_pairs`; perpendicular links relate consecutive ``beta`` by
    :func:`perpendicular_beta` (two solutions each); the solutions are enumerated exactly and
    mirror images (:func:`mirror_beta`) identified. Groups 1-3 have two consecutive parallel
    links, whose ``beta`` requirements conflict: no arm. Groups 4-7 have eight arms each;
    group 8 is a one-parameter family in ``beta_1`` (eight branches per ``beta_1``).

    Args:
        beta1_group8_deg: The ``beta_1`` [deg] at which group 8's eight branches are listed.

    Returns:
        Eight groups in order.

    Raises:
        InvalidArgumentError: If ``beta1_group8_deg`` is not a finite number.
    """
    beta1_group8_deg = finite_float(beta1_group8_deg, "beta1_group8_deg")
    groups = []
    for g, rel in GROUP_AXES.items():
        axes = (*rel, "||")
        if g == 8:
            arms = group8_arms(math.radians(float(beta1_group8_deg)))
            groups.append(RobotGroup(g, axes, None, tuple(arms)))
        else:
            arms = _solve_group(rel, None)
            groups.append(RobotGroup(g, axes, len(arms), tuple(arms)))
    return groups


def twist_combinations(beta1_grid_deg: ArrayLike | None = None) -> list[dict[str, Any]]:
    """Every combination of ``alpha_1..alpha_3`` in ``{90, -90, 0, 180}`` degrees: feasible or not.

    Feasibility is a property of the parallel/perpendicular pattern (the group of Table 6):
    the sign of a ``+-90`` twist is a convention -- for intersecting axes (``a_i = 0``) it is
    the free choice of the direction of ``x_i``, for skew axes it flips with the mirror image.
    ``n_arms_signed`` counts the group's arms whose twists have exactly these signs in the DH
    solver's ``"away"`` convention (as in Table 8) for the mirror representative listed by
    :func:`robot_groups`; group 8's arms are sampled over ``beta1_grid_deg``.

    Args:
        beta1_grid_deg: ``beta_1`` values [deg] for group 8 (default every 5 degrees in
            ``[0, 180)``).

    Returns:
        64 dicts ``{"alpha_deg": [a1, a2, a3, 0], "group": g, "feasible": bool,
        "n_arms_group": int | "inf", "n_arms_signed": int | "inf"}``.
    """
    grid = np.arange(0.0, 180.0, 5.0) if beta1_grid_deg is None else np.asarray(beta1_grid_deg)
    counts: dict[tuple[int, ...], int] = {}
    inf: set[tuple[int, ...]] = set()

    def signs(beta_deg: Sequence[float]) -> tuple[int, ...]:
        al = np.rad2deg(positioning_design(np.deg2rad(beta_deg)).dh.alpha[:3])
        r = [round(float(x)) % 360 for x in al]
        r = [x - 360 if x > 180 else x for x in r]
        return tuple(r)

    groups = robot_groups()
    for g in groups:
        if g.size:
            for arm in g.arms:
                key = signs(arm.beta_deg)
                counts[key] = counts.get(key, 0) + 1
    for b1 in grid:
        for arm in group8_arms(math.radians(float(b1))):
            inf.add(signs(arm.beta_deg))
    out = []
    rel = {0: "||", 180: "||", 90: "⊥", -90: "⊥"}
    pattern_to_group = {v: k for k, v in GROUP_AXES.items()}
    for combo in itertools.product((90, -90, 0, 180), repeat=3):
        grp = pattern_to_group[(rel[combo[0]], rel[combo[1]], rel[combo[2]])]
        size = groups[grp - 1].size
        signed: int | str = "inf" if combo in inf else counts.get(combo, 0)
        out.append(
            {
                "alpha_deg": [*combo, 0],
                "group": grp,
                "feasible": size is None or size > 0,
                "n_arms_group": "inf" if size is None else size,
                "n_arms_signed": signed,
            }
        )
    return out


# --------------------------------------------------------------------------- tetrahedral symmetry


@dataclass(frozen=True)
class SymmetryOperation:
    """An orthogonal map of the base frame that permutes the columns of ``J_v`` (Section 6.6).

    ``Q @ J_v == J_v[:, p]`` with ``p = [c - 1 for c in permutation]``.

    Attributes:
        permutation: 1-based column order, e.g. ``(1, 4, 2, 3)`` for ``J_{1423}``.
        matrix: ``Q``, shape ``(3, 3)``, orthogonal.
        kind: ``"identity"``, ``"rotation"``, ``"reflection"`` (``I - 2 k k^T``) or
            ``"rotoreflection"`` (eq 95 with ``theta != 0``).
        axis: Unit axis ``k`` (shape ``(3,)``; for a rotation the direction that makes
            ``theta`` in ``(0, pi]`` counterclockwise by eq 93, for a rotoreflection by eq 95).
        angle: ``theta`` [rad] of eq 93 / 95.
    """

    permutation: tuple[int, int, int, int]
    matrix: NDArray[np.float64]
    kind: str
    axis: NDArray[np.float64]
    angle: float

    @property
    def is_rotation(self) -> bool:
        """``det Q = +1``."""
        return self.kind in ("identity", "rotation")


def _axis_angle(R: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Axis and angle in [0, pi] of a rotation matrix (eq 93)."""
    vee = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin_t = float(np.linalg.norm(vee)) / 2.0
    theta = math.atan2(sin_t, (float(np.trace(R)) - 1.0) / 2.0)
    if theta < 1e-12:
        return np.array([1.0, 0.0, 0.0]), 0.0
    if sin_t < 1e-6:  # theta = pi: R = 2 k k^T - I
        M = (R + np.eye(3)) / 2.0
        j = int(np.argmax(np.diag(M)))
        k = M[:, j] / math.sqrt(M[j, j])
        return k / np.linalg.norm(k), math.pi
    return vee / np.linalg.norm(vee), theta


def tetrahedral_symmetries() -> list[SymmetryOperation]:
    """The 24 column permutations of ``J_v`` as orthogonal transforms (Tables 9 and 10).

    The columns of ``J_v`` are the vertices of a regular tetrahedron; since ``J_v J_v^T = I``
    and every permutation fixes the null vector, ``Q = J_v P J_v^T`` satisfies ``Q J_v = J_v P``
    and is orthogonal. Even permutations give the 12 rotations (Table 9), odd ones the 6 pure
    reflections and 6 rotoreflections of ``+-90`` degrees (Table 10).

    Returns:
        24 operations, permutations in lexicographic order.
    """
    V = j_v()
    ops = []
    for perm in itertools.permutations((1, 2, 3, 4)):
        P = np.zeros((4, 4))
        for new, old in enumerate(perm):
            P[old - 1, new] = 1.0
        Q = V @ P @ V.T
        det = float(np.linalg.det(Q))
        if det > 0:
            axis, theta = _axis_angle(Q)
            kind = "identity" if theta == 0.0 else "rotation"
        else:
            # Q = -R' with R' = -Q a rotation by phi about k: Q = Q_k(phi - pi) of eq 95.
            axis, phi = _axis_angle(-Q)
            theta = phi - math.pi
            if phi == 0.0:  # -Q = I: Q = -I = Q_k(pi)
                theta = math.pi
            if abs(theta) < 1e-12:
                kind, theta = "reflection", 0.0
            else:
                kind = "rotoreflection"
        ops.append(SymmetryOperation(perm, Q, kind, axis, float(theta)))  # type: ignore[arg-type]
    return ops


def permuted_family_beta(
    beta: ArrayLike, permutation: Sequence[int]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Eq 96: a column-permuted family member is an orthogonal transform of another member.

    For ``J(beta)`` of :func:`family_jacobian` and the permutation ``p`` (1-based), find
    ``beta'`` and the orthogonal ``Q`` of :func:`tetrahedral_symmetries` with
    ``J(beta)[:, p] = blockdiag(Q, Q) J(beta')``.

    Args:
        beta: [rad], shape ``(4,)``.
        permutation: 1-based column order, a permutation of ``(1, 2, 3, 4)``.

    Returns:
        ``(beta_prime, Q)``: ``beta'`` [rad] in ``[0, 2 pi)``, shape ``(4,)``, and ``Q (3, 3)``.

    Raises:
        InvalidArgumentError: If ``permutation`` is not a permutation of 1..4 or ``beta`` is
            not a finite ``(4,)`` array.
    """
    p = tuple(int(c) for c in permutation)
    if sorted(p) != [1, 2, 3, 4]:
        raise InvalidArgumentError(
            f"permutation must be a permutation of (1, 2, 3, 4); got {permutation!r}", permutation
        )
    b = _as_beta(beta)
    if b.shape != (4,):
        raise InvalidArgumentError(f"beta must have shape (4,); got {b.shape}", b.shape)
    op = next(o for o in tetrahedral_symmetries() if o.permutation == p)
    Wp = j_omega(b)[:, [c - 1 for c in p]]
    W0 = op.matrix.T @ Wp
    beta_prime = np.array([beta_from_omega(W0[:, j], j + 1) for j in range(4)])
    return beta_prime, op.matrix
