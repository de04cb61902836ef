"""Helpers shared by the CLI subcommands: JSON output, argument types, ``--seed``, progress bars."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import Any

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import to_jsonable
from fault_tolerant_design.seeds import DEFAULT_SEED
from fault_tolerant_design.validation import MAX_ITEMS

__all__ = [
    "add_seed_option",
    "dh_table_lines",
    "emit_json",
    "finite_numbers",
    "nonnegative_float",
    "nonnegative_int",
    "positive_float",
    "positive_int",
    "progress_bar",
    "unit_interval",
]


def emit_json(obj: Any) -> None:
    """Print exactly one JSON object on stdout (strict JSON: NaN and inf as ``null``, see
    :func:`~fault_tolerant_design.io.to_jsonable`)."""
    sys.stdout.write(json.dumps(to_jsonable(obj), indent=2) + "\n")


def _integer(text: str) -> int:
    """``text`` as an integer; whole numbers spelt ``1e6`` or ``10_000`` are accepted."""
    t = text.strip().replace("_", "")
    try:
        return int(t)
    except ValueError:
        return int(_number(t, lambda f: f == int(f), "an integer"))


def positive_int(text: str) -> int:
    """argparse type: an integer in ``1..MAX_ITEMS`` (``1e6`` and ``10_000`` spellings accepted
    when they are whole numbers); larger counts cannot finish and are refused, naming the size."""
    v = _integer(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer")
    if v > MAX_ITEMS:
        raise argparse.ArgumentTypeError(
            f"{text!r} ({v:.3g}) is more than one request runs (at most {MAX_ITEMS:.0e})"
        )
    return v


def _number(text: str, ok: Callable[[float], bool], what: str) -> float:
    """``text`` as a finite float satisfying ``ok``; else an argparse error naming ``what``."""
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and ok(v)):
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
    return v


def finite_numbers(items: Iterable[str], what: str, hint: str = "") -> list[float]:
    """Each of ``items`` (one option's list) as a finite float.

    Raises:
        InvalidArgumentError: Naming ``what``, the first item that is not a finite number, and
            ``hint`` (how to spell the option).
    """
    vals = []
    for item in items:
        try:
            vals.append(float(item))
        except ValueError:
            raise InvalidArgumentError(
                f"{what}: {item.strip()!r} is not a number{hint}", item
            ) from None
        if not math.isfinite(vals[-1]):
            raise InvalidArgumentError(f"{what}: {item.strip()!r} is not finite{hint}", item)
    return vals


def unit_interval(text: str) -> float:
    """argparse type: a float in (0, 1]."""
    return _number(text, lambda v: 0 < v <= 1, "a number in (0, 1]")


def positive_float(text: str) -> float:
    """argparse type: a finite float > 0."""
    return _number(text, lambda v: v > 0, "a finite positive number")


def nonnegative_float(text: str) -> float:
    """argparse type: a finite float >= 0."""
    return _number(text, lambda v: v >= 0, "a finite number >= 0")


def nonnegative_int(text: str) -> int:
    """argparse type: an integer >= 0 (spelt as for :func:`positive_int`)."""
    v = _integer(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a non-negative integer")
    return v


def add_seed_option(parser: argparse.ArgumentParser, what: str = "random seed") -> None:
    """Add ``--seed S`` to a command: a non-negative integer, refused as a usage error (exit 2)
    otherwise; absent, ``None`` reaches the library, which runs with
    :data:`~fault_tolerant_design.seeds.DEFAULT_SEED` and records it.

    Args:
        parser: The command's parser (or argument group).
        what: What the seed seeds, the start of the help text.
    """
    parser.add_argument(
        "--seed",
        type=nonnegative_int,
        default=None,
        metavar="S",
        help=f"{what} (default {DEFAULT_SEED})",
    )


@contextmanager
def progress_bar(total: int, desc: str) -> Iterator[Callable[[int], None]]:
    """A tqdm progress bar on stderr; yields ``advance(n)``. Hidden when stderr is not a
    terminal (a log or a pipe then holds only the result and at most one error line); library
    code receives ``advance`` as a ``progress`` callback and never prints."""
    from tqdm import tqdm

    quiet = not (hasattr(sys.stderr, "isatty") and sys.stderr.isatty())
    with tqdm(
        total=total,
        desc=desc,
        file=sys.stderr,
        leave=False,
        dynamic_ncols=True,
        disable=quiet,
    ) as bar:
        yield bar.update


def dh_table_lines(d: dict[str, Any]) -> list[str]:
    """Rows of a readable DH table from a dict with ``alpha_deg``, ``a``, ``d``, ``theta_deg``."""
    lines = [f"  {'i':>2} {'alpha [deg]':>12} {'a [m]':>10} {'d [m]':>10} {'theta [deg]':>12}"]
    for i in range(len(d["a"])):
        lines.append(
            f"  {i + 1:>2} {d['alpha_deg'][i]:12.4f} {d['a'][i]:10.4f} {d['d'][i]:10.4f} "
            f"{d['theta_deg'][i]:12.4f}"
        )
    return lines
