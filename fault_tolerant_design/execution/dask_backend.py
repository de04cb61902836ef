"""The Dask backend of the execution layer: a local cluster or a running scheduler.

A ``distributed.LocalCluster`` of single-threaded worker processes on 127.0.0.1 (ports chosen
by the OS, closed when the run ends), or a ``Client`` of a running scheduler. The job's context
is scattered by value to every worker once, each worker runs the job's warm-up and reports its
code version (a worker running other code is refused), then every chunk is one task.

Every wait is bounded by ``ExecutionConfig.timeout`` (``T``, default 4 s): connecting to the
scheduler (an unreachable address, one that accepts the connection but never answers, or one
that answers something else is refused with one line), a first worker (``T``), and a watchdog
while the chunks run: a worker whose last heartbeat is older than ``6 T`` (stopped, hung,
cut off) is removed from the scheduler, which resubmits its chunks to the other workers (also
the finished chunks whose results it still holds: fetching a result is bounded and watched the
same way); with no worker left for ``T`` the run fails with one line. distributed's own log
lines are silenced while a run is on (a lost worker is handled here, and the result is the same).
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

__all__ = ["WATCHDOG_FACTOR", "check_scheduler", "dask_chunks"]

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
    """Silence distributed's (and tornado's) loggers in this process while a run is on.

    Every logger of those packages is set, not only the top ones: distributed's logging
    configuration gives some children their own level (``distributed.client: warning``).
    """
    import distributed  # noqa: F401  (its loggers and their configured levels exist from here)

    tops = ("distributed", "tornado", "asyncio")
    names = [n for n in logging.root.manager.loggerDict if n.split(".")[0] in tops]
    loggers = [logging.getLogger(n) for n in sorted({*tops, *names})]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


async def _identity(connect: Any, address: str, timeout: float) -> Any:
    """The scheduler's ``identity`` reply over a throwaway connection."""
    comm = await connect(address, timeout=timeout)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def _probe(address: str, timeout: float) -> dict[str, Any]:
    """Refuse, within ``timeout`` s, an address where no Dask scheduler answers.

    distributed's own connect bounds the TCP connection but not a peer that accepts it and
    never answers (or answers something else), so one ``identity`` request is made first on a
    private event loop under a hard deadline.

    Returns:
        The scheduler's identity (``"workers"``: the workers it has).

    Raises:
        InvalidArgumentError: If nothing answers in time or the answer is not a scheduler's.
    """
    import asyncio

    from distributed.comm import connect  # imported before the clock starts

    async def bounded() -> Any:
        return await asyncio.wait_for(_identity(connect, address, timeout), timeout)

    try:
        reply = asyncio.run(bounded())
    except TimeoutError:
        why = f"no answer within {timeout:g} s"
    except Exception as exc:  # refused, reset, garbage on the wire: all one line
        why = _one_line(exc)
    else:
        if isinstance(reply, dict) and reply.get("type") == "Scheduler":
            return reply
        why = f"the peer answered, but not as a Dask scheduler ({type(reply).__name__})"
    raise InvalidArgumentError(
        f"cannot reach the Dask scheduler at {address!r}: {why} (--timeout SECONDS sets the wait)",
        address,
    )


def check_scheduler(cfg: ExecutionConfig) -> None:
    """Refuse, before any work and within ``cfg.timeout`` s, a scheduler that does not answer.

    Nothing is checked for an in-process run, a local cluster or an ``inproc://`` address.

    Args:
        cfg: The execution configuration.

    Raises:
        InvalidArgumentError: If nothing answers at ``cfg.scheduler`` in time, the answer is
            not a Dask scheduler's, or the scheduler has no worker after ``cfg.timeout`` s.
    """
    if cfg.scheduler is None:
        return
    address = str(cfg.scheduler).strip()
    if address.lower().startswith("inproc://"):
        return
    t = float(cfg.timeout)
    deadline = time.monotonic() + t
    while not _probe(address, t).get("workers"):
        if time.monotonic() >= deadline:
            raise _no_worker(cfg)
        time.sleep(min(0.25, max(0.0, deadline - time.monotonic())))


def _no_worker(cfg: ExecutionConfig) -> InvalidArgumentError:
    return InvalidArgumentError(
        f"the Dask scheduler at {cfg.scheduler!r} has no worker after {float(cfg.timeout):g} s; "
        "start one with: dask worker ADDRESS (--timeout SECONDS sets the wait)",
        cfg.scheduler,
    )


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
    check_scheduler(cfg)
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
        raise _no_worker(cfg) from None
    return client, None


def _ship(client: Any, job: ChunkedJob[ContextT], cfg: ExecutionConfig) -> Any:
    """Scatter the context to every worker, warm them up and check their code version.

    The scatter is bounded by the watchdog's limit; the warm-up (which may compile kernels for
    minutes) is watched like the chunks: a worker that stops answering is dropped.
    """
    from distributed import wait

    limit = WATCHDOG_FACTOR * float(cfg.timeout)
    ctx = client.scatter(job.context, broadcast=True, hash=False, timeout=limit)
    warmup = job.warmup if job.warmup is not None else _no_warmup
    workers = list(client.scheduler_info()["workers"])
    futs = {
        client.submit(_warm, warmup, ctx, workers=[w], allow_other_workers=False, pure=False): w
        for w in workers
    }
    mine = code_version()
    since = [time.monotonic()]
    while futs:
        try:
            finished = wait(list(futs), timeout=_POLL_S, return_when="FIRST_COMPLETED")
        except TimeoutError:
            alive = _watch(client, cfg, since)
            for f in [f for f, w in futs.items() if w not in alive]:
                del futs[f]  # its worker was dropped; the others carry the run
            continue
        for fut in finished.done:
            w = futs.pop(fut)
            v = fut.result()
            if v != mine:
                raise InvalidArgumentError(
                    f"Dask worker {w} runs code version {v}, this client {mine}: install the "
                    "same fault_tolerant_design on every worker",
                    w,
                )
    return ctx


def _no_warmup(context: object) -> None:
    """Default warm-up: nothing."""


def _drop_silent_fn() -> Callable[..., Any]:
    """The scheduler-side watchdog, built here so that it is pickled by value (a scheduler
    needs no fault_tolerant_design installed)."""

    async def drop_silent(ttl: float, dask_scheduler: Any = None) -> list[str]:
        """Remove workers without a heartbeat for ``ttl`` s (the scheduler reschedules their
        tasks); returns the workers left."""
        from time import time as now

        t = now()
        silent = [a for a, ws in dask_scheduler.workers.items() if t - ws.last_seen > ttl]
        for a in silent:
            await dask_scheduler.remove_worker(a, stimulus_id=f"ftd-silent-{t}", close=False)
        return list(dask_scheduler.workers)

    return drop_silent


def _watch(client: Any, cfg: ExecutionConfig, since: list[float]) -> set[str]:
    """One watchdog check: drop silent workers; fail if none is left for ``timeout`` s.

    Returns:
        The workers left.
    """
    t = float(cfg.timeout)
    try:
        left = client.run_on_scheduler(_drop_silent_fn(), WATCHDOG_FACTOR * t)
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
    return set(left)


def _first_done(wait: Callable[..., Any], futures: list[Any]) -> Any:
    """The first finished of ``futures`` within a poll interval, or ``None``."""
    try:
        return wait(futures, timeout=_POLL_S, return_when="FIRST_COMPLETED")
    except TimeoutError:
        return None


def _fetch(client: Any, cfg: ExecutionConfig, fut: Any, since: list[float]) -> Any:
    """The result of a finished chunk, watched like the chunks themselves.

    The result lives in the memory of the worker that computed it and is fetched through the
    scheduler; a worker stopped after finishing a chunk holds the fetch forever. Each try is
    bounded, and between tries the watchdog runs: once it drops the silent worker, the
    scheduler recomputes the chunk on another one and the fetch completes.
    """
    wait_s = max(_POLL_S, float(cfg.timeout))
    while True:
        try:
            return fut.result(timeout=wait_s)
        except TimeoutError:
            _watch(client, cfg, since)


def _lost_on_error(cfg: ExecutionConfig, call: Callable[..., Any], *args: Any) -> Any:
    """``call(*args)``, with a lost connection or worker (not a chunk's own error) one line."""
    from concurrent.futures import CancelledError

    from distributed import KilledWorker
    from distributed.client import FuturesCancelledError
    from distributed.comm import CommClosedError

    try:
        return call(*args)
    except (
        CommClosedError,
        KilledWorker,
        TimeoutError,
        CancelledError,
        FuturesCancelledError,
    ) as exc:
        where = cfg.scheduler or "the local cluster"
        raise InvalidArgumentError(
            f"the Dask run on {where!r} failed: {_one_line(exc)}; the finished chunks are "
            "kept if --checkpoint was given",
            where,
        ) from None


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
            ctx = _lost_on_error(cfg, _ship, client, job, cfg)
            yield Started(len(client.scheduler_info()["workers"]), time.perf_counter() - t0)
            pending = {
                client.submit(compute_chunk, job.chunk, ctx, job.seed, i, pure=False): i
                for i in todo
            }
            since = [time.monotonic()]
            checked = time.monotonic()
            retries = 0
            while pending:
                try:
                    finished = _lost_on_error(cfg, _first_done, wait, list(pending))
                except InvalidArgumentError:
                    if retries >= len(todo):
                        raise
                    retries += 1  # futures a dropped worker took with it: submit them again
                    ctx = _lost_on_error(cfg, _ship, client, job, cfg)
                    pending = {
                        client.submit(compute_chunk, job.chunk, ctx, job.seed, i, pure=False): i
                        for i in pending.values()
                    }
                    continue
                if time.monotonic() - checked >= _POLL_S:
                    _watch(client, cfg, since)
                    checked = time.monotonic()
                if finished is None:
                    continue
                for fut in finished.done:
                    i = pending.pop(fut)
                    part = _lost_on_error(cfg, _fetch, client, cfg, fut, since)
                    fut.release()
                    yield i, part
        finally:
            client.close(timeout=cfg.timeout)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=cfg.timeout)
