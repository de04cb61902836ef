"""The reference's Jacobians by name, loading Jacobians from files, Gram matrices and signed permutations.

Chapter 2 of the reference: two Jacobians are *equivalent* when ``J' = Q J`` for an orthogonal ``Q``
(equivalently, equal Gram matrices ``G = J^T J``), and *similar* when ``J' = J S`` for a signed
permutation ``S``. Similar Jacobians share every local fault-tolerance property and generally
describe different arms.

Signed permutations are written as tuples of signed 1-based column numbers, as in the reference's
subscripts: ``(1, -2, 3)`` is ``J_{1(-2)3}``, the Jacobian whose second column is ``-j_2``.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.errors import (
    InputFileError,
    InvalidArgumentError,
    InvalidJacobianError,
    UnknownNameError,
)
from fault_tolerant_design.validation import finite_float, integer

__all__ = [
    "JACOBIAN_NAMES",
    "MAX_SIGNED_PERMUTATION_COLUMNS",
    "Alignment",
    "align_jacobians",
    "apply_signed_permutation",
    "are_equivalent",
    "as_jacobian",
    "find_similarity",
    "gram",
    "load_jacobian",
    "named_jacobian",
    "parse_signed_permutation",
    "signed_permutation_count",
    "signed_permutation_matrix",
    "signed_permutations",
    "unit_scale",
]

#: Largest ``n`` :func:`signed_permutations` enumerates (``8! 2^8 = 10,321,920``; ``n = 9`` gives
#: 185,794,560, which takes too long in Python).
MAX_SIGNED_PERMUTATION_COLUMNS = 8

#: Largest Jacobian file accepted by :func:`load_jacobian` [bytes].
MAX_JACOBIAN_FILE_BYTES = 64 << 20

_s = np.sqrt


def _eq32() -> NDArray[np.float64]:
    return np.array(
        [
            [-_s(2 / 3), _s(1 / 6), _s(1 / 6)],
            [0.0, -_s(1 / 2), _s(1 / 2)],
        ]
    )


def _eq41() -> NDArray[np.float64]:
    r2 = 1 / _s(2)
    return np.array(
        [
            [r2, 0.5, 0.0, -0.5],
            [0.0, 0.5, r2, 0.5],
        ]
    )


def _eq46() -> NDArray[np.float64]:
    return np.array(
        [
            [-_s(3 / 4), _s(1 / 12), _s(1 / 12), _s(1 / 12)],
            [0.0, -_s(2 / 3), _s(1 / 6), _s(1 / 6)],
            [0.0, 0.0, -_s(1 / 2), _s(1 / 2)],
        ]
    )


def _eq91() -> NDArray[np.float64]:
    # Row 4 is garbled in the OCR ("-..., 0, 0, 0"); unit omega columns force it to zero
    # (docs/errata.md).
    r2 = 1 / _s(2)
    return np.array(
        [
            [-0.5, 0.5, -0.5, 0.5],
            [-r2, 0.0, r2, 0.0],
            [0.0, -r2, 0.0, r2],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, -1.0],
            [1.0, 0.0, -1.0, 0.0],
        ]
    )


def _eq97() -> NDArray[np.float64]:
    n, m = 7, 6
    J = np.zeros((m, n))
    for i in range(m):
        k = n - i  # columns i..n-1 form the i-th canonical row
        J[i, i] = -_s((k - 1) / k)
        J[i, i + 1 :] = _s(1 / (k * (k - 1)))
    return J


def _eq98() -> NDArray[np.float64]:
    return np.array(
        [
            [1, 0.4296, 0.7495, -0.5431, 0.1401, 0.3298, -0.3783],
            [0, -0.6041, 0.6479, 0.4640, -0.7889, -0.1853, -0.8047],
            [0, -0.6712, -0.1357, -0.6998, 0.5983, -0.9257, -0.4575],
            [0, 0.7678, 0.1449, 0.8391, 0.5831, -0.6882, -0.4296],
            [1, -0.1469, -0.3607, 0.3308, -0.4226, -0.7184, 0.5904],
            [0, 0.6236, -0.9214, -0.4319, -0.6938, -0.1014, -0.6832],
        ],
        dtype=float,
    )


def _eq99() -> NDArray[np.float64]:
    return np.array(
        [
            [-0.2937, 0.7136, 0.6495, -0.9856, -0.0356, 0.2941, -0.3424],
            [-0.4233, 0.5893, 0.2041, 0.1238, -0.5771, -0.8564, 0.9396],
            [0.8571, 0.3788, -0.7325, -0.1150, -0.8159, 0.4243, 0.0033],
            [0.4676, 0.6923, -0.3226, 0.1359, 0.5575, -0.8910, -0.6397],
            [0.7184, -0.5105, 0.9463, 0.1769, -0.6891, -0.4063, -0.2356],
            [0.5151, -0.5101, -0.0224, -0.9748, 0.4630, -0.2025, 0.7316],
        ]
    )


_NAMED = {
    "eq32": (_eq32, "planar 3R, optimal for one failure (eq 32)"),
    "eq41": (_eq41, "planar 4R, optimal for two failures (eq 41)"),
    "eq46": (_eq46, "spatial positioning 3x4 J_v, canonical form (eq 46)"),
    "eq91": (_eq91, "6x4 Jacobian of the globally optimal positioning arm, Table 8 (eq 91)"),
    "eq97": (_eq97, "6x7 canonical optimally fault-tolerant form (eq 97; not revolute)"),
    "eq98": (_eq98, "6x7 revolute, closest to isotropic (eq 98, 4 printed decimals)"),
    "eq99": (_eq99, "6x7 revolute, equal failure values (eq 99, 4 printed decimals)"),
}

#: The names accepted by :func:`named_jacobian`, with a one-line description each.
JACOBIAN_NAMES: dict[str, str] = {k: v[1] for k, v in _NAMED.items()}


def named_jacobian(name: str) -> NDArray[np.float64]:
    """Return one of the reference's Jacobians by name (a fresh copy).

    Args:
        name: One of :data:`JACOBIAN_NAMES` (``eq32``, ``eq41``, ``eq46``, ``eq91``, ``eq97``,
            ``eq98``, ``eq99``).

    Returns:
        The Jacobian, shape ``(m, n)``.

    Raises:
        UnknownNameError: If ``name`` is not a known Jacobian name.
    """
    try:
        if not isinstance(name, str):
            raise KeyError(name)
        factory = _NAMED[name][0]
    except KeyError:
        raise UnknownNameError(
            f"unknown Jacobian name {name!r}; known names: {', '.join(sorted(_NAMED))}", name
        ) from None
    return factory()


def as_jacobian(J: ArrayLike, *, batched: bool = True, min_rows: int = 1) -> NDArray[np.float64]:
    """Validate and convert a Jacobian (or a stack of them) to a float array.

    Args:
        J: Array of shape ``(m, n)`` or, if ``batched``, ``(..., m, n)``.
        batched: Accept leading batch dimensions.
        min_rows: Smallest acceptable ``m``.

    Returns:
        A float64 array of the same shape.

    Raises:
        InvalidJacobianError: If the array is not real numeric (complex, text, dates, objects),
            has the wrong number of dimensions, fewer than ``min_rows`` rows, no columns, or
            non-finite entries.
    """
    if isinstance(J, np.ndarray) and J.dtype == np.float64:
        A = J
    else:
        try:
            raw = np.asarray(J)
        except (TypeError, ValueError, OverflowError, RecursionError) as exc:
            msg = " ".join(str(exc).split())[:200]
            raise InvalidJacobianError(f"Jacobian is not a numeric array: {msg}", None) from None
        if raw.dtype.kind not in "biuf":
            raise InvalidJacobianError(
                f"Jacobian must hold real numbers; got dtype {raw.dtype} (complex, text, date and "
                "object arrays are refused; an integer too large for a float is an object)",
                str(raw.dtype),
            )
        A = np.asarray(raw, dtype=float)
    if A.ndim < 2 or (not batched and A.ndim != 2):
        want = "(..., m, n)" if batched else "(m, n)"
        raise InvalidJacobianError(
            f"Jacobian must have shape {want}; got an array of shape {A.shape}", A.shape
        )
    m, n = A.shape[-2:]
    if m < min_rows or n < 1:
        raise InvalidJacobianError(
            f"Jacobian must have at least {min_rows} row(s) and one column; got shape {A.shape}",
            A.shape,
        )
    if not np.all(np.isfinite(A)):
        bad = np.argwhere(~np.isfinite(A))[0]
        raise InvalidJacobianError(
            f"Jacobian has a non-finite entry at index {tuple(int(i) for i in bad)}", A.shape
        )
    return A


def load_jacobian(source: str | Path) -> NDArray[np.float64]:
    """Load a Jacobian from a built-in name or a ``.npy``, ``.csv`` or ``.json`` file.

    A ``.json`` file holds a list of rows; a ``.csv`` file one row per line.

    Args:
        source: A name from :data:`JACOBIAN_NAMES` or a path.

    Returns:
        The Jacobian, shape ``(m, n)``.

    Raises:
        UnknownNameError: If ``source`` is neither a known name nor an existing file.
        InputFileError: If the file cannot be read, is empty, or has an unsupported suffix.
        InvalidJacobianError: If its content is not a finite 2-D numeric array.
    """
    s = str(source)
    if s in _NAMED:
        return named_jacobian(s)
    path = Path(s)
    try:
        exists = bool(s) and path.exists()
    except (OSError, ValueError):  # a NUL byte or a name too long for the file system
        exists = False
    if not exists:
        raise UnknownNameError(
            f"{s!r} is neither a built-in Jacobian ({', '.join(sorted(_NAMED))}) nor an existing "
            "file (.npy, .csv, .json)",
            s,
        )
    data = _read_jacobian_file(path, s)
    if isinstance(data, np.ndarray) and data.size == 0:
        raise InputFileError(f"Jacobian file {s!r} holds an empty array", s)
    if isinstance(data, list) and (len(data) == 0 or all(r == [] for r in data)):
        raise InputFileError(f"Jacobian file {s!r} holds an empty list", s)
    try:
        return as_jacobian(data, batched=False)
    except InvalidJacobianError as exc:
        raise InvalidJacobianError(f"Jacobian file {s!r}: {exc}", s) from None


def _read_jacobian_file(path: Path, s: str) -> Any:
    """The raw content of a ``.npy`` / ``.csv`` / ``.json`` file (one error type per failure)."""
    suffix = path.suffix.lower()
    if suffix not in (".npy", ".csv", ".json"):
        raise InputFileError(
            f"unsupported Jacobian file suffix {suffix!r} in {s!r}; use .npy, .csv or .json", s
        )
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise InputFileError(f"cannot read Jacobian file {s!r}: {exc.strerror}", s) from None
    if not path.is_file():
        raise InputFileError(f"Jacobian path {s!r} is not a regular file", s)
    if size == 0:
        raise InputFileError(f"Jacobian file {s!r} is empty (0 bytes)", s)
    if size > MAX_JACOBIAN_FILE_BYTES:
        raise InputFileError(
            f"Jacobian file {s!r} has {size} bytes; at most {MAX_JACOBIAN_FILE_BYTES} are read", s
        )
    try:
        if suffix == ".npy":
            return np.load(path, allow_pickle=False)
        text = path.read_text(encoding="utf-8")
        if suffix == ".csv":
            rows = [r for r in csv.reader(text.splitlines()) if r and any(c.strip() for c in r)]
            return [[float(c) for c in r] for r in rows]
        return json.loads(text)
    except RecursionError:
        raise InputFileError(
            f"Jacobian file {s!r} is nested too deeply; a Jacobian is a list of rows", s
        ) from None
    except (OSError, ValueError, EOFError, OverflowError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise InputFileError(f"cannot read Jacobian file {s!r}: {msg}", s) from None


def gram(J: ArrayLike) -> NDArray[np.float64]:
    """Gram matrix ``G = J^T J`` (eq 7), batched over leading dimensions.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.

    Returns:
        Shape ``(..., n, n)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    A = as_jacobian(J)
    return np.swapaxes(A, -1, -2) @ A


def are_equivalent(J1: ArrayLike, J2: ArrayLike, *, atol: float = 1e-9) -> bool:
    """Whether ``J2 = Q J1`` for an orthogonal ``Q``, i.e. whether the Gram matrices agree.

    Args:
        J1: Jacobian, shape ``(m, n)``.
        J2: Jacobian, shape ``(m', n)``.
        atol: Absolute tolerance on the Gram matrix entries.

    Returns:
        True if equivalent.

    Raises:
        InvalidJacobianError: If either input is not a finite 2-D array.
    """
    atol = finite_float(atol, "atol", minimum=0.0)
    G1 = gram(as_jacobian(J1, batched=False))
    G2 = gram(as_jacobian(J2, batched=False))
    return G1.shape == G2.shape and bool(np.allclose(G1, G2, atol=atol, rtol=0.0))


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


def unit_scale(J: ArrayLike) -> tuple[NDArray[np.float64], float]:
    """Scale a Jacobian by a power of two so that its largest entry lies in ``[0.5, 1)``.

    Multiplying by a power of two is exact in floating point, so quantities that scale linearly
    with ``J`` (singular values, K, link lengths) computed on the scaled matrix and multiplied by
    ``scale`` are what they would be in exact arithmetic, without the overflow of ``J^T J`` at
    entries near 1e308 or the underflow near 1e-308.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.

    Returns:
        ``(J / scale, scale)``; ``scale = 1`` for an all-zero ``J``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    A = as_jacobian(J)
    top = float(np.max(np.abs(A)))
    if top == 0.0:
        return A, 1.0
    e = int(np.frexp(top)[1])
    if e == 0:
        return A, 1.0
    return np.ldexp(A, -e), float(np.ldexp(1.0, e))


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
