"""workspace: the Monte Carlo reachable volume ``V_r`` and fault-tolerant fraction ``W_K`` (Chapter 6).

The seeded set-up (:mod:`.setup`: task, seed cloud, maximum reach), one chunk's work
(:mod:`.chunks`), the estimate from chunk partials (:mod:`.result`) and the run on the execution
layer (:mod:`.estimate`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.workspace.chunks import (
    WorkspaceChunk,
    WorkspaceSetup,
    combine_chunks,
    evaluate_chunk,
    evaluate_points,
    workspace_setup,
)
from fault_tolerant_design.analysis.workspace.estimate import (
    effort_check,
    estimate_workspace,
    iter_workspace,
    workspace_job,
)
from fault_tolerant_design.analysis.workspace.result import (
    WorkspaceResult,
)
from fault_tolerant_design.analysis.workspace.setup import (
    WorkspaceCloud,
    ball_points,
    max_reach,
    uniform_ball,
    workspace_cloud,
    workspace_task,
)

__all__ = [
    "WorkspaceChunk",
    "WorkspaceCloud",
    "WorkspaceResult",
    "WorkspaceSetup",
    "ball_points",
    "combine_chunks",
    "effort_check",
    "estimate_workspace",
    "evaluate_chunk",
    "evaluate_points",
    "iter_workspace",
    "max_reach",
    "uniform_ball",
    "workspace_cloud",
    "workspace_job",
    "workspace_setup",
    "workspace_task",
]
