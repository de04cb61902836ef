"""Null-space algebra, batched over Jacobians: pseudoinverse, projector, DLS, gradient projection.

Everything takes Jacobians of shape ``(..., m, n)`` and works on the whole batch at once. This is
pure linear algebra (no kinematics): the IK built on it lives in
:mod:`fault_tolerant_design.analysis.selfmotion.ik`.

* :func:`pseudoinverse`, :func:`nullspace_basis`, :func:`nullspace_projector` -- from the SVD
  ``J = U D V^T``: ``P = sum_{i > r} v_i v_i^T = I - J^+ J`` (eq 130).
* :func:`damped_least_squares` -- ``J^T (J J^T + lambda I)^{-1} x`` (eq 126), the minimiser of
  ``||x - J q'||^2 + lambda ||q'||^2`` (eq 127 prints ``lambda^2``; see ``docs/errata.md``).
* :func:`project_gradient` -- ``(I - J^+ J) grad`` (eq 115) of any objective;
  :func:`gradient_projection_rate` -- ``J^+ x' + P grad`` (eq 130).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import as_jacobian
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_array, finite_float

__all__ = [
    "damped_least_squares",
    "gradient_projection_rate",
    "nullspace_basis",
    "nullspace_projector",
    "project_gradient",
    "pseudoinverse",
]


def _rank_tol(s: NDArray[np.float64], rtol: float) -> NDArray[np.float64]:
    return np.asarray(rtol * np.maximum(s[..., :1], 1e-300))


def pseudoinverse(J: ArrayLike, rcond: float = 1e-12) -> NDArray[np.float64]:
    """Moore-Penrose pseudoinverse ``J^+`` (singular values below ``rcond * sigma_1`` dropped).

    Args:
        J: Shape ``(..., m, n)``.
        rcond: Relative cut-off.

    Returns:
        Shape ``(..., n, m)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``rcond`` is not a finite number in ``[0, 1]``.
    """
    A = as_jacobian(J)
    rcond = finite_float(rcond, "rcond", minimum=0.0, maximum=1.0)
    U, s, Vt = np.linalg.svd(A, full_matrices=False)
    keep = s > _rank_tol(s, rcond)
    sinv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
    return np.asarray(np.swapaxes(Vt, -1, -2) @ (sinv[..., :, None] * np.swapaxes(U, -1, -2)))


def nullspace_basis(J: ArrayLike, rank_tolerance: float = 1e-10) -> NDArray[np.float64]:
    """Orthonormal null-space basis ``[v_{m+1} .. v_n]`` for full-rank ``J`` (last columns of V).

    Args:
        J: Shape ``(..., m, n)`` with ``n > m``.
        rank_tolerance: Unused singular directions below ``rank_tolerance * sigma_1`` are
            *not* added (the basis always has ``n - m`` columns); see :func:`nullspace_projector`
            for the rank-revealing projector.

    Returns:
        Shape ``(..., n, n - m)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``n <= m``.
    """
    A = as_jacobian(J)
    m, n = A.shape[-2:]
    if n <= m:
        raise InvalidArgumentError(f"J must have more columns than rows; got {m}x{n}", A.shape)
    del rank_tolerance
    _, _, Vt = np.linalg.svd(A, full_matrices=True)
    return np.asarray(np.swapaxes(Vt[..., m:, :], -1, -2))


def nullspace_projector(J: ArrayLike, rank_tolerance: float = 1e-10) -> NDArray[np.float64]:
    """Null-space projector ``sum_{i > r} v_i v_i^T`` (eq 130) = ``I - J^+ J``.

    Args:
        J: Shape ``(..., m, n)``.
        rank_tolerance: ``r`` counts singular values above ``rank_tolerance * sigma_1``.

    Returns:
        Shape ``(..., n, n)``, symmetric and idempotent.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``rank_tolerance`` is not a finite number in ``[0, 1]``.
    """
    A = as_jacobian(J)
    rank_tolerance = finite_float(rank_tolerance, "rank_tolerance", minimum=0.0, maximum=1.0)
    n = A.shape[-1]
    _, s, Vt = np.linalg.svd(A, full_matrices=True)
    sfull = np.zeros((*s.shape[:-1], n))
    sfull[..., : s.shape[-1]] = s
    null = sfull <= _rank_tol(s, rank_tolerance)  # (..., n)
    V = np.swapaxes(Vt, -1, -2)
    return np.asarray((V * null[..., None, :]) @ Vt)


def project_gradient(
    J: ArrayLike, gradient: ArrayLike, rank_tolerance: float = 1e-10
) -> NDArray[np.float64]:
    """Project an objective's gradient onto the null space: ``(I - J^+ J) grad`` (eq 115).

    Args:
        J: Shape ``(..., m, n)``.
        gradient: Shape ``(..., n)``.
        rank_tolerance: See :func:`nullspace_projector`.

    Returns:
        Shape ``(..., n)``: a joint rate that leaves the task coordinates fixed (to first order).

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``gradient`` does not match ``J``.
    """
    P = nullspace_projector(J, rank_tolerance)
    g = finite_array(gradient, "gradient")
    if g.ndim < 1 or g.shape[-1] != P.shape[-1]:
        raise InvalidArgumentError(
            f"gradient must have last dimension {P.shape[-1]}; got {g.shape}", g.shape
        )
    return np.asarray((P @ g[..., :, None])[..., 0])


def gradient_projection_rate(
    J: ArrayLike, task_rate: ArrayLike, gradient: ArrayLike, rank_tolerance: float = 1e-10
) -> NDArray[np.float64]:
    """``q' = J^+ x' + (sum_{i > r} v_i v_i^T) grad`` (eq 130).

    Args:
        J: Shape ``(..., m, n)``.
        task_rate: Desired task velocity ``x'``, shape ``(..., m)``.
        gradient: Objective gradient, shape ``(..., n)``.
        rank_tolerance: See :func:`nullspace_projector`.

    Returns:
        Shape ``(..., n)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``task_rate`` or ``gradient`` does not match ``J``.
    """
    A = as_jacobian(J)
    x = finite_array(task_rate, "task_rate")
    if x.ndim < 1 or x.shape[-1] != A.shape[-2]:
        raise InvalidArgumentError(
            f"task_rate must have last dimension {A.shape[-2]}; got {x.shape}", x.shape
        )
    Jp = pseudoinverse(A, rank_tolerance)
    return np.asarray(
        (Jp @ x[..., :, None])[..., 0] + project_gradient(A, gradient, rank_tolerance)
    )


def damped_least_squares(J: ArrayLike, task_rate: ArrayLike, damping: float) -> NDArray[np.float64]:
    """Damped least squares ``q' = J^T (J J^T + lambda I)^{-1} x'`` (eq 126).

    Args:
        J: Shape ``(..., m, n)``.
        task_rate: ``x'``, shape ``(..., m)``.
        damping: ``lambda >= 0``, added to ``J J^T`` as printed in eq 126 (so in the units of
            ``J J^T``; see :mod:`fault_tolerant_design.analysis.selfmotion.ik`); ``0`` gives ``J^+ x'``.

    Returns:
        Shape ``(..., n)``: the minimiser of ``||x' - J q'||^2 + lambda ||q'||^2``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``damping`` is negative or ``task_rate`` does not match.
    """
    A = as_jacobian(J)
    damping = finite_float(damping, "damping", minimum=0.0)
    x = finite_array(task_rate, "task_rate")
    m = A.shape[-2]
    if x.ndim < 1 or x.shape[-1] != m:
        raise InvalidArgumentError(
            f"task_rate must have last dimension {m}; got {x.shape}", x.shape
        )
    if damping == 0:
        return np.asarray((pseudoinverse(A) @ x[..., :, None])[..., 0])
    M = A @ np.swapaxes(A, -1, -2) + damping * np.eye(m)
    y = np.linalg.solve(M, x[..., :, None])
    return np.asarray((np.swapaxes(A, -1, -2) @ y)[..., 0])
