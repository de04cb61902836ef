"""Compiled kernels of :mod:`fault_tolerant_design.engine.kinematics` (numba, ``cache=True``, lazy).

Kernels work on *lanes* (blocks of ``L = 8`` configurations along the last, contiguous axis; see
:mod:`fault_tolerant_design.core._single_failure_k`, which holds the single-failure ``K`` kernel
:func:`~fault_tolerant_design.core._single_failure_k.k1_lanes` that :func:`k1_range` calls after FK + J).
Every kernel releases the GIL; ``forward.run_blocks`` spreads blocks over Python threads.

The arm is described by arrays read from the Pinocchio model (see ``Kinematics._describe``):
``Xr (n, 3, 3)``, ``Xp (n, 3)`` joint placements re-expressed so each joint turns about its local
z axis, and the tool placement ``Tr (3, 3)``, ``Tp (3,)``. The kernels take joint angles; cosines and sines are
computed in the kernel (:func:`_load`).

Numba's on-disk cache of a kernel is keyed on its own file only: after editing
``core/_single_failure_k.py``, ``core/_secular.py``, ``core/_min_failure_k.py``,
``core/_jacobi.py`` or ``core/_eigh.py`` (whose code is compiled into ``k1_range``), delete
``engine/__pycache__/*.nbi`` / ``*.nbc`` or the engine keeps running the old code. A fresh install rewrites every file and is not affected.
"""

from __future__ import annotations

import math

import numpy as np

from fault_tolerant_design.core import _single_failure_k as k1
from fault_tolerant_design.core._numba_cache import load_numba
from fault_tolerant_design.core._single_failure_k import L, gram_u, k1_lanes, k1_scratch

nb = load_numba()  # the cache directory is chosen before numba is imported

__all__ = ["L", "contract_batch", "djdq_batch", "fk_range", "k1_range"]


# fdlibm's split of pi/2 and its sin/cos kernel polynomials on [-pi/4, pi/4] (< 1 ulp)
_PIO2_1 = 1.57079632673412561417e00
_PIO2_1T = 6.07710050650619224932e-11
_TWO_OVER_PI = 6.36619772367581382433e-01
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _load(Q, base, cnt, Cb, Sb):  # pragma: no cover - compiled
    """``Cb[i, l], Sb[i, l] = cos, sin`` of joint ``i`` of configuration ``base + l``.

    Vectorised across lanes (numpy's float64 ``cos``/``sin`` are scalar): ``x = k pi/2 + r``
    with fdlibm's two-constant Cody-Waite reduction (exact to ~1e-19 absolute for
    ``|x| < 2^19``; ``Kinematics`` rejects angles beyond 1e5 rad) and fdlibm's kernel polynomials,
    within 1 ulp of the C library (tested).
    """
    n = Q.shape[1]
    Ln = Cb.shape[-1]
    Cf = Cb.reshape(-1)
    Sf = Sb.reshape(-1)
    for i in range(n):
        for l in range(Ln):
            Cf[i * L + l] = Q[base + min(l, cnt - 1), i]
    for i in range(n):
        for l in range(Ln):
            x = Cf[i * L + l]
            k = math.floor(x * _TWO_OVER_PI + 0.5)
            r = (x - k * _PIO2_1) - k * _PIO2_1T
            z = r * r
            sp = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
            hz = 0.5 * z
            w = 1.0 - hz
            cp = w + (
                ((1.0 - w) - hz)
                + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
            )
            q = k - 4.0 * math.floor(0.25 * k)  # k mod 4 in {0, 1, 2, 3}
            odd = q == 1.0 or q == 3.0
            c = sp if odd else cp
            sn = cp if odd else sp
            c = -c if q == 1.0 or q == 2.0 else c
            sn = -sn if q >= 2.0 else sn
            Cf[i * L + l] = c
            Sf[i * L + l] = sn


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _fk_lanes(Cb, Sb, Xr, Xp, Tr, Tp, J6, pos, rot, R, A, P, Z, O):  # pragma: no cover
    """FK + geometric Jacobian (tool point, base-aligned) for one block of lanes.

    Outputs: ``J6 (6, n, L)``, ``pos (3, L)``, ``rot (3, 3, L)``.
    """
    n = Xp.shape[0]
    Ln = J6.shape[-1]
    for a in range(3):
        for b in range(3):
            v = 1.0 if a == b else 0.0
            for l in range(Ln):
                R[a, b, l] = v
        for l in range(Ln):
            P[a, l] = 0.0
    for i in range(n):
        t0 = Xp[i, 0]
        t1 = Xp[i, 1]
        t2 = Xp[i, 2]
        for a in range(3):
            for l in range(Ln):
                P[a, l] += R[a, 0, l] * t0 + R[a, 1, l] * t1 + R[a, 2, l] * t2
        for a in range(3):
            for b in range(3):
                x0 = Xr[i, 0, b]
                x1 = Xr[i, 1, b]
                x2 = Xr[i, 2, b]
                for l in range(Ln):
                    A[a, b, l] = R[a, 0, l] * x0 + R[a, 1, l] * x1 + R[a, 2, l] * x2
        for a in range(3):
            for l in range(Ln):
                c = Cb[i, l]
                s = Sb[i, l]
                a0 = A[a, 0, l]
                a1 = A[a, 1, l]
                R[a, 0, l] = c * a0 + s * a1
                R[a, 1, l] = c * a1 - s * a0
                R[a, 2, l] = A[a, 2, l]
                Z[i, a, l] = A[a, 2, l]
                O[i, a, l] = P[a, l]
    t0 = Tp[0]
    t1 = Tp[1]
    t2 = Tp[2]
    for a in range(3):
        for l in range(Ln):
            pos[a, l] = P[a, l] + R[a, 0, l] * t0 + R[a, 1, l] * t1 + R[a, 2, l] * t2
        for b in range(3):
            x0 = Tr[0, b]
            x1 = Tr[1, b]
            x2 = Tr[2, b]
            for l in range(Ln):
                rot[a, b, l] = R[a, 0, l] * x0 + R[a, 1, l] * x1 + R[a, 2, l] * x2
    for i in range(n):
        for l in range(Ln):
            zx = Z[i, 0, l]
            zy = Z[i, 1, l]
            zz = Z[i, 2, l]
            dx = pos[0, l] - O[i, 0, l]
            dy = pos[1, l] - O[i, 1, l]
            dz = pos[2, l] - O[i, 2, l]
            J6[0, i, l] = zy * dz - zz * dy
            J6[1, i, l] = zz * dx - zx * dz
            J6[2, i, l] = zx * dy - zy * dx
            J6[3, i, l] = zx
            J6[4, i, l] = zy
            J6[5, i, l] = zz


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _contract_lanes(J6, u6, v, out, acc):  # pragma: no cover - compiled
    """``out[i] = u6^T (dJ6/dq_i) v`` per lane in O(n), from the closed form of dJ/dq.

    Column ``k`` turns with every joint ``i <= k`` (``dj_k = z_i x j_k``) and, for ``i > k``,
    only its linear part moves: ``dv_k = w_k x v_i``. Hence
    ``out_i = z_i . sum_{k>=i} v_k (V_k x u_v + W_k x u_w) + V_i . (u_v x sum_{k<i} v_k W_k)``.
    ``J6 (6, n, L)``, ``u6 (6, L)``, ``v (n, L)``, ``out (n, L)``, scratch ``acc (3, L)``.
    """
    n = J6.shape[1]
    Ln = out.shape[-1]
    for a in range(3):
        for l in range(Ln):
            acc[a, l] = 0.0
    for i in range(n - 1, -1, -1):
        for l in range(Ln):
            vk = v[i, l]
            Vx = J6[0, i, l]
            Vy = J6[1, i, l]
            Vz = J6[2, i, l]
            Wx = J6[3, i, l]
            Wy = J6[4, i, l]
            Wz = J6[5, i, l]
            ux = u6[0, l]
            uy = u6[1, l]
            uz = u6[2, l]
            wx = u6[3, l]
            wy = u6[4, l]
            wz = u6[5, l]
            sx = acc[0, l] + vk * ((Vy * uz - Vz * uy) + (Wy * wz - Wz * wy))
            sy = acc[1, l] + vk * ((Vz * ux - Vx * uz) + (Wz * wx - Wx * wz))
            sz = acc[2, l] + vk * ((Vx * uy - Vy * ux) + (Wx * wy - Wy * wx))
            acc[0, l] = sx
            acc[1, l] = sy
            acc[2, l] = sz
            out[i, l] = Wx * sx + Wy * sy + Wz * sz
    for a in range(3):
        for l in range(Ln):
            acc[a, l] = 0.0
    for i in range(n):
        for l in range(Ln):
            ux = u6[0, l]
            uy = u6[1, l]
            uz = u6[2, l]
            ax = acc[0, l]
            ay = acc[1, l]
            az = acc[2, l]
            cx = uy * az - uz * ay
            cy = uz * ax - ux * az
            cz = ux * ay - uy * ax
            out[i, l] += J6[0, i, l] * cx + J6[1, i, l] * cy + J6[2, i, l] * cz
            acc[0, l] = ax + v[i, l] * J6[3, i, l]
            acc[1, l] = ay + v[i, l] * J6[4, i, l]
            acc[2, l] = az + v[i, l] * J6[5, i, l]


@nb.njit(cache=True, nogil=True, inline="always")
def _fk_scratch(n):  # pragma: no cover - compiled
    """The scratch of :func:`_fk_lanes` for ``n`` joints: ``(Cb, Sb, J6, pos, rot, R, A, P, Z, O)``."""
    return (
        np.empty((n, L)),
        np.empty((n, L)),
        np.empty((6, n, L)),
        np.empty((3, L)),
        np.empty((3, 3, L)),
        np.empty((3, 3, L)),
        np.empty((3, 3, L)),
        np.empty((3, L)),
        np.empty((n, 3, L)),
        np.empty((n, 3, L)),
    )


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def fk_range(b0, b1, N, Q, Xr, Xp, Tr, Tp, POS, ROT, J6o):  # pragma: no cover
    n = Xp.shape[0]
    Cb, Sb, J6, pos, rot, R, A, P, Z, O = _fk_scratch(n)
    for blk in range(b0, b1):
        base = blk * L
        cnt = min(L, N - base)
        _load(Q, base, cnt, Cb, Sb)
        _fk_lanes(Cb, Sb, Xr, Xp, Tr, Tp, J6, pos, rot, R, A, P, Z, O)
        for l in range(cnt):
            for a in range(3):
                POS[base + l, a] = pos[a, l]
                for b in range(3):
                    ROT[base + l, a, b] = rot[a, b, l]
            for r in range(6):
                for c in range(n):
                    J6o[base + l, r, c] = J6[r, c, l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def k1_range(
    b0, b1, N, Q, Xr, Xp, Tr, Tp, rows, want_sig, want_grad, K, SIG, LOW, GRAD
):  # pragma: no cover - compiled
    """FK + J + single-failure ``K`` (and its gradient) for blocks ``b0 .. b1 - 1``.

    ``K (N,)``, ``SIG (N, n)`` (``sigma_m`` after each failure, written when ``want_sig`` or
    ``want_grad``), ``LOW (N,)`` (K below the refinement threshold), ``GRAD (N, n)`` (written
    when ``want_grad``): ``dK/dq_i = u^T (d ^f J / dq_i) v`` (eq 118) with the critical
    failure's singular vectors. With neither, ``K`` alone comes from
    :func:`~fault_tolerant_design.core._min_failure_k.kmin_failures` (the same values, most
    failures settled without a secular solve).
    """
    only_k = not (want_sig or want_grad)
    n = Xp.shape[0]
    m = len(rows)
    Cb, Sb, J6, pos, rot, R, A3, P, Z, O = _fk_scratch(n)
    S = k1_scratch(m, n)
    U, lam, lmin, thr, uf = S[k1.S_U], S[k1.S_LAM], S[k1.S_LMIN], S[k1.S_THR], S[k1.S_UF]
    ub, zb, taub, w1, w2 = S[k1.S_UB], S[k1.S_ZB], S[k1.S_TAUB], S[k1.S_W1], S[k1.S_W2]
    best, sig, refb, Fb = S[k1.S_BEST], S[k1.S_SIG], S[k1.S_REFB], S[k1.S_FB]
    u6 = np.empty((6, L))
    v = np.empty((n, L))
    g = np.empty((n, L))
    acc = np.empty((3, L))
    Ln = sig.shape[1]  # a runtime lane count lets LLVM vectorise the lane loops
    for blk in range(b0, b1):
        base = blk * L
        cnt = min(L, N - base)
        _load(Q, base, cnt, Cb, Sb)
        _fk_lanes(Cb, Sb, Xr, Xp, Tr, Tp, J6, pos, rot, R, A3, P, Z, O)
        k1_lanes(J6, rows, S, only_k)
        for l in range(cnt):
            K[base + l] = best[l]
            LOW[base + l] = best[l] < thr[l]
        if only_k:
            continue
        for l in range(cnt):
            for f in range(n):
                SIG[base + l, f] = sig[f, l]
        if not want_grad:
            continue
        gram_u(U, lam, lmin, zb, taub, m, uf, w1, w2)
        for k in range(6):
            for l in range(Ln):
                u6[k, l] = 0.0
        for r in range(m):
            rr = rows[r]
            for l in range(Ln):
                u6[rr, l] = ub[r, l] if refb[l] else uf[r, l]
        for c in range(n):
            for l in range(Ln):
                w2[l] = 0.0
            for r in range(m):
                rr = rows[r]
                for l in range(Ln):
                    w2[l] += J6[rr, c, l] * u6[rr, l]
            for l in range(Ln):
                ok = Fb[l] != c and best[l] > 0.0
                v[c, l] = w2[l] / best[l] if ok else 0.0
        _contract_lanes(J6, u6, v, g, acc)
        for l in range(cnt):
            ok = best[l] > 0.0
            for i in range(n):
                GRAD[base + l, i] = g[i, l] if ok else 0.0


@nb.njit(cache=True, error_model="numpy", fastmath={"contract"})
def contract_batch(J6o, U6o, Vo, OUT):  # pragma: no cover - compiled
    """``OUT[j, i] = U6o[j]^T (dJ6/dq_i)(J6o[j]) Vo[j]`` for every row ``j``."""
    M, _, n = J6o.shape
    J6 = np.empty((6, n, L))
    u6 = np.empty((6, L))
    v = np.empty((n, L))
    g = np.empty((n, L))
    acc = np.empty((3, L))
    for base in range(0, M, L):
        cnt = min(L, M - base)
        for l in range(L):
            j = base + min(l, cnt - 1)
            for r in range(6):
                u6[r, l] = U6o[j, r]
                for c in range(n):
                    J6[r, c, l] = J6o[j, r, c]
            for c in range(n):
                v[c, l] = Vo[j, c]
        _contract_lanes(J6, u6, v, g, acc)
        for l in range(cnt):
            for i in range(n):
                OUT[base + l, i] = g[i, l]


@nb.njit(cache=True, error_model="numpy", fastmath={"contract"})
def djdq_batch(J6, OUT):  # pragma: no cover - compiled
    """``OUT[., r, c, i] = dJ6[r, c] / dq_i`` from the closed form (see ``_contract_lanes``)."""
    M, _, n = J6.shape
    for idx in range(M):
        A = J6[idx]
        for c in range(n):
            Vx, Vy, Vz = A[0, c], A[1, c], A[2, c]
            Wx, Wy, Wz = A[3, c], A[4, c], A[5, c]
            for i in range(n):
                zx, zy, zz = A[3, i], A[4, i], A[5, i]
                if i <= c:
                    OUT[idx, 0, c, i] = zy * Vz - zz * Vy
                    OUT[idx, 1, c, i] = zz * Vx - zx * Vz
                    OUT[idx, 2, c, i] = zx * Vy - zy * Vx
                    OUT[idx, 3, c, i] = zy * Wz - zz * Wy
                    OUT[idx, 4, c, i] = zz * Wx - zx * Wz
                    OUT[idx, 5, c, i] = zx * Wy - zy * Wx
                else:
                    ix, iy, iz = A[0, i], A[1, i], A[2, i]
                    OUT[idx, 0, c, i] = Wy * iz - Wz * iy
                    OUT[idx, 1, c, i] = Wz * ix - Wx * iz
                    OUT[idx, 2, c, i] = Wx * iy - Wy * ix
                    OUT[idx, 3, c, i] = 0.0
                    OUT[idx, 4, c, i] = 0.0
                    OUT[idx, 5, c, i] = 0.0
