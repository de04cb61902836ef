"""One chunked, seeded execution layer for every Monte Carlo job: in-process or on Dask.

A Monte Carlo job is split into ``n_chunks`` chunks. Chunk ``i`` is computed by a *pure* chunk
function of ``(context, i, rng)`` where ``rng`` is the generator of :func:`chunk_rng` -- the
``i``-th child of ``numpy.random.SeedSequence(seed)`` -- and returns a *partial result*: a dict of
NumPy arrays (saved without pickle in checkpoints). The caller combines the partials in chunk
order. Because a chunk depends on ``(seed, i)`` and the shared context only, the combined result
is bit-identical for any number of workers, any completion order and any interruption, as long
as the chunking itself (the job's parameters) does not change.

Backends (:class:`ExecutionConfig`):

- in-process (default): the chunks run one after the other in this process, no cluster;
- ``workers=N``: a ``distributed.LocalCluster`` of ``N`` single-threaded worker processes on
  127.0.0.1 (closed when the run ends);
- ``scheduler=ADDRESS``: a running Dask cluster (``dask scheduler`` / ``dask worker``).

On a cluster the context is shipped *by value* once to every worker (``Client.scatter`` with
``broadcast=True``), every worker runs the job's warm-up (compiling the numba kernels once) and
must run the same code version as the client. With a checkpoint directory every finished chunk
is written atomically with a checksum (:mod:`fault_tolerant_design.analysis.checkpoint`); a
resumed run loads the valid chunks and computes only the missing or corrupt ones.

Progress is reported through a callback receiving :class:`ProgressUpdate` (chunks and units done,
the running estimate and its 95 % interval); this module never prints.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.checkpoint import CheckpointStore, code_version
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "ChunkDone",
    "ChunkedJob",
    "ExecutionConfig",
    "ExecutionTimings",
    "Partial",
    "ProgressUpdate",
    "RunningEstimate",
    "chunk_rng",
    "iter_chunks",
    "run_chunked",
]

#: A chunk's partial result: named NumPy arrays (summed or concatenated by the job's combine).
Partial = dict[str, NDArray[Any]]

#: Seconds to wait for a running cluster's first worker before giving up (connecting to the
#: scheduler itself uses Dask's ``distributed.comm.timeouts.connect``).
WORKER_TIMEOUT_S = 120.0


def chunk_rng(seed: int, index: int) -> np.random.Generator:
    """The random generator of chunk ``index``: child ``index`` of ``SeedSequence(seed)``.

    Identical to ``np.random.default_rng(np.random.SeedSequence(seed).spawn(index + 1)[index])``
    without spawning the ``index`` earlier children.

    Args:
        seed: The run's seed (non-negative integer).
        index: Chunk index (non-negative integer).

    Returns:
        A PCG64 generator.

    Raises:
        InvalidArgumentError: If ``seed`` or ``index`` is not a non-negative integer.
    """
    for name, v in (("seed", seed), ("chunk index", index)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise InvalidArgumentError(f"{name} must be a non-negative integer; got {v!r}", v)
    ss = np.random.SeedSequence(int(seed), spawn_key=(int(index),))
    return np.random.Generator(np.random.PCG64(ss))


@dataclass(frozen=True)
class RunningEstimate:
    """The running value of a job's headline figure, for progress display.

    Attributes:
        label: What is estimated (e.g. ``"W_K %"``).
        value: Current estimate (``nan`` if undefined yet).
        low: Lower end of its 95 % interval.
        high: Upper end of its 95 % interval.
    """

    label: str
    value: float
    low: float
    high: float


@dataclass(frozen=True)
class ProgressUpdate:
    """One progress event of a chunked run (after every finished or loaded chunk).

    Attributes:
        chunks_done: Chunks finished so far (loaded from a checkpoint included).
        n_chunks: Chunks in the job.
        units_done: Work units (e.g. Monte Carlo points) finished so far.
        units_total: Work units in the job.
        units_new: Units added by this event (for a progress bar's ``update``).
        estimate: The running estimate over the finished chunks, or ``None``.
        from_checkpoint: Whether this chunk was loaded from a checkpoint.
    """

    chunks_done: int
    n_chunks: int
    units_done: int
    units_total: int
    units_new: int
    estimate: RunningEstimate | None
    from_checkpoint: bool


@dataclass(frozen=True)
class ChunkedJob:
    """A Monte Carlo job as pure chunks plus the data they share.

    Attributes:
        name: Job name (e.g. ``"workspace"``); checkpoints of another job are refused.
        seed: The run's seed; chunk ``i`` draws from :func:`chunk_rng` ``(seed, i)``.
        units: Work units of each chunk ``(n_chunks,)`` (e.g. points per chunk).
        params: JSON-serialisable parameters the partial results depend on (recorded in a
            checkpoint; a resume with different values is refused, naming the differing key).
        context: Data every chunk reads (picklable; shipped by value to cluster workers).
        chunk: Module-level function ``chunk(context, index, rng) -> Partial``, pure.
        estimate: Optional ``estimate(partials) -> RunningEstimate`` over finished chunks
            (any order, any subset).
        warmup: Optional ``warmup(context)`` run once per cluster worker before the chunks
            (e.g. compile numba kernels).
    """

    name: str
    seed: int
    units: tuple[int, ...]
    params: Mapping[str, Any]
    context: Any = field(repr=False)
    chunk: Callable[[Any, int, np.random.Generator], Partial] = field(repr=False)
    estimate: Callable[[Sequence[Partial]], RunningEstimate] | None = field(
        default=None, repr=False
    )
    warmup: Callable[[Any], None] | None = field(default=None, repr=False)

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return len(self.units)


@dataclass(frozen=True)
class ExecutionConfig:
    """Where and how a chunked job runs.

    Attributes:
        workers: Start a local Dask cluster with this many worker processes (``None``: none).
        scheduler: Address of a running Dask scheduler (e.g. ``"tcp://127.0.0.1:8786"``).
        checkpoint: Directory to write a new checkpoint to (must not hold a run yet).
        resume: Directory of a checkpoint to continue (and keep writing to).

    Raises:
        InvalidArgumentError: If ``workers < 1``, or both ``workers`` and ``scheduler``, or both
            ``checkpoint`` and ``resume`` are given.
    """

    workers: int | None = None
    scheduler: str | None = None
    checkpoint: str | os.PathLike[str] | None = None
    resume: str | os.PathLike[str] | None = None

    def __post_init__(self) -> None:
        w = self.workers
        if w is not None and (isinstance(w, bool) or not isinstance(w, int) or w < 1):
            raise InvalidArgumentError(f"workers must be a positive integer; got {w!r}", w)
        if w is not None and self.scheduler is not None:
            raise InvalidArgumentError(
                "give either workers (a local cluster) or scheduler (a running one), not both",
                (w, self.scheduler),
            )
        if self.checkpoint is not None and self.resume is not None:
            raise InvalidArgumentError(
                "give either checkpoint (a new run) or resume (continue one), not both",
                (self.checkpoint, self.resume),
            )
        if self.scheduler is not None and not str(self.scheduler).strip():
            raise InvalidArgumentError("scheduler address is empty", self.scheduler)

    @property
    def backend(self) -> str:
        """``"in-process"``, ``"local-cluster"`` or ``"scheduler"``."""
        if self.workers is not None:
            return "local-cluster"
        if self.scheduler is not None:
            return "scheduler"
        return "in-process"


@dataclass(frozen=True)
class ExecutionTimings:
    """How a run went (goes under the ``timings`` key of JSON results).

    Attributes:
        backend: ``"in-process"``, ``"local-cluster"`` or ``"scheduler"``.
        n_workers: Worker processes used (1 in-process).
        n_chunks: Chunks in the job.
        chunks_computed: Chunks computed by this run.
        chunks_loaded: Chunks taken from a checkpoint.
        chunks_corrupt: Indices of checkpoint chunks that failed their checksum (recomputed).
        seconds_startup: Cluster start, connection, context shipping and warm-up [s].
        seconds_execution: Wall time of the execution so far, start-up included [s].
    """

    backend: str
    n_workers: int
    n_chunks: int
    chunks_computed: int
    chunks_loaded: int
    chunks_corrupt: tuple[int, ...]
    seconds_startup: float
    seconds_execution: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "backend": self.backend,
            "n_workers": self.n_workers,
            "n_chunks": self.n_chunks,
            "chunks_computed": self.chunks_computed,
            "chunks_loaded": self.chunks_loaded,
            "chunks_corrupt": list(self.chunks_corrupt),
            "seconds_startup": self.seconds_startup,
            "seconds_execution": self.seconds_execution,
        }


@dataclass(frozen=True)
class ChunkDone:
    """One finished chunk, as yielded by :func:`iter_chunks`.

    Attributes:
        index: Chunk index.
        partial: Its partial result.
        timings: The run's timings so far.
    """

    index: int
    partial: Partial = field(repr=False)
    timings: ExecutionTimings


def _compute_chunk(
    chunk: Callable[[Any, int, np.random.Generator], Partial],
    context: Any,
    seed: int,
    index: int,
) -> Partial:
    """Run one chunk with its own stream (the unit of work shipped to a Dask worker)."""
    out = chunk(context, index, chunk_rng(seed, index))
    return {str(k): np.asarray(v) for k, v in out.items()}


def _warm(warmup: Callable[[Any], None], context: Any) -> str:
    """Warm a worker up; returns its code version (checked against the client's)."""
    warmup(context)
    return code_version()


def _validate_job(job: ChunkedJob) -> None:
    if job.n_chunks < 1 or any(int(u) < 1 for u in job.units):
        raise InvalidArgumentError(
            f"a job needs at least one chunk of at least one unit; got units {job.units!r}",
            job.units,
        )


def iter_chunks(
    job: ChunkedJob,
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
        progress: Called after every chunk with a :class:`ProgressUpdate`.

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
    backend = _dask_chunks if cfg.backend != "in-process" else _local_chunks
    computed = 0
    for item in backend(job, cfg, todo):
        if isinstance(item, _Started):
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
    job: ChunkedJob,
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
    parts: dict[int, Partial] = {}
    last = None
    for ev in iter_chunks(job, config, progress=progress):
        parts[ev.index] = ev.partial
        last = ev.timings
    assert last is not None  # _validate_job guarantees a chunk
    return [parts[i] for i in range(job.n_chunks)], last


# --------------------------------------------------------------------------- internals


@dataclass(frozen=True)
class _Started:
    """Backend started: how many workers and how long it took [s]."""

    n_workers: int
    seconds: float


class _Progress:
    """Accumulates finished chunks for :class:`ProgressUpdate` events."""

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


def _open_store(job: ChunkedJob, cfg: ExecutionConfig) -> CheckpointStore | None:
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
    job: ChunkedJob, cfg: ExecutionConfig, todo: list[int]
) -> Iterator[_Started | tuple[int, Partial]]:
    yield _Started(1, 0.0)
    for i in todo:
        yield i, _compute_chunk(job.chunk, job.context, job.seed, i)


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


def _ship(client: Any, job: ChunkedJob) -> Any:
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


def _no_warmup(context: Any) -> None:
    """Default warm-up: nothing."""


def _dask_chunks(
    job: ChunkedJob, cfg: ExecutionConfig, todo: list[int]
) -> Iterator[_Started | tuple[int, Partial]]:
    from distributed import as_completed

    t0 = time.perf_counter()
    client, cluster = _connect(cfg)
    try:
        ctx = _ship(client, job)
        yield _Started(len(client.scheduler_info()["workers"]), time.perf_counter() - t0)
        futures = [
            client.submit(_compute_chunk, job.chunk, ctx, job.seed, i, pure=False) for i in todo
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
