"""The report's sections on worker processes: ``reproduce(workers=N)``, ``ftd reproduce --workers N``.

A section is a coarse task (seconds to minutes) that writes its own figures and returns a
:class:`~fault_tolerant_design.report.base.Section` of text, tables and JSON-ready data, not the
NumPy partials of a chunked Monte Carlo job; so sections run on a
``concurrent.futures.ProcessPoolExecutor`` of ``N`` processes started with ``spawn`` (a fresh
interpreter: nothing of this process's threads, numba state or open figures is copied), while
the Monte Carlo jobs inside a section keep running on the execution layer in that worker, as
they do in a serial run. Every section derives its seeds from the report's seed and its own key,
so its result does not depend on the process it runs in; the runner assembles the sections in
report order, and ``results.json`` is byte-identical to the serial run's.

Shared results (:mod:`~fault_tolerant_design.report.shared`): a section named in
:data:`~fault_tolerant_design.report.sections.SHARES` starts only after the sections whose
computations it reuses have finished, and receives what they computed (pickled), so a shared
estimate is computed once also here. Among the sections that are ready, those that others wait
for go first, then the longest (by :data:`COST_HINT`).

Workers ignore SIGINT (a Ctrl-C reaches the whole process group; this process handles it): on
an interruption the running sections' workers are terminated and the finished sections
returned. A section's error ends the run with that error, as in a serial run.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import signal
import time
from collections.abc import Callable, Hashable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from fault_tolerant_design.report.base import ReportContext, Section, SharedResults
from fault_tolerant_design.report.sections import SECTIONS, SHARES

__all__ = ["COST_HINT", "handed_forward", "needs", "run_section", "run_sections_parallel"]

#: Rough wall time [s] of the slowest sections, quick and full (the rest count as 1 s): quick
#: from ``timings.json`` of a serial run on a 2-core machine, full estimated from per-point
#: costs at the full sample sizes (docs/reproduce.md). Only the order in which ready sections
#: start depends on them (longest first), never a result.
COST_HINT: dict[bool, dict[str, float]] = {
    True: {
        "planar3r": 36, "table4": 28, "column_orders": 16, "table7": 13, "table19": 6,
        "trajectories": 5, "measures": 5, "synthesis": 4, "table3": 3, "joint_limits": 3,
        "anthropomorphic": 3, "table8": 2, "figs16_17": 2, "appendix_f": 2,
    },
    False: {
        "appendix_f": 1570, "table15": 560, "table12": 500, "table4": 480, "table19": 400,
        "table7": 250, "trajectories": 175, "planar3r": 160, "anthropomorphic": 130,
        "measures": 115, "joint_limits": 50, "table8": 45, "synthesis": 25, "column_orders": 16,
        "section4_5": 10,
    },
}  # fmt: skip

#: A finished section: the section, its wall time [s] and the shared results it computed.
SectionOutcome = tuple[Section, float, dict[Hashable, Any]]


def run_section(
    key: str, ctx: ReportContext, known: Mapping[Hashable, Any] | None = None
) -> SectionOutcome:
    """Run one section with ``known`` shared results; what it computed comes back with it.

    Args:
        key: The section key.
        ctx: The context (its ``shared`` is replaced by one holding ``known``).
        known: Shared results computed by earlier sections.

    Returns:
        ``(section, wall time [s], shared results computed by this section)``.
    """
    shared = SharedResults(known)
    run_ctx = ReportContext(ctx.out_dir, ctx.quick, ctx.seed, ctx.progress_factory, shared)
    t0 = time.perf_counter()
    section = SECTIONS[key](run_ctx)
    return section, round(time.perf_counter() - t0, 3), shared.computed()


def needs(key: str, keys: Sequence[str]) -> list[str]:
    """The sections of ``keys`` whose shared results section ``key`` reuses."""
    return [p for p in SHARES.get(key, ()) if p in keys]


def handed_forward(key: str, computed: Mapping[str, Mapping[Hashable, Any]]) -> dict[Hashable, Any]:
    """What the sections that ``key`` reuses computed (those that ran), merged."""
    return {h: v for p in SHARES.get(key, ()) for h, v in computed.get(p, {}).items()}


def _worker_init() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C


@contextlib.contextmanager
def _sigint_blocked() -> Iterator[None]:
    """SIGINT held back while workers are started: a worker process inherits the blocked
    signal, so a Ctrl-C during its start-up (before :func:`_worker_init`) cannot interrupt it;
    here it is delivered when the block ends."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _task(
    key: str, out_dir: str, quick: bool, seed: int, known: dict[Hashable, Any], export: bool
) -> SectionOutcome:
    """One section in a worker; its shared results travel back only if a later one reuses them."""
    section, seconds, computed = run_section(key, ReportContext(Path(out_dir), quick, seed), known)
    return section, seconds, computed if export else {}


def _priority(keys: Sequence[str], quick: bool) -> dict[str, tuple[float, int]]:
    """Sort key of each section: producers of shared results first, then the longest."""
    waited_for = {p for k in keys for p in SHARES.get(k, ()) if p in keys}
    hint = COST_HINT[quick]
    return {k: (-(k in waited_for) * 1e9 - hint.get(k, 1.0), i) for i, k in enumerate(keys)}


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and terminate the workers of what has."""
    procs = list(getattr(pool, "_processes", {}).values())  # no public handle on the workers
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=10)


def run_sections_parallel(
    ctx: ReportContext,
    keys: Sequence[str],
    workers: int,
    progress: Callable[[str], None] | None = None,
    done: Callable[[str], None] | None = None,
) -> tuple[dict[str, Section], dict[str, float]]:
    """Run ``keys`` on ``workers`` processes (see the module doc).

    Args:
        ctx: The run's context (``out_dir``, ``quick``, ``seed``; the progress of steps inside
            sections is not shown from worker processes).
        keys: Section keys, in report order.
        workers: Number of worker processes (>= 2).
        progress: Called with a section key when it starts.
        done: Called with a section key when it has finished.

    Returns:
        The finished sections and their wall times [s], by key; fewer than ``keys`` after an
        interruption.

    Raises:
        Exception: The first error of a section, as raised by it.
        RuntimeError: If a worker process ended abruptly.
    """
    order = _priority(keys, ctx.quick)
    reused = {p for k in keys for p in needs(k, keys)}
    pending = list(keys)
    sections: dict[str, Section] = {}
    seconds: dict[str, float] = {}
    computed: dict[str, dict[Hashable, Any]] = {}
    running: dict[Future[Any], str] = {}
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(keys)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_worker_init,
    )
    try:
        while pending or running:
            ready = [k for k in pending if all(p in sections for p in needs(k, keys))]
            for key in sorted(ready, key=order.__getitem__)[: max(0, workers - len(running))]:
                known = handed_forward(key, computed)
                pending.remove(key)
                if progress is not None:
                    progress(key)
                with _sigint_blocked():  # submit starts a worker if none is idle
                    fut = pool.submit(
                        _task, key, str(ctx.out_dir), ctx.quick, ctx.seed, known, key in reused
                    )
                running[fut] = key
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in finished:
                key = running.pop(fut)
                try:
                    sections[key], seconds[key], computed[key] = fut.result()
                except BrokenProcessPool:
                    raise RuntimeError(
                        f"the worker process of report section {key!r} ended abruptly (killed, "
                        "or out of memory)"
                    ) from None
                if done is not None:
                    done(key)
    except KeyboardInterrupt:
        _stop(pool)
        return sections, seconds
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)
    return sections, seconds
