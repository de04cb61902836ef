"""execution: chunked, seeded jobs in-process or on Dask, with checkpoints and resume (no maths).

A Monte Carlo job is split into chunks; chunk ``i`` is a pure function of ``(context, i, rng)``
with ``rng`` the ``i``-th child of ``numpy.random.SeedSequence(seed)``, so the combined result is
bit-identical for any number of workers, completion order or interruption. The job model
(:mod:`.job`), the runner (:mod:`.run`), the Dask backend (:mod:`.dask_backend`) and chunk files
(:mod:`.checkpoint`). A leaf layer: any layer from core/ on may use it.
"""

from __future__ import annotations

from fault_tolerant_design.execution import checkpoint, dask_backend, job, run
from fault_tolerant_design.execution.checkpoint import *  # noqa: F403
from fault_tolerant_design.execution.dask_backend import *  # noqa: F403
from fault_tolerant_design.execution.job import *  # noqa: F403
from fault_tolerant_design.execution.run import *  # noqa: F403

__all__ = [*checkpoint.__all__, *dask_backend.__all__, *job.__all__, *run.__all__]
