"""Signed column permutations of Jacobians and similarity (Chapter 2).

Two Jacobians are *similar* when ``J' = J S`` for a signed permutation ``S``. Similar Jacobians
share every local fault-tolerance property and generally describe different arms.

Signed permutations are written as tuples of signed 1-based column numbers, as in the reference's
subscripts: ``(1, -2, 3)`` is ``J_{1(-2)3}``, the Jacobian whose second column is ``-j_2``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import as_jacobian, gram
from fault_tolerant_design.errors import InvalidArgumentError, InvalidJacobianError
from fault_tolerant_design.validation import finite_float, integer

__all__ = [
    "MAX_SIGNED_PERMUTATION_COLUMNS",
    "Alignment",
    "align_jacobians",
    "apply_signed_permutation",
    "find_similarity",
    "parse_signed_permutation",
    "signed_permutation_count",
    "signed_permutation_matrix",
    "signed_permutations",
]

#: Largest ``n`` :func:`signed_permutations` enumerates (``8! 2^8 = 10,321,920``; ``n = 9`` gives
#: 185,794,560, which takes too long in Python).
MAX_SIGNED_PERMUTATION_COLUMNS = 8


def parse_signed_permutation(spec: str | Sequence[int], n: int) -> tuple[int, ...]:
    """Parse and validate a signed permutation of ``1..n``.

    Args:
        spec: ``"1,2,-5,7,4,3,6"`` or a sequence of signed 1-based column numbers.
        n: The number of columns.

    Returns:
        The signed permutation as a tuple of ints.

    Raises:
        InvalidArgumentError: If ``spec`` is not a signed permutation of ``1..n``.
    """
    n = integer(n, "number of columns", minimum=0)
    if isinstance(spec, str):
        try:
            items = tuple(int(t) for t in spec.replace(" ", "").split(",") if t != "")
        except ValueError:
            raise InvalidArgumentError(
                f"column list {spec!r} is not a comma-separated list of signed integers", spec
            ) from None
    else:
        try:
            raw = list(spec)
        except TypeError:
            raise InvalidArgumentError(
                f"column list {spec!r} is not a list of integers", spec
            ) from None
        if any(isinstance(t, bool) or not isinstance(t, (int, np.integer)) for t in raw):
            raise InvalidArgumentError(f"column list {spec!r} is not a list of integers", spec)
        items = tuple(int(t) for t in raw)
    if sorted(abs(i) for i in items) != list(range(1, n + 1)):
        raise InvalidArgumentError(
            f"column list {list(items)} is not a signed permutation of 1..{n} (each of 1..{n} "
            "exactly once, optionally negated)",
            spec,
        )
    return items


def signed_permutation_matrix(perm: Sequence[int]) -> NDArray[np.float64]:
    """The matrix ``S`` with ``J S = J[:, |perm|-1] * sign(perm)``.

    Args:
        perm: Signed 1-based column numbers, a signed permutation of ``1..n`` (``n >= 1``; a
            list, tuple or ``"1,-2,3"`` string).

    Returns:
        Shape ``(n, n)``.

    Raises:
        InvalidArgumentError: If ``perm`` is not a non-empty signed permutation.
    """
    if isinstance(perm, str):
        p = parse_signed_permutation(perm, len([t for t in perm.split(",") if t.strip()]))
    elif not isinstance(perm, (list, tuple, np.ndarray)) or len(perm) == 0:
        raise InvalidArgumentError(
            f"a signed permutation is a non-empty list of signed 1-based column numbers such as "
            f"(1, -2, 3); got {perm!r}",
            perm,
        )
    else:
        p = parse_signed_permutation(perm, len(perm))
    n = len(p)
    S = np.zeros((n, n))
    for new, old in enumerate(p):
        S[abs(old) - 1, new] = 1.0 if old > 0 else -1.0
    return S


def apply_signed_permutation(J: ArrayLike, perm: Sequence[int] | str) -> NDArray[np.float64]:
    """Reorder and negate columns: column ``i`` of the result is ``sign(perm[i]) j_|perm[i]|``.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.
        perm: Signed permutation of ``1..n`` (tuple or ``"1,-2,3"``).

    Returns:
        Shape ``(..., m, n)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``perm`` is not a signed permutation of ``1..n``.
    """
    A = as_jacobian(J)
    p = parse_signed_permutation(perm, A.shape[-1])
    idx = [abs(i) - 1 for i in p]
    signs = np.array([1.0 if i > 0 else -1.0 for i in p])
    return A[..., idx] * signs


def signed_permutation_count(n: int) -> int:
    """``n! 2^n``, the number of signed permutations of ``1..n``.

    Args:
        n: Number of columns, ``n >= 1``.

    Returns:
        The count.

    Raises:
        InvalidArgumentError: If ``n`` is not an integer in ``1..10000``.
    """
    n = integer(n, "n", minimum=1, maximum=10_000)
    return math.factorial(n) * 2**n


def signed_permutations(n: int) -> Iterator[tuple[int, ...]]:
    """All ``n! 2^n`` signed permutations of ``1..n``, in a stable order.

    Permutations in lexicographic order, each with its sign patterns from all-positive onwards
    (the last column's sign varying fastest). The arguments are checked when this is called,
    not when the iterator is first advanced.

    Args:
        n: Number of columns, ``1 <= n <= MAX_SIGNED_PERMUTATION_COLUMNS`` (8).

    Returns:
        An iterator of tuples of signed 1-based column numbers.

    Raises:
        InvalidArgumentError: If ``n`` is not an integer in ``1..8`` (the message says how many
            signed permutations ``n`` would give).
    """
    n = integer(n, "n", minimum=1)
    if n > MAX_SIGNED_PERMUTATION_COLUMNS:
        count = f"{signed_permutation_count(n):,}" if n <= 20 else f"about 10^{_log10_count(n):.0f}"
        raise InvalidArgumentError(
            f"n = {n} columns have {n}! 2^{n} = {count} signed permutations; at most "
            f"n = {MAX_SIGNED_PERMUTATION_COLUMNS} ("
            f"{signed_permutation_count(MAX_SIGNED_PERMUTATION_COLUMNS):,}) are enumerated",
            n,
        )
    return _signed_permutations(int(n))


def _log10_count(n: int) -> float:
    return (math.lgamma(n + 1) + n * math.log(2)) / math.log(10)


def _signed_permutations(n: int) -> Iterator[tuple[int, ...]]:
    for perm in itertools.permutations(range(1, n + 1)):
        for signs in itertools.product((1, -1), repeat=n):
            yield tuple(s * p for s, p in zip(signs, perm, strict=True))


def _signed_matches(
    G1: NDArray[np.float64], G2: NDArray[np.float64], atol: float
) -> Iterator[tuple[int, ...]]:
    """Every signed permutation ``S`` with ``|S^T G1 S - G2| <= atol`` entrywise (backtracking).

    Columns are matched one at a time by their norms and mutual dot products.
    """
    n = G1.shape[0]
    chosen: list[int] = []

    def extend(i: int) -> Iterator[tuple[int, ...]]:
        if i == n:
            yield tuple(chosen)
            return
        used = {abs(c) for c in chosen}
        for col in range(1, n + 1):
            if col in used or abs(G1[col - 1, col - 1] - G2[i, i]) > atol:
                continue
            for sign in (1, -1):
                ok = True
                for j, c in enumerate(chosen):
                    sj = 1 if c > 0 else -1
                    if abs(sign * sj * G1[col - 1, abs(c) - 1] - G2[i, j]) > atol:
                        ok = False
                        break
                if ok:
                    chosen.append(sign * col)
                    yield from extend(i + 1)
                    chosen.pop()

    yield from extend(0)


def find_similarity(J1: ArrayLike, J2: ArrayLike, *, atol: float = 1e-9) -> tuple[int, ...] | None:
    """Find a signed permutation ``S`` with ``J1 S`` equivalent to ``J2`` (equal Gram matrices).

    Works on Gram matrices, so it also finds ``S`` when ``J2 = Q J1 S`` for an orthogonal ``Q``;
    for ``J2 = J1 S`` exactly it finds that ``S`` (or another with the same Gram matrix).
    The search matches columns one at a time by their norms and mutual dot products, so it is
    fast for the 7-column Jacobians of Chapter 7.

    Args:
        J1: Jacobian, shape ``(m, n)``.
        J2: Jacobian, shape ``(m', n)``.
        atol: Absolute tolerance on Gram matrix entries.

    Returns:
        The signed permutation as a tuple of signed 1-based columns, or ``None`` if there is none.

    Raises:
        InvalidJacobianError: If either input is not a finite 2-D array.
    """
    atol = finite_float(atol, "atol", minimum=0.0)
    G1 = gram(as_jacobian(J1, batched=False))
    G2 = gram(as_jacobian(J2, batched=False))
    if G2.shape != G1.shape:
        return None
    return next(_signed_matches(G1, G2, atol), None)


@dataclass(frozen=True)
class Alignment:
    """The best alignment ``J2 ~ Q J1 S`` of two Jacobians (Chapter 2's equivalence + similarity).

    Attributes:
        columns: The signed permutation ``S`` (signed 1-based columns of ``J1``).
        rotation: ``Q``, orthogonal ``(m, m)``, the Procrustes solution for that ``S``.
        distance: ``||Q J1 S - J2||_F``.
        max_entry_error: ``max |Q J1 S - J2|``.
        gram_error: ``max |S^T G1 S - G2|`` (Gram matrices ``G = J^T J``).
        candidates: Signed permutations within the Gram tolerance that were compared.
    """

    columns: tuple[int, ...]
    rotation: NDArray[np.float64]
    distance: float
    max_entry_error: float
    gram_error: float
    candidates: int


def align_jacobians(
    J1: ArrayLike, J2: ArrayLike, *, atol: float = 1e-6, max_candidates: int = 100000
) -> Alignment | None:
    """Best ``Q`` (orthogonal) and ``S`` (signed permutation) bringing ``Q J1 S`` onto ``J2``.

    Candidate ``S`` are the signed permutations with Gram matrices equal to ``atol``
    (:func:`find_similarity`'s search, all matches); for each the orthogonal Procrustes problem
    ``min_Q ||Q J1 S - J2||_F`` is solved by the SVD of ``J2 (J1 S)^T``, and the smallest distance
    is kept.

    Args:
        J1: Jacobian, shape ``(m, n)``.
        J2: Jacobian, shape ``(m, n)``.
        atol: Gram-entry tolerance of the candidate search.
        max_candidates: Stop after this many candidates.

    Returns:
        The :class:`Alignment`, or ``None`` if no signed permutation matches within ``atol``.

    Raises:
        InvalidJacobianError: If either input is not a finite 2-D array or the shapes differ.
    """
    A = as_jacobian(J1, batched=False)
    B = as_jacobian(J2, batched=False)
    if A.shape != B.shape:
        raise InvalidJacobianError(
            f"cannot align Jacobians of shapes {A.shape} and {B.shape}", (A.shape, B.shape)
        )
    G1, G2 = gram(A), gram(B)
    best: Alignment | None = None
    count = 0
    for perm in _signed_matches(G1, G2, atol):
        count += 1
        AS = apply_signed_permutation(A, perm)
        U, _, Vt = np.linalg.svd(B @ AS.T)
        Q = U @ Vt
        E = Q @ AS - B
        dist = float(np.linalg.norm(E))
        if best is None or dist < best.distance:
            GS = AS.T @ AS
            best = Alignment(
                columns=perm,
                rotation=Q,
                distance=dist,
                max_entry_error=float(np.max(np.abs(E))),
                gram_error=float(np.max(np.abs(GS - G2))),
                candidates=0,
            )
        if count >= max_candidates:
            break
    if best is None:
        return None
    return Alignment(
        best.columns, best.rotation, best.distance, best.max_entry_error, best.gram_error, count
    )
