"""The Dask backend of the execution layer: a local cluster or a running scheduler.

A ``distributed.LocalCluster`` of single-threaded worker processes on 127.0.0.1 (ports chosen
by the OS, closed when the run ends), or a ``Client`` of a running scheduler. The job's context
is scattered by value to every worker once, each worker runs the job's warm-up and reports its
code version (a worker running other code is refused), then every chunk is one task.
"""

from __future__ import annotations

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

__all__ = ["WORKER_TIMEOUT_S", "dask_chunks"]

#: Seconds to wait for a running cluster's first worker before giving up (connecting to the
#: scheduler itself uses Dask's ``distributed.comm.timeouts.connect``).
WORKER_TIMEOUT_S = 120.0


def _warm(warmup: Callable[[ContextT], None], context: ContextT) -> str:
    """Warm a worker up; returns its code version (checked against the client's)."""
    warmup(context)
    return code_version()


def _connect(cfg: ExecutionConfig) -> tuple[Any, Any]:
    """``(client, cluster or None)`` for the configured Dask backend."""
    from distributed import Client, LocalCluster

    if cfg.workers is not None:
        cluster = LocalCluster(
            n_workers=cfg.workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",  # any free port on host, never a fixed one
            silence_logs=logging.ERROR,
        )
        try:
            return Client(cluster), cluster
        except BaseException:
            cluster.close()
            raise
    try:
        client = Client(str(cfg.scheduler))
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidArgumentError(
            f"cannot reach the Dask scheduler at {cfg.scheduler!r}: {' '.join(str(exc).split())}",
            cfg.scheduler,
        ) from None
    try:
        client.wait_for_workers(1, timeout=WORKER_TIMEOUT_S)
    except (OSError, TimeoutError):
        client.close()
        raise InvalidArgumentError(
            f"the Dask scheduler at {cfg.scheduler!r} has no worker after {WORKER_TIMEOUT_S:g} s; "
            "start one with: dask worker ADDRESS",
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


def dask_chunks(
    job: ChunkedJob[ContextT], cfg: ExecutionConfig, todo: list[int]
) -> Iterator[Started | tuple[int, Partial]]:
    from distributed import as_completed

    t0 = time.perf_counter()
    client, cluster = _connect(cfg)
    try:
        ctx = _ship(client, job)
        yield Started(len(client.scheduler_info()["workers"]), time.perf_counter() - t0)
        futures = [
            client.submit(compute_chunk, job.chunk, ctx, job.seed, i, pure=False) for i in todo
        ]
        index = {f.key: i for f, i in zip(futures, todo, strict=True)}
        done = as_completed(futures)
        del futures  # as_completed holds them; each is released once its result is taken
        for fut in done:
            part = fut.result()
            i = index[fut.key]
            fut.release()
            yield i, part
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
