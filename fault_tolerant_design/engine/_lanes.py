"""Compiled kernels of :mod:`fault_tolerant_design.engine.kinematics` (numba, ``cache=True``, lazy).

Every kernel works on *lanes*: blocks of ``L = 8`` configurations stored as the last (contiguous)
axis of its scratch arrays, written so that the innermost ``for l in range(Ln)`` loops are
SIMD-friendly: branches depend only on loop indices, never on a lane's data (lane-dependent
choices are selects), except the "all lanes converged" tests of the iterative parts, and the lane
count is a runtime value (a constant 8 gets fully unrolled into scalar code). How much LLVM
actually vectorises is limited (see ``docs/engine.md``); the per-lane eigendecomposition
(``_eigh_small``) is scalar. Every kernel releases the GIL; ``kernels._run_blocks`` spreads
blocks over Python threads.

The arm is described by arrays read from the Pinocchio model (see ``Kinematics._describe``):
``Xr (n, 3, 3)``, ``Xp (n, 3)`` joint placements re-expressed so each joint turns about its local
z axis, and the tool placement ``Tr (3, 3)``, ``Tp (3,)``. Joint cosines and sines come in
precomputed (numpy's vectorised ``cos``/``sin``).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__: list[str] = []

L = 8  # lanes per block
#: Values below ``RECHECK * ||J||`` are recomputed without a Gram matrix (QR + inverse
#: iteration); above it the Gram route's error ``eps ||J||^2 / sigma`` is below ``3e-12 ||J||``.
RECHECK = 1e-4


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _load(CQ, SQ, base, cnt, Cb, Sb):  # pragma: no cover - compiled
    n = CQ.shape[1]
    Ln = Cb.shape[-1]
    for i in range(n):
        for l in range(Ln):
            r = base + min(l, cnt - 1)
            Cb[i, l] = CQ[r, i]
            Sb[i, l] = SQ[r, i]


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


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _eigh_small(a, d, e, m):  # pragma: no cover - compiled
    """Symmetric eigen-decomposition of ``a[1:m+1, 1:m+1]`` (1-based, destroyed).

    Householder tridiagonalisation (``tred2``) then the implicit QL method (``tqli``), as in
    EISPACK / Numerical Recipes: about ``9 m^3`` flops with eigenvectors, a third of a cyclic
    Jacobi. On return ``d[1:m+1]`` holds the eigenvalues (unsorted) and the columns of
    ``a[1:m+1, 1:m+1]`` the orthonormal eigenvectors.
    """
    n = m
    for i in range(n, 1, -1):
        l = i - 1
        h = 0.0
        scale = 0.0
        if l > 1:
            for k in range(1, l + 1):
                scale += abs(a[i, k])
            if scale == 0.0:
                e[i] = a[i, l]
            else:
                for k in range(1, l + 1):
                    a[i, k] /= scale
                    h += a[i, k] * a[i, k]
                f = a[i, l]
                g = -math.sqrt(h) if f >= 0.0 else math.sqrt(h)
                e[i] = scale * g
                h -= f * g
                a[i, l] = f - g
                f = 0.0
                for j in range(1, l + 1):
                    a[j, i] = a[i, j] / h
                    g = 0.0
                    for k in range(1, j + 1):
                        g += a[j, k] * a[i, k]
                    for k in range(j + 1, l + 1):
                        g += a[k, j] * a[i, k]
                    e[j] = g / h
                    f += e[j] * a[i, j]
                hh = f / (h + h)
                for j in range(1, l + 1):
                    f = a[i, j]
                    g = e[j] - hh * f
                    e[j] = g
                    for k in range(1, j + 1):
                        a[j, k] -= f * e[k] + g * a[i, k]
        else:
            e[i] = a[i, l]
        d[i] = h
    d[1] = 0.0
    e[1] = 0.0
    for i in range(1, n + 1):
        l = i - 1
        if d[i] != 0.0:
            for j in range(1, l + 1):
                g = 0.0
                for k in range(1, l + 1):
                    g += a[i, k] * a[k, j]
                for k in range(1, l + 1):
                    a[k, j] -= g * a[k, i]
        d[i] = a[i, i]
        a[i, i] = 1.0
        for j in range(1, l + 1):
            a[j, i] = 0.0
            a[i, j] = 0.0
    # implicit QL on the tridiagonal (d, e), accumulating into a
    for i in range(2, n + 1):
        e[i - 1] = e[i]
    e[n] = 0.0
    for l in range(1, n + 1):
        for _iter in range(60):
            mm = l
            while mm < n:
                dd = abs(d[mm]) + abs(d[mm + 1])
                if abs(e[mm]) + dd == dd:
                    break
                mm += 1
            if mm == l:
                break
            g = (d[l + 1] - d[l]) / (2.0 * e[l])
            r = math.sqrt(g * g + 1.0)
            g = d[mm] - d[l] + e[l] / (g + math.copysign(r, g))
            s = 1.0
            c = 1.0
            p = 0.0
            i = mm - 1
            early = False
            while i >= l:
                f = s * e[i]
                b = c * e[i]
                r = math.sqrt(f * f + g * g)
                e[i + 1] = r
                if r == 0.0:
                    d[i + 1] -= p
                    e[mm] = 0.0
                    early = True
                    break
                s = f / r
                c = g / r
                g = d[i + 1] - p
                r = (d[i] - g) * s + 2.0 * c * b
                p = s * r
                d[i + 1] = g + p
                g = c * r - b
                for k in range(1, n + 1):
                    f = a[k, i + 1]
                    a[k, i + 1] = s * a[k, i] + c * f
                    a[k, i] = c * a[k, i] - s * f
                i -= 1
            if early:
                continue
            d[l] -= p
            e[l] = g
            e[mm] = 0.0


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _eig_lanes(G, U, lam, m, a, d, e):  # pragma: no cover - compiled
    """Per-lane eigen-decomposition of ``G (m, m, L)``: ``lam (m, L)``, ``U (m, m, L)``."""
    Ln = G.shape[-1]
    for l in range(Ln):
        for i in range(m):
            for j in range(m):
                a[i + 1, j + 1] = G[i, j, l]
        _eigh_small(a, d, e, m)
        for i in range(m):
            lam[i, l] = d[i + 1]
            for j in range(m):
                U[i, j, l] = a[i + 1, j + 1]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _secular_lanes(lam, lmin, z, m, s, gv, gp, act, tau):  # pragma: no cover - compiled
    """``tau = lam_min - mu`` for the smallest eigenvalue ``mu`` of ``diag(lam) - z z^T`` per lane.

    The secular function ``g(s) = 1 - sum_a z_a^2 s / ((lam_a - lam_min) s + 1)`` of
    ``s = 1 / tau`` is convex and decreasing, so Newton's method started left of the root
    (``tau_0 = min(lam_min, ||z||^2)``, both upper bounds of ``tau``) increases monotonically to
    it. No sorting is needed: the pole term has ``lam_a - lam_min = 0``.
    """
    Ln = s.shape[-1]
    for l in range(Ln):
        nz2 = 0.0
        for a in range(m):
            nz2 += z[a, l] * z[a, l]
        t0 = min(lmin[l], nz2)
        ok = t0 > 0.0
        s[l] = 1.0 / t0 if ok else 0.0
        act[l] = ok
    for _it in range(60):
        for l in range(Ln):
            gv[l] = 1.0
            gp[l] = 0.0
        for a in range(m):
            for l in range(Ln):
                inv = 1.0 / ((lam[a, l] - lmin[l]) * s[l] + 1.0)
                zi = z[a, l] * z[a, l] * inv
                gv[l] -= zi * s[l]
                gp[l] -= zi * inv
        busy = 0
        for l in range(Ln):
            g = gv[l]
            dg = gp[l]
            ds = -g / dg if dg < 0.0 else 0.0
            live = act[l] and g > 0.0 and ds > 1e-14 * s[l]
            s[l] = s[l] + ds if act[l] and g > 0.0 else s[l]
            act[l] = live
            busy += 1 if live else 0
        if busy == 0:
            break
    for l in range(Ln):
        tau[l] = 1.0 / s[l] if s[l] > 0.0 else 0.0


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _gram_u(U, lam, lmin, z, tau, m, u, w1, w2):  # pragma: no cover - compiled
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
def _refine_lanes(J6, rows, f, B, w, x, nv, sg):  # pragma: no cover - compiled
    """Accurate small ``sigma_m(^f J)`` per lane, without a Gram matrix.

    Householder QR of ``B = (^f J)^T`` (``p x m``) gives ``R`` with ``sigma(R) = sigma(^f J)``;
    a few steps of inverse iteration ``w <- R^{-1} R^{-T} w`` from the Gram-route singular vector
    ``w (m, L)`` converge at rate ``(sigma_m / sigma_{m-1})^2``, and ``sigma_m = 1 / ||R^{-T} w||``
    then has the absolute accuracy of an SVD (``eps ||J||``) instead of the Gram route's
    ``eps ||J||^2 / sigma``. On return ``w`` is the refined left singular vector and ``sg`` the
    value. Scratch: ``B (p, m, L)``, ``x (m, L)``, ``nv (L,)``.
    """
    Ln = w.shape[-1]
    n = J6.shape[1]
    m = rows.shape[0]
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
    # B[:m, :m] upper triangle = R. Inverse iteration on (R^T R)^{-1} = (^f J ^f J^T)^{-1}.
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


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def fk_range(b0, b1, N, CQ, SQ, Xr, Xp, Tr, Tp, POS, ROT, J6o):  # pragma: no cover
    n = Xp.shape[0]
    Cb = np.empty((n, L))
    Sb = np.empty((n, L))
    J6 = np.empty((6, n, L))
    pos = np.empty((3, L))
    rot = np.empty((3, 3, L))
    R = np.empty((3, 3, L))
    A = np.empty((3, 3, L))
    P = np.empty((3, L))
    Z = np.empty((n, 3, L))
    O = np.empty((n, 3, L))
    for blk in range(b0, b1):
        base = blk * L
        cnt = min(L, N - base)
        _load(CQ, SQ, base, cnt, Cb, Sb)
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
    b0, b1, N, CQ, SQ, Xr, Xp, Tr, Tp, rows, want_grad, K, SIG, LOW, GRAD
):  # pragma: no cover
    n = Xp.shape[0]
    m = rows.shape[0]
    Cb = np.empty((n, L))
    Sb = np.empty((n, L))
    J6 = np.empty((6, n, L))
    pos = np.empty((3, L))
    rot = np.empty((3, 3, L))
    R = np.empty((3, 3, L))
    A3 = np.empty((3, 3, L))
    P = np.empty((3, L))
    Z = np.empty((n, 3, L))
    O = np.empty((n, 3, L))
    G = np.empty((m, m, L))
    U = np.empty((m, m, L))
    lam = np.empty((m, L))
    lmin = np.empty(L)
    z = np.empty((m, L))
    thr = np.empty(L)
    low = np.empty(L, dtype=np.bool_)
    uf = np.empty((m, L))
    ub = np.empty((m, L))
    zb = np.empty((m, L))
    taub = np.empty(L)
    refb = np.zeros(L, dtype=np.bool_)
    wr = np.empty((m, L))
    xq = np.empty((m, L))
    nq = np.empty(L)
    sref = np.empty(L)
    Bq = np.empty((n, m, L))
    ea = np.empty((m + 1, m + 1))
    ed = np.empty(m + 1)
    ee = np.empty(m + 1)
    w1 = np.empty(L)
    w2 = np.empty(L)
    s = np.empty(L)
    act = np.empty(L, dtype=np.bool_)
    tau = np.empty(L)
    best = np.empty(L)
    Fb = np.empty(L, dtype=np.int64)
    scale = np.empty(L)
    u6 = np.empty((6, L))
    v = np.empty((n, L))
    g = np.empty((n, L))
    acc = np.empty((3, L))
    sig = np.empty((n, L))
    Ln = sig.shape[1]  # a runtime lane count lets LLVM vectorise the lane loops
    for blk in range(b0, b1):
        base = blk * L
        cnt = min(L, N - base)
        _load(CQ, SQ, base, cnt, Cb, Sb)
        _fk_lanes(Cb, Sb, Xr, Xp, Tr, Tp, J6, pos, rot, R, A3, P, Z, O)
        for l in range(Ln):
            scale[l] = 0.0
        for c in range(n):
            for l in range(Ln):
                cn = 0.0
                for r in range(m):
                    x = J6[rows[r], c, l]
                    cn += x * x
                scale[l] = max(scale[l], cn)
        for a in range(m):
            for b in range(a, m):
                ra = rows[a]
                rb = rows[b]
                for l in range(Ln):
                    w1[l] = 0.0
                for c in range(n):
                    for l in range(Ln):
                        w1[l] += J6[ra, c, l] * J6[rb, c, l]
                for l in range(Ln):
                    G[a, b, l] = w1[l]
                    G[b, a, l] = w1[l]
        _eig_lanes(G, U, lam, m, ea, ed, ee)
        for l in range(Ln):
            lmin[l] = np.inf
            best[l] = np.inf
            Fb[l] = 0
            thr[l] = RECHECK * math.sqrt(scale[l] * n)
        for a in range(m):
            for l in range(Ln):
                lmin[l] = min(lmin[l], lam[a, l])
        for f in range(n):
            for a in range(m):
                for l in range(Ln):
                    z[a, l] = 0.0
                for r in range(m):
                    rr = rows[r]
                    for l in range(Ln):
                        z[a, l] += U[r, a, l] * J6[rr, f, l]
            _secular_lanes(lam, lmin, z, m, s, w1, w2, act, tau)
            nlow = 0
            for l in range(Ln):
                mu = lmin[l] - tau[l]
                sg = math.sqrt(mu) if mu > 0.0 else 0.0
                sig[f, l] = sg
                lw = sg < thr[l]
                low[l] = lw
                nlow += 1 if lw else 0
            if nlow > 0:
                _gram_u(U, lam, lmin, z, tau, m, uf, w1, w2)
                for r in range(m):
                    for l in range(Ln):
                        wr[r, l] = uf[r, l]
                _refine_lanes(J6, rows, f, Bq, wr, xq, nq, sref)
                for l in range(Ln):
                    sig[f, l] = sref[l] if low[l] else sig[f, l]
            for l in range(Ln):
                better = sig[f, l] < best[l]
                best[l] = sig[f, l] if better else best[l]
                Fb[l] = f if better else Fb[l]
                taub[l] = tau[l] if better else taub[l]
                refb[l] = (low[l] and nlow > 0) if better else refb[l]
            for a in range(m):
                for l in range(Ln):
                    keep = Fb[l] == f
                    zb[a, l] = z[a, l] if keep else zb[a, l]
                    if nlow > 0:
                        ub[a, l] = wr[a, l] if keep and low[l] else ub[a, l]
        for l in range(cnt):
            K[base + l] = best[l]
            LOW[base + l] = best[l] < thr[l]
            for f in range(n):
                SIG[base + l, f] = sig[f, l]
        if not want_grad:
            continue
        _gram_u(U, lam, lmin, zb, taub, m, uf, w1, w2)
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


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def secular_batch(A, OUT):  # pragma: no cover - compiled
    """``OUT[b, f] = sigma_m`` of ``A[b]`` without column ``f``, for given Jacobians ``A (B, m, n)``.

    The Gram route of ``k1_range`` (one eigendecomposition of ``A A^T`` per Jacobian, then the
    secular root of each rank-one downdate) without the small-value refinement: the caller
    (:mod:`fault_tolerant_design.core.measures`, ``method="numba"``) rechecks small values by SVD.
    """
    B, m, n = A.shape
    G = np.empty((m, m, L))
    U = np.empty((m, m, L))
    lam = np.empty((m, L))
    lmin = np.empty(L)
    z = np.empty((m, L))
    ea = np.empty((m + 1, m + 1))
    ed = np.empty(m + 1)
    ee = np.empty(m + 1)
    s = np.empty(L)
    gv = np.empty(L)
    gp = np.empty(L)
    act = np.empty(L, dtype=np.bool_)
    tau = np.empty(L)
    Ln = s.shape[0]
    for base in range(0, B, L):
        cnt = min(L, B - base)
        for a in range(m):
            for b in range(a, m):
                for l in range(Ln):
                    acc = 0.0
                    if l < cnt:
                        for c in range(n):
                            acc += A[base + l, a, c] * A[base + l, b, c]
                    G[a, b, l] = acc
                    G[b, a, l] = acc
        _eig_lanes(G, U, lam, m, ea, ed, ee)
        for l in range(Ln):
            lmin[l] = np.inf
        for a in range(m):
            for l in range(Ln):
                lmin[l] = min(lmin[l], lam[a, l])
        for f in range(n):
            for a in range(m):
                for l in range(Ln):
                    acc = 0.0
                    if l < cnt:
                        for r in range(m):
                            acc += U[r, a, l] * A[base + l, r, f]
                    z[a, l] = acc
            _secular_lanes(lam, lmin, z, m, s, gv, gp, act, tau)
            for l in range(cnt):
                mu = lmin[l] - tau[l]
                OUT[base + l, f] = math.sqrt(mu) if mu > 0.0 else 0.0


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
