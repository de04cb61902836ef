"""Pluggable local measures of a Jacobian: ``K``, relative manipulability, or your own.

The reference optimises ``K`` (eq 5), the worst-case ``sigma_m`` after locked joints; its Chapter
2 notes that any local measure defines an optimal Jacobian the same way. This module makes the
measure a parameter (docs/core.md, Other local measures):

* ``"k"`` -- :func:`~fault_tolerant_design.core.measures.fault_tolerance_index`;
* ``"relative-manipulability"`` -- the worst-case ratio of Yoshikawa manipulabilities
  ``min_F prod sigma(^F J) / prod sigma(J)`` (:func:`relative_manipulability`);
* a callable taking a Jacobian stack ``(B, m, n)`` and returning ``(B,)`` values.

By the matrix determinant lemma, ``prod sigma(^F J)^2 / prod sigma(J)^2 = det(P_N[F, F])`` with
``P_N = I - J^+ J`` the null-space projector, so for one failure the ratio is the norm of row
``f`` of an orthonormal null-space basis, ``sqrt(1 - j_f^T (J J^T)^{-1} j_f)``: the
equal-null-row-norm condition of Section 2.2 reappears as the optimum of this measure too.
Values are computed that way, from one SVD per Jacobian (absolute accuracy ``eps``, as the
ratio of singular-value products it equals); every function is batched. The ratio is homogeneous
of degree 0 in ``J``: each Jacobian is scaled by an exact power of two into ``[0.5, 1)``
(:func:`~fault_tolerant_design.core.jacobians.unit_exponents`, the scaling of every measure)
before its SVD, so entries from 1e-308 to 1.8e308 give the same value as ``J`` of order one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import _unit_exponents, as_jacobian
from fault_tolerant_design.core.measures import failure_sets, fault_tolerance_index
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "LOCAL_MEASURES",
    "LocalMeasure",
    "MeasureFunction",
    "check_measure",
    "local_measure",
    "relative_manipulability",
    "relative_manipulability_after_failure",
]

LocalMeasure = Literal["k", "relative-manipulability"]
#: The named local measures, in the order the CLI lists them.
LOCAL_MEASURES: tuple[LocalMeasure, ...] = get_args(LocalMeasure)
#: A user measure: Jacobian stack ``(B, m, n)`` -> values ``(B,)``.
MeasureFunction = Callable[[NDArray[np.float64]], ArrayLike]

_RANK_TOL = 1e-12  # relative to sigma_1: below it J is singular and the ratio is taken as 0


def check_measure(measure: object) -> LocalMeasure | MeasureFunction:
    """Validate a measure argument: one of :data:`LOCAL_MEASURES` or a callable.

    Raises:
        InvalidArgumentError: If ``measure`` is neither; the message lists the valid names.
    """
    if callable(measure):
        return measure  # type: ignore[return-value]
    if isinstance(measure, str) and measure in LOCAL_MEASURES:
        return measure  # type: ignore[return-value]
    raise InvalidArgumentError(
        f"unknown measure {measure!r}; valid: {', '.join(LOCAL_MEASURES)} "
        "(or, from Python, a callable on a (B, m, n) Jacobian stack)",
        measure,
    )


def relative_manipulability_after_failure(J: ArrayLike, k: int = 1) -> NDArray[np.float64]:
    """``prod sigma(^F J) / prod sigma(J)`` for every failure set of ``failure_sets(n, k)``.

    Args:
        J: Jacobian(s), shape ``(..., m, n)`` with ``n > m``.
        k: Number of simultaneously locked joints, ``0 <= k < n``. Zero where ``n - k < m``
            and where ``J`` itself is singular (``sigma_m <= 1e-12 sigma_1``).

    Returns:
        Shape ``(..., binom(n, k))``, values in ``[0, 1]``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array or ``n <= m``.
        InvalidArgumentError: If ``k`` is out of range.
    """
    A = as_jacobian(J, redundant=True)
    m, n = A.shape[-2:]
    sets = failure_sets(n, k)
    out = np.zeros((*A.shape[:-2], sets.shape[0]))
    if n - k < m or out.size == 0:
        return out
    A = np.ldexp(A, -_unit_exponents(A)[..., None, None])  # degree 0: nothing to scale back
    _, s, Vt = np.linalg.svd(A)  # s (..., m), Vt (..., n, n)
    N = Vt[..., m:, :]  # orthonormal null-space basis, as rows (..., n - m, n)
    if k == 1:
        val = np.sqrt(np.einsum("...rf,...rf->...f", N, N))  # row norms of the basis
    else:
        NF = np.moveaxis(N[..., :, sets], -2, -3)  # (..., C, n - m, k)
        val = np.sqrt(np.clip(np.linalg.det(np.swapaxes(NF, -1, -2) @ NF), 0.0, None))
    ok = s[..., -1] > _RANK_TOL * s[..., 0]
    out[...] = np.where(ok[..., None], val, 0.0)
    return np.clip(out, 0.0, 1.0)


def relative_manipulability(J: ArrayLike, k: int = 1) -> NDArray[np.float64]:
    """Worst-case relative manipulability ``min_F prod sigma(^F J) / prod sigma(J)``.

    Args:
        J: Jacobian(s), shape ``(..., m, n)`` with ``n > m``.
        k: Number of simultaneously locked joints.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array or ``n <= m``.
        InvalidArgumentError: If ``k`` is out of range.
    """
    return np.min(relative_manipulability_after_failure(J, k), axis=-1)


def local_measure(
    J: ArrayLike, measure: LocalMeasure | MeasureFunction = "k", k: int = 1
) -> NDArray[np.float64]:
    """The local measure ``measure`` of every Jacobian of a stack.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.
        measure: ``"k"`` (eq 5, ``k`` locked joints), ``"relative-manipulability"`` or a
            callable ``(B, m, n) -> (B,)`` (``k`` is not passed to it).
        k: Number of simultaneously locked joints for the named measures.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidArgumentError: If ``measure`` is unknown, or a callable returns values of the
            wrong shape or non-finite values.
        InvalidJacobianError: If ``J`` is invalid for the measure.
    """
    fn = check_measure(measure)
    if fn == "k":
        return np.asarray(fault_tolerance_index(J, k), dtype=np.float64)
    if fn == "relative-manipulability":
        return relative_manipulability(J, k)
    A = as_jacobian(J)
    flat = A.reshape(-1, *A.shape[-2:])
    try:
        vals = np.asarray(fn(flat), dtype=np.float64)  # type: ignore[operator]
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(
            f"measure callable failed on a {flat.shape} stack: {exc}", fn
        ) from exc
    if vals.shape != (flat.shape[0],) or not np.all(np.isfinite(vals)):
        raise InvalidArgumentError(
            f"measure callable must return {flat.shape[0]} finite values for a {flat.shape} "
            f"stack; got shape {vals.shape}",
            fn,
        )
    return vals.reshape(A.shape[:-2])
