"""Symmetric eigendecomposition of one small matrix: Householder tridiagonalisation + implicit QL.

The per-lane fallback of :mod:`fault_tolerant_design.core._single_failure_k` for Gram matrices of sizes
without a lane-wise Jacobi (:data:`~fault_tolerant_design.core._jacobi.JACOBI_SIZES`). Arrays
are 1-based, as in EISPACK / Numerical Recipes (``tred2``, ``tqli``): ``a (m + 1, m + 1)``,
``d``, ``e`` of length ``m + 1``, row and column 0 unused. Compiled by numba on first use
(``cache=True``); :func:`tred2` and :func:`tqli` are inlined into :func:`eigh_small`.
"""

from __future__ import annotations

import math

from fault_tolerant_design.core._numba_cache import load_numba

nb = load_numba()  # the cache directory is chosen before numba is imported


__all__ = ["eigh_small", "tqli", "tred2"]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def eigh_small(a, d, e, m):  # pragma: no cover - compiled
    """Symmetric eigen-decomposition of ``a[1:m+1, 1:m+1]`` (1-based, destroyed).

    Householder tridiagonalisation (:func:`tred2`) then the implicit QL method (:func:`tqli`),
    as in EISPACK / Numerical Recipes: about ``9 m^3`` flops with eigenvectors, a third of a
    cyclic Jacobi. On return ``d[1:m+1]`` holds the eigenvalues (unsorted) and the columns of
    ``a[1:m+1, 1:m+1]`` the orthonormal eigenvectors.
    """
    tred2(a, d, e, m)
    tqli(a, d, e, m)


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def tred2(a, d, e, n):  # pragma: no cover - compiled
    """Householder reduction of ``a[1:n+1, 1:n+1]`` (1-based) to tridiagonal form (``tred2``).

    On return ``d[1:n+1]`` holds the diagonal, ``e[2:n+1]`` the subdiagonal (``e[1] = 0``) and
    ``a`` the orthogonal matrix of the accumulated transformations.
    """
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


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def tqli(a, d, e, n):  # pragma: no cover - compiled
    """Implicit QL on the tridiagonal ``(d, e)`` of :func:`tred2`, accumulating into ``a``.

    On return ``d[1:n+1]`` holds the eigenvalues (unsorted) and the columns of
    ``a[1:n+1, 1:n+1]`` the eigenvectors; ``e`` is destroyed. At most 60 QL steps per eigenvalue.
    """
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
