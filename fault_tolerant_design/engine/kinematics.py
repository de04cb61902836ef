"""Batched fault tolerance: K, grad K, local measures, isotropy and grad I over configurations.

:class:`Kinematics` is the :class:`~fault_tolerant_design.engine.forward.ForwardKinematics` of a
robot and task plus the measures of its task Jacobian, evaluated for ``(N, n)`` joint angles at
once.

Fault tolerance. ``K_k = min_F sigma_m(^F J)`` with the semantics of
:func:`fault_tolerant_design.core.measures.sigma_after_failure`. For one failure the compiled kernel
(:func:`fault_tolerant_design.engine._batched_kinematics.k1_range`: FK + J, then the single-failure kernel of
:mod:`fault_tolerant_design.core._single_failure_k`, shared with ``measures``' ``method="numba"``) uses one
symmetric eigendecomposition of ``G = J J^T`` (cyclic Jacobi vectorised across configurations,
:mod:`fault_tolerant_design.core._jacobi`) and, per locked joint ``f``, the smallest root of the
secular equation of the rank-one downdate ``G - j_f j_f^T`` (monotone Newton in
``s = 1/(lambda_min - mu)``). A Gram route has absolute error about ``eps ||J||^2 / sigma``, so
every value below ``1e-4 ||J||`` is recomputed without a Gram matrix: Householder QR of
``(^f J)^T`` and inverse iteration on ``R`` from the Gram singular vector, which has the absolute
accuracy of an SVD (``eps ||J||``; ``K`` of a structurally singular arm comes out ~1e-16). Values
agree with :mod:`~fault_tolerant_design.core.measures` to ~1e-12.
:meth:`Kinematics.fault_tolerance` (``K`` alone, task spaces of 4 or more rows) settles most
failures without their secular solve (a failure whose ``sigma_m^2`` provably exceeds the running
minimum by a margin, by one determinant-lemma evaluation;
:mod:`~fault_tolerant_design.core._min_failure_k`), with the same values bit for bit. For
``k >= 2`` the engine calls
:func:`~fault_tolerant_design.core.measures.sigma_after_failure` on the batch.

Gradients. ``dK/dq_i = u^T (d ^F J / dq_i) v`` (eq 118) for the critical failure set ``F`` with
``u``, ``v`` the singular vectors of ``sigma_m(^F J)``; the contraction with the closed-form
``dJ/dq`` costs ``O(n)`` per configuration (prefix/suffix sums). ``dI/dq`` by eq 124. Where
several failure sets attain ``K`` within ``tie_tolerance * ||J||`` (``K`` is not differentiable),
the returned vector is the minimum-norm element of the convex hull of their gradients -- the
steepest-ascent direction of ``min_F sigma_m(^F J)`` (a Clarke subgradient); it is zero at a
stationary tie. Appendix B.2 instead scales steps by ``K' - K``; see ``docs/engine.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.local_measures import (
    LocalMeasure,
    MeasureFunction,
    check_measure,
    local_measure,
    relative_manipulability_after_failure,
)
from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.engine.forward import ForwardKinematics, lanes, run_blocks
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["FaultToleranceGradient", "Kinematics"]


# ---------------------------------------------------------------------------- results
@dataclass(frozen=True)
class FaultToleranceGradient:
    """``K`` and its (sub)gradient over a batch of configurations.

    Attributes:
        K: Fault tolerance ``K_k``, shape ``(N,)``.
        gradient: ``dK/dq`` [1/rad], shape ``(N, n)``; at ties the minimum-norm element of the
            convex hull of the active failure sets' gradients.
        critical: The critical failure set (0-based joints), shape ``(N, k)``.
        ties: Whether more than one failure set attains ``K`` within the tie tolerance, ``(N,)``.
        sigma_after_failure: ``sigma_m`` after every failure set, shape ``(N, C)`` (order of
            :func:`~fault_tolerant_design.core.measures.failure_sets`).
        failures: ``k``.
    """

    K: NDArray[np.float64]
    gradient: NDArray[np.float64]
    critical: NDArray[np.intp]
    ties: NDArray[np.bool_]
    sigma_after_failure: NDArray[np.float64]
    failures: int


def _min_norm_hull(Gs: NDArray[np.float64], mask: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Minimum-norm point of ``conv{Gs[b, j] : mask[b, j]}`` for each batch row.

    Solved exactly as a non-negative least-squares problem with the simplex constraint as a
    heavily weighted extra row. Only rows with ties reach this (a measure-zero set of
    configurations), so the per-row loop is not a hot path.

    Args:
        Gs: Shape ``(B, A, n)``.
        mask: Shape ``(B, A)``, at least one True per row.

    Returns:
        Shape ``(B, n)``.
    """
    from scipy.optimize import nnls

    out = np.empty((Gs.shape[0], Gs.shape[2]))
    for b in range(Gs.shape[0]):
        G = Gs[b, mask[b]]  # (a, n)
        rho = 1e3 * max(1.0, float(np.abs(G).max()))
        A = np.vstack([G.T, np.full((1, G.shape[0]), rho)])
        rhs = np.zeros(A.shape[0])
        rhs[-1] = rho
        lam, _ = nnls(A, rhs, maxiter=50 * A.shape[1])
        lam = lam / max(lam.sum(), 1e-300)
        out[b] = lam @ G
    return out


class Kinematics(ForwardKinematics):
    """Batched kinematics and fault-tolerance measures of a robot for one task space.

    Built like :class:`~fault_tolerant_design.engine.forward.ForwardKinematics` (the same
    ``robot`` and ``task`` arguments, the same errors).
    """

    # ------------------------------------------------------------------ fault tolerance
    def _k_arrays(
        self, A: NDArray[np.float64], k: int, want_grad: bool
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """(SIG (N, C), GRAD of the argmin set (N, n), LOW mask (N,))."""
        N, n, m = A.shape[0], self.n, self.m
        failure_sets(n, k)  # validates k
        C = math.comb(n, k)
        if n - k < m:
            return (np.zeros((N, C)), np.zeros((N, n)), np.zeros(N, bool))
        if k == 1 and self._compiled and self._lengths_in_kernel_range():
            K = np.empty(N)
            SIG = np.empty((N, n))
            LOW = np.empty(N, dtype=np.bool_)
            GRAD = np.empty((N, n)) if want_grad else np.empty((1, n))
            run_blocks(
                lanes().k1_range,
                N,
                A,
                *self._arm,
                tuple(self.rows.tolist()),  # a tuple: the kernel specialises on the row count
                True,
                want_grad,
                K,
                SIG,
                LOW,
                GRAD,
            )
            return SIG, GRAD, LOW
        J6 = self._fk(A)[2]
        SIG = sigma_after_failure(J6[:, self.rows], k)
        GRAD = np.empty((N, n))
        if want_grad:
            sets = failure_sets(n, k)
            GRAD = self._grad_svd(J6, sets[np.argmin(SIG, axis=1)])
        return SIG, GRAD, np.zeros(N, bool)

    def _k_min(self, A: NDArray[np.float64], k: int) -> NDArray[np.float64]:
        """``K_k`` ``(N,)`` alone: for one failure the compiled kernel settles most failures
        without solving them (same values as ``_k_arrays(...).min(axis=1)``)."""
        N, n = A.shape[0], self.n
        failure_sets(n, k)  # validates k
        if k == 1 and n - 1 >= self.m and self._compiled and self._lengths_in_kernel_range():
            K = np.empty(N)
            LOW = np.empty(N, dtype=np.bool_)
            unused = np.empty((1, n))
            rows = tuple(self.rows.tolist())
            run_blocks(
                lanes().k1_range, N, A, *self._arm, rows, False, False, K, unused, LOW, unused
            )
            return K
        return self._k_arrays(A, k, False)[0].min(axis=1)

    def _lengths_in_kernel_range(self) -> bool:
        """Whether the compiled single-failure kernel suits this arm's length scale.

        It works on ``J J^T`` unscaled, so an arm whose lengths are all below ``2**-128`` m
        (the URDF gate bounds them only from above) would underflow; such an arm takes the
        route of :func:`~fault_tolerant_design.core.measures.sigma_after_failure`, which scales
        every Jacobian by a power of two first.
        """
        top = max(
            float(np.max(np.abs(self._arm[1]), initial=0.0)), float(np.max(np.abs(self._arm[3])))
        )
        return top == 0.0 or top >= 2.0**-128

    def _grad_svd(self, J6: NDArray[np.float64], F: NDArray[np.intp]) -> NDArray[np.float64]:
        """Gradient of ``sigma_m(^F J)`` by SVD for each row's failure set ``F`` ``(M, k)``."""
        M, n, m = J6.shape[0], self.n, self.m
        if M == 0:
            return np.zeros((0, n))
        keep_mask = np.ones((M, n), dtype=bool)
        keep_mask[np.arange(M)[:, None], F] = False
        keep = np.nonzero(keep_mask)[1].reshape(M, n - F.shape[1])
        Jt = J6[:, self.rows]
        JF = np.take_along_axis(Jt, keep[:, None, :], axis=2)  # (M, m, p)
        U, s, Vt = np.linalg.svd(JF, full_matrices=False)
        u = U[:, :, m - 1]
        vF = Vt[:, m - 1, :]
        U6 = np.zeros((M, 6))
        U6[:, self.rows] = u
        V = np.zeros((M, n))
        np.put_along_axis(V, keep, vF, axis=1)
        out = np.empty((M, n))
        lanes().contract_batch(np.ascontiguousarray(J6), U6, V, out)
        out[s[:, m - 1] <= 0] = 0.0
        return out

    def sigma_after_failure(self, Q: ArrayLike, k: int = 1) -> NDArray[np.float64]:
        """``sigma_m`` of every post-failure Jacobian: ``(N, C)``, sets as in ``failure_sets``.

        Raises:
            InvalidArgumentError: If ``Q`` or ``k`` is invalid.
        """
        A, single = self._q(Q)
        SIG = self._k_arrays(A, k, False)[0]
        return SIG[0] if single else SIG

    def fault_tolerance(self, Q: ArrayLike, k: int = 1) -> NDArray[np.float64]:
        """``K_k`` for every configuration: ``(N,)`` (a float array of shape ``()`` for one).

        Raises:
            InvalidArgumentError: If ``Q`` or ``k`` is invalid.
        """
        A, single = self._q(Q)
        K = self._k_min(A, k)
        return K[0] if single else K

    def fault_tolerance_details(
        self, Q: ArrayLike, k: int = 1, *, tie_tolerance: float = 1e-9
    ) -> FaultToleranceGradient:
        """``K_k``, its (sub)gradient, the critical failure sets and tie flags.

        Args:
            Q: Joint angles ``(N, n)`` [rad].
            k: Number of simultaneously locked joints.
            tie_tolerance: Failure sets with ``sigma <= K + tie_tolerance * ||J||`` are active;
                with more than one active set the gradient is the minimum-norm convex
                combination of theirs.

        Returns:
            The batched result (always with the leading ``N`` axis).

        Raises:
            InvalidArgumentError: If ``Q``, ``k`` or ``tie_tolerance`` is invalid.
        """
        if not (isinstance(tie_tolerance, (int, float)) and 0 <= tie_tolerance < 1):
            raise InvalidArgumentError(
                f"tie_tolerance must be in [0, 1); got {tie_tolerance!r}", tie_tolerance
            )
        A, _ = self._q(Q)
        N, n = A.shape
        SIG, GRAD, _ = self._k_arrays(A, k, True)
        sets = failure_sets(n, k)
        K = SIG.min(axis=1)
        crit = np.argmin(SIG, axis=1)
        ties = np.zeros(N, dtype=bool)
        if n - k >= self.m and SIG.shape[1] > 1:
            J6 = None
            # ||J|| bound without recomputing J: sigma after failure <= ||J||; use max sigma
            scale = np.maximum(SIG.max(axis=1), 1e-300)
            active = SIG <= (K + tie_tolerance * scale)[:, None]
            ties = active.sum(axis=1) > 1
            if np.any(ties):
                idx = np.flatnonzero(ties)
                J6 = self._fk(A[idx])[2]
                act = active[idx]
                Cn = SIG.shape[1]
                Gs = np.zeros((idx.size, Cn, n))
                for c in range(Cn):  # loop over failure sets (C <= 35 for 7 joints), not samples
                    rows_c = np.flatnonzero(act[:, c])
                    if rows_c.size:
                        F = np.repeat(sets[c][None, :], rows_c.size, axis=0)
                        Gs[rows_c, c] = self._grad_svd(J6[rows_c], F)
                GRAD[idx] = _min_norm_hull(Gs, act)
        return FaultToleranceGradient(
            K=K,
            gradient=GRAD,
            critical=sets[crit],
            ties=ties,
            sigma_after_failure=SIG,
            failures=int(k),
        )

    def fault_tolerance_and_gradient(
        self, Q: ArrayLike, k: int = 1, *, tie_tolerance: float = 1e-9
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``K_k`` ``(N,)`` and ``dK/dq`` ``(N, n)`` [1/rad] (eqs 116-120); ties as documented.

        Raises:
            InvalidArgumentError: If ``Q``, ``k`` or ``tie_tolerance`` is invalid.
        """
        single = np.ndim(Q) == 1
        r = self.fault_tolerance_details(Q, k, tie_tolerance=tie_tolerance)
        return (r.K[0], r.gradient[0]) if single else (r.K, r.gradient)

    def local_measure(
        self, Q: ArrayLike, measure: LocalMeasure | MeasureFunction = "k", k: int = 1
    ) -> NDArray[np.float64]:
        """A local measure of the task Jacobian for every configuration: ``(N,)``.

        Args:
            Q: Joint angles ``(N, n)`` [rad].
            measure: ``"k"`` (:meth:`fault_tolerance`), ``"relative-manipulability"`` or a
                callable ``(B, m, n) -> (B,)`` (see :mod:`fault_tolerant_design.core.local_measures`).
            k: Number of simultaneously locked joints for the named measures.

        Raises:
            InvalidArgumentError: If ``Q``, ``k`` or ``measure`` is invalid.
        """
        fn = check_measure(measure)
        if fn == "k":
            return self.fault_tolerance(Q, k)
        single = np.ndim(Q) == 1
        A, _ = self._q(Q)
        vals = local_measure(self._fk(A)[2][:, self.rows], fn, k)
        return vals[0] if single else vals

    def local_measure_and_gradient(
        self, Q: ArrayLike, measure: LocalMeasure = "k", k: int = 1
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """A named local measure ``(N,)`` and its gradient ``(N, n)`` [1/rad].

        ``"k"``: :meth:`fault_tolerance_and_gradient`. ``"relative-manipulability"`` (``k = 1``):
        with ``r_f^2 = 1 - j_f^T G^{-1} j_f`` (``G = J J^T``), ``y = G^{-1} j_f`` and
        ``v = e_f - J^T y``, ``dr_f/dq_i = -y^T (dJ/dq_i) v / r_f``, contracted with the closed
        form of dJ/dq, for the critical joint ``f`` (at a tie, the first one; zero where
        ``r_f = 0``).

        Raises:
            InvalidArgumentError: If ``Q`` or ``measure`` is invalid, or the measure has no
                gradient here (a callable, or relative manipulability with ``k != 1``).
        """
        fn = check_measure(measure)
        if fn == "k":
            return self.fault_tolerance_and_gradient(Q, k)
        if fn != "relative-manipulability" or k != 1:
            raise InvalidArgumentError(
                f"no gradient for measure {measure!r} with k = {k}; gradients exist for 'k' "
                "(any k) and 'relative-manipulability' (k = 1)",
                measure,
            )
        single = np.ndim(Q) == 1
        A, _ = self._q(Q)
        J6 = np.ascontiguousarray(self._fk(A)[2])
        J = J6[:, self.rows]
        vals = relative_manipulability_after_failure(J, 1)
        f = np.argmin(vals, axis=1)
        r = vals[np.arange(len(f)), f]
        jf = J[np.arange(len(f)), :, f]  # (N, m)
        with np.errstate(all="ignore"):
            y = np.linalg.solve(J @ np.swapaxes(J, 1, 2), jf[..., None])[..., 0]
        y = np.where(r[:, None] > 0, y, 0.0)
        v = -np.einsum("bmn,bm->bn", J, y)
        v[np.arange(len(f)), f] += 1.0
        U6 = np.zeros((len(f), 6))
        U6[:, self.rows] = y
        out = np.empty((len(f), self.n))
        lanes().contract_batch(J6, U6, np.ascontiguousarray(v), out)
        grad = np.where(r[:, None] > 0, -out / np.where(r > 0, r, 1.0)[:, None], 0.0)
        return (r[0], grad[0]) if single else (r, grad)

    def isotropy(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Isotropy index ``I = sigma_m / sigma_1`` of the task Jacobian (eq 114): ``(N,)``.

        Raises:
            InvalidArgumentError: If ``Q`` is invalid.
        """
        return self.isotropy_and_gradient(Q)[0]

    def isotropy_and_gradient(
        self, Q: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``I = sigma_m / sigma_1`` ``(N,)`` and ``dI/dq`` ``(N, n)`` by eq 124.

        Raises:
            InvalidArgumentError: If ``Q`` is invalid.
        """
        A, single = self._q(Q)
        N, n, m = A.shape[0], self.n, self.m
        if m > n:  # fewer joints than task rows: sigma_m = 0 identically
            zI, zg = np.zeros(N), np.zeros((N, n))
            return (zI[0], zg[0]) if single else (zI, zg)
        J6 = np.ascontiguousarray(self._fk(A)[2])
        U, s, Vt = np.linalg.svd(J6[:, self.rows], full_matrices=False)
        s1, sm = s[:, 0], s[:, m - 1]
        grads = []
        for j in (0, m - 1):
            U6 = np.zeros((N, 6))
            U6[:, self.rows] = U[:, :, j]
            out = np.empty((N, n))
            lanes().contract_batch(J6, U6, np.ascontiguousarray(Vt[:, j, :]), out)
            grads.append(out)
        with np.errstate(invalid="ignore", divide="ignore"):
            I = np.where(s1 > 0, sm / np.where(s1 > 0, s1, 1.0), 0.0)
            gI = (s1[:, None] * grads[1] - sm[:, None] * grads[0]) / np.where(s1 > 0, s1, 1.0)[
                :, None
            ] ** 2
        gI[s1 <= 0] = 0.0
        return (I[0], gI[0]) if single else (I, gI)
