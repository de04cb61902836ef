"""Local fault-tolerance measures of a Jacobian (Chapter 2.2 of the reference).

For a Jacobian ``J`` (``m x n``, ``n > m``) and a number ``k`` of simultaneously locked joints,
the post-failure Jacobian ``^F J`` drops the columns in the failure set ``F`` (``|F| = k``).
The fault-tolerance measure is (eq 5, generalised to ``k`` failures)

    K_k(J) = min over F of sigma_m(^F J),

the worst-case minimum singular value after any ``k`` locked joints. If fewer than ``m`` columns
remain, ``sigma_m`` is zero.

Every function here is batched: ``J`` of shape ``(..., m, n)`` gives results of shape ``(...)``
(or ``(..., C)`` for per-failure-set values, ``C = binom(n, k)``), computed without Python loops
over the batch.

Routes (``method=``), one per case:

* ``"secular"`` (NumPy, ``k = 1``): one eigendecomposition of ``J J^T`` per Jacobian; every
  post-failure ``sigma_m`` from a rank-one downdate, solved as a secular equation (vectorised
  over the batch).
* ``"numba"`` (compiled, ``k = 1``): the same algorithm as one compiled kernel
  (:func:`fault_tolerant_design.core._single_failure_k.secular_batch`, also the engine's kernel; compiled
  on first use and cached), with small values refined inside the kernel.
* ``"closed-form"`` (``m = 3``, any ``k``): the smallest eigenvalue of each reduced ``3 x 3``
  Gram matrix by the trigonometric solution of its characteristic cubic (the positioning arms).
* ``"gram"`` (any ``k``): the smallest eigenvalue of each reduced ``m x m`` Gram matrix.
* ``"svd"``: an SVD of every reduced matrix; the reference route.
* ``"auto"`` (default): ``"numba"`` for ``k = 1`` stacks of at least
  :data:`AUTO_NUMBA_MIN_STACK` Jacobians, ``"secular"`` for smaller ones, ``"gram"`` for
  ``k > 1``.

The eigenvalue routes have an absolute error of about ``eps * ||J||^2 / sigma``, so near
``sigma = 0`` they lose relative accuracy (``sqrt(eps) ||J||`` absolute). Except with
``"secular"`` and ``"gram"`` (raw routes, for testing), every value below ``1e-3 ||J||`` is
therefore recomputed by an SVD of the reduced matrix, and small values (e.g. ``K = 0`` of a
structurally singular arm) come out at the ``eps ||J||`` level. Further backends drop in as
routes of :func:`sigma_after_failure` with the same ``(..., m, n) -> (..., C)`` contract.

Every route sees each Jacobian scaled by an exact power of two so that its largest entry lies in
``[0.5, 1)`` (:func:`~fault_tolerant_design.core.jacobians.unit_exponents`); singular values and
``K`` (homogeneous of degree 1 in ``J``) are scaled back exactly
(:func:`~fault_tolerant_design.core.jacobians.from_unit`), so entries from 1e-308 to 1.8e308 give
the answer of the SVD, and a value beyond the float64 range is refused, never returned as
``inf``.
"""

from __future__ import annotations

import itertools
import math
from functools import cache
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import _unit_exponents, as_jacobian, from_unit
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import check_work, integer

__all__ = [
    "AUTO_NUMBA_MIN_STACK",
    "CHUNK_ENTRIES",
    "Method",
    "failure_sets",
    "fault_tolerance_index",
    "isotropy_index",
    "sigma_after_failure",
    "singular_values",
]


#: ``method="auto"`` switches to the compiled route for single-failure stacks at least this large
#: (below it the one-off compilation and call overhead outweigh the gain; values agree to 1e-12).
AUTO_NUMBA_MIN_STACK = 4096
Method = Literal["auto", "secular", "numba", "closed-form", "gram", "svd"]
_METHODS: tuple[Method, ...] = get_args(Method)
_RECHECKED = ("auto", "numba", "closed-form")  # routes whose small values are redone by SVD
_RECHECK = 1e-3  # relative threshold below which the Gram route is redone by SVD
_EPS = float(np.finfo(float).eps)
_SECULAR_MAXIT = 40
_SECULAR_FULL_STEPS = 3

#: Reduced-matrix entries per chunk of :func:`sigma_after_failure` (bounds its memory to ~100 MB).
CHUNK_ENTRIES = 1 << 22


@cache
def _failure_sets_cached(n: int, k: int) -> NDArray[np.intp]:
    combos = list(itertools.combinations(range(n), k))
    return np.array(combos, dtype=np.intp).reshape(len(combos), k)


def failure_sets(n: int, k: int = 1) -> NDArray[np.intp]:
    """All ``k``-subsets of ``n`` joints, 0-based, in lexicographic order.

    Args:
        n: Number of joints.
        k: Number of simultaneously locked joints, ``0 <= k < n``.

    Returns:
        Integer array of shape ``(binom(n, k), k)``.

    Raises:
        InvalidArgumentError: If ``n`` is not a positive integer, ``k`` is not in ``0..n-1``,
            or ``binom(n, k)`` exceeds :data:`fault_tolerant_design.validation.MAX_ITEMS`.
    """
    n = integer(n, "number of joints", minimum=1)
    if isinstance(k, bool) or not (isinstance(k, (int, np.integer)) and 0 <= k < n):
        raise InvalidArgumentError(
            f"number of failures must be an integer in 0..{n - 1} for {n} joints; got {k!r}", k
        )
    check_work(f"{n} joints with {k} locked", math.comb(n, int(k)), math.comb(n, int(k)) * k * 8.0)
    return _failure_sets_cached(int(n), int(k)).copy()


@cache
def _kept_columns(n: int, k: int) -> NDArray[np.intp]:
    sets = _failure_sets_cached(n, k)
    keep = [[c for c in range(n) if c not in set(s)] for s in sets.tolist()]
    return np.array(keep, dtype=np.intp).reshape(len(sets), n - k)


def singular_values(J: ArrayLike) -> NDArray[np.float64]:
    """Singular values of ``J``, largest first.

    Args:
        J: Shape ``(..., m, n)``.

    Returns:
        Shape ``(..., min(m, n))``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array, or if ``sigma_1``
            is beyond the float64 range (entries near 1.8e308).
    """
    s, e = _unit_singular_values(as_jacobian(J))
    return from_unit(s, e, "sigma_1")


def _unit(A: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int_]]:
    """Each Jacobian of ``A`` scaled into ``[0.5, 1)`` by a power of two, and the exponents."""
    e = _unit_exponents(A)
    return np.ldexp(A, -e[..., None, None]), e


def _unit_singular_values(A: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int_]]:
    """Singular values of the scaled Jacobians (largest first) and the exponents of :func:`_unit`."""
    U, e = _unit(A)
    return np.asarray(np.linalg.svd(U, compute_uv=False), dtype=np.float64), e


def _validate(J: ArrayLike, k: int, method: str) -> NDArray[np.float64]:
    A = as_jacobian(J, redundant=True)
    m, n = A.shape[-2:]
    failure_sets(n, k)  # validates k
    if method not in _METHODS:
        raise InvalidArgumentError(
            f"unknown method {method!r}; valid: {', '.join(repr(x) for x in _METHODS)}", method
        )
    if method in ("secular", "numba") and k != 1:
        raise InvalidArgumentError(
            f"method {method!r} handles one failure only; got k = {k} (use 'auto', 'gram' or "
            "'svd')",
            method,
        )
    if method == "closed-form" and m != 3:
        raise InvalidArgumentError(
            f"method 'closed-form' needs 3-row Jacobians; got shape {m}x{n} (use 'auto')", method
        )
    return A


def _reduced(A: NDArray[np.float64], k: int) -> NDArray[np.float64]:
    """The post-failure Jacobians ``(..., C, m, n - k)`` in :func:`failure_sets` order."""
    keep = _kept_columns(A.shape[-1], k)
    return np.moveaxis(A[..., :, keep], -2, -3)


def _sigma_min_svd(R: NDArray[np.float64], m: int) -> NDArray[np.float64]:
    """m-th singular value of each ``(m, p)`` matrix in ``R`` (zero where ``p < m``)."""
    if R.shape[-1] < m:
        return np.zeros(R.shape[:-2])
    return np.asarray(np.linalg.svd(R, compute_uv=False)[..., m - 1], dtype=np.float64)


def _sigma_min_gram(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """sqrt of the smallest eigenvalue of ``R R^T`` for each ``(m, p)`` matrix, ``p >= m``."""
    M = R @ np.swapaxes(R, -1, -2)
    lam = np.linalg.eigvalsh(M)[..., 0]
    return np.sqrt(np.clip(lam, 0.0, None))


def _sym3_min_eig(G: NDArray[np.float64]) -> NDArray[np.float64]:
    """Smallest eigenvalue of symmetric ``(..., 3, 3)`` matrices (trigonometric closed form)."""
    a, b, c = G[..., 0, 0], G[..., 1, 1], G[..., 2, 2]
    d, e, f = G[..., 0, 1], G[..., 1, 2], G[..., 0, 2]
    q = (a + b + c) / 3.0
    p1 = d * d + e * e + f * f
    p2 = (a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2.0 * p1
    p = np.sqrt(p2 / 6.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(p > 0, 1.0 / p, 0.0)
        B00, B11, B22 = (a - q) * inv, (b - q) * inv, (c - q) * inv
        B01, B12, B02 = d * inv, e * inv, f * inv
        detB = (
            B00 * (B11 * B22 - B12 * B12)
            - B01 * (B01 * B22 - B12 * B02)
            + B02 * (B01 * B12 - B11 * B02)
        )
    phi = np.arccos(np.clip(detB / 2.0, -1.0, 1.0)) / 3.0
    return np.asarray(q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0))


def _sigma_min_closed3(A: NDArray[np.float64], k: int) -> NDArray[np.float64]:
    """``sigma_3`` of every ``k``-failure reduction of ``(B, 3, n)`` Jacobians, ``(B, C)``.

    With ``n - k = 3`` columns left the reduced matrix is square and its ``3 x 3`` column Gram
    (a sub-block of ``J^T J``, formed once) has the same eigenvalues as ``R R^T``.
    """
    keep = _kept_columns(A.shape[-1], k)
    if keep.shape[1] == 3:
        G = np.swapaxes(A, -1, -2) @ A  # (B, n, n)
        M = G[:, keep[:, :, None], keep[:, None, :]]  # (B, C, 3, 3)
    else:
        R = _reduced(A, k)
        M = R @ np.swapaxes(R, -1, -2)
    return np.sqrt(np.clip(_sym3_min_eig(M), 0.0, None))


def _sigma_min_compiled(A: NDArray[np.float64]) -> NDArray[np.float64]:
    """The compiled single-failure route, ``(B, m, n) -> (B, n)`` (imports numba on first use)."""
    from fault_tolerant_design.core import _single_failure_k  # numba only on this route

    A = np.ascontiguousarray(A, dtype=np.float64)
    out = np.empty((A.shape[0], A.shape[2]))
    if out.size:
        _single_failure_k.secular_batch(A, tuple(range(A.shape[1])), out)
    return out


def _sigma_min_secular(A: NDArray[np.float64]) -> NDArray[np.float64]:
    """Single-failure ``sigma_m`` of every column removal, ``(B, m, n) -> (B, n)``.

    One eigendecomposition ``J J^T = U diag(lam) U^T`` per Jacobian; removing column ``j_f`` is
    the rank-one downdate ``diag(lam) - z z^T`` with ``z = U^T j_f``, whose smallest eigenvalue is
    ``lam_1 - t`` where ``t`` is the root of the secular equation

        g(t) = 1 - sum_i z_i^2 / (d_i + t) = 0,   d_i = lam_i - lam_1 >= 0,

    in ``(0, min(|z|^2, lam_1)]`` (``t = 0`` when ``g(0) >= 0``, i.e. ``z`` misses the smallest
    eigenvector). ``g`` is increasing and concave there; each step solves the two-pole model
    ``1 - e - z_1^2 / t - s / (d_2 + t)`` (the ``z_1`` pole exact, the other terms fitted by one
    pole at ``-d_2`` in value and slope at the current ``t``, as in LAPACK's dlaed4); started at
    the right end of the bracket it descends to the root in 3-6 steps for random 6 x 7 stacks. Entries that have not converged after ``_SECULAR_MAXIT`` steps are redone by
    the Gram route.
    """
    B, m, n = A.shape
    M = A @ np.swapaxes(A, -1, -2)
    lam, U = np.linalg.eigh(M)  # ascending
    Z = np.swapaxes(U, -1, -2) @ A  # (B, m, n): column f is U^T j_f
    w = np.swapaxes(Z * Z, -1, -2)  # (B, n, m)
    lam1 = np.clip(lam[:, :1], 0.0, None)  # (B, 1)
    t = np.minimum(w.sum(-1), lam1)  # right end of the bracket, (B, n)
    if m == 1:
        return np.sqrt(np.clip(lam1 - w[..., 0], 0.0, None))
    d = np.clip(lam - lam[:, :1], 0.0, None)  # (B, m)
    w1 = np.ascontiguousarray(w[..., 0]).reshape(-1)
    wr = np.ascontiguousarray(w[..., 1:]).reshape(-1, m - 1)
    dr = np.repeat(d[:, 1:], n, axis=0)  # (B n, m - 1)
    d2 = dr[:, 0].copy()
    # Stop when the step is below the eigen route's own error, a few eps * lambda_max.
    tol = np.repeat(4.0 * _EPS * np.abs(lam[:, -1]), n)
    t = t.reshape(-1).copy()
    active = np.flatnonzero(t > 0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for it in range(_SECULAR_MAXIT):
            if active.size == 0:
                break
            full = it < _SECULAR_FULL_STEPS  # first steps on whole arrays: no gather/scatter
            sel = slice(None) if full else active
            ta, a1, ar, dra, da, tl = t[sel], w1[sel], wr[sel], dr[sel], d2[sel], tol[sel]
            den = dra + ta[:, None]
            q = ar / den
            psi = q.sum(-1)
            dpsi = (q / den).sum(-1)
            dt = da + ta
            s = dpsi * dt * dt
            c = 1.0 - (psi - s / dt)
            bq = c * da - a1 - s
            disc = np.sqrt(bq * bq + 4.0 * c * a1 * da)
            pos = bq > 0
            tn = np.where(
                pos, 2.0 * a1 * da / np.where(pos, bq + disc, 1.0), (disc - bq) / (2.0 * c)
            )
            ok = np.isfinite(tn) & (tn >= 0)
            tn = np.where(ok, np.minimum(tn, ta), ta)
            tn = np.where(ta > 0, tn, ta)  # t = 0 is final
            done = ~ok | (ta - tn <= tl)
            tn = np.where(ok, tn, np.nan)
            if full:
                t[:] = tn
                active = np.flatnonzero(~done)
            else:
                t[active] = tn
                active = active[~done]
    t = t.reshape(B, n)
    sig = np.sqrt(np.clip(lam1 - t, 0.0, None))
    redo = ~np.isfinite(sig)
    if active.size:
        redo.reshape(-1)[active] = True
    if np.any(redo):
        b, f = np.nonzero(redo)
        keep = _kept_columns(n, 1)[f]  # (r, n - 1)
        R = np.take_along_axis(A[b], keep[:, None, :], axis=-1)
        sig[b, f] = _sigma_min_gram(R)
    return sig


def _sigma_after_failure_chunk(A: NDArray[np.float64], k: int, method: str) -> NDArray[np.float64]:
    """``(B, m, n) -> (B, C)`` for one chunk."""
    m, n = A.shape[-2:]
    if method == "svd":
        return _sigma_min_svd(_reduced(A, k), m)
    if n - k < m:
        return np.zeros((A.shape[0], _kept_columns(n, k).shape[0]))
    if method == "numba":
        sig = _sigma_min_compiled(A)
    elif method == "closed-form":
        sig = _sigma_min_closed3(A, k)
    elif k == 1 and method in ("auto", "secular"):
        sig = _sigma_min_secular(A)
    else:
        sig = _sigma_min_gram(_reduced(A, k))
    if method not in _RECHECKED:
        return sig
    # Eigenvalue routes lose relative accuracy near zero: redo small values by SVD.
    scale = np.sqrt(np.max(np.sum(A * A, axis=-2), axis=-1, keepdims=True) * n)  # >= ||J||
    low = ~(sig >= _RECHECK * scale)  # NaN included
    if np.any(low):
        b, c = np.nonzero(low)
        keep = _kept_columns(n, k)[c]  # (r, n - k)
        R = np.take_along_axis(A[b], keep[:, None, :], axis=-1)
        sig[b, c] = _sigma_min_svd(R, m)
    return sig


def sigma_after_failure(
    J: ArrayLike, k: int = 1, *, method: Method = "auto"
) -> NDArray[np.float64]:
    """``sigma_m`` of every post-failure Jacobian, one per failure set of :func:`failure_sets`.

    Args:
        J: Jacobian(s), shape ``(..., m, n)`` with ``n > m``.
        k: Number of simultaneously locked joints, ``0 <= k < n``. If ``n - k < m`` every
            value is zero.
        method: The route (see the module docstring): ``"auto"``, ``"numba"`` (``k = 1``),
            ``"closed-form"`` (``m = 3``), ``"svd"`` -- all accurate near zero (values below
            ``1e-3 ||J||`` redone by SVD) -- or the raw eigenvalue routes ``"secular"``
            (``k = 1``) and ``"gram"``, without that recheck.

    Returns:
        Shape ``(..., binom(n, k))``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array or ``n <= m``, or
            a value is beyond the float64 range (entries near 1.8e308).
        InvalidArgumentError: If ``k`` is out of range, ``method`` unknown, ``"secular"`` /
            ``"numba"`` is asked for ``k != 1`` or ``"closed-form"`` for ``m != 3``.
    """
    sig, e = _unit_sigma_after_failure(J, k, method)
    return from_unit(sig, e, f"sigma_m after {k} locked joint(s)")


def _unit_sigma_after_failure(
    J: ArrayLike, k: int, method: Method
) -> tuple[NDArray[np.float64], NDArray[np.int_]]:
    """:func:`sigma_after_failure` of the scaled Jacobians ``(..., C)`` and their exponents."""
    A = _validate(J, k, method)
    m, n = A.shape[-2:]
    C = _kept_columns(n, k).shape[0]
    batch = A.shape[:-2]
    flat = A.reshape(-1, m, n)
    out = np.empty((flat.shape[0], C))
    if method == "auto" and k == 1 and flat.shape[0] >= AUTO_NUMBA_MIN_STACK:
        method = "numba"  # large single-failure stacks: the compiled route (same SVD recheck)
    if method == "numba":
        per = n * m  # the compiled kernel needs no intermediates
    elif method == "closed-form":
        per = C * (9 + n * n)
    elif k == 1 and method in ("auto", "secular"):
        per = 24 * n * m  # about 24 arrays of n m numbers per Jacobian; ~4000 per chunk at 6x7
    else:
        per = C * m * (n - k)  # the reduced matrices of every failure set
    step = max(1, CHUNK_ENTRIES // max(1, per))
    exps = np.zeros(flat.shape[0], dtype=np.int_)
    for lo in range(0, flat.shape[0], step):
        chunk, exps[lo : lo + step] = _unit(flat[lo : lo + step])
        out[lo : lo + step] = _sigma_after_failure_chunk(chunk, k, method)
    return out.reshape(*batch, C), exps.reshape(batch)


def fault_tolerance_index(
    J: ArrayLike, k: int = 1, *, method: Method = "auto"
) -> NDArray[np.float64]:
    """The fault-tolerance measure ``K_k`` (eq 5): worst ``sigma_m`` over all ``k``-failure sets.

    Args:
        J: Jacobian(s), shape ``(..., m, n)`` with ``n > m``.
        k: Number of simultaneously locked joints, ``0 <= k < n``.
        method: See :func:`sigma_after_failure`.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array or ``n <= m``, or
            ``K`` is beyond the float64 range (entries near 1.8e308).
        InvalidArgumentError: If ``k`` is out of range, ``method`` unknown or not applicable
            (see :func:`sigma_after_failure`).
    """
    sig, e = _unit_sigma_after_failure(J, k, method)
    return from_unit(np.min(sig, axis=-1), e, f"K for {k} locked joint(s)")


def isotropy_index(J: ArrayLike) -> NDArray[np.float64]:
    """Isotropy index ``sigma_m / sigma_1`` (1 for an isotropic Jacobian, 0 when singular).

    Args:
        J: Shape ``(..., m, n)``.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    s = _unit_singular_values(as_jacobian(J))[0]  # a ratio: no scaling back
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(s[..., 0] > 0, s[..., -1] / np.where(s[..., 0] > 0, s[..., 0], 1.0), 0.0)
    return out
