"""The Dask backend of the execution layer: a local cluster or a running scheduler.

A ``distributed.LocalCluster`` of single-threaded worker processes on 127.0.0.1 (ports chosen
by the OS, closed when the run ends), or a ``Client`` of a running scheduler. The job's context
is scattered by value to every worker once, each worker runs the job's warm-up and reports its
code version (a worker running other code is refused), then every chunk is one task.

Every wait is bounded by ``ExecutionConfig.timeout`` (``T``, default 5 s): connecting to the
scheduler (an unreachable address, one that accepts the connection but never answers, or one
that answers something else is refused with one line), a first worker (``T``), and a watchdog
while the chunks run: a worker whose last heartbeat is older than ``6 T`` (stopped, hung,
cut off) is removed from the scheduler, which resubmits its chunks to the other workers; with
no worker left for ``T`` the run fails with one line. distributed's own log lines are silenced
while a run is on (a lost worker is handled here, and the result is the same).
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Callable, Iterator
from typing import Any

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution.checkpoint import code_version
from fault_tolerant_design.execution.job import (
    ChunkedJob,
    ContextT,
    ExecutionConfig,
    Partial,
    Started,
    compute_chunk,
)

__all__ = ["WATCHDOG_FACTOR", "dask_chunks"]

#: A worker silent for this many times ``ExecutionConfig.timeout`` is dropped (its chunks rerun).
WATCHDOG_FACTOR = 6.0
#: Seconds between two watchdog checks while waiting for chunks.
_POLL_S = 1.0


def _warm(warmup: Callable[[ContextT], None], context: ContextT) -> str:
    """Warm a worker up; returns its code version (checked against the client's)."""
    warmup(context)
    return code_version()


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 200 else text[:197] + "..."


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence distributed's (and tornado's) loggers in this process while a run is on."""
    loggers = [logging.getLogger(n) for n in ("distributed", "tornado", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def _connect(cfg: ExecutionConfig) -> tuple[Any, Any]:
    """``(client, cluster or None)`` for the configured Dask backend."""
    import dask
    from distributed import Client, LocalCluster

    t = float(cfg.timeout)
    ttl = f"{WATCHDOG_FACTOR * t}s"
    if cfg.workers is not None:
        with dask.config.set({"distributed.scheduler.worker-ttl": ttl}):
            cluster = LocalCluster(
                n_workers=cfg.workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=":0",  # any free port on host, never a fixed one
                silence_logs=logging.CRITICAL,
            )
        try:
            return Client(cluster), cluster
        except BaseException:
            cluster.close()
            raise
    address = str(cfg.scheduler).strip()
    try:
        with dask.config.set({"distributed.comm.timeouts.connect": f"{t}s"}):
            client = Client(address, timeout=t)
    except Exception as exc:  # refused, timed out, garbage on the wire: all one line
        raise InvalidArgumentError(
            f"cannot reach the Dask scheduler at {cfg.scheduler!r} within {t:g} s: "
            f"{_one_line(exc)} (--timeout SECONDS sets the wait)",
            cfg.scheduler,
        ) from None
    try:
        client.wait_for_workers(1, timeout=t)
    except Exception:
        client.close(timeout=t)
        raise InvalidArgumentError(
            f"the Dask scheduler at {cfg.scheduler!r} has no worker after {t:g} s; "
            "start one with: dask worker ADDRESS (--timeout SECONDS sets the wait)",
            cfg.scheduler,
        ) from None
    return client, None


def _ship(client: Any, job: ChunkedJob[ContextT]) -> Any:
    """Scatter the context to every worker, warm them up and check their code version."""
    ctx = client.scatter(job.context, broadcast=True, hash=False)
    warmup = job.warmup if job.warmup is not None else _no_warmup
    workers = list(client.scheduler_info()["workers"])
    futs = [
        client.submit(_warm, warmup, ctx, workers=[w], allow_other_workers=False, pure=False)
        for w in workers
    ]
    mine = code_version()
    for w, v in zip(workers, client.gather(futs), strict=True):
        if v != mine:
            raise InvalidArgumentError(
                f"Dask worker {w} runs code version {v}, this client {mine}: install the same "
                "fault_tolerant_design on every worker",
                w,
            )
    return ctx


def _no_warmup(context: object) -> None:
    """Default warm-up: nothing."""


async def _drop_silent(dask_scheduler: Any, ttl: float) -> tuple[list[str], int]:
    """On the scheduler: remove workers without a heartbeat for ``ttl`` s (their tasks are
    rescheduled); returns ``(removed, workers left)``."""
    from time import time as now

    t = now()
    silent = [a for a, ws in dask_scheduler.workers.items() if t - ws.last_seen > ttl]
    for a in silent:
        await dask_scheduler.remove_worker(a, stimulus_id=f"ftd-silent-{t}", close=True)
    return silent, len(dask_scheduler.workers)


def _watch(client: Any, cfg: ExecutionConfig, since: list[float]) -> None:
    """One watchdog check: drop silent workers; fail if none is left for ``timeout`` s."""
    t = float(cfg.timeout)
    try:
        _, left = client.run_on_scheduler(_drop_silent, WATCHDOG_FACTOR * t)
    except Exception as exc:
        raise InvalidArgumentError(
            f"lost the Dask scheduler {cfg.scheduler or 'of the local cluster'!r} mid-run: "
            f"{_one_line(exc)}",
            cfg.scheduler,
        ) from None
    if left:
        since[0] = time.monotonic()
    elif time.monotonic() - since[0] > t:
        raise InvalidArgumentError(
            f"every Dask worker stopped answering (no heartbeat for {WATCHDOG_FACTOR * t:g} s) "
            f"and none joined within {t:g} s; the finished chunks are kept if --checkpoint "
            "was given",
            cfg.scheduler,
        )


def dask_chunks(
    job: ChunkedJob[ContextT], cfg: ExecutionConfig, todo: list[int]
) -> Iterator[Started | tuple[int, Partial]]:
    """The Dask backend of :func:`~fault_tolerant_design.execution.run.iter_chunks`.

    Yields:
        One :class:`Started`, then ``(index, partial)`` per chunk of ``todo`` as it finishes.

    Raises:
        InvalidArgumentError: If the scheduler cannot be reached, has no worker, runs other
            code, or every worker stops answering (see the module docstring).
    """
    from distributed import wait

    with _quiet():
        t0 = time.perf_counter()
        client, cluster = _connect(cfg)
        try:
            ctx = _ship(client, job)
            yield Started(len(client.scheduler_info()["workers"]), time.perf_counter() - t0)
            pending = {
                client.submit(compute_chunk, job.chunk, ctx, job.seed, i, pure=False): i
                for i in todo
            }
            since = [time.monotonic()]
            checked = time.monotonic()
            while pending:
                try:
                    finished = wait(list(pending), timeout=_POLL_S, return_when="FIRST_COMPLETED")
                except TimeoutError:
                    finished = None
                if time.monotonic() - checked >= _POLL_S:
                    _watch(client, cfg, since)
                    checked = time.monotonic()
                if finished is None:
                    continue
                for fut in finished.done:
                    i = pending.pop(fut)
                    part = fut.result()
                    fut.release()
                    yield i, part
        finally:
            client.close(timeout=cfg.timeout)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=cfg.timeout)
