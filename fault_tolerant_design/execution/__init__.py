"""execution: chunked, seeded jobs in-process or on Dask, with checkpoints and resume (no maths).

A Monte Carlo job is split into chunks; chunk ``i`` is a pure function of ``(context, i, rng)``
with ``rng`` the ``i``-th child of ``numpy.random.SeedSequence(seed)``, so the combined result is
bit-identical for any number of workers, completion order or interruption. The job model
(:mod:`.job`), the runner (:mod:`.run`), the Dask backend (:mod:`.dask_backend`) and chunk files
(:mod:`.checkpoint`). A leaf layer: any layer from core/ on may use it.
"""

from __future__ import annotations

from fault_tolerant_design.execution.checkpoint import (
    CheckpointStore,
    code_version,
)
from fault_tolerant_design.execution.dask_backend import (
    WORKER_TIMEOUT_S,
    dask_chunks,
)
from fault_tolerant_design.execution.job import (
    ChunkDone,
    ChunkedJob,
    ExecutionConfig,
    ExecutionTimings,
    Partial,
    ProgressUpdate,
    RunningEstimate,
    Started,
    chunk_rng,
    compute_chunk,
)
from fault_tolerant_design.execution.run import (
    iter_chunks,
    run_chunked,
)

__all__ = [
    "WORKER_TIMEOUT_S",
    "CheckpointStore",
    "ChunkDone",
    "ChunkedJob",
    "ExecutionConfig",
    "ExecutionTimings",
    "Partial",
    "ProgressUpdate",
    "RunningEstimate",
    "Started",
    "chunk_rng",
    "code_version",
    "compute_chunk",
    "dask_chunks",
    "iter_chunks",
    "run_chunked",
]
