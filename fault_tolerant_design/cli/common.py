"""Helpers shared by the CLI subcommands: JSON output, argument types, ``--seed``, progress bars,
and the guards of the standard streams.

Streams. While ``ftd`` runs (:func:`guarded_streams`, installed by
:func:`fault_tolerant_design.cli.main`), ``sys.stdout`` raises :class:`OutputStreamError` (one line,
exit status 2) when the output cannot be written -- a full device, an I/O error, a closed stream,
a character the stream's encoding cannot represent -- and :class:`BrokenPipeError` when the reader
went away (``ftd ... | head``; ``main`` then ends quietly with 141, the status of a process killed
by ``SIGPIPE``). ``sys.stderr`` never fails a run: what cannot be written there is dropped. After
a failure the stream's file descriptor points at ``/dev/null``, so nothing is left to fail again
at interpreter exit.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import json
import math
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import IO, Any

from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.io import to_jsonable
from fault_tolerant_design.seeds import DEFAULT_SEED
from fault_tolerant_design.validation import MAX_ITEMS

__all__ = [
    "OutputStreamError",
    "add_seed_option",
    "dh_table_lines",
    "emit_json",
    "finite_numbers",
    "guarded_streams",
    "new_bar",
    "nonnegative_float",
    "nonnegative_int",
    "positive_float",
    "positive_int",
    "progress_bar",
    "stdout_closed",
    "unit_interval",
]


class OutputStreamError(InputFileError):
    """The standard output cannot be written (full device, I/O error, closed, encoding)."""


def _silence(stream: Any) -> None:
    """Point ``stream``'s file descriptor at ``/dev/null`` (pending output then goes nowhere)."""
    try:
        fd = stream.fileno()
    except (OSError, ValueError, AttributeError):
        return
    with contextlib.suppress(OSError):
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, fd)
        finally:
            os.close(null)


_DIRECT = 1024  # longer texts bypass TextIOWrapper.write (see _GuardedStream._write_all)


class _GuardedStream:
    """A text stream whose write errors follow the CLI's output rules (see the module doc)."""

    def __init__(self, stream: IO[str], name: str, *, quiet: bool) -> None:
        self._stream = stream
        self._name = name
        self._quiet = quiet  # stderr: drop what cannot be written
        self.failed = False
        self.error: BaseException | None = None

    def _fail(self, exc: BaseException) -> None:
        first = not self.failed
        self.failed = True
        _silence(self._stream)
        if self._quiet or not first:
            return
        if isinstance(exc, BrokenPipeError):
            self.error = exc
        elif isinstance(exc, UnicodeEncodeError):
            bad = exc.object[exc.start : exc.end]
            self.error = OutputStreamError(
                f"cannot write {bad!r} to {self._name}: its encoding {exc.encoding!r} cannot "
                "represent it; set PYTHONIOENCODING=utf-8 (or use --json, which is ASCII)",
                self._name,
            )
        else:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            self.error = OutputStreamError(f"cannot write {self._name}: {reason}", self._name)
        self.check()

    def check(self) -> None:
        """Raise the first failure again (e.g. after a caller swallowed it: argparse does)."""
        if self.error is not None:
            raise self.error.with_traceback(None)

    def write(self, text: str) -> int:
        if self.failed:
            return len(text)
        try:
            if len(text) > _DIRECT and getattr(self._stream, "buffer", None) is not None:
                self._write_all(text)
                return len(text)
            return self._stream.write(text)
        except (OSError, ValueError, UnicodeEncodeError) as exc:  # ValueError: closed file
            self._fail(exc)
            return len(text)

    def _write_all(self, text: str) -> None:
        """Write a long text through the binary buffer until every byte is taken.

        ``TextIOWrapper.write`` ignores a short count of its buffer: a pipe whose reader leaves
        mid-write (``| head -c 20``) takes a part, and the rest is dropped without an error. Here
        the rest is offered again, and the next write meets the broken pipe.
        """
        stream: Any = self._stream
        data = text.encode(stream.encoding or "utf-8", stream.errors or "strict")
        stream.flush()  # what is already buffered goes first
        view = memoryview(data)
        while len(view):
            n = stream.buffer.write(view)
            if not n:
                raise OSError(errno.EAGAIN, "the stream takes no more data")
            view = view[n:]
        if getattr(stream, "line_buffering", False):
            stream.buffer.flush()

    def writelines(self, lines: Iterable[str]) -> None:
        for line in lines:
            self.write(line)

    def flush(self) -> None:
        if self.failed:
            return
        try:
            self._stream.flush()
        except (OSError, ValueError) as exc:
            self._fail(exc)

    def isatty(self) -> bool:
        try:
            return bool(self._stream.isatty())
        except (OSError, ValueError, AttributeError):
            return False

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def stdout_closed() -> bool:
    """Whether the process was started with its standard output closed (``ftd ... >&-``)."""
    stream: Any = sys.stdout
    if stream is None:
        return True
    if stream is not sys.__stdout__:  # e.g. a test's capture
        return False
    try:
        os.fstat(1)  # sys.__stdout__ is descriptor 1
    except (OSError, ValueError):
        return True
    return False


@contextmanager
def guarded_streams() -> Iterator[_GuardedStream]:
    """Install the stream guards of the module doc on ``sys.stdout``/``sys.stderr`` for the block.

    A closed standard error (``2>&-``) becomes ``/dev/null`` (its descriptor too, so that no file
    opened later takes descriptor 2). On ``SystemExit`` (argparse's ``--help``, which swallows
    write errors) ``sys.stdout`` is flushed and a failure raised as above; both streams are
    restored at the end.

    Yields:
        The guard of ``sys.stdout``: ``flush()`` then ``check()`` it at the end of a successful
        run (a write failure that was swallowed on the way is still a failure).
    """
    if sys.stderr is None:
        try:
            os.fstat(2)
        except OSError:
            null = os.open(os.devnull, os.O_WRONLY)
            if null != 2:
                os.dup2(null, 2)
                os.close(null)
        sys.stderr = open(os.devnull, "w")  # lives as long as the process
    out, err = sys.stdout, sys.stderr
    guard_out = _GuardedStream(out, "stdout", quiet=False)
    sys.stdout = guard_out  # type: ignore[assignment]
    sys.stderr = _GuardedStream(err, "stderr", quiet=True)  # type: ignore[assignment]
    try:
        try:
            yield guard_out
        except SystemExit:  # argparse's --help and usage errors: their text must reach stdout
            guard_out.flush()
            guard_out.check()
            raise
    finally:
        sys.stdout, sys.stderr = out, err


def emit_json(obj: Any) -> None:
    """Print exactly one JSON object on stdout (strict JSON: NaN and inf as ``null``, see
    :func:`~fault_tolerant_design.io.to_jsonable`; ASCII, so any stream encoding takes it).

    Raises:
        OutputStreamError: If stdout cannot be written (see the module doc).
        BrokenPipeError: If the reader of stdout went away.
    """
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


def new_bar(total: int | None, desc: str) -> Any:
    """The one way the CLI makes a tqdm progress bar: on stderr, cleared when closed, and
    disabled (draws nothing) when stderr is not a terminal -- a log or a pipe then holds only
    the result and at most one error line, and ``2>/dev/full`` cannot fail the run.

    Args:
        total: Number of units, ``None`` when unknown.
        desc: The bar's label.

    Returns:
        A ``tqdm`` object (close it, or use it as a context manager).
    """
    from tqdm import tqdm

    isatty = getattr(sys.stderr, "isatty", None)
    try:
        terminal = bool(isatty()) if isatty is not None else False
    except (OSError, ValueError):
        terminal = False
    return tqdm(
        total=total,
        desc=desc,
        file=sys.stderr,
        leave=False,
        dynamic_ncols=True,
        disable=not terminal,
    )


@contextmanager
def progress_bar(total: int, desc: str) -> Iterator[Callable[[int], None]]:
    """A progress bar (:func:`new_bar`) as a context; yields ``advance(n)``. Library code
    receives ``advance`` as a ``progress`` callback and never prints."""
    with new_bar(total, desc) as bar:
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
