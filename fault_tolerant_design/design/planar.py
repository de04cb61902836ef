"""Planar nR arms from a planar Jacobian or Gram matrix, and their enumeration (Ch. 2.3, 4.3, 5.3).

A planar nR arm with link lengths ``a_i`` and joint angles ``theta_i`` has the positional
Jacobian (eq 8, any ``n``)

    j_i = sum_{k >= i} a_k (-sin phi_k, cos phi_k),   phi_k = theta_1 + ... + theta_k,

so the differences ``j*_i = j_i - j_{i+1}`` (``j*_n = j_n``, eq 12) are the link vectors turned by
90 degrees: ``a_i = ||j*_i||`` (eq 13) and the absolute link angle is
``phi_i = arctan2(-j*_{1i}, j*_{2i})``. The design joint angles are the *relative* angles
``theta_i = phi_i - phi_{i-1}`` (``phi_0 = 0``), wrapped to ``(-180, 180]`` degrees. This is the
convention that reproduces Table 2; eq (15) as printed, ``arctan2(j*_{1i}, j*_{2i})``, gives
``-phi_i``, the absolute link angles of the mirror image (docs/errata.md).

The enumeration of every distinct arm of a Jacobian is
:mod:`~fault_tolerant_design.design.planar_designs`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.angles import rotation_angle
from fault_tolerant_design.core.jacobians import as_jacobian
from fault_tolerant_design.errors import InvalidArgumentError, NotPlanarError
from fault_tolerant_design.validation import finite_array

__all__ = [
    "PlanarArm",
    "as_planar_jacobian",
    "link_lengths_from_gram",
    "planar_arm",
    "planar_arm_arrays",
    "planar_arm_from_gram",
    "planar_jacobian",
]


@dataclass(frozen=True)
class PlanarArm:
    """A planar nR arm in one configuration.

    Attributes:
        link_lengths: ``a_i``, shape ``(n,)`` [m] (eq 13).
        theta: Joint angles ``theta_i`` (relative, ``theta_1`` from the base x-axis), shape
            ``(n,)`` [rad], each in ``(-pi, pi]``.
    """

    link_lengths: NDArray[np.float64]
    theta: NDArray[np.float64]

    @property
    def theta_deg(self) -> NDArray[np.float64]:
        """``theta`` in degrees, shape ``(n,)``."""
        return np.degrees(self.theta)

    @property
    def reach(self) -> float:
        """Maximum reach, the sum of the link lengths [m]."""
        return float(np.sum(self.link_lengths))


def as_planar_jacobian(J: ArrayLike, *, batched: bool = False) -> NDArray[np.float64]:
    """A validated planar positional Jacobian ``(2, n)`` (``(..., 2, n)`` if ``batched``), ``n >= 2``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite array of that rank.
        NotPlanarError: If it does not have 2 rows and at least 2 columns.
    """
    A = as_jacobian(J, batched=batched)
    if A.shape[-2] != 2:
        raise NotPlanarError(
            f"a planar positional Jacobian has 2 rows (x, y); got shape {A.shape}", A.shape
        )
    if A.shape[-1] < 2:
        raise NotPlanarError(
            f"a planar arm Jacobian needs at least 2 columns; got shape {A.shape}", A.shape
        )
    return A


def planar_arm_arrays(J: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Link lengths [m] and relative joint angles [rad] of planar Jacobians ``(..., 2, n)``
    (eqs 12-15), each of shape ``(..., n)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite array of that rank.
        NotPlanarError: If it does not have 2 rows and at least 2 columns.
    """
    A = as_planar_jacobian(J, batched=True)
    star = A.copy()
    star[..., :, :-1] -= A[..., :, 1:]  # j*_i = j_i - j_{i+1}, j*_n = j_n (eq 12)
    a = np.hypot(star[..., 0, :], star[..., 1, :])  # eq 13
    phi = np.arctan2(-star[..., 0, :], star[..., 1, :])  # absolute link angles (eq 15 corrected)
    scale = np.max(np.abs(A), axis=(-2, -1), keepdims=True)[..., 0]
    zero = a <= 1e-14 * np.maximum(scale, 1e-300)
    if np.any(zero):  # a zero-length link keeps the direction of the previous link
        phi = phi.copy()
        phi[..., 0] = np.where(zero[..., 0], 0.0, phi[..., 0])
        for i in range(1, phi.shape[-1]):
            phi[..., i] = np.where(zero[..., i], phi[..., i - 1], phi[..., i])
    rel = phi.copy()
    rel[..., 1:] -= phi[..., :-1]
    return a, rotation_angle(rel)


def planar_arm(J: ArrayLike) -> PlanarArm:
    """Link lengths and joint angles of the planar nR arm whose Jacobian is ``J`` (eqs 12-15).

    The angle convention is the one that reproduces Table 2 (see the module docstring); a link of
    zero length gets the angle that keeps its direction along the previous link.

    Args:
        J: Planar positional Jacobian, shape ``(2, n)``, rows ``(x, y)`` [m/rad].

    Returns:
        The arm: ``link_lengths`` [m] and ``theta`` [rad].

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array.
        NotPlanarError: If ``J`` does not have 2 rows and at least 2 columns.
    """
    A = as_planar_jacobian(J)
    a, theta = planar_arm_arrays(A)
    return PlanarArm(link_lengths=a, theta=theta)


def planar_jacobian(link_lengths: ArrayLike, theta: ArrayLike) -> NDArray[np.float64]:
    """Positional Jacobian of a planar nR arm (eq 8 for any ``n``), batched over ``theta``.

    Args:
        link_lengths: ``a_i``, shape ``(n,)`` [m].
        theta: Joint angles, shape ``(..., n)`` [rad].

    Returns:
        Shape ``(..., 2, n)`` [m/rad], rows ``(x, y)`` in the base frame.

    Raises:
        InvalidArgumentError: If the shapes do not match or entries are not finite.
    """
    a = finite_array(link_lengths, "link_lengths")
    q = finite_array(theta, "theta")
    if a.ndim != 1 or q.ndim < 1 or q.shape[-1] != a.shape[0]:
        raise InvalidArgumentError(
            f"link_lengths must have shape (n,) and theta (..., n); got {a.shape} and {q.shape}",
            (a.shape, q.shape),
        )
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(q))):
        raise InvalidArgumentError("link_lengths and theta must be finite", (a, q))
    phi = np.cumsum(q, axis=-1)
    vx = -a * np.sin(phi)
    vy = a * np.cos(phi)
    # j_i = sum_{k >= i} of the turned link vectors: reverse cumulative sum
    jx = np.flip(np.cumsum(np.flip(vx, -1), -1), -1)
    jy = np.flip(np.cumsum(np.flip(vy, -1), -1), -1)
    return np.stack([jx, jy], axis=-2)


def link_lengths_from_gram(G: ArrayLike) -> NDArray[np.float64]:
    """Link lengths of the planar nR arms with Gram matrix ``G`` (eqs 16-17).

    ``a_i^2 = g_ii + g_{i+1,i+1} - 2 g_{i,i+1}`` for ``i < n`` and ``a_n^2 = g_nn``.

    Args:
        G: Symmetric positive semi-definite Gram matrix, shape ``(..., n, n)`` [m^2].

    Returns:
        Shape ``(..., n)`` [m].

    Raises:
        InvalidArgumentError: If ``G`` is not a finite square (stack of) matrix.
    """
    g = finite_array(G, "Gram matrix G")
    if g.ndim < 2 or g.shape[-1] != g.shape[-2] or not np.all(np.isfinite(g)):
        raise InvalidArgumentError(
            f"Gram matrix must be a finite (..., n, n) array; got shape {g.shape}", g.shape
        )
    diag = np.diagonal(g, axis1=-2, axis2=-1)
    sup = np.diagonal(g, offset=1, axis1=-2, axis2=-1)
    sq = np.concatenate([diag[..., :-1] + diag[..., 1:] - 2.0 * sup, diag[..., -1:]], axis=-1)
    return np.sqrt(np.clip(sq, 0.0, None))


def planar_arm_from_gram(G: ArrayLike, *, atol: float = 1e-9) -> PlanarArm:
    """The planar arm with Gram matrix ``G``, in a normalised base frame.

    ``G`` fixes the arm up to a base rotation and a mirror image (Ch. 2.3). This returns the
    member with ``theta_1 = 0`` (first link along the base x-axis) and the first non-zero
    relative angle in ``(0, pi]``. Link lengths are those of eqs (16)-(17).

    Args:
        G: Gram matrix ``J^T J`` of a planar Jacobian, shape ``(n, n)`` [m^2].
        atol: Absolute tolerance on ``G``'s symmetry and on its eigenvalues beyond the second.

    Returns:
        The arm.

    Raises:
        InvalidArgumentError: If ``G`` is not a finite symmetric square matrix.
        NotPlanarError: If ``G`` has rank above 2 or a negative eigenvalue (beyond ``atol``).
    """
    g = finite_array(G, "Gram matrix G")
    if g.ndim != 2 or g.shape[0] != g.shape[1] or g.shape[0] < 2 or not np.all(np.isfinite(g)):
        raise InvalidArgumentError(
            f"Gram matrix must be a finite (n, n) array with n >= 2; got shape {g.shape}", g.shape
        )
    if not np.allclose(g, g.T, atol=atol, rtol=0.0):
        raise InvalidArgumentError("Gram matrix must be symmetric", g)
    lam, V = np.linalg.eigh(g)
    if lam[0] < -atol or (g.shape[0] > 2 and lam[-3] > atol):
        raise NotPlanarError(
            "Gram matrix is not that of a planar Jacobian (needs rank <= 2, positive "
            f"semi-definite); eigenvalues {np.round(lam, 12).tolist()}",
            g,
        )
    J = np.sqrt(np.clip(lam[-2:], 0.0, None))[:, None] * V[:, -2:].T
    arm = planar_arm(J)
    theta = arm.theta.copy()
    theta[0] = 0.0
    nz = np.flatnonzero(np.abs(theta[1:]) > 1e-12)
    if nz.size and theta[1 + nz[0]] < 0:
        theta = -theta
        theta[theta <= -math.pi + 1e-15] = math.pi
    return PlanarArm(link_lengths=link_lengths_from_gram(g), theta=theta)
