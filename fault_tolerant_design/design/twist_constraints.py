"""The twist constraints of the positioning family (Section 6.5): ``beta`` of consecutive axes.

Perpendicular consecutive axes relate ``beta_i`` and ``beta_{i+1}`` (eqs 84-88, solved exactly
with ``atan2``); parallel ones fix them to discrete pairs (Table 5). Angles are in radians
unless a name ends in ``_deg``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design.positioning import axis_plane_basis, beta_from_omega, j_v
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "parallel_beta_pairs",
    "perpendicular_beta",
    "perpendicular_beta_previous",
    "perpendicular_beta_printed",
    "round_deg",
]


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
    return _perpendicular_partner(beta_i, i, i + 1)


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
    return _perpendicular_partner(beta_next, i + 1, i)


def _perpendicular_partner(beta: ArrayLike, known: int, other: int) -> NDArray[np.float64]:
    """The two ``beta_other`` in ``[0, 2 pi)`` with ``omega_known(beta) . omega_other = 0``:
    ``A cos + B sin = 0`` solved exactly, ``atan2(-A, B) + k pi``."""
    b = np.asarray(beta, dtype=float)
    u_k, w_k = axis_plane_basis(known)
    u_o, w_o = axis_plane_basis(other)
    w = np.cos(b)[..., None] * u_k + np.sin(b)[..., None] * w_k
    b0 = np.arctan2(-(w @ u_o), w @ w_o)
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
    r3 = math.sqrt(3)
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
        pairs.append((round_deg(b1), round_deg(b2)))
    return sorted(pairs)


def round_deg(x: float) -> float:
    """``x`` [deg] wrapped to ``[0, 360)`` and rounded to 1e-9 degrees."""
    r = round(float(x) % 360.0, 9)
    return 0.0 if r >= 360.0 - 1e-9 or r == 0.0 else r
