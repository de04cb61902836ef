"""The chunked Monte Carlo job model: seeded chunk streams, jobs, configs, progress, timings.

See :mod:`fault_tolerant_design.execution` for how jobs run.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import integer

__all__ = [
    "DEFAULT_TIMEOUT_S",
    "SCHEDULER_SCHEMES",
    "ChunkDone",
    "ChunkedJob",
    "ContextT",
    "ExecutionConfig",
    "ExecutionTimings",
    "Partial",
    "ProgressUpdate",
    "RunningEstimate",
    "Started",
    "arrays_sha256",
    "chunk_rng",
    "compute_chunk",
]

#: A chunk's partial result: named NumPy arrays (summed or concatenated by the job's combine).
Partial = dict[str, NDArray[Any]]
#: The type of a job's shared context (what its chunks read).
ContextT = TypeVar("ContextT")


def arrays_sha256(*arrays: NDArray[Any]) -> str:
    """SHA-256 (hex) of the arrays' bytes in C order, one after the other: the fingerprint of a
    job's data that its parameters record (a resume with other data is refused)."""
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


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
    index = integer(index, "chunk index", minimum=0)
    ss = np.random.SeedSequence(resolve_seed(seed), spawn_key=(index,))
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
class ChunkedJob(Generic[ContextT]):
    """A Monte Carlo job as pure chunks plus the data they share (``ContextT``: their type).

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
    context: ContextT = field(repr=False)
    chunk: Callable[[ContextT, int, np.random.Generator], Partial] = field(repr=False)
    estimate: Callable[[Sequence[Partial]], RunningEstimate] | None = field(
        default=None, repr=False
    )
    warmup: Callable[[ContextT], None] | None = field(default=None, repr=False)

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return len(self.units)


#: Default Dask timeout [s]: connecting to a scheduler, waiting for its first worker.
DEFAULT_TIMEOUT_S = 4.0
#: Scheduler address schemes the Dask backend supports (besides a plain ``HOST:PORT``).
SCHEDULER_SCHEMES = ("tcp", "inproc")


def _check_scheduler(address: object) -> None:
    if not isinstance(address, str) or not address.strip():
        raise InvalidArgumentError(
            f"scheduler address is empty or not a string; got {address!r}", address
        )
    scheme, sep, rest = address.strip().partition("://")
    valid = "tcp://HOST:PORT, HOST:PORT or inproc://ADDRESS"
    if sep and scheme.lower() not in SCHEDULER_SCHEMES:
        raise InvalidArgumentError(
            f"scheduler address {address!r}: scheme {scheme + '://'!r} is not supported; "
            f"use {valid}",
            address,
        )
    if sep and not rest.strip():
        raise InvalidArgumentError(
            f"scheduler address {address!r} names no host; use {valid}", address
        )


def _check_dir(value: object, what: str) -> None:
    if value is None:
        return
    if not isinstance(value, (str, os.PathLike)) or not str(os.fspath(value)).strip():
        raise InvalidArgumentError(
            f"{what} directory is an empty path or not a path; got {value!r}; give a directory",
            value,
        )


@dataclass(frozen=True)
class ExecutionConfig:
    """Where and how a chunked job runs.

    Attributes:
        workers: Start a local Dask cluster with this many worker processes (``None``: none).
        scheduler: Address of a running Dask scheduler: ``"tcp://HOST:PORT"``, ``"HOST:PORT"``
            or ``"inproc://..."`` (other schemes, e.g. ``tls://``, are refused by name).
        checkpoint: Directory to write a new checkpoint to (must not hold a run yet).
        resume: Directory of a checkpoint to continue (and keep writing to).
        timeout: Dask timeout [s] (default :data:`DEFAULT_TIMEOUT_S`): for connecting to the
            scheduler and for a first worker; a worker silent (no heartbeat) for 6 x
            ``timeout`` is dropped and its chunks resubmitted to the others.

    Raises:
        InvalidArgumentError: If ``workers < 1``, or both ``workers`` and ``scheduler``, or both
            ``checkpoint`` and ``resume`` are given, a directory is empty, the scheduler's
            scheme is not supported, or ``timeout`` is not a positive finite number.
    """

    workers: int | None = None
    scheduler: str | None = None
    checkpoint: str | os.PathLike[str] | None = None
    resume: str | os.PathLike[str] | None = None
    timeout: float = DEFAULT_TIMEOUT_S

    def __post_init__(self) -> None:
        t = self.timeout
        if (
            isinstance(t, bool)
            or not isinstance(t, (int, float))
            or not np.isfinite(t)
            or not 0 < t <= 86400
        ):
            raise InvalidArgumentError(
                f"timeout must be a number of seconds in (0, 86400]; got {t!r}", t
            )
        _check_dir(self.checkpoint, "checkpoint")
        _check_dir(self.resume, "resume")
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
        if self.scheduler is not None:
            _check_scheduler(self.scheduler)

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


def compute_chunk(
    chunk: Callable[[ContextT, int, np.random.Generator], Partial],
    context: ContextT,
    seed: int,
    index: int,
) -> Partial:
    """Run chunk ``index`` of a job on its own stream (the unit of work shipped to a worker)."""
    out = chunk(context, index, chunk_rng(seed, index))
    return {str(k): np.asarray(v) for k, v in out.items()}


@dataclass(frozen=True)
class Started:
    """A backend's first event: how many workers it has and how long starting took.

    Attributes:
        n_workers: Worker processes (1 in-process).
        seconds: Start-up time [s].
    """

    n_workers: int
    seconds: float
