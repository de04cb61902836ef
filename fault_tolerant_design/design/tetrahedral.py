"""The tetrahedral symmetry of the positioning family (Section 6.6, Tables 9-10, eq 96).

Each of the 24 column permutations of ``J_v`` is an orthogonal transform of it, and a permuted
family member is a rotated/reflected copy of another member.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design.positioning import as_beta, beta_from_omega, j_omega, j_v
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["SymmetryOperation", "permuted_family_beta", "tetrahedral_symmetries"]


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
    b = as_beta(beta, single=True)
    op = next(o for o in tetrahedral_symmetries() if o.permutation == p)
    Wp = j_omega(b)[:, [c - 1 for c in p]]
    W0 = op.matrix.T @ Wp
    beta_prime = np.array([beta_from_omega(W0[:, j], j + 1) for j in range(4)])
    return beta_prime, op.matrix
