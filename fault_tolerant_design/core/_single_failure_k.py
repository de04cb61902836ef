"""Compiled single-failure ``K`` kernel (numba, ``cache=True``; compiled on first use).

The one implementation of the single-failure secular route, shared by
:mod:`fault_tolerant_design.core.measures` (``method="numba"``, Jacobians given) and the engine
(:mod:`fault_tolerant_design.engine._batched_kinematics`, Jacobians computed from joint angles in the same
kernel). Per Jacobian ``J`` (``m x n``): one symmetric eigendecomposition ``J J^T = U diag(lam)
U^T``; removing column ``f`` is the rank-one downdate ``diag(lam) - z z^T`` (``z = U^T j_f``),
whose smallest eigenvalue is the root of a secular equation; values below ``RECHECK * ||J||``
(where the Gram route's absolute error ``eps ||J||^2 / sigma`` is no longer small) are recomputed
without a Gram matrix (Householder QR + inverse iteration), with the absolute accuracy of an SVD.

Kernels work on *lanes*: blocks of ``L = 8`` Jacobians stored along the last (contiguous) axis of
their arrays, so the innermost ``for l in range(Ln)`` loops are SIMD-friendly (lane-dependent
choices are selects; the lane count is a runtime value: a constant 8 is unrolled into scalar
code). Every kernel releases the GIL. The named steps of :func:`k1_lanes` and
:func:`_refine_lanes` are inlined into them at numba's IR level (``inline="always"``): LLVM does
not inline calls between numba functions, and a call per failure and block is measurable for
small Jacobians.

This module imports numba; :mod:`~fault_tolerant_design.core.measures` imports it only when the
compiled route is asked for.
"""

from __future__ import annotations

import math

import numpy as np

from fault_tolerant_design.core._eigh import eigh_small
from fault_tolerant_design.core._jacobi import JACOBI_SIZES, L, jacobi_rows
from fault_tolerant_design.core._min_failure_k import kmin_failures
from fault_tolerant_design.core._numba_cache import load_numba
from fault_tolerant_design.core._secular import gram_u, refine_lanes, secular_lanes

nb = load_numba()  # the cache directory is chosen before numba is imported

from numba.extending import overload  # noqa: E402  (after the cache directory is chosen)

__all__ = ["RECHECK", "gram_u", "k1_lanes", "k1_scratch", "secular_batch"]

#: Values below ``RECHECK * ||J||`` are recomputed without a Gram matrix (QR + inverse
#: iteration); above it the Gram route's error ``eps ||J||^2 / sigma`` is below ``3e-12 ||J||``.
RECHECK = 1e-4
#: Task rows from which ``k1_lanes(..., only_k=True)`` takes the K-alone route.
KMIN_ROWS = 4


def _eig_rows(rows, G, U, lam, a, d, e, off, dia):  # pragma: no cover - compiled callers only
    """Eigen-decomposition of every lane of ``G (m, m, L)`` (destroyed), ``m = len(rows)``:
    ``lam (m, L)``, ``U (m, m, L)``. Sizes with a generated SIMD Jacobi (:mod:`._jacobi`) use
    it; others run :func:`~._eigh.eigh_small` lane by lane (scratch ``a``, ``d``, ``e``). The
    route is chosen when numba compiles the caller, so only one of them is compiled."""
    raise NotImplementedError("compiled callers only")


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _eigh_lanes(G, U, lam, a, d, e):  # pragma: no cover - compiled
    """:func:`~._eigh.eigh_small` on every lane of ``G (m, m, L)``."""
    m = G.shape[0]
    Ln = G.shape[-1]
    for l in range(Ln):
        for i in range(m):
            for j in range(m):
                a[i + 1, j + 1] = G[i, j, l]
        eigh_small(a, d, e, m)
        for i in range(m):
            lam[i, l] = d[i + 1]
            for j in range(m):
                U[i, j, l] = a[i + 1, j + 1]


@overload(_eig_rows, jit_options={"nogil": True, "error_model": "numpy", "fastmath": {"contract"}})
def _eig_rows_typed(rows, G, U, lam, a, d, e, off, dia):  # pragma: no cover - typing only
    if getattr(rows, "count", -1) in JACOBI_SIZES:

        def jacobi(rows, G, U, lam, a, d, e, off, dia):  # pragma: no cover - compiled
            jacobi_rows(rows, G, U, lam, off, dia)

        return jacobi

    def tridiagonal_ql(rows, G, U, lam, a, d, e, off, dia):  # pragma: no cover - compiled
        _eigh_lanes(G, U, lam, a, d, e)

    return tridiagonal_ql


#: Indices of the scratch arrays of :func:`k1_scratch` that callers read after :func:`k1_lanes`
#: (module-level ints, so numba compiles ``S[S_SIG]`` as a constant index into the tuple).
S_U, S_LAM, S_LMIN, S_THR, S_UF, S_UB, S_ZB, S_TAUB = 1, 2, 3, 5, 6, 7, 8, 9
S_W1, S_W2, S_BEST, S_SIG, S_REFB, S_FB = 18, 19, 22, 24, 26, 28


@nb.njit(cache=True, nogil=True)
def k1_scratch(m, n):  # pragma: no cover - compiled
    """Scratch arrays of :func:`k1_lanes` for ``m x n`` Jacobians (allocate once per thread)."""
    return (
        np.empty((m, m, L)),  # 0 G
        np.empty((m, m, L)),  # 1 U (eigenvectors, columns)
        np.empty((m, L)),  # 2 lam
        np.empty(L),  # 3 lmin
        np.empty((m, L)),  # 4 z
        np.empty(L),  # 5 thr
        np.empty((m, L)),  # 6 uf
        np.empty((m, L)),  # 7 ub: refined left singular vector of the best failure
        np.empty((m, L)),  # 8 zb: z of the best failure
        np.empty(L),  # 9 taub: tau of the best failure
        np.empty((m, L)),  # 10 wr
        np.empty((m, L)),  # 11 xq
        np.empty(L),  # 12 nq
        np.empty(L),  # 13 sref
        np.empty((n, m, L)),  # 14 Bq (QR scratch)
        np.empty((m + 1, m + 1)),  # 15 eigen scratch a
        np.empty(m + 1),  # 16 d
        np.empty(m + 1),  # 17 e
        np.empty(L),  # 18 w1
        np.empty(L),  # 19 w2
        np.empty(L),  # 20 s
        np.empty(L),  # 21 tau
        np.empty(L),  # 22 best: K per lane
        np.empty(L),  # 23 scale
        np.empty((n, L)),  # 24 sig: sigma_m after each failure
        np.empty(L, dtype=np.bool_),  # 25 low
        np.zeros(L, dtype=np.bool_),  # 26 refb: best failure was refined
        np.empty(L, dtype=np.bool_),  # 27 act
        np.empty(L, dtype=np.int64),  # 28 Fb: best failure (critical joint)
        np.empty(L),  # 29 off (Jacobi scratch)
        np.empty(L),  # 30 dia
        np.empty((n, m, L)),  # 31 Z: z of every failure (K alone)
        np.empty((n, L)),  # 32 e: j_f^T G^-1 j_f (K alone: solve order)
        np.empty((n, L), dtype=np.bool_),  # 33 pend: failure not settled (K alone)
        np.empty(L),  # 34 sg: a round's value per lane (K alone)
        np.empty(L),  # 35 marg: margin per lane (K alone)
    )


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def k1_lanes(J, rows, S, only_k):  # pragma: no cover - compiled
    """``sigma_m`` after each single failure for one block of lanes of Jacobians.

    With ``only_k`` and at least :data:`KMIN_ROWS` task rows, ``S[S_BEST]`` (``K``) alone, from
    :func:`~fault_tolerant_design.core._min_failure_k.kmin_failures` (the same values; most
    failures are settled without a secular solve; ``S[S_SIG]`` and the critical failure's
    quantities are not written). With fewer rows every failure is solved either way (measured
    faster for ``m = 3``: the secular solves there are cheap).

    ``J (R, n, L)`` holds the lanes' Jacobians, of which the rows ``rows`` (a tuple of ``m``
    ints) are the task
    (``m x n`` post-selection); ``S`` is :func:`k1_scratch`. On return ``S[S_SIG] (n, L)`` holds
    ``sigma_m(^f J)``, ``S[S_BEST]`` the minimum ``K`` and ``S[S_FB]`` the critical joint;
    ``S[S_U]``, ``S[S_LAM]``, ``S[S_LMIN]`` the eigendecomposition, ``S[S_ZB]``/``S[S_TAUB]``
    the critical failure's ``z`` and ``tau``, ``S[S_REFB]`` whether it was refined and then
    ``S[S_UB]`` its left singular vector (what the gradient needs).
    """
    G, U, lam, lmin, z, thr, uf, ub, zb, taub = S[0:10]
    wr, xq, nq, sref, Bq, ea, ed, ee, w1, w2 = S[10:20]
    s, tau, best, scale, sig, low, refb, act, Fb, off, dia = S[20:31]
    n = J.shape[1]
    m = len(rows)  # rows is a tuple: m is a compile-time constant
    Ln = sig.shape[1]  # a runtime lane count lets LLVM vectorise the lane loops
    # Flat views with the compile-time lane stride L: LLVM vectorises these loops across lanes.
    Jf = J.reshape(-1)
    Gf = G.reshape(-1)
    Uf = U.reshape(-1)
    zf = z.reshape(-1)
    zbf = zb.reshape(-1)
    _gram_lanes(Jf, rows, n, Ln, Gf, scale, w1)
    _eig_rows(rows, G, U, lam, ea, ed, ee, off, dia)
    _start_lanes(lam, rows, scale, n, lmin, best, Fb, refb, thr)
    if only_k and m >= KMIN_ROWS:  # m is a constant: LLVM drops this branch for fewer rows
        Z, e, pend, sg, marg = S[31:36]
        kmin_failures(
            J, Jf, Uf, rows, U, lam, lmin, thr, scale, best, z, uf, s, tau, act, low,
            (w1, w2, wr, xq, nq, sref, Bq), Z, e, pend, Fb, sg, marg,
        )  # fmt: skip
        return
    for f in range(n):
        _downdate_vector(Uf, Jf, rows, n, f, Ln, zf)
        secular_lanes(lam, lmin, z, rows, s, act, tau)
        nlow = _sigma_lanes(lmin, tau, thr, f, sig, low)
        if nlow > 0:
            gram_u(U, lam, lmin, z, tau, m, uf, w1, w2)
            _refine_low(J, rows, f, uf, low, wr, xq, nq, sref, Bq, sig)
        _keep_best(rows, f, nlow, sig, low, zf, tau, wr, best, Fb, taub, refb, zbf, ub)


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _gram_lanes(Jf, rows, n, Ln, Gf, scale, w1):  # pragma: no cover - compiled
    """``G = J_rows J_rows^T`` per lane and ``scale`` the largest squared column norm of
    ``J_rows``; ``Jf``, ``Gf`` are the flat views of ``J (R, n, L)``, ``G (m, m, L)``, ``Ln`` the
    lane count. Scratch: ``w1 (L,)``."""
    m = len(rows)
    for l in range(Ln):
        scale[l] = 0.0
    for c in range(n):
        for l in range(Ln):
            w1[l] = 0.0
        for r in range(m):
            o = (rows[r] * n + c) * L
            for l in range(Ln):
                w1[l] += Jf[o + l] * Jf[o + l]
        for l in range(Ln):
            scale[l] = max(scale[l], w1[l])
    for a in range(m):
        for b in range(a, m):
            oa = rows[a] * n * L
            ob = rows[b] * n * L
            for l in range(Ln):
                w1[l] = 0.0
            for c in range(n):
                for l in range(Ln):
                    w1[l] += Jf[oa + c * L + l] * Jf[ob + c * L + l]
            for l in range(Ln):
                Gf[(a * m + b) * L + l] = w1[l]
                Gf[(b * m + a) * L + l] = w1[l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _start_lanes(lam, rows, scale, n, lmin, best, Fb, refb, thr):  # pragma: no cover - compiled
    """Per lane: ``lmin`` the smallest eigenvalue, ``thr`` the refinement threshold (``RECHECK``
    times ``sqrt(n scale)``, a bound of ``||J||``), and the running minimum (``best``, ``Fb``,
    ``refb``) reset."""
    Ln = lmin.shape[0]
    for l in range(Ln):
        lmin[l] = np.inf
        best[l] = np.inf
        Fb[l] = 0
        refb[l] = False
        thr[l] = RECHECK * math.sqrt(scale[l] * n)
    for a in range(len(rows)):
        for l in range(Ln):
            lmin[l] = min(lmin[l], lam[a, l])


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _downdate_vector(Uf, Jf, rows, n, f, Ln, zf):  # pragma: no cover - compiled
    """``z = U^T j_f`` per lane: the rank-one downdate of removing column ``f``.

    ``Uf``, ``Jf``, ``zf`` are the flat views of ``U (m, m, L)``, ``J (R, n, L)``, ``z (m, L)``;
    ``Ln`` the lane count.
    """
    m = len(rows)
    for a in range(m):
        for l in range(Ln):
            zf[a * L + l] = 0.0
        for r in range(m):
            ou = (r * m + a) * L
            oj = (rows[r] * n + f) * L
            for l in range(Ln):
                zf[a * L + l] += Uf[ou + l] * Jf[oj + l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _sigma_lanes(lmin, tau, thr, f, sig, low):  # pragma: no cover - compiled
    """``sig[f] = sqrt(lmin - tau)`` per lane and ``low`` where it is below ``thr``; returns the
    number of low lanes (those :func:`_refine_low` recomputes)."""
    Ln = lmin.shape[0]
    nlow = 0
    for l in range(Ln):
        mu = lmin[l] - tau[l]
        sg = math.sqrt(mu) if mu > 0.0 else 0.0
        sig[f, l] = sg
        lw = sg < thr[l]
        low[l] = lw
        nlow += 1 if lw else 0
    return nlow


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _refine_low(J, rows, f, uf, low, wr, xq, nq, sref, Bq, sig):  # pragma: no cover - compiled
    """Recompute ``sig[f]`` of the ``low`` lanes by :func:`_refine_lanes`, started from the
    Gram-route singular vector ``uf``; the refined vector is left in ``wr``. Scratch: ``xq``,
    ``nq``, ``sref``, ``Bq``."""
    m = len(rows)
    Ln = low.shape[0]
    for r in range(m):
        for l in range(Ln):
            wr[r, l] = uf[r, l]
    refine_lanes(J, rows, f, Bq, wr, xq, nq, sref)
    for l in range(Ln):
        sig[f, l] = sref[l] if low[l] else sig[f, l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _keep_best(
    rows, f, nlow, sig, low, zf, tau, wr, best, Fb, taub, refb, zbf, ub
):  # pragma: no cover - compiled
    """Fold failure ``f`` (``sig[f]``, ``low``, ``z``, ``tau``, refined vector ``wr``) into the
    running minimum over failures: ``best`` (``K``), ``Fb`` (the critical joint) and its
    ``taub``, ``refb``, ``zb``, ``ub``. ``zf``, ``zbf`` are the flat views of ``z``, ``zb``."""
    m = len(rows)
    Ln = best.shape[0]
    for l in range(Ln):
        better = sig[f, l] < best[l]
        best[l] = sig[f, l] if better else best[l]
        Fb[l] = f if better else Fb[l]
        taub[l] = tau[l] if better else taub[l]
        refb[l] = (low[l] and nlow > 0) if better else refb[l]
    for a in range(m):
        for l in range(Ln):
            zbf[a * L + l] = zf[a * L + l] if Fb[l] == f else zbf[a * L + l]
    if nlow > 0:
        for a in range(m):
            for l in range(Ln):
                keep = Fb[l] == f and low[l]
                ub[a, l] = wr[a, l] if keep else ub[a, l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def secular_batch(A, rows, OUT):  # pragma: no cover - compiled
    """``OUT[b, f] = sigma_m`` of ``A[b]`` without column ``f``, for Jacobians ``A (B, m, n)``;
    ``rows = tuple(range(m))``.

    :func:`k1_lanes` on blocks of ``L`` Jacobians (the last block padded with copies of its last
    Jacobian), small values refined as documented there.
    """
    B, m, n = A.shape
    S = k1_scratch(m, n)
    J = np.empty((m, n, L))
    sig = S[S_SIG]
    for base in range(0, B, L):
        cnt = min(L, B - base)
        for l in range(L):
            b = base + min(l, cnt - 1)
            for r in range(m):
                for c in range(n):
                    J[r, c, l] = A[b, r, c]
        k1_lanes(J, rows, S, False)
        for l in range(cnt):
            for f in range(n):
                OUT[base + l, f] = sig[f, l]
