"""Options every Monte Carlo command shares: where it runs, checkpoints, one progress bar.

Contract (scripts depend on it): ``--workers N`` (a local Dask cluster), ``--scheduler ADDRESS``
(a running one; default ``$FTD_SCHEDULER``), ``--timeout SECONDS`` (Dask waits; default
``$FTD_DASK_TIMEOUT`` or 4), ``--checkpoint DIR`` and ``--resume DIR``. The JSON result is the
same with or without them except its ``timings`` key. SIGTERM ends a run like Ctrl-C (the
partial estimate on stdout, the checkpoint kept for ``--resume``) with exit status 143.

A command wires them in four lines::

    add_execution_options(parser)                       # in register()
    config = execution_config(args)                     # in run()
    with execution_progress(total, "points") as monitor: ...  # pass monitor to the library
    return finish_estimate("cmd", last_until_interrupt(it), show, done=...)  # output, status
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Protocol, TypeVar

from .common import emit_json, new_bar, positive_float, positive_int

if TYPE_CHECKING:
    from fault_tolerant_design.execution import ExecutionConfig, ProgressUpdate

T = TypeVar("T")


class _Estimate(Protocol):
    """A chunked run's result as the CLI reports it."""

    @property
    def complete(self) -> bool: ...

    @property
    def timings(self) -> Mapping[str, Any]: ...


E = TypeVar("E", bound=_Estimate)

__all__ = [
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "SCHEDULER_ENV",
    "TIMEOUT_ENV",
    "Terminated",
    "add_execution_options",
    "execution_config",
    "execution_progress",
    "finish_estimate",
    "last_until_interrupt",
    "sigterm_as_interrupt",
    "warn_corrupt_chunks",
]

#: Environment variable giving the default ``--scheduler`` address.
SCHEDULER_ENV = "FTD_SCHEDULER"
#: Environment variable giving the default ``--timeout`` [s].
TIMEOUT_ENV = "FTD_DASK_TIMEOUT"


def add_execution_options(parser: argparse.ArgumentParser, *, checkpoints: bool = True) -> None:
    """Add ``--workers``, ``--scheduler``, ``--timeout`` and (``checkpoints``) ``--checkpoint``,
    ``--resume`` (a command that keeps its own state, e.g. ``ftd optimize``'s study, omits them)."""
    g = parser.add_argument_group(
        "execution",
        "where the chunks run and where finished chunks are kept"
        if checkpoints
        else "where the chunks run",
    )
    where = g.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=positive_int,
        default=None,
        metavar="N",
        help="start a local Dask cluster of N worker processes (default: run in this process)",
    )
    where.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help=f"run on a running Dask cluster, e.g. tcp://HOST:8786 (default: ${SCHEDULER_ENV})",
    )
    g.add_argument(
        "--timeout",
        type=positive_float,
        default=None,
        metavar="SECONDS",
        help=f"Dask: wait this long to connect and for a first worker; a worker silent for 6x "
        f"this is dropped and its chunks rerun (default: ${TIMEOUT_ENV} or 4)",
    )
    if not checkpoints:
        return
    keep = g.add_mutually_exclusive_group()
    keep.add_argument(
        "--checkpoint",
        default=None,
        metavar="DIR",
        help="write every finished chunk to DIR (atomic, checksummed) so a killed run can resume",
    )
    keep.add_argument(
        "--resume",
        default=None,
        metavar="DIR",
        help="continue the run checkpointed in DIR (refused if its parameters differ)",
    )


def execution_config(args: argparse.Namespace) -> ExecutionConfig:
    """The :class:`~fault_tolerant_design.execution.ExecutionConfig` of parsed options.

    ``--scheduler`` defaults to ``$FTD_SCHEDULER`` unless ``--workers`` is given, ``--timeout``
    to ``$FTD_DASK_TIMEOUT``. The checkpoint directory is checked here, before any work
    (:func:`~fault_tolerant_design.execution.checkpoint.check_checkpoint_dir`).

    Raises:
        InvalidArgumentError: On an inconsistent combination (see ``ExecutionConfig``), a bad
            ``$FTD_DASK_TIMEOUT``, a ``--checkpoint`` directory that already holds a run, or a
            ``--scheduler`` where no Dask scheduler answers within the timeout.
        InputFileError: If the ``--checkpoint`` or ``--resume`` directory cannot be written
            (too long a name, a file or special file, no permission) or (``--resume``) holds no
            well-formed checkpoint, before any work.
    """
    from fault_tolerant_design.errors import InvalidArgumentError
    from fault_tolerant_design.execution import DEFAULT_TIMEOUT_S, ExecutionConfig
    from fault_tolerant_design.execution.checkpoint import check_checkpoint_dir
    from fault_tolerant_design.execution.dask_backend import check_scheduler
    from fault_tolerant_design.io import check_output_dir

    for option in ("checkpoint", "resume"):
        if getattr(args, option, None) is not None:
            check_output_dir(getattr(args, option), f"--{option}")

    scheduler = args.scheduler
    if scheduler is None and args.workers is None:
        scheduler = os.environ.get(SCHEDULER_ENV) or None
    timeout = getattr(args, "timeout", None)
    if timeout is None:
        env = os.environ.get(TIMEOUT_ENV, "").strip()
        try:
            timeout = positive_float(env) if env else DEFAULT_TIMEOUT_S
        except (argparse.ArgumentTypeError, ValueError) as exc:
            raise InvalidArgumentError(f"${TIMEOUT_ENV}={env!r}: {exc}", env) from None
    config = ExecutionConfig(
        workers=args.workers,
        scheduler=scheduler,
        checkpoint=getattr(args, "checkpoint", None),
        resume=getattr(args, "resume", None),
        timeout=timeout,
    )
    check_checkpoint_dir(config.checkpoint, config.resume)
    check_scheduler(config)
    return config


def _postfix(update: ProgressUpdate) -> str:
    est = update.estimate
    if est is None or not math.isfinite(est.value):
        return ""
    return f"{est.label} {est.value:.2f} (95 %: {est.low:.2f}..{est.high:.2f})"


@contextmanager
def execution_progress(total: int | None, desc: str) -> Iterator[Callable[[ProgressUpdate], None]]:
    """One tqdm bar on stderr for a chunked run, whichever backend; yields the ``monitor``.

    The bar counts work units (e.g. points, checkpointed ones included; ``total=None`` for an
    adaptive run of unknown length), shows the running
    estimate with its 95 % interval, and appears with the first finished chunk (an error
    before it, e.g. a refused resume, stays one line on stderr); drawn only when stderr is a
    terminal (:func:`~fault_tolerant_design.cli.common.new_bar`).
    """
    bars: list[Any] = []

    def monitor(update: ProgressUpdate) -> None:
        if not bars:
            bars.append(new_bar(total, desc))
        text = _postfix(update)
        if text:
            bars[0].set_postfix_str(text, refresh=False)
        bars[0].update(update.units_new)

    try:
        yield monitor
    finally:
        for bar in bars:
            bar.close()


def warn_corrupt_chunks(command: str, timings: Mapping[str, Any]) -> None:
    """One line on stderr if checkpoint chunks failed their checksum (and were recomputed)."""
    bad = list(timings.get("chunks_corrupt") or [])
    if bad:
        print(
            f"ftd {command}: checkpoint chunks {', '.join(map(str, bad))} failed their checksum "
            "and were recomputed",
            file=sys.stderr,
        )


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the run ends the same way (partial result)."""


#: Exit status of a run ended by Ctrl-C (SIGINT) and by SIGTERM: 128 + the signal number.
EXIT_SIGINT = 128 + int(signal.SIGINT)
EXIT_SIGTERM = 128 + int(signal.SIGTERM)


@contextmanager
def sigterm_as_interrupt() -> Iterator[Callable[[], bool]]:
    """SIGTERM (a job scheduler's stop) raises :class:`Terminated`, a ``KeyboardInterrupt``,
    while the block runs: every command ends on it as on Ctrl-C (one line; a running estimate
    reports its partial result), with status :data:`EXIT_SIGTERM`. Outside the main thread
    nothing changes.

    Yields:
        A function telling whether SIGTERM arrived (for a caller that catches the interrupt
        itself, e.g. to stop worker processes, and must still exit 143, not 130).
    """
    seen: list[bool] = []

    def handler(signum: int, frame: object) -> None:
        seen.append(True)
        raise Terminated

    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGTERM, handler) if main else None
    try:
        yield lambda: bool(seen)
    finally:
        if main:
            signal.signal(signal.SIGTERM, old)


def last_until_interrupt(results: Iterable[T]) -> tuple[T | None, int]:
    """Drain a running-estimate iterator: ``(last result or None, interruption status)``.

    The CLI's partial-result rule: on Ctrl-C (``KeyboardInterrupt``) or SIGTERM (a job
    scheduler's stop, raised as :class:`Terminated` under :func:`sigterm_as_interrupt`) the last
    finished estimate is kept and reported as partial by the caller. Chunks already finished are
    in the checkpoint (every chunk file is written atomically as it finishes), so the run resumes.

    Returns:
        ``(last, status)`` with ``status`` 0 if the iterator ran out, 130 after Ctrl-C and 143
        after SIGTERM.
    """
    last: T | None = None
    with sigterm_as_interrupt():
        try:
            for res in results:
                last = res
        except Terminated:
            return last, EXIT_SIGTERM
        except KeyboardInterrupt:
            return last, EXIT_SIGINT
    return last, 0


def finish_estimate(
    command: str,
    drained: tuple[E | None, int],
    show: Callable[[E], Mapping[str, Any] | str],
    *,
    done: Callable[[E], str],
) -> int:
    """The end of an interruptible ``ftd COMMAND``: its output and exit status.

    Warns of corrupt checkpoint chunks, prints ``show(last)`` (a mapping as one JSON object, a
    string as text) and returns 0. Interrupted (:func:`last_until_interrupt`) before its last
    chunk, it adds ``interrupted; partial estimate from done(last)`` on stderr and returns 130
    (Ctrl-C) or 143 (SIGTERM); before its first chunk it prints only that on stderr.

    Args:
        command: The subcommand's name, for the stderr lines.
        drained: What :func:`last_until_interrupt` returned.
        show: The output of a finished or partial result.
        done: How much a partial result covers, e.g. ``"40 of 100 points"``.

    Returns:
        The exit status, 0, 130 or 143.
    """
    last, interrupted = drained
    status = int(interrupted) if interrupted not in (True, False) else EXIT_SIGINT * interrupted
    if last is None:
        print(f"ftd {command}: interrupted before any chunk finished", file=sys.stderr)
        return status or EXIT_SIGINT
    warn_corrupt_chunks(command, last.timings)
    out = show(last)
    if isinstance(out, str):
        print(out)
    else:
        emit_json(out)
    if interrupted and not last.complete:
        print(f"ftd {command}: interrupted; partial estimate from {done(last)}", file=sys.stderr)
        return status
    return 0
