"""Compiled ``K`` alone (the minimum over single failures), most failures settled without a solve.

:func:`kmin_failures` (``k1_lanes(..., only_k=True)``) returns the same ``K`` as
:func:`~._single_failure_k.k1_lanes` (bit for bit: the failures it solves go through the same
eigendecomposition, downdate vectors, secular solves and refinement) but solves the secular equation
only for the failures that can still be critical.

Settling a failure without solving it. With ``G = J J^T = U diag(lam) U^T`` and ``z = U^T j_f``,
``sigma_m(^f J)^2 = mu_f``, the smallest eigenvalue of ``diag(lam) - z z^T``. For ``b < lam_min``,
``diag(lam) - b I - z z^T`` is positive definite exactly when

    h_f(b) = 1 - sum_a z_a^2 / (lam_a - b) > 0,

(the matrix determinant lemma; ``h_f`` decreases in ``b``), so one evaluation of ``h_f`` -- ``m``
divisions -- proves ``mu_f > b`` without the secular iteration. Per lane, the failure most likely to
be critical (largest ``j_f^T G^{-1} j_f = sum_a z_a^2 / lam_a``, i.e. the smallest relative
manipulability) is solved first; its value ``K_0`` bounds ``K``; every other failure with
``h_f(K_0^2 + M) > 0`` cannot be critical and is dropped; the rest are solved in rounds (each lane
its own next failure; lanes with none left are masked), re-testing after each round.

The margin ``M = 1e-9 n max_c ||j_c||^2 >= 1e-9 ||J||^2`` exceeds, by about six orders of magnitude,
both the rounding error of ``h_f`` (all ``lam_a - b > M`` is required as well, so every term is
computed to a few ``eps lam_a / (lam_a - b)``) and the difference between the eigenvalue of the
computed ``diag(lam) - z z^T`` and the value the solve would return (the Gram route's
``eps ||G||``, or the refined value's SVD accuracy): a dropped failure's value exceeds ``K``.
A failure within the margin of ``K`` is solved, never dropped, so ties and near-ties give the value
of :func:`~._single_failure_k.k1_lanes`. Which failure attains the minimum is not reported (at an
exact tie the solve order could pick another); callers that need it use ``k1_lanes``.
"""

from __future__ import annotations

import math

import numpy as np

from fault_tolerant_design.core._jacobi import L
from fault_tolerant_design.core._numba_cache import load_numba
from fault_tolerant_design.core._secular import gram_u, refine_lanes, secular_lanes

nb = load_numba()  # the cache directory is chosen before numba is imported

__all__ = ["MARGIN", "kmin_failures"]

#: Relative margin (of ``n max_c ||j_c||^2``) by which a failure's ``sigma_m^2`` must exceed
#: ``K^2`` to be dropped without solving it.
MARGIN = 1e-9


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def kmin_failures(
    J, Jf, Uf, rows, U, lam, lmin, thr, scale, best, z, uf, s, tau, act, low, W, Z, e, pend, fl, sg,
    marg,
):  # pragma: no cover - compiled  # fmt: skip
    """``best = K = min_f sigma_m(^f J)`` per lane, after the eigendecomposition of ``k1_lanes``.

    ``J (R, n, L)`` and its flat view ``Jf``, ``U``/``Uf``, ``lam``, ``lmin``, ``thr``, ``scale``
    as left by ``k1_lanes``' first steps (``rows`` a tuple of ``m`` ints). Scratch: ``z``,
    ``uf``, ``W = (w1, w2, wr, xq, nq, sref, Bq)`` (``(m, L)`` or ``(L,)``, ``Bq (n, m, L)``),
    ``s``, ``tau``, ``sg``, ``marg`` ``(L,)``, ``act``, ``low`` ``(L,)`` bool, ``fl (L,)`` int,
    ``Z (n, m, L)``, ``e (n, L)``, ``pend (n, L)`` bool.
    """
    w1, w2, wr, xq, nq, sref, Bq = W
    n = J.shape[1]
    Ln = best.shape[0]
    Zf = Z.reshape(-1)
    _all_downdates(Uf, Jf, rows, n, Ln, Zf, lam, e, w1, pend, fl, marg, scale)
    for _round in range(n):
        if not _gather(Zf, rows, fl, Ln, z):
            break
        secular_lanes(lam, lmin, z, rows, s, act, tau)
        _value_lanes(
            J, rows, n, U, lam, lmin, z, tau, thr, fl, uf, wr, xq, nq, sref, Bq, w1, w2, sg, low
        )
        for l in range(Ln):
            f = fl[l]
            better = f >= 0 and sg[l] < best[l]
            best[l] = sg[l] if better else best[l]
            if f >= 0:
                pend[f, l] = False
        _settle(Zf, rows, n, Ln, lam, best, marg, e, pend, fl, wr, act)


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _all_downdates(Uf, Jf, rows, n, Ln, Zf, lam, e, w1, pend, fl, marg, scale):  # pragma: no cover
    """``Z[f] = U^T j_f`` for every failure (the arithmetic of ``_downdate_vector``), the solve
    order ``e[f] = sum_a z_a^2 / lam_a``, every failure pending, the margin ``marg`` and ``fl``
    the first failure to solve (largest ``e``) per lane."""
    m = len(rows)
    for l in range(Ln):
        marg[l] = MARGIN * scale[l] * n
    for a in range(m):
        for l in range(Ln):
            la = lam[a, l]
            lam_pos = la if la > 1e-300 else 1e-300
            w1[l] = 1.0 / lam_pos
        for f in range(n):
            o = (f * m + a) * L
            for l in range(Ln):
                Zf[o + l] = 0.0
            for r in range(m):
                ou = (r * m + a) * L
                oj = (rows[r] * n + f) * L
                for l in range(Ln):
                    Zf[o + l] += Uf[ou + l] * Jf[oj + l]
            for l in range(Ln):
                za = Zf[o + l]
                prev = e[f, l] if a > 0 else 0.0
                e[f, l] = prev + za * za * w1[l]
    for l in range(Ln):
        fl[l] = 0
    for f in range(n):
        for l in range(Ln):
            pend[f, l] = True
            fl[l] = f if e[f, l] > e[fl[l], l] else fl[l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _gather(Zf, rows, fl, Ln, z):  # pragma: no cover - compiled
    """``z[:, l] = Z[fl[l], :, l]`` (zero where ``fl[l] < 0``: the secular solve then leaves the
    lane inactive); returns whether any lane has a failure to solve."""
    m = len(rows)
    anyf = False
    for l in range(Ln):
        anyf = anyf or fl[l] >= 0
    if anyf:
        for a in range(m):
            for l in range(Ln):
                f = fl[l]
                z[a, l] = Zf[((f if f >= 0 else 0) * m + a) * L + l] if f >= 0 else 0.0
    return anyf


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _value_lanes(
    J, rows, n, U, lam, lmin, z, tau, thr, fl, uf, wr, xq, nq, sref, Bq, w1, w2, sg, low
):  # pragma: no cover - compiled
    """``sg = sigma_m(^f J)`` of each lane's failure ``fl`` from its secular root ``tau``;
    values below ``thr`` are refined as in ``k1_lanes`` (QR + inverse iteration from the Gram
    singular vector), one failure at a time."""
    m = len(rows)
    Ln = sg.shape[0]
    nlow = 0
    for l in range(Ln):
        mu = lmin[l] - tau[l]
        v = math.sqrt(mu) if mu > 0.0 else 0.0
        sg[l] = v if fl[l] >= 0 else np.inf
        lw = fl[l] >= 0 and v < thr[l]
        low[l] = lw
        nlow += 1 if lw else 0
    if nlow == 0:
        return
    gram_u(U, lam, lmin, z, tau, m, uf, w1, w2)
    for f in range(n):
        hit = False
        for l in range(Ln):
            hit = hit or (low[l] and fl[l] == f)
        if not hit:
            continue
        for r in range(m):
            for l in range(Ln):
                wr[r, l] = uf[r, l]
        refine_lanes(J, rows, f, Bq, wr, xq, nq, sref)
        for l in range(Ln):
            sg[l] = sref[l] if low[l] and fl[l] == f else sg[l]


@nb.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"}, inline="always")
def _settle(Zf, rows, n, Ln, lam, best, marg, e, pend, fl, rd, okl):  # pragma: no cover - compiled
    """Drop the pending failures proven above ``K`` (``h_f(best^2 + M) > 0`` with every
    ``lam_a - b > M``); ``fl`` becomes each lane's next failure to solve (largest ``e``), or -1.
    Scratch: ``rd (m, L)`` (``1 / (lam_a - b)``), ``okl (L,)``."""
    m = len(rows)
    for l in range(Ln):
        fl[l] = -1
        okl[l] = True
    for a in range(m):
        for l in range(Ln):
            d = lam[a, l] - (best[l] * best[l] + marg[l])
            okl[l] = okl[l] and d > marg[l]
            rd[a, l] = 1.0 / d if d > 0.0 else 0.0
    for f in range(n):
        anyp = False
        for l in range(Ln):
            anyp = anyp or pend[f, l]
        if not anyp:
            continue
        for l in range(Ln):
            h = 1.0
            for a in range(m):
                za = Zf[(f * m + a) * L + l]
                h -= za * za * rd[a, l]
            still = pend[f, l] and not (okl[l] and h > 0.0)
            pend[f, l] = still
            cur = fl[l]
            take = still and (cur < 0 or e[f, l] > e[cur if cur >= 0 else 0, l])
            fl[l] = f if take else cur
