"""workspace: the Monte Carlo reachable volume ``V_r`` and fault-tolerant fraction ``W_K`` (Chapter 6).

The seeded set-up (:mod:`.setup`: task, seed cloud, maximum reach), one chunk's work
(:mod:`.chunks`), the estimate from chunk partials (:mod:`.result`) and the run on the execution
layer (:mod:`.estimate`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.workspace import chunks, estimate, result, setup
from fault_tolerant_design.analysis.workspace.chunks import *  # noqa: F403
from fault_tolerant_design.analysis.workspace.estimate import *  # noqa: F403
from fault_tolerant_design.analysis.workspace.result import *  # noqa: F403
from fault_tolerant_design.analysis.workspace.setup import *  # noqa: F403

__all__ = [*chunks.__all__, *estimate.__all__, *result.__all__, *setup.__all__]
