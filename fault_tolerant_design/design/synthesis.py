"""Synthesis of optimally fault-tolerant revolute Jacobians (Section 7.2, eqs 98-99; Section 8.2).

An ``m x n`` Jacobian is sought whose columns are realisable by revolute joints:

* ``m = 6`` (full pose): columns ``[v_i; w_i]`` with ``||v_i|| = ||w_i|| = 1`` and
  ``v_i . w_i = 0`` (``3n`` constraints; unit ``v_i`` because isotropy with equal column norms
  requires it, Section 7.2). The isotropic value is ``sigma = sqrt(2n / 6) = sqrt(n / 3)``.
* ``m = 2, 3`` (planar, positioning): any column is the velocity of some revolute joint; equal
  norms ``||j_i|| = 1`` (``n`` constraints), isotropic value ``sigma = sqrt(n / m)``.

Two objectives, both solved by scipy's SLSQP (or trust-constr) with analytic gradients
(``tests/test_synthesis.py`` checks them against finite differences):

* ``"isotropy"`` (approach 1, eq 98): minimise the sum of squares of the ``m (m + 1) / 2``
  unique entries of ``J J^T - sigma^2 I`` subject to the column constraints.
* ``"max-k"`` (approach 2, eq 99): starting from the approach-1 optimum of the same start,
  maximise ``K`` subject to the column constraints, all ``^f sigma_m`` equal, and all rows of the
  null-space basis ``N`` of equal norm (``P_ii = (n - m) / n`` with ``P = I - J^+ J``; for
  ``n = m + 1`` the null-vector components of equal magnitude). One constraint of each family is
  implied by the others and dropped, so the constraint Jacobian has full rank.

Every start is a pure function of ``(start index, numpy Generator)``; generators come from
``SeedSequence(seed).spawn(starts)``, so the optima do not depend on how the starts are chunked.
The eq 6 bound is ``sigma sqrt((n - m) / n)``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.measures import sigma_after_failure, singular_values
from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError
from fault_tolerant_design.execution.job import chunk_rng
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import positive_count

__all__ = [
    "APPROACHES",
    "MAX_SYNTHESIS_JOINTS",
    "METHODS",
    "TASK_ROWS",
    "Optimum",
    "approach_cost",
    "best_optimum",
    "column_constraints",
    "eq6_bound",
    "equality_constraints",
    "isotropic_sigma",
    "random_revolute_jacobian",
    "synthesize",
    "synthesize_start",
]

Approach = Literal["isotropy", "max-k"]

#: The objectives: approach 1 (eq 98) and approach 2 (eq 99).
APPROACHES: dict[str, str] = {
    "isotropy": "approach 1 (eq 98): least squares of the unique entries of J J^T - sigma^2 I",
    "max-k": "approach 2 (eq 99): max K with all f-sigma_m equal and equal null-space row norms",
}
#: The scipy methods accepted; ``"auto"`` runs SLSQP for approach 1 and trust-constr for
#: approach 2 (SLSQP's equality subproblem often stalls there as rank-deficient), and retries a
#: failed SLSQP run with trust-constr.
METHODS = ("auto", "SLSQP", "trust-constr")
#: Task names and their number of rows.
TASK_ROWS: dict[str, int] = {"planar": 2, "position": 3, "full": 6}


#: Most joints one synthesis accepts: one start of a 6 x 20 problem (120 variables) takes about
#: a second, a 6 x 24 one about twenty and a 6 x 60 one does not return in minutes (the
#: optimisers' cost grows with a high power of ``m n``).
MAX_SYNTHESIS_JOINTS = 20


def _check_shape(m: int, n: int) -> None:
    if isinstance(m, bool) or m not in (2, 3, 6):
        raise UnknownNameError(
            f"unsupported number of task rows {m!r}; valid: 2 (planar), 3 (position), 6 (full)", m
        )
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n <= m:
        raise InvalidArgumentError(
            f"a redundant arm needs more joints than task rows: got {n!r} joints for {m} rows "
            f"(use at least {m + 1})",
            n,
        )
    if n > MAX_SYNTHESIS_JOINTS:
        raise InvalidArgumentError(
            f"{n} joints is more than a synthesis finishes in reasonable time (at most "
            f"{MAX_SYNTHESIS_JOINTS} joints; a start of a {m} x {MAX_SYNTHESIS_JOINTS} problem "
            "takes about a second, the cost grows with a high power of m n)",
            n,
        )


def isotropic_sigma(m: int, n: int) -> float:
    """``sigma`` of an isotropic ``m x n`` Jacobian with the column norms of this module."""
    return math.sqrt(n * (2.0 if m == 6 else 1.0) / m)


def eq6_bound(m: int, n: int) -> float:
    """The eq 6 bound ``sigma sqrt((n - m) / n)`` on ``K`` for isotropic ``sigma``."""
    _check_shape(m, n)
    return isotropic_sigma(m, n) * math.sqrt((n - m) / n)


# --------------------------------------------------------------------------- constraints


def column_constraints(x: FloatArray, m: int, n: int) -> tuple[FloatArray, FloatArray]:
    """Revolute column constraints ``c(J) = 0`` and their Jacobian ``dc/dx``.

    ``x`` is ``J`` flattened row-major (``J[r, c] = x[r * n + c]``). For ``m = 6``: per column
    ``||v||^2 - 1``, ``||w||^2 - 1``, ``v . w`` (``3n`` values); else ``||j||^2 - 1`` (``n``).

    Returns:
        ``(c (k,), dc/dx (k, m n))``.
    """
    J = x.reshape(m, n)
    cols = np.arange(n)
    if m == 6:
        v, w = J[:3], J[3:]
        c = np.concatenate([np.sum(v * v, 0) - 1, np.sum(w * w, 0) - 1, np.sum(v * w, 0)])
        D = np.zeros((3, n, m, n))
        D[0, cols, :3, cols] = 2 * v.T
        D[1, cols, 3:, cols] = 2 * w.T
        D[2, cols, :3, cols] = w.T
        D[2, cols, 3:, cols] = v.T
        return c, D.reshape(3 * n, m * n)
    c = np.sum(J * J, 0) - 1
    D = np.zeros((n, m, n))
    D[cols, :, cols] = 2 * J.T
    return c, D.reshape(n, m * n)


def _failure_sigmas(J: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``^f sigma_m`` for every ``f`` ``(n,)`` and their gradients w.r.t. ``J`` ``(n, m, n)``."""
    m, n = J.shape
    sig = np.empty(n)
    grad = np.zeros((n, m, n))
    for f in range(n):
        keep = [c for c in range(n) if c != f]
        U, s, Vt = np.linalg.svd(J[:, keep])
        sig[f] = s[m - 1]
        grad[f][:, keep] = np.outer(U[:, m - 1], Vt[m - 1])
    return sig, grad


def _null_row_norms(J: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``P_ii = ||N_i||^2`` of ``P = I - J^+ J`` ``(n,)`` and gradients ``(n, m, n)``.

    ``P_ii = 1 - j_i^T M j_i`` with ``M = (J J^T)^-1``; ``dP_ii/dJ = 2 y (z - e_i)^T`` with
    ``y = M j_i`` and ``z = J^T y``.
    """
    n = J.shape[1]
    M = np.linalg.inv(J @ J.T)
    Y = M @ J  # column i is y_i
    Z = J.T @ Y  # column i is z_i
    P = 1.0 - np.sum(J * Y, axis=0)
    grad = 2.0 * np.einsum("ri,ci->irc", Y, Z - np.eye(n))
    return P, grad


def equality_constraints(
    x: FloatArray, m: int, n: int, approach: Approach
) -> tuple[FloatArray, FloatArray]:
    """All equality constraints of an approach and their Jacobian (see the module docstring)."""
    c, D = column_constraints(x, m, n)
    if approach == "isotropy":
        return c, D
    J = x.reshape(m, n)
    sig, gs = _failure_sigmas(J)
    P, gp = _null_row_norms(J)
    c2 = sig[:-1] - sig[-1]
    D2 = (gs[:-1] - gs[-1]).reshape(n - 1, m * n)
    c3 = P[:-1] - (n - m) / n
    D3 = gp[:-1].reshape(n - 1, m * n)
    return np.concatenate([c, c2, c3]), np.vstack([D, D2, D3])


def approach_cost(x: FloatArray, m: int, n: int, approach: Approach) -> tuple[float, FloatArray]:
    """The cost the synthesis minimises for ``approach`` and its gradient w.r.t. ``x``.

    ``"isotropy"``: ``sum_{i <= j} E_ij^2`` with ``E = J J^T - sigma^2 I``; gradient
    ``2 (E + diag(E)) J``. ``"max-k"``: ``-mean_f ^f sigma_m`` (all equal at a feasible point,
    so it is ``-K`` there); gradient ``-mean_f u_f v_f^T``.
    """
    J = x.reshape(m, n)
    if approach == "isotropy":
        E = J @ J.T - isotropic_sigma(m, n) ** 2 * np.eye(m)
        f = 0.5 * (float(np.sum(E * E)) + float(np.sum(np.diag(E) ** 2)))
        g = 2.0 * (E + np.diag(np.diag(E))) @ J
        return f, g.reshape(-1)
    sig, gs = _failure_sigmas(J)
    return -float(np.mean(sig)), -np.mean(gs, axis=0).reshape(-1)


# --------------------------------------------------------------------------- one start


def random_revolute_jacobian(m: int, n: int, rng: np.random.Generator) -> FloatArray:
    """A random feasible ``m x n`` Jacobian: unit columns (``m = 2, 3``) or unit ``w`` with a
    unit ``v`` perpendicular to it (``m = 6``), directions uniform on the sphere."""
    _check_shape(m, n)
    if m != 6:
        J = rng.standard_normal((m, n))
        return J / np.linalg.norm(J, axis=0)
    w = rng.standard_normal((3, n))
    w /= np.linalg.norm(w, axis=0)
    v = rng.standard_normal((3, n))
    v -= np.sum(v * w, 0) * w
    v /= np.linalg.norm(v, axis=0)
    return np.vstack([v, w])


@dataclass(frozen=True)
class Optimum:
    """One local optimum of a synthesis start.

    Attributes:
        jacobian: ``J``, shape ``(m, n)``, linear rows first.
        K: ``min_f ^f sigma_m`` (eq 5).
        sigma: Singular values, descending ``(m,)``.
        sigma_after_failure: ``^f sigma_m`` for ``f = 1..n`` ``(n,)``.
        objective: Final objective value (approach 1: the sum of squares; approach 2: ``-K``).
        residual: Largest ``|c(J)|`` of the approach's equality constraints.
        approach: ``"isotropy"`` or ``"max-k"``.
        start: Index of the start.
        success: scipy's success flag.
        iterations: Optimiser iterations (approach 2: its own, after approach 1's).
        message: scipy's message.
    """

    jacobian: FloatArray = field(repr=False)
    K: float
    sigma: FloatArray = field(repr=False)
    sigma_after_failure: FloatArray = field(repr=False)
    objective: float
    residual: float
    approach: str
    start: int
    success: bool
    iterations: int
    message: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready entry (``K``, ``sigma``, ``jacobian``, ``objective``, ``residual``, ...)."""
        return {
            "start": self.start,
            "K": self.K,
            "sigma": self.sigma.tolist(),
            "sigma_after_failure": self.sigma_after_failure.tolist(),
            "jacobian": self.jacobian.tolist(),
            "objective": self.objective,
            "residual": self.residual,
            "success": self.success,
            "iterations": self.iterations,
        }


def _solve(
    x0: FloatArray, m: int, n: int, approach: Approach, method: str, maxiter: int
) -> tuple[FloatArray, Any]:
    from scipy.optimize import NonlinearConstraint, minimize

    def fun(x: FloatArray) -> tuple[float, FloatArray]:
        return approach_cost(x, m, n, approach)

    def cfun(x: FloatArray) -> FloatArray:
        return equality_constraints(x, m, n, approach)[0]

    def cjac(x: FloatArray) -> FloatArray:
        return equality_constraints(x, m, n, approach)[1]

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if method == "SLSQP":
            cons: list[Any] = [{"type": "eq", "fun": cfun, "jac": cjac}]
            opts: dict[str, float] = {"maxiter": maxiter, "ftol": 1e-12}
        else:  # "trust-constr"
            k = len(cfun(x0))
            cons = [NonlinearConstraint(cfun, np.zeros(k), np.zeros(k), jac=cjac)]
            opts = {"maxiter": maxiter, "gtol": 1e-12, "xtol": 1e-14}
        res = minimize(fun, x0, jac=True, method=method, constraints=cons, options=opts)
    return np.asarray(res.x), res


def _optimum(x: FloatArray, res: Any, m: int, n: int, approach: Approach, start: int) -> Optimum:
    J = x.reshape(m, n).copy()
    sfa = sigma_after_failure(J, 1, method="svd")
    c, _ = equality_constraints(x, m, n, approach)
    return Optimum(
        jacobian=J,
        K=float(np.min(sfa)),
        sigma=np.asarray(singular_values(J), dtype=float),
        sigma_after_failure=np.asarray(sfa, dtype=float),
        objective=float(approach_cost(x, m, n, approach)[0]),
        residual=float(np.max(np.abs(c))),
        approach=approach,
        start=start,
        success=bool(res.success),
        iterations=int(getattr(res, "nit", 0)),
        message=str(res.message),
    )


def synthesize_start(
    start: int,
    rng: np.random.Generator,
    *,
    rows: int = 6,
    joints: int = 7,
    approach: Approach = "isotropy",
    method: str = "auto",
    maxiter: int = 1000,
) -> Optimum:
    """One start: a random feasible Jacobian, approach 1, then (for ``"max-k"``) approach 2.

    A pure function of ``(start, rng)`` for the execution layer.

    Args:
        start: Index recorded in the result.
        rng: Generator of this start.
        rows: Task rows ``m`` (2, 3 or 6).
        joints: Joints ``n > m``.
        approach: ``"isotropy"`` or ``"max-k"``.
        method: ``"auto"``, ``"SLSQP"`` or ``"trust-constr"`` (:data:`METHODS`).
        maxiter: Iteration limit of each optimisation.

    Returns:
        The :class:`Optimum`.

    Raises:
        UnknownNameError: If ``rows``, ``approach`` or ``method`` is not supported.
        InvalidArgumentError: If ``joints <= rows``.
    """
    _check_shape(rows, joints)
    if approach not in APPROACHES:
        raise UnknownNameError(
            f"unknown approach {approach!r}; valid: {', '.join(APPROACHES)}", approach
        )
    if method not in METHODS:
        raise UnknownNameError(f"unknown method {method!r}; valid: {', '.join(METHODS)}", method)
    x = random_revolute_jacobian(rows, joints, rng).reshape(-1)
    for phase in ("isotropy", "max-k") if approach == "max-k" else ("isotropy",):
        first = method if method != "auto" else ("SLSQP" if phase == "isotropy" else "trust-constr")
        xs, res = _solve(x, rows, joints, phase, first, maxiter)  # type: ignore[arg-type]
        feasible = np.max(np.abs(equality_constraints(xs, rows, joints, phase)[0])) <= 1e-9  # type: ignore[arg-type]
        if method == "auto" and first == "SLSQP" and not (res.success and feasible):
            xs, res = _solve(x, rows, joints, phase, "trust-constr", maxiter)  # type: ignore[arg-type]
        x = xs
    return _optimum(x, res, rows, joints, approach, start)


def synthesize(
    *,
    rows: int = 6,
    joints: int = 7,
    approach: Approach = "isotropy",
    starts: int = 8,
    seed: int | None = None,
    method: str = "auto",
    maxiter: int = 1000,
    progress: Callable[[int], None] | None = None,
) -> tuple[list[Optimum], int]:
    """Optima of an approach from ``starts`` seeded random starts (Section 7.2).

    Args:
        rows: Task rows ``m`` (2, 3 or 6).
        joints: Joints ``n > m``.
        approach: ``"isotropy"`` (eq 98) or ``"max-k"`` (eq 99).
        starts: Number of random starts, ``>= 1``.
        seed: Seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        method: ``"auto"``, ``"SLSQP"`` or ``"trust-constr"`` (:data:`METHODS`).
        maxiter: Iteration limit of each optimisation.
        progress: Called with 1 after each start.

    Returns:
        ``(optima in start order, seed)``.

    Raises:
        UnknownNameError: If ``rows``, ``approach`` or ``method`` is not supported.
        InvalidArgumentError: If ``joints <= rows``, ``starts < 1`` or the seed is invalid.
    """
    _check_shape(rows, joints)
    starts = positive_count(starts, "starts")
    seed = resolve_seed(seed)
    out = []
    for i in range(starts):
        out.append(
            synthesize_start(
                i,
                chunk_rng(seed, i),
                rows=rows,
                joints=joints,
                approach=approach,
                method=method,
                maxiter=maxiter,
            )
        )
        if progress is not None:
            progress(1)
    return out, seed


def best_optimum(optima: Sequence[Optimum], *, residual_tol: float = 1e-8) -> Optimum:
    """The feasible optimum (``residual <= residual_tol``) with the best objective (largest ``K``
    for ties); falls back to all optima if none is feasible."""
    feas = [o for o in optima if o.residual <= residual_tol] or list(optima)
    return min(feas, key=lambda o: (round(o.objective, 12), -o.K))
