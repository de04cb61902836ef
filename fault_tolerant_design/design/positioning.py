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

Beside this module: :mod:`~fault_tolerant_design.design.twist_constraints` (the ``beta``
relations of perpendicular and parallel consecutive axes, eqs 84-88 and Table 5),
:mod:`~fault_tolerant_design.design.robot_groups` (the robot groups of Table 6) and
:mod:`~fault_tolerant_design.design.tetrahedral` (the tetrahedral symmetry of Section 6.6).

Angles are in radians unless a name ends in ``_deg``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import DHSolution, dh_from_jacobian
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [  # noqa: RUF022 - plain sorted() order
    "CATALOG_BETA_DEG",
    "K_MAX",
    "PositioningDesign",
    "TABLE7_BETA_DEG",
    "TABLE8_BETA_DEG",
    "as_beta",
    "axis_plane_basis",
    "beta_from_omega",
    "catalog_dh_tables",
    "catalog_entries",
    "family_jacobian",
    "j_omega",
    "j_v",
    "mirror_beta",
    "positioning_design",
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


def j_v() -> NDArray[np.float64]:
    """The canonical optimally fault-tolerant positioning Jacobian ``J_v`` of eq 46.

    Returns:
        Shape ``(3, 4)``; ``J_v J_v^T = I`` and its null vector is ``(1, 1, 1, 1) / 2``.
    """
    return named_jacobian("eq46")


#: Largest accepted ``|beta_i|`` [rad]: one full turn (``omega_i`` is ``2 pi``-periodic in
#: ``beta_i``; beyond a turn the angle only loses digits, and at ``1e20`` deg none are left).
MAX_BETA = 2 * np.pi * (1 + 1e-12)


def as_beta(beta: ArrayLike, *, single: bool = False) -> NDArray[np.float64]:
    """``beta`` as a finite float array of shape ``(..., 4)`` [rad] (``(4,)`` with ``single``).

    Raises:
        InvalidArgumentError: If ``beta`` is not numeric, finite, within ``+-2 pi`` and of that
            shape.
    """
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
    if b.size and float(np.max(np.abs(b))) > MAX_BETA:
        worst = float(b.flat[int(np.argmax(np.abs(b)))])
        raise InvalidArgumentError(
            f"beta must be angles within +-2 pi rad (+-360 deg; omega_i is 2 pi-periodic in "
            f"beta_i, eqs 52, 66, 73, 74); got {worst:g} rad ({np.rad2deg(worst):g} deg)",
            worst,
        )
    if single and b.shape != (4,):
        raise InvalidArgumentError(f"beta must have shape (4,); got {b.shape}", b.shape)
    return b


def axis_plane_basis(joint: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(u_i, w_i)``: the orthonormal basis of the plane orthogonal to column ``i`` of
    :func:`j_v` in which ``omega_i(beta_i) = cos(beta_i) u_i + sin(beta_i) w_i`` (``joint`` 1..4).
    """
    return _U[joint - 1], _W[joint - 1]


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
    b = as_beta(beta)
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
    return np.mod(as_beta(beta) + np.pi, 2 * np.pi)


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
    b = as_beta(beta, single=True)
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
