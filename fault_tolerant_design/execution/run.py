"""One chunked, seeded execution layer for every Monte Carlo job: in-process or on Dask.

A Monte Carlo job is split into ``n_chunks`` chunks. Chunk ``i`` is computed by a *pure* chunk
function of ``(context, i, rng)`` where ``rng`` is the generator of :func:`~fault_tolerant_design.execution.job.chunk_rng` -- the
``i``-th child of ``numpy.random.SeedSequence(seed)`` -- and returns a *partial result*: a dict of
NumPy arrays (saved without pickle in checkpoints). The caller combines the partials in chunk
order. Because a chunk depends on ``(seed, i)`` and the shared context only, the combined result
is bit-identical for any number of workers, any completion order and any interruption, as long
as the chunking itself (the job's parameters) does not change.

Backends (:class:`~fault_tolerant_design.execution.job.ExecutionConfig`):

- in-process (default): the chunks run one after the other in this process, no cluster;
- ``workers=N``: a ``distributed.LocalCluster`` of ``N`` single-threaded worker processes on
  127.0.0.1 (closed when the run ends);
- ``scheduler=ADDRESS``: a running Dask cluster (``dask scheduler`` / ``dask worker``).

On a cluster the context is shipped *by value* once to every worker (``Client.scatter`` with
``broadcast=True``), every worker runs the job's warm-up (compiling the numba kernels once) and
must run the same code version as the client. With a checkpoint directory every finished chunk
is written atomically with a checksum (:mod:`fault_tolerant_design.execution.checkpoint`); a
resumed run loads the valid chunks and computes only the missing or corrupt ones.

Progress is reported through a callback receiving :class:`~fault_tolerant_design.execution.job.ProgressUpdate` (chunks and units done,
the running estimate and its 95 % interval); this module never prints.

The job model (:class:`~fault_tolerant_design.execution.job.ChunkedJob`, ...) is in
:mod:`~fault_tolerant_design.execution.job`, the Dask backend in
:mod:`~fault_tolerant_design.execution.dask_backend`; this module runs a job on either.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import replace

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution.checkpoint import CheckpointStore, code_version
from fault_tolerant_design.execution.dask_backend import dask_chunks
from fault_tolerant_design.execution.job import (
    ChunkDone,
    ChunkedJob,
    ContextT,
    ExecutionConfig,
    ExecutionTimings,
    Partial,
    ProgressUpdate,
    Started,
    compute_chunk,
)

__all__ = ["iter_chunks", "iter_prefixes", "run_chunked"]


def _validate_job(job: ChunkedJob[ContextT]) -> None:
    if job.n_chunks < 1 or any(int(u) < 1 for u in job.units):
        raise InvalidArgumentError(
            f"a job needs at least one chunk of at least one unit; got units {job.units!r}",
            job.units,
        )


def iter_chunks(
    job: ChunkedJob[ContextT],
    config: ExecutionConfig | None = None,
    *,
    progress: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[ChunkDone]:
    """Run ``job`` and yield every chunk as it finishes (checkpointed chunks first).

    Closing the iterator early (or an exception, e.g. ``KeyboardInterrupt``) shuts any local
    cluster down; chunks already checkpointed stay on disk for ``resume``.

    Args:
        job: The job.
        config: Backend and checkpointing (default: in-process, no checkpoint).
        progress: Called after every chunk with a :class:`~fault_tolerant_design.execution.job.ProgressUpdate`.

    Yields:
        :class:`ChunkDone` per chunk, in completion order; each index exactly once.

    Raises:
        InvalidArgumentError: On a job without chunks, a checkpoint directory that already
            holds a run, a resume whose job, parameters or code version differ, a scheduler
            that cannot be reached, or cluster workers running other code.
        InputFileError: If the checkpoint directory cannot be written or read.
    """
    _validate_job(job)
    cfg = config or ExecutionConfig()
    t0 = time.perf_counter()
    store = _open_store(job, cfg)
    done: dict[int, Partial] = {}
    corrupt: tuple[int, ...] = ()
    if store is not None:
        loaded, corrupt = store.load_all(job.n_chunks)
        done.update(loaded)
    base = ExecutionTimings(
        backend=cfg.backend,
        n_workers=1,
        n_chunks=job.n_chunks,
        chunks_computed=0,
        chunks_loaded=len(done),
        chunks_corrupt=corrupt,
        seconds_startup=0.0,
        seconds_execution=0.0,
    )
    tracker = _Progress(job, progress)
    for i in sorted(done):
        tracker.add(i, done[i], from_checkpoint=True)
        yield ChunkDone(i, done[i], replace(base, seconds_execution=time.perf_counter() - t0))
    todo = [i for i in range(job.n_chunks) if i not in done]
    if not todo:
        return
    backend = dask_chunks if cfg.backend != "in-process" else _local_chunks
    computed = 0
    for item in backend(job, cfg, todo):
        if isinstance(item, Started):
            base = replace(base, n_workers=item.n_workers, seconds_startup=item.seconds)
            continue
        i, part = item
        if store is not None:
            store.save(i, part)
        computed += 1
        tracker.add(i, part, from_checkpoint=False)
        yield ChunkDone(
            i,
            part,
            replace(base, chunks_computed=computed, seconds_execution=time.perf_counter() - t0),
        )


def run_chunked(
    job: ChunkedJob[ContextT],
    config: ExecutionConfig | None = None,
    *,
    progress: Callable[[ProgressUpdate], None] | None = None,
) -> tuple[list[Partial], ExecutionTimings]:
    """Run ``job`` to completion; the partials in chunk order and the timings.

    Args:
        job: The job.
        config: See :func:`iter_chunks`.
        progress: See :func:`iter_chunks`.

    Returns:
        ``(partials, timings)`` with ``partials[i]`` the result of chunk ``i``.

    Raises:
        InvalidArgumentError: See :func:`iter_chunks`.
        InputFileError: See :func:`iter_chunks`.
    """
    # the last prefix is the whole job (_validate_job guarantees a chunk); keep only that one
    [(parts, last)] = deque(iter_prefixes(job, config, progress=progress), maxlen=1)
    return parts, last.timings


def iter_prefixes(
    job: ChunkedJob,
    config: ExecutionConfig | None = None,
    *,
    progress: Callable[[ProgressUpdate], None] | None = None,
) -> Iterator[tuple[list[Partial], ChunkDone]]:
    """Run ``job`` and yield the partials of chunks ``0 .. k`` in chunk order, for every ``k``.

    The ordered-prefix combine of every running estimate: a chunk that finishes beyond a gap is
    held back until the gap is filled, so whatever the caller computes from a prefix (and any
    stop it decides on) is the same on every backend and completion order.

    Args:
        job: The job.
        config: See :func:`iter_chunks`.
        progress: See :func:`iter_chunks`.

    Yields:
        ``(partials, event)`` each time the prefix grows by one chunk: ``partials[i]`` is the
        result of chunk ``i`` (a new list each time), ``event`` the chunk that completed it.

    Raises:
        InvalidArgumentError: See :func:`iter_chunks`.
        InputFileError: See :func:`iter_chunks`.
    """
    done: dict[int, Partial] = {}
    prefix: list[Partial] = []
    for ev in iter_chunks(job, config, progress=progress):
        done[ev.index] = ev.partial
        while len(prefix) in done:
            prefix.append(done[len(prefix)])
            yield list(prefix), ev


# --------------------------------------------------------------------------- internals


class _Progress:
    """Accumulates finished chunks for :class:`~fault_tolerant_design.execution.job.ProgressUpdate` events."""

    def __init__(self, job: ChunkedJob, callback: Callable[[ProgressUpdate], None] | None):
        self.job = job
        self.callback = callback
        self.parts: list[Partial] = []
        self.units = 0

    def add(self, index: int, part: Partial, *, from_checkpoint: bool) -> None:
        if self.callback is None:
            return
        self.parts.append(part)
        new = int(self.job.units[index])
        self.units += new
        est = None if self.job.estimate is None else self.job.estimate(self.parts)
        self.callback(
            ProgressUpdate(
                chunks_done=len(self.parts),
                n_chunks=self.job.n_chunks,
                units_done=self.units,
                units_total=int(sum(self.job.units)),
                units_new=new,
                estimate=est,
                from_checkpoint=from_checkpoint,
            )
        )


def _open_store(job: ChunkedJob[ContextT], cfg: ExecutionConfig) -> CheckpointStore | None:
    manifest = {
        "job": job.name,
        "seed": int(job.seed),
        "n_chunks": job.n_chunks,
        "units": [int(u) for u in job.units],
        "params": dict(job.params),
        "code_version": code_version(),
    }
    if cfg.resume is not None:
        return CheckpointStore.resume(cfg.resume, manifest)
    if cfg.checkpoint is not None:
        return CheckpointStore.create(cfg.checkpoint, manifest)
    return None


def _local_chunks(
    job: ChunkedJob[ContextT], cfg: ExecutionConfig, todo: list[int]
) -> Iterator[Started | tuple[int, Partial]]:
    yield Started(1, 0.0)
    for i in todo:
        yield i, compute_chunk(job.chunk, job.context, job.seed, i)
