"""Compiled single-failure route of :mod:`fault_tolerant_design.measures` (``method="numba"``).

Imported only when that route is asked for; the kernel compiles on its first call (``cache=True``
keeps the machine code in ``__pycache__`` for later processes). Per Jacobian: ``M = J J^T``, its
eigendecomposition (Householder tridiagonalisation + implicit QL), then for every column the secular equation of the rank-one
downdate ``M - j_f j_f^T`` solved with the same two-pole iteration as the NumPy route
(:func:`fault_tolerant_design.measures._sigma_min_secular`). Entries that do not converge come
back as NaN and are redone by the caller.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["sigma_min_secular_numba"]

_EPS = 2.220446049250313e-16


@nb.njit(cache=True)
def _eig_sym(a, d, e):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """Symmetric eigendecomposition in place (Householder tridiagonalisation + implicit QL,
    EISPACK tred2/tql2): ``a`` becomes the eigenvectors (columns), ``d`` the eigenvalues
    (unsorted); ``e`` is work space. Returns False if QL did not converge."""
    n = a.shape[0]
    for i in range(n - 1, 0, -1):
        l = i - 1
        h = 0.0
        scale = 0.0
        if l > 0:
            for k in range(l + 1):
                scale += abs(a[i, k])
            if scale == 0.0:
                e[i] = a[i, l]
            else:
                for k in range(l + 1):
                    a[i, k] /= scale
                    h += a[i, k] * a[i, k]
                f = a[i, l]
                g = -math.sqrt(h) if f >= 0.0 else math.sqrt(h)
                e[i] = scale * g
                h -= f * g
                a[i, l] = f - g
                f = 0.0
                for j in range(l + 1):
                    a[j, i] = a[i, j] / h
                    g = 0.0
                    for k in range(j + 1):
                        g += a[j, k] * a[i, k]
                    for k in range(j + 1, l + 1):
                        g += a[k, j] * a[i, k]
                    e[j] = g / h
                    f += e[j] * a[i, j]
                hh = f / (h + h)
                for j in range(l + 1):
                    f = a[i, j]
                    g = e[j] - hh * f
                    e[j] = g
                    for k in range(j + 1):
                        a[j, k] -= f * e[k] + g * a[i, k]
        else:
            e[i] = a[i, l]
        d[i] = h
    d[0] = 0.0
    e[0] = 0.0
    for i in range(n):
        l = i - 1
        if d[i] != 0.0:
            for j in range(l + 1):
                g = 0.0
                for k in range(l + 1):
                    g += a[i, k] * a[k, j]
                for k in range(l + 1):
                    a[k, j] -= g * a[k, i]
        d[i] = a[i, i]
        a[i, i] = 1.0
        for j in range(l + 1):
            a[j, i] = 0.0
            a[i, j] = 0.0
    # tqli
    for i in range(1, n):
        e[i - 1] = e[i]
    e[n - 1] = 0.0
    for l in range(n):
        it = 0
        while True:
            m = l
            while m < n - 1:
                dd = abs(d[m]) + abs(d[m + 1])
                if abs(e[m]) <= 2.220446049250313e-16 * dd:
                    break
                m += 1
            if m == l:
                break
            it += 1
            if it > 60:
                return False
            g = (d[l + 1] - d[l]) / (2.0 * e[l])
            r = math.hypot(g, 1.0)
            g = d[m] - d[l] + e[l] / (g + (r if g >= 0 else -r))
            s = 1.0
            c = 1.0
            p = 0.0
            i = m - 1
            early = False
            while i >= l:
                f = s * e[i]
                b = c * e[i]
                r = math.hypot(f, g)
                e[i + 1] = r
                if r == 0.0:
                    d[i + 1] -= p
                    e[m] = 0.0
                    early = True
                    break
                s = f / r
                c = g / r
                g = d[i + 1] - p
                r = (d[i] - g) * s + 2.0 * c * b
                p = s * r
                d[i + 1] = g + p
                g = c * r - b
                for k in range(n):
                    f = a[k, i + 1]
                    a[k, i + 1] = s * a[k, i] + c * f
                    a[k, i] = c * a[k, i] - s * f
                i -= 1
            if early:
                continue
            d[l] -= p
            e[l] = g
            e[m] = 0.0
    return True


@nb.njit(cache=True, error_model="numpy")
def _kernel(A, out, maxit):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    B, m, n = A.shape
    for b in range(B):
        M = np.empty((m, m))
        lam = np.empty(m)
        work = np.empty(m)
        z = np.empty(m)
        for i in range(m):
            for j in range(i, m):
                acc = 0.0
                for k in range(n):
                    acc += A[b, i, k] * A[b, j, k]
                M[i, j] = acc
                M[j, i] = acc
        if not _eig_sym(M, lam, work):
            for f in range(n):
                out[b, f] = np.nan
            continue
        order = np.argsort(lam)
        l1 = lam[order[0]]
        lmax = abs(lam[order[m - 1]])
        lp = max(l1, 0.0)
        d2 = lam[order[1]] - l1 if m > 1 else 0.0
        tol = 4.0 * _EPS * lmax
        for f in range(n):
            W = 0.0
            for i in range(m):
                acc = 0.0
                col = order[i]
                for k in range(m):
                    acc += M[k, col] * A[b, k, f]
                z[i] = acc * acc
                W += z[i]
            if m == 1:
                out[b, f] = math.sqrt(max(l1 - z[0], 0.0))
                continue
            t = min(W, lp)
            w1 = z[0]
            it = 0
            while t > 0.0 and it < maxit:
                psi = 0.0
                dpsi = 0.0
                for i in range(1, m):
                    den = max(lam[order[i]] - l1, 0.0) + t
                    qv = z[i] / den
                    psi += qv
                    dpsi += qv / den
                dt = d2 + t
                s = dpsi * dt * dt
                c = 1.0 - (psi - s / dt)
                bq = c * d2 - w1 - s
                disc = math.sqrt(bq * bq + 4.0 * c * w1 * d2)
                if bq > 0:
                    tn = 2.0 * w1 * d2 / (bq + disc)
                else:
                    tn = (disc - bq) / (2.0 * c)
                if not (tn >= 0.0 and tn < np.inf):
                    t = np.nan
                    break
                if tn > t:
                    tn = t
                done = t - tn <= tol
                t = tn
                it += 1
                if done:
                    break
            if it >= maxit:
                t = np.nan
            out[b, f] = math.sqrt(max(l1 - t, 0.0)) if t == t else np.nan


def sigma_min_secular_numba(A: np.ndarray, maxit: int = 40) -> np.ndarray:
    """Single-failure ``sigma_m`` of every column removal, ``(B, m, n) -> (B, n)`` (NaN where the
    iteration did not converge)."""
    A = np.ascontiguousarray(A, dtype=np.float64)
    out = np.empty((A.shape[0], A.shape[2]))
    _kernel(A, out, maxit)
    return out
