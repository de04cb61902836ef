"""Local fault-tolerance measures of a Jacobian (Chapter 2.2 of the reference).

For a Jacobian ``J`` (``m x n``, ``n > m``) and a number ``k`` of simultaneously locked joints,
the post-failure Jacobian ``^F J`` drops the columns in the failure set ``F`` (``|F| = k``).
The fault-tolerance measure is (eq 5, generalised to ``k`` failures)

    K_k(J) = min over F of sigma_m(^F J),

the worst-case minimum singular value after any ``k`` locked joints. If fewer than ``m`` columns
remain, ``sigma_m`` is zero.

Every function here is batched: ``J`` of shape ``(..., m, n)`` gives results of shape ``(...)``
(or ``(..., C)`` for per-failure-set values, ``C = binom(n, k)``), computed without Python loops
over the batch.

Accuracy: singular values are computed by a Gram-matrix eigenvalue route, which is fast but
has an absolute error of about ``eps * ||J||^2 / sigma`` -- near ``sigma = 0`` it loses relative
accuracy (``sqrt(eps) ||J||`` absolute). Every value below ``1e-3 ||J||`` is therefore recomputed
by an SVD of the reduced matrix, so small values (e.g. ``K = 0`` of a structurally singular arm)
come out at the ``eps ||J||`` level. ``method="svd"`` forces SVD everywhere.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from functools import cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidArgumentError, InvalidJacobianError
from .jacobians import as_jacobian

__all__ = [
    "FaultToleranceReport",
    "Method",
    "failure_sets",
    "fault_tolerance_index",
    "isotropy_index",
    "measure",
    "sigma_after_failure",
    "singular_values",
]

Method = Literal["auto", "svd", "gram"]

_RECHECK = 1e-3  # relative threshold below which the Gram route is redone by SVD


@cache
def _failure_sets_cached(n: int, k: int) -> NDArray[np.intp]:
    sets = np.array(list(itertools.combinations(range(n), k)), dtype=np.intp)
    return sets.reshape(-1, k)


def failure_sets(n: int, k: int = 1) -> NDArray[np.intp]:
    """All ``k``-subsets of ``n`` joints, 0-based, in lexicographic order.

    Args:
        n: Number of joints.
        k: Number of simultaneously locked joints, ``0 <= k < n``.

    Returns:
        Integer array of shape ``(binom(n, k), k)``.

    Raises:
        InvalidArgumentError: If ``k`` is not in ``0..n-1``.
    """
    if not (isinstance(k, (int, np.integer)) and 0 <= k < n):
        raise InvalidArgumentError(
            f"number of failures must be an integer in 0..{n - 1} for {n} joints; got {k!r}", k
        )
    return _failure_sets_cached(int(n), int(k)).copy()


@cache
def _kept_columns(n: int, k: int) -> NDArray[np.intp]:
    sets = _failure_sets_cached(n, k)
    keep = [[c for c in range(n) if c not in set(s)] for s in sets.tolist()]
    return np.array(keep, dtype=np.intp).reshape(len(sets), n - k)


def singular_values(J: ArrayLike) -> NDArray[np.float64]:
    """Singular values of ``J``, largest first.

    Args:
        J: Shape ``(..., m, n)``.

    Returns:
        Shape ``(..., min(m, n))``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    A = as_jacobian(J)
    return np.asarray(np.linalg.svd(A, compute_uv=False), dtype=np.float64)


def _sigma_min_svd(R: NDArray[np.float64], m: int) -> NDArray[np.float64]:
    """m-th singular value of each ``(m, p)`` matrix in ``R`` (zero where ``p < m``)."""
    if R.shape[-1] < m:
        return np.zeros(R.shape[:-2])
    return np.asarray(np.linalg.svd(R, compute_uv=False)[..., m - 1], dtype=np.float64)


def sigma_after_failure(
    J: ArrayLike, k: int = 1, *, method: Method = "auto"
) -> NDArray[np.float64]:
    """``sigma_m`` of every post-failure Jacobian, one per failure set of :func:`failure_sets`.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.
        k: Number of simultaneously locked joints, ``0 <= k < n``.
        method: ``"auto"`` (Gram eigenvalues, small values redone by SVD), ``"svd"`` or ``"gram"``.

    Returns:
        Shape ``(..., binom(n, k))``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``k`` is out of range or ``method`` unknown.
    """
    A = as_jacobian(J)
    m, n = A.shape[-2:]
    failure_sets(n, k)  # validates k
    if method not in ("auto", "svd", "gram"):
        raise InvalidArgumentError(
            f"unknown method {method!r}; valid: 'auto', 'svd', 'gram'", method
        )
    keep = _kept_columns(n, k)
    p = n - k
    if p < m:
        return np.zeros((*A.shape[:-2], keep.shape[0]))
    R = A[..., :, keep]  # (..., m, C, p)
    R = np.moveaxis(R, -2, -3)  # (..., C, m, p)
    if method == "svd":
        return _sigma_min_svd(R, m)
    # Gram route on the smaller side: m x m (R R^T) when m <= p.
    M = R @ np.swapaxes(R, -1, -2)
    lam = np.linalg.eigvalsh(M)[..., 0]
    sig = np.sqrt(np.clip(lam, 0.0, None))
    if method == "gram":
        return sig
    scale = np.sqrt(np.max(np.sum(A * A, axis=-2), axis=-1, keepdims=True) * n)  # >= ||J||
    low = sig < _RECHECK * scale
    if np.any(low):
        sig = sig.copy()
        sig[low] = _sigma_min_svd(R[low], m)
    return sig


def fault_tolerance_index(
    J: ArrayLike, k: int = 1, *, method: Method = "auto"
) -> NDArray[np.float64]:
    """The fault-tolerance measure ``K_k`` (eq 5): worst ``sigma_m`` over all ``k``-failure sets.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.
        k: Number of simultaneously locked joints.
        method: See :func:`sigma_after_failure`.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``k`` is out of range or ``method`` unknown.
    """
    return np.min(sigma_after_failure(J, k, method=method), axis=-1)


def isotropy_index(J: ArrayLike) -> NDArray[np.float64]:
    """Isotropy index ``sigma_m / sigma_1`` (1 for an isotropic Jacobian, 0 when singular).

    Args:
        J: Shape ``(..., m, n)``.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    s = singular_values(J)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(s[..., 0] > 0, s[..., -1] / np.where(s[..., 0] > 0, s[..., 0], 1.0), 0.0)
    return out


@dataclass(frozen=True)
class FaultToleranceReport:
    """Local fault tolerance of one Jacobian.

    Attributes:
        K: Worst-case ``sigma_m`` after ``failures`` locked joints (eq 5).
        failures: Number ``k`` of simultaneously locked joints.
        shape: ``(m, n)`` of the Jacobian.
        sigma: Singular values of ``J``, largest first, shape ``(m,)``.
        failure_sets: Locked joints of each failure set, 1-based, shape ``(C, k)``.
        sigma_after_failure: ``sigma_m`` of each post-failure Jacobian, shape ``(C,)``.
        critical: The failure sets (1-based) attaining ``K`` within ``tolerance``.
        isotropy: ``sigma_m / sigma_1``.
        bound: Single-failure bound ``sigma sqrt((n - m) / n)`` (eq 6) when ``J`` is isotropic and
            ``failures == 1``; ``None`` otherwise.
        rank_deficient: Whether ``sigma_m <= tolerance * sigma_1`` (then ``K = 0``).
        isotropic: All singular values equal within ``tolerance`` (relative to ``sigma_1``).
        equal_column_norms: All column norms equal within ``tolerance``.
        equal_null_row_norms: All rows of an orthonormal null-space basis have equal norms.
        optimal: Isotropic, equal column norms and equal null-space row norms.
        reasons: One sentence for each condition that fails (empty when optimal).
        tolerance: The relative tolerance used for every comparison.
    """

    K: float
    failures: int
    shape: tuple[int, int]
    sigma: NDArray[np.float64]
    failure_sets: NDArray[np.intp]
    sigma_after_failure: NDArray[np.float64]
    critical: tuple[tuple[int, ...], ...]
    isotropy: float
    bound: float | None
    rank_deficient: bool
    isotropic: bool
    equal_column_norms: bool
    equal_null_row_norms: bool
    optimal: bool
    reasons: tuple[str, ...] = field(default=())
    tolerance: float = 1e-6

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary (1-based joint numbers)."""
        return {
            "K": self.K,
            "failures": self.failures,
            "shape": list(self.shape),
            "sigma": self.sigma.tolist(),
            "sigma_after_failure": [
                {"locked": [int(j) for j in fs], "sigma_min": float(v)}
                for fs, v in zip(self.failure_sets.tolist(), self.sigma_after_failure, strict=True)
            ],
            "critical": [list(c) for c in self.critical],
            "isotropy": self.isotropy,
            "bound": self.bound,
            "rank_deficient": self.rank_deficient,
            "isotropic": self.isotropic,
            "equal_column_norms": self.equal_column_norms,
            "equal_null_row_norms": self.equal_null_row_norms,
            "optimal": self.optimal,
            "reasons": list(self.reasons),
            "tolerance": self.tolerance,
        }


def measure(J: ArrayLike, failures: int = 1, *, tolerance: float = 1e-6) -> FaultToleranceReport:
    """Full local fault-tolerance report of one Jacobian, with an optimality verdict.

    Args:
        J: Jacobian, shape ``(m, n)`` with ``n > m``.
        failures: Number of simultaneously locked joints, ``1 <= failures < n``.
        tolerance: Relative tolerance for equalities (singular values, norms, critical sets).

    Returns:
        The report.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array or ``n <= m``.
        InvalidArgumentError: If ``failures`` or ``tolerance`` is out of range.
    """
    A = as_jacobian(J, batched=False)
    m, n = A.shape
    if n <= m:
        raise InvalidJacobianError(
            f"Jacobian must be redundant (more columns than rows); got shape {m}x{n}", A.shape
        )
    if not isinstance(failures, (int, np.integer)) or not 1 <= failures < n:
        raise InvalidArgumentError(
            f"failures must be an integer in 1..{n - 1} for {n} joints; got {failures!r}", failures
        )
    if not (isinstance(tolerance, (int, float)) and 0 < tolerance < 1):
        raise InvalidArgumentError(f"tolerance must be in (0, 1); got {tolerance!r}", tolerance)
    k = int(failures)
    _U, s, Vt = np.linalg.svd(A)
    sig = s[:m]
    s1 = float(sig[0])
    scale = s1 if s1 > 0 else 1.0
    sets = failure_sets(n, k)
    saf = sigma_after_failure(A, k)
    K = float(np.min(saf))
    crit = tuple(
        tuple(int(j) + 1 for j in sets[i]) for i in np.flatnonzero(saf <= K + tolerance * scale)
    )
    rank_def = bool(sig[-1] <= tolerance * scale)
    isotropic = bool(sig[0] - sig[-1] <= tolerance * scale)
    norms = np.linalg.norm(A, axis=0)
    eq_cols = bool(norms.max() - norms.min() <= tolerance * max(norms.max(), 1e-300))
    N = Vt[m:].T  # (n, n - m) orthonormal null-space basis (when rank m)
    rn = np.linalg.norm(N, axis=1)
    eq_null = bool(not rank_def and rn.max() - rn.min() <= tolerance * max(rn.max(), 1e-300))
    reasons: list[str] = []
    if rank_def:
        reasons.append(
            f"J is rank deficient (sigma_{m} = {sig[-1]:.3g} <= {tolerance:g} * sigma_1), so K = 0"
        )
    if not isotropic:
        reasons.append(
            f"not isotropic: singular values range from {sig[-1]:.6g} to {sig[0]:.6g} "
            f"(relative spread {(sig[0] - sig[-1]) / scale:.3g} > tolerance {tolerance:g})"
        )
    if not eq_cols:
        reasons.append(
            f"column norms differ: {norms.min():.6g} to {norms.max():.6g} (tolerance {tolerance:g})"
        )
    if not eq_null:
        if rank_def:
            reasons.append("null-space row norms undefined for a rank-deficient J")
        else:
            reasons.append(
                f"null-space row norms differ: {rn.min():.6g} to {rn.max():.6g} "
                f"(should all be sqrt((n-m)/n) = {math.sqrt((n - m) / n):.6g} when optimal)"
            )
    bound = s1 * math.sqrt((n - m) / n) if (isotropic and k == 1) else None
    optimal = isotropic and eq_cols and eq_null and not rank_def
    return FaultToleranceReport(
        K=K,
        failures=k,
        shape=(m, n),
        sigma=sig.copy(),
        failure_sets=sets + 1,
        sigma_after_failure=saf,
        critical=crit,
        isotropy=float(sig[-1] / s1) if s1 > 0 else 0.0,
        bound=bound,
        rank_deficient=rank_def,
        isotropic=isotropic,
        equal_column_norms=eq_cols,
        equal_null_row_norms=eq_null,
        optimal=optimal,
        reasons=tuple(reasons),
        tolerance=float(tolerance),
    )
