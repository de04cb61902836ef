"""Argument validation shared by every public entry point: integers, finite numbers, work sizes.

One place per kind of input: these helpers raise
:class:`~fault_tolerant_design.errors.InvalidArgumentError` naming the offending value and the
valid range, so that a bad argument never reaches numpy or Pinocchio (where it would raise a bare
builtin exception, hang, or silently give a wrong answer).

Work sizes. A request that cannot fit in memory or finish in reasonable time is refused before any
work starts, naming the size: :func:`check_work` compares an estimate of the bytes a request
needs with the memory available (``MemAvailable`` of ``/proc/meminfo``, else 8 GiB) and a count
of elementary items with :data:`MAX_ITEMS`.
"""

from __future__ import annotations

import math
from typing import Any, TypeGuard

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "MAX_ITEMS",
    "MAX_JOINT_ANGLE",
    "available_memory_bytes",
    "check_work",
    "finite_array",
    "finite_float",
    "integer",
    "is_integer",
    "positive_count",
]

#: Largest number of elementary work items (samples, failure sets, permutations, grid points) one
#: request may ask for; above it the request is refused before any work starts.
MAX_ITEMS = 100_000_000

#: Largest accepted ``|angle|`` of a joint [rad] (beyond it, sin and cos of the angle carry no
#: useful digits and results print as inf or noise).
MAX_JOINT_ANGLE = 1e6

_FALLBACK_MEMORY = 8 << 30


def is_integer(value: object) -> TypeGuard[int | np.integer[Any]]:
    """Whether ``value`` is an integer argument: a Python or numpy integer, never a bool."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def positive_count(value: object, name: str) -> int:
    """``value`` as a Python int ``>= 1`` (a count: samples, points, iterations).

    Raises:
        InvalidArgumentError: If ``value`` is a bool, not an integer, or ``< 1``; the message
            reads "NAME must be a positive integer; got VALUE".
    """
    if not is_integer(value) or value < 1:
        raise InvalidArgumentError(f"{name} must be a positive integer; got {value!r}", value)
    return int(value)


def integer(
    value: object, name: str, *, minimum: int | None = None, maximum: int | None = None
) -> int:
    """``value`` as a Python int, refusing floats, bools, strings and out-of-range values.

    Args:
        value: The argument.
        name: Its name in the message.
        minimum: Smallest accepted value (inclusive), or ``None``.
        maximum: Largest accepted value (inclusive), or ``None``.

    Returns:
        The integer.

    Raises:
        InvalidArgumentError: If ``value`` is not an integer in ``[minimum, maximum]``.
    """
    lo = "-inf" if minimum is None else str(minimum)
    hi = "inf" if maximum is None else str(maximum)
    if not is_integer(value):
        raise InvalidArgumentError(
            f"{name} must be an integer in {lo}..{hi}; got {value!r} ({type(value).__name__})",
            value,
        )
    v = int(value)
    if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
        raise InvalidArgumentError(f"{name} must be an integer in {lo}..{hi}; got {v}", value)
    return v


def finite_float(
    value: object,
    name: str,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    open_minimum: bool = False,
) -> float:
    """``value`` as a finite float in range (ints and numpy scalars accepted, bools refused).

    Args:
        value: The argument.
        name: Its name in the message.
        minimum: Smallest accepted value, or ``None``.
        maximum: Largest accepted value (inclusive), or ``None``.
        open_minimum: Refuse ``value == minimum`` too.

    Returns:
        The float.

    Raises:
        InvalidArgumentError: If ``value`` is not a finite number in range.
    """
    lo = "-inf" if minimum is None else f"{minimum:g}"
    hi = "inf" if maximum is None else f"{maximum:g}"
    rng = f"{'(' if open_minimum else '['}{lo}, {hi}]"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidArgumentError(
            f"{name} must be a finite number in {rng}; got {value!r} ({type(value).__name__})",
            value,
        )
    v = float(value)
    bad = not math.isfinite(v)
    bad = bad or (minimum is not None and (v < minimum or (open_minimum and v == minimum)))
    bad = bad or (maximum is not None and v > maximum)
    if bad:
        raise InvalidArgumentError(f"{name} must be a finite number in {rng}; got {v!r}", value)
    return v


def finite_array(
    value: ArrayLike, name: str, *, shape: tuple[int | None, ...] | None = None
) -> NDArray[np.float64]:
    """``value`` as a finite float64 array (real numbers only), optionally of a given shape.

    Args:
        value: The argument.
        name: Its name in the message.
        shape: Expected shape; ``None`` entries match any size (``None``: any shape).

    Returns:
        A float64 array (a copy only when conversion needs one).

    Raises:
        InvalidArgumentError: If ``value`` is not numeric (complex, strings, objects, dates are
            refused), has the wrong shape, or has a NaN or infinite entry.
    """
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError, OverflowError, RecursionError):
        raise InvalidArgumentError(f"{name} is not a numeric array", None) from None
    if raw.dtype.kind not in "biuf":
        raise InvalidArgumentError(
            f"{name} must hold real numbers; got an array of dtype {raw.dtype} "
            "(complex, text, date and object arrays are refused)",
            str(raw.dtype),
        )
    try:
        A = np.asarray(raw, dtype=np.float64)
    except OverflowError:  # pragma: no cover - huge Python ints arrive as object dtype
        raise InvalidArgumentError(f"{name} has an entry too large for a float", None) from None
    if shape is not None:
        ok = A.ndim == len(shape) and all(
            s is None or s == a for s, a in zip(shape, A.shape, strict=False)
        )
        if not ok:
            want = "(" + ", ".join("*" if s is None else str(s) for s in shape) + ")"
            raise InvalidArgumentError(
                f"{name} must have shape {want}; got shape {A.shape}", A.shape
            )
    if A.size and not np.isfinite(A).all():
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(A))[0])
        raise InvalidArgumentError(f"{name} has a non-finite entry at index {bad}", bad)
    return A


def available_memory_bytes() -> int:
    """Memory available to a new request [bytes]: ``MemAvailable`` of ``/proc/meminfo``, else
    8 GiB."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return _FALLBACK_MEMORY


def check_work(what: str, items: int, bytes_needed: float | None = None) -> None:
    """Refuse a request before it starts if it has too many items or cannot fit in memory.

    Args:
        what: The request in words, e.g. ``"--samples 10**12 configurations of a 7-joint arm"``.
        items: Number of elementary work items.
        bytes_needed: Estimated peak memory [bytes], or ``None``.

    Raises:
        InvalidArgumentError: If ``items > MAX_ITEMS`` or ``bytes_needed`` exceeds the available
            memory.
    """
    if items > MAX_ITEMS:
        raise InvalidArgumentError(
            f"{what}: {items:.4g} items is more than this toolkit runs in one request "
            f"(at most {MAX_ITEMS:.0e}); ask for fewer",
            items,
        )
    if bytes_needed is not None:
        avail = available_memory_bytes()
        if bytes_needed > avail:
            raise InvalidArgumentError(
                f"{what}: needs about {bytes_needed / 2**30:.3g} GiB of memory, "
                f"{avail / 2**30:.3g} GiB available; ask for fewer",
                items,
            )
