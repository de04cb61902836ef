"""The per-failure solves of the single-failure ``K`` kernels (numba, compiled on first use).

Shared by :mod:`~fault_tolerant_design.core._single_failure_k` (every failure's ``sigma_m``) and
:mod:`~fault_tolerant_design.core._min_failure_k` (``K`` alone). Arrays are *lanes* (blocks of ``L``
Jacobians along the last axis), as documented in :mod:`~fault_tolerant_design.core._single_failure_k`:
the secular solve of a rank-one downdate of ``J J^T`` (:func:`secular_lanes`), the Gram-route left
singular vector (:func:`gram_u`) and the refinement of small values without a Gram matrix
(:func:`refine_lanes`: Householder QR + inverse iteration).
"""

from __future__ import annotations

import math

import numpy as np

from fault_tolerant_design.core._jacobi import L
from fault_tolerant_design.core._numba_cache import load_numba

nb = load_numba()  # the cache directory is chosen before numba is imported

__all__ = ["gram_u", "refine_lanes", "secular_lanes"]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def secular_lanes(lam, lmin, z, rows, s, act, tau):  # pragma: no cover - compiled
    """``tau = lam_min - mu`` for the smallest eigenvalue ``mu`` of ``diag(lam) - z z^T`` per lane.

    The secular function ``g(s) = 1 - sum_a z_a^2 s / ((lam_a - lam_min) s + 1)`` of
    ``s = 1 / tau`` is convex and decreasing, so Newton's method started left of the root
    (``tau_0 = min(lam_min, ||z||^2)``, both upper bounds of ``tau``) increases monotonically to
    it. No sorting is needed: the pole term has ``lam_a - lam_min = 0``. Since
    ``|g'' / g'| <= 2 / s``, the error after a step is at most ``s (e / s)^2`` for an error ``e``
    before it, so iterating stops after the first step below ``1e-8 s`` (error ``<= 1e-16 s``).
    ``m = len(rows)`` is a compile-time constant (``rows`` is a tuple), so the sum over ``a``
    unrolls and each Newton step is one loop over the lanes, which LLVM vectorises (``lam`` and
    ``z`` are read through flat views with the compile-time lane stride ``L``).
    """
    m = len(rows)
    Ln = s.shape[-1]
    lf = lam.reshape(-1)
    zf = z.reshape(-1)
    for l in range(Ln):
        nz2 = 0.0
        for a in range(m):
            nz2 += zf[a * L + l] * zf[a * L + l]
        t0 = min(lmin[l], nz2)
        ok = t0 > 0.0
        s[l] = 1.0 / t0 if ok else 0.0
        act[l] = ok
    for _it in range(60):
        busy = 0
        for l in range(Ln):
            sl = s[l]
            lm = lmin[l]
            gv = 1.0
            gp = 0.0
            for a in range(m):
                inv = 1.0 / ((lf[a * L + l] - lm) * sl + 1.0)
                zi = zf[a * L + l] * zf[a * L + l] * inv
                gv -= zi * sl
                gp -= zi * inv
            ds = -gv / gp if gp < 0.0 else 0.0
            step = act[l] and gv > 0.0
            live = step and ds > 1e-8 * sl
            s[l] = sl + ds if step else sl
            act[l] = live
            busy += 1 if live else 0
        if busy == 0:
            break
    for l in range(Ln):
        tau[l] = 1.0 / s[l] if s[l] > 0.0 else 0.0


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def gram_u(U, lam, lmin, z, tau, m, u, w1, w2):  # pragma: no cover - compiled
    """Gram-route left singular vector ``u = U y / ||y||``, ``y_a = z_a / (lam_a - mu)``, with
    ``lam_a - mu = (lam_a - lam_min) + tau`` (no cancellation)."""
    Ln = u.shape[-1]
    for l in range(Ln):
        w1[l] = 0.0
    for a in range(m):
        for l in range(Ln):
            den = (lam[a, l] - lmin[l]) + tau[l]
            y = z[a, l] / den if den > 0.0 else 0.0
            w1[l] += y * y
    for l in range(Ln):
        w2[l] = 1.0 / math.sqrt(w1[l]) if w1[l] > 0.0 else 0.0
    for r in range(m):
        for l in range(Ln):
            u[r, l] = 0.0
        for a in range(m):
            for l in range(Ln):
                den = (lam[a, l] - lmin[l]) + tau[l]
                y = z[a, l] / den if den > 0.0 else 0.0
                u[r, l] += U[r, a, l] * y
        for l in range(Ln):
            u[r, l] = u[r, l] * w2[l] if w1[l] > 0.0 else (1.0 if r == 0 else 0.0)


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def refine_lanes(J6, rows, f, B, w, x, nv, sg):  # pragma: no cover - compiled
    """Accurate small ``sigma_m(^f J)`` per lane, without a Gram matrix.

    Householder QR of ``B = (^f J)^T`` (``p x m``) gives ``R`` with ``sigma(R) = sigma(^f J)``;
    a few steps of inverse iteration ``w <- R^{-1} R^{-T} w`` from the Gram-route singular vector
    ``w (m, L)`` converge at rate ``(sigma_m / sigma_{m-1})^2``, and ``sigma_m = 1 / ||R^{-T} w||``
    then has the absolute accuracy of an SVD (``eps ||J||``) instead of the Gram route's
    ``eps ||J||^2 / sigma``. On return ``w`` is the refined left singular vector and ``sg`` the
    value. Scratch: ``B (p, m, L)``, ``x (m, L)``, ``nv (L,)``.
    """
    _qr_lanes(J6, rows, f, B, x, nv, sg)
    _inverse_iteration(B, rows, w, x, nv, sg)


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _qr_lanes(J6, rows, f, B, x, nv, sg):  # pragma: no cover - compiled
    """Householder QR of ``B = (^f J)^T`` (``p x m``, ``p = n - 1``) per lane.

    On return the upper triangle of ``B[:m, :m]`` is ``R`` (the reflectors below it are not
    kept). Scratch: ``x[0] (L,)`` (the Householder factor), ``nv (L,)``, ``sg (L,)``.
    """
    Ln = x.shape[-1]
    n = J6.shape[1]
    m = len(rows)
    p = 0
    for c in range(n):
        if c == f:
            continue
        for a in range(m):
            ra = rows[a]
            for l in range(Ln):
                B[p, a, l] = J6[ra, c, l]
        p += 1
    for j in range(m):
        for l in range(Ln):
            nv[l] = 0.0
        for r in range(j, p):
            for l in range(Ln):
                nv[l] += B[r, j, l] * B[r, j, l]
        for l in range(Ln):
            nrm = math.sqrt(nv[l])
            alpha = -math.copysign(nrm, B[j, j, l])
            v0 = B[j, j, l] - alpha
            vtv = nv[l] - B[j, j, l] * B[j, j, l] + v0 * v0
            B[j, j, l] = v0
            x[0, l] = 2.0 / vtv if vtv > 0.0 else 0.0  # Householder factor
            nv[l] = alpha
        for k in range(j + 1, m):
            for l in range(Ln):
                sg[l] = 0.0
            for r in range(j, p):
                for l in range(Ln):
                    sg[l] += B[r, j, l] * B[r, k, l]
            for r in range(j, p):
                for l in range(Ln):
                    B[r, k, l] -= x[0, l] * sg[l] * B[r, j, l]
        for l in range(Ln):
            B[j, j, l] = nv[l]  # R[j, j]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _inverse_iteration(B, rows, w, x, nv, sg):  # pragma: no cover - compiled
    """Four steps of ``w <- R^{-1} R^{-T} w`` (``R`` the upper triangle of ``B[:m, :m]``), then
    ``sg = 1 / ||R^{-T} w||`` per lane (``0`` where it is not finite).

    ``(R^T R)^{-1} = (^f J ^f J^T)^{-1}``, so ``w`` converges to the left singular vector of the
    smallest singular value, which ``sg`` then is. Scratch: ``x (m, L)``, ``nv (L,)``.
    """
    Ln = w.shape[-1]
    m = len(rows)
    for _it in range(4):
        for i in range(m):  # x = R^{-T} w (forward substitution)
            for l in range(Ln):
                acc = w[i, l]
                for j in range(i):
                    acc -= B[j, i, l] * x[j, l]
                x[i, l] = acc / B[i, i, l]
        for i in range(m - 1, -1, -1):  # w = R^{-1} x (back substitution)
            for l in range(Ln):
                acc = x[i, l]
                for j in range(i + 1, m):
                    acc -= B[i, j, l] * w[j, l]
                w[i, l] = acc / B[i, i, l]
        for l in range(Ln):
            nv[l] = 0.0
        for i in range(m):
            for l in range(Ln):
                nv[l] += w[i, l] * w[i, l]
        for i in range(m):
            for l in range(Ln):
                w[i, l] = w[i, l] / math.sqrt(nv[l])
    for i in range(m):
        for l in range(Ln):
            acc = w[i, l]
            for j in range(i):
                acc -= B[j, i, l] * x[j, l]
            x[i, l] = acc / B[i, i, l]
    for l in range(Ln):
        nv[l] = 0.0
    for i in range(m):
        for l in range(Ln):
            nv[l] += x[i, l] * x[i, l]
    for l in range(Ln):
        val = 1.0 / math.sqrt(nv[l])
        sg[l] = val if val == val and val < np.inf else 0.0
