"""The full local fault-tolerance report of one Jacobian with an optimality verdict (Section 2.2).

:func:`measure` (``ftd measure``) gives ``K`` (eq 5) for ``k`` locked joints through
:func:`~fault_tolerant_design.core.measures.sigma_after_failure`, the critical failure sets, the
isotropy and the single-failure bound of eq (6), and checks the optimality criteria of Section
2.2 (isotropic, equal column norms, equal null-space row norms), with one sentence for each
that fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import _unit_exponents, as_jacobian, from_unit
from fault_tolerant_design.core.measures import CHUNK_ENTRIES, failure_sets, sigma_after_failure
from fault_tolerant_design.errors import InvalidArgumentError, InvalidJacobianError
from fault_tolerant_design.validation import check_work

__all__ = [
    "FaultToleranceReport",
    "measure",
]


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
        optimal: Isotropic, equal column norms and equal null-space row norms (and at least ``m``
            columns left after the failures) -- the criteria of
            Section 2.2, which make ``K`` attain the bound of eq (6) for one failure. For
            ``failures > 1`` they are necessary, not sufficient (Section 5.2 adds a spreading
            condition on the null-space rows that is not checked).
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


def _work_bytes(m: int, n: int, k: int) -> float:
    """Peak memory of :func:`measure` [bytes]: the failure sets and a chunk of reduced matrices."""
    sets = math.comb(n, k)
    return 8.0 * (sets * (k + 2) + min(sets * m * (n - k), 4 * CHUNK_ENTRIES) + n * n)


def measure(J: ArrayLike, failures: int = 1, *, tolerance: float = 1e-6) -> FaultToleranceReport:
    """Full local fault-tolerance report of one Jacobian, with an optimality verdict.

    Args:
        J: Jacobian, shape ``(m, n)`` with ``n > m``.
        failures: Number of simultaneously locked joints, ``1 <= failures < n``.
        tolerance: Relative tolerance for equalities (singular values, norms, critical sets).

    Returns:
        The report.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array or ``n <= m``, or if
            ``sigma_1`` (which bounds every reported length) is beyond the float64 range.
        InvalidArgumentError: If ``failures`` or ``tolerance`` is out of range.
    """
    A = as_jacobian(J, batched=False)
    m, n = A.shape
    k = _check_arguments(A, failures, tolerance)
    check_work(
        f"{m} x {n} Jacobian with {k} locked joint(s)", math.comb(n, k), _work_bytes(m, n, k)
    )
    # Exact power-of-two scaling (no overflow near 1e308, no underflow near 1e-308), the one of
    # every measure: the verdict is decided on the scaled matrix (`_u` values, scale-free), and
    # the reported lengths are scaled back by `from_unit`, refused where a true value is beyond
    # the float64 range (sigma_1 bounds them all).
    e = _unit_exponents(A)
    A = np.ldexp(A, -e)
    _U, s, Vt = np.linalg.svd(A)
    sig_u = s[:m]
    s1_u = float(sig_u[0])
    scale = s1_u if s1_u > 0 else 1.0
    sets = failure_sets(n, k)
    saf_u = sigma_after_failure(A, k)
    K_u = float(np.min(saf_u))
    crit = tuple(
        tuple(int(j) + 1 for j in sets[i]) for i in np.flatnonzero(saf_u <= K_u + tolerance * scale)
    )
    rank_def = bool(sig_u[-1] <= tolerance * scale)
    isotropic = bool(not rank_def and sig_u[0] - sig_u[-1] <= tolerance * scale)
    norms_u = np.linalg.norm(A, axis=0)
    eq_cols = bool(norms_u.max() - norms_u.min() <= tolerance * max(norms_u.max(), 1e-300))
    N = Vt[m:].T  # (n, n - m) orthonormal null-space basis (when rank m)
    rn = np.linalg.norm(N, axis=1)
    eq_null = bool(not rank_def and rn.max() - rn.min() <= tolerance * max(rn.max(), 1e-300))
    too_many = n - k < m
    sig = from_unit(sig_u, e, "sigma_1")
    saf = from_unit(saf_u, e, f"sigma_m after {k} locked joint(s)")
    norms = from_unit(norms_u, e, "a column norm")
    reasons = _reasons(
        sig, norms, rn, k, tolerance, rank_def=rank_def, isotropic=isotropic, eq_cols=eq_cols,
        eq_null=eq_null, too_many=too_many,
    )  # fmt: skip
    bound = (
        float(from_unit(s1_u * math.sqrt((n - m) / n), e, "the bound of eq 6"))
        if (isotropic and k == 1)
        else None
    )
    optimal = isotropic and eq_cols and eq_null and not rank_def and not too_many
    return FaultToleranceReport(
        K=float(from_unit(K_u, e, f"K for {k} locked joint(s)")),
        failures=k,
        shape=(m, n),
        sigma=sig.copy(),
        failure_sets=sets + 1,
        sigma_after_failure=saf,
        critical=crit,
        isotropy=float(sig_u[-1] / s1_u) if s1_u > 0 else 0.0,
        bound=bound,
        rank_deficient=rank_def,
        isotropic=isotropic,
        equal_column_norms=eq_cols,
        equal_null_row_norms=eq_null,
        optimal=optimal,
        reasons=reasons,
        tolerance=float(tolerance),
    )


def _check_arguments(A: NDArray[np.float64], failures: object, tolerance: object) -> int:
    """The number of failures ``k`` after checking ``A`` is redundant and the arguments in range.

    Raises:
        InvalidJacobianError: If ``n <= m``.
        InvalidArgumentError: If ``failures`` or ``tolerance`` is out of range.
    """
    m, n = A.shape
    if n <= m:
        raise InvalidJacobianError(
            f"Jacobian must be redundant (more columns than rows); got shape {m}x{n}", A.shape
        )
    if (
        isinstance(failures, bool)
        or not isinstance(failures, (int, np.integer))
        or not 1 <= failures < n
    ):
        raise InvalidArgumentError(
            f"failures must be an integer in 1..{n - 1} for {n} joints; got {failures!r}", failures
        )
    if isinstance(tolerance, bool) or not (
        isinstance(tolerance, (int, float, np.floating)) and 0 < tolerance < 1
    ):
        raise InvalidArgumentError(f"tolerance must be in (0, 1); got {tolerance!r}", tolerance)
    return int(failures)


def _reasons(
    sig: NDArray[np.float64],
    norms: NDArray[np.float64],
    rn: NDArray[np.float64],
    k: int,
    tolerance: float,
    *,
    rank_def: bool,
    isotropic: bool,
    eq_cols: bool,
    eq_null: bool,
    too_many: bool,
) -> tuple[str, ...]:
    """One sentence for each optimality condition that fails (Section 2.2).

    Args:
        sig: Singular values ``(m,)``, largest first.
        norms: Column norms ``(n,)``.
        rn: Row norms of the orthonormal null-space basis ``(n,)``.
        k: Number of locked joints.
        tolerance: The relative tolerance.
        rank_def: ``sigma_m <= tolerance sigma_1``.
        isotropic: All singular values equal.
        eq_cols: All column norms equal.
        eq_null: All null-space row norms equal.
        too_many: Fewer than ``m`` columns are left after ``k`` failures.
    """
    m, n = len(sig), len(norms)
    scale = float(sig[0]) if sig[0] > 0 else 1.0
    reasons: list[str] = []
    if rank_def:
        reasons.append(
            f"J is rank deficient (sigma_{m} = {sig[-1]:.3g} <= {tolerance:g} * sigma_1), so K = 0 "
            "and J is not isotropic"
        )
    if not isotropic and not rank_def:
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
    if too_many:
        reasons.append(
            f"after {k} locked joints only {n - k} column(s) remain for a {m}-dimensional task, "
            "so K = 0 for every J"
        )
    return tuple(reasons)
