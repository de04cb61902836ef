"""The reference's Jacobians by name, loading Jacobians from files, Gram matrices, equivalence.

Chapter 2 of the reference: two Jacobians are *equivalent* when ``J' = Q J`` for an orthogonal ``Q``
(equivalently, equal Gram matrices ``G = J^T J``). Similarity (``J' = J S`` for a signed
permutation ``S``) lives in :mod:`fault_tolerant_design.core.signed_permutations`.
"""

from __future__ import annotations

import csv
import io
import json
import math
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
from fault_tolerant_design.validation import check_work, finite_float

__all__ = [
    "JACOBIAN_NAMES",
    "are_equivalent",
    "as_jacobian",
    "from_unit",
    "gram",
    "load_jacobian",
    "named_jacobian",
    "unit_exponents",
    "unit_scale",
]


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


def as_jacobian(
    J: ArrayLike, *, batched: bool = True, min_rows: int = 1, redundant: bool = False
) -> NDArray[np.float64]:
    """Validate and convert a Jacobian (or a stack of them) to a float array.

    Args:
        J: Array of shape ``(m, n)`` or, if ``batched``, ``(..., m, n)``.
        batched: Accept leading batch dimensions.
        min_rows: Smallest acceptable ``m``.
        redundant: Require more columns than rows (``n > m``, what every fault-tolerance
            measure needs).

    Returns:
        A float64 array of the same shape.

    Raises:
        InvalidJacobianError: If the array is not real numeric (complex, text, dates, objects),
            has the wrong number of dimensions, fewer than ``min_rows`` rows, no columns, or
            non-finite entries, or (``redundant``) ``n <= m``.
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
    if redundant and n <= m:
        raise InvalidJacobianError(
            f"Jacobian must be redundant (more columns than rows, n > m); got shape {m}x{n}",
            A.shape,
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
    if suffix == ".npy":
        _check_npy_header(path, s, size)
    else:  # text: at most one number per two characters, each a Python float in a list
        check_work(f"Jacobian file {s!r} ({size} bytes of text)", size // 2, size * 20.0)
    try:
        if suffix == ".npy":
            return np.load(path, allow_pickle=False)
        text = path.read_text(encoding="utf-8")
        if suffix == ".csv":
            return _csv_rows(text, s)
        return json.loads(text)
    except InputFileError:
        raise
    except RecursionError:
        raise InputFileError(
            f"Jacobian file {s!r} is nested too deeply; a Jacobian is a list of rows", s
        ) from None
    except (OSError, ValueError, EOFError, OverflowError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise InputFileError(f"cannot read Jacobian file {s!r}: {msg}", s) from None


def _check_npy_header(path: Path, s: str, size: int) -> None:
    """Refuse a ``.npy`` file whose header promises more than the file holds or than fits.

    The header is read alone (``numpy.lib.format``), so a small file claiming ``10**10``
    elements is refused before :func:`numpy.load` allocates anything.

    Raises:
        InputFileError: If the header cannot be read, the dtype is not a plain number type,
            or ``shape x itemsize`` differs from the bytes after the header.
        InvalidArgumentError: If the array is more than
            :data:`~fault_tolerant_design.validation.MAX_ITEMS` elements or cannot fit in
            memory (:func:`~fault_tolerant_design.validation.check_work`).
    """
    from numpy.lib import format as npy_format

    try:
        with open(path, "rb") as fh:
            version = npy_format.read_magic(fh)
            if version == (1, 0):
                shape, _, dtype = npy_format.read_array_header_1_0(fh)
            else:  # read_magic refuses unknown major versions; 3.0 has the 2.0 layout
                shape, _, dtype = npy_format.read_array_header_2_0(fh)
            offset = fh.tell()
    except (OSError, ValueError, EOFError, SyntaxError, TypeError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise InputFileError(f"cannot read the .npy header of {s!r}: {msg}", s) from None
    if dtype.hasobject or dtype.kind not in "biuf":
        raise InputFileError(
            f"Jacobian file {s!r} holds dtype {dtype} (.npy header); a Jacobian is real numbers",
            s,
        )
    count = math.prod(int(d) for d in shape)
    check_work(
        f"Jacobian file {s!r} (.npy header: shape {tuple(shape)}, dtype {dtype})",
        count,
        count * max(dtype.itemsize, 8) * 2.0,
    )
    if count * dtype.itemsize != size - offset:
        raise InputFileError(
            f"Jacobian file {s!r}: its .npy header claims shape {tuple(shape)} of {dtype} "
            f"({count * dtype.itemsize} bytes) but the file holds {size - offset} bytes of data "
            "after it",
            s,
        )


def _csv_rows(text: str, s: str) -> list[list[float]]:
    """The numeric rows of a CSV text (blank lines skipped).

    Raises:
        InputFileError: If a field holds a line break (a quoted field spanning lines is never
            one number).
        ValueError: If a field is not a number.
    """
    out = []
    for k, r in enumerate(csv.reader(io.StringIO(text, newline="")), start=1):
        if any(("\n" in c or "\r" in c) for c in r):
            raise InputFileError(
                f"Jacobian file {s!r}: record {k} has a quoted field spanning lines; a CSV "
                "Jacobian has one number per field and one row per line",
                s,
            )
        if r and any(c.strip() for c in r):
            out.append([float(c) for c in r])
    return out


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


#: Largest exponent :func:`unit_exponents` returns: ``2**1024`` is not a float64, so a Jacobian
#: with entries in ``[2**1023, 2**1024)`` is scaled into ``[1, 2)`` instead of ``[0.5, 1)``.
_MAX_UNIT_EXPONENT = int(np.finfo(np.float64).maxexp) - 1


def unit_exponents(J: ArrayLike) -> NDArray[np.int_]:
    """Per Jacobian of a stack, the exponent ``e`` with ``max |J| / 2**e`` in ``[0.5, 1)``.

    ``np.ldexp(A, -e[..., None, None])`` is then exact (a power of two) and of order one, so the
    measures' kernels (``J J^T``, eigen-decompositions, secular equations) neither overflow near
    1e308 nor underflow near 1e-308; a quantity homogeneous of degree ``d`` in ``J`` is scaled
    back by :func:`from_unit` (``d = 1``: singular values, ``K``; ``d = 0``: ratios need none).
    ``e`` is at most 1023 (entries in ``[2**1023, 2**1024)`` land in ``[1, 2)``) and 0 for an
    all-zero Jacobian.

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.

    Returns:
        Integer exponents, shape ``(...)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    return _unit_exponents(as_jacobian(J))


def _unit_exponents(A: NDArray[np.float64]) -> NDArray[np.int_]:
    """:func:`unit_exponents` of an array already checked by :func:`as_jacobian`."""
    if A.size == 0:
        return np.zeros(A.shape[:-2], dtype=np.int_)
    # max |entry| per Jacobian as an integer max of the bit patterns without the sign bit (the
    # order of non-negative doubles, subnormals included): several times faster than a float
    # max over the small trailing axes, and exact.
    bits = np.ascontiguousarray(A, dtype=np.float64).reshape(*A.shape[:-2], -1).view(np.uint64)
    top = (bits & np.uint64(0x7FFF_FFFF_FFFF_FFFF)).max(axis=-1).view(np.float64)
    return np.minimum(np.frexp(top)[1], _MAX_UNIT_EXPONENT)


def from_unit(
    values: ArrayLike, exponents: ArrayLike, what: str, degree: int = 1
) -> NDArray[np.float64]:
    """``values * 2**(degree * exponents)`` exactly, refusing a result beyond the float64 range.

    Args:
        values: Values computed on Jacobians scaled by :func:`unit_exponents`, shape
            ``(...)`` or ``(..., C)``.
        exponents: The exponents of :func:`unit_exponents`, shape ``(...)`` (broadcast over
            trailing value axes).
        what: What the values are, for the message (``"K"``, ``"sigma_1"``, ...).
        degree: Homogeneity degree of the values in ``J``.

    Returns:
        The values for the unscaled Jacobians (subnormal results round as float64 does).

    Raises:
        InvalidJacobianError: If a value is too large for a float64 (it would be ``inf``); the
            message gives its size.
        InvalidArgumentError: If ``values`` is not a real array, ``exponents`` not integers
            whose shape is a prefix of it, ``what`` not a string or ``degree`` not an integer.
    """
    try:
        v = np.asarray(values, dtype=np.float64)
        e = np.asarray(exponents)
    except (TypeError, ValueError, OverflowError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise InvalidArgumentError(f"from_unit needs numeric arrays: {msg}", None) from None
    if e.dtype.kind not in "iu" or v.shape[: e.ndim] != e.shape:
        raise InvalidArgumentError(
            f"exponents must be integers of shape {v.shape[: e.ndim]} (a prefix of the values' "
            f"shape {v.shape}); got {e.dtype} of shape {e.shape}",
            exponents,
        )
    if not isinstance(what, str) or isinstance(degree, bool) or not isinstance(degree, int):
        raise InvalidArgumentError(
            f"what must be a string and degree an integer; got {what!r}, {degree!r}", degree
        )
    e = e.astype(np.int_, copy=False)
    if degree != 1:
        e = e * int(degree)
    if e.ndim < v.ndim:
        e = e.reshape(e.shape + (1,) * (v.ndim - e.ndim))
    with np.errstate(over="ignore"):
        out = np.asarray(np.ldexp(v, e), dtype=np.float64)
    bad = np.isinf(out) & np.isfinite(v) if np.isinf(out).any() else None
    if bad is not None and bad.any():
        i = tuple(int(x) for x in np.argwhere(bad)[0])
        mant, exp = float(v[i]), int(np.broadcast_to(e, v.shape)[i])
        log10 = math.log10(abs(mant)) + exp * math.log10(2.0)
        raise InvalidJacobianError(
            f"{what} of this Jacobian is about {10 ** (log10 % 1):.4g}e{int(log10 // 1)}, beyond "
            f"the float64 range (max {np.finfo(np.float64).max:.4g}); scale the Jacobian down "
            "(K and the singular values scale linearly with J)",
            i,
        )
    return out


def unit_scale(J: ArrayLike) -> tuple[NDArray[np.float64], float]:
    """Scale a Jacobian by a power of two so that its largest entry lies in ``[0.5, 1)``.

    Multiplying by a power of two is exact in floating point, so quantities that scale linearly
    with ``J`` (singular values, K, link lengths) computed on the scaled matrix and multiplied by
    ``scale`` are what they would be in exact arithmetic, without the overflow of ``J^T J`` at
    entries near 1e308 or the underflow near 1e-308. The exponent is that of
    :func:`unit_exponents` over the whole array (at most 1023, so ``scale`` is finite; entries
    in ``[2**1023, 2**1024)`` land in ``[1, 2)``).

    Args:
        J: Jacobian(s), shape ``(..., m, n)``.

    Returns:
        ``(J / scale, scale)``; ``scale = 1`` for an all-zero ``J``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
    """
    A = as_jacobian(J)
    e = int(_unit_exponents(A.reshape(1, 1, -1))[0])
    if e == 0:
        return A, 1.0
    return np.ldexp(A, -e), float(np.ldexp(1.0, e))
