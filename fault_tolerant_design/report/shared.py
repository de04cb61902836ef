"""Computations that more than one report section uses, computed once per run.

Each function names its computation by a key of everything it depends on (the arm, the derived
seed, every sample size and option) and goes through
:class:`~fault_tolerant_design.report.base.SharedResults` (``ctx.shared``): the first section to
ask computes, later ones reuse the value. The Table 8 section's workspace estimate is the
measures section's ``K`` row, and every estimate on the Table 8 arm (and on one Table 7 arm)
with the same seed and sample sizes draws its cloud once.

Section modules import this module and :mod:`~fault_tolerant_design.report.base` only.
"""

from __future__ import annotations

from collections.abc import Callable

from fault_tolerant_design.analysis.selfmotion.search_options import SearchMode
from fault_tolerant_design.analysis.selfmotion.task import TaskSource
from fault_tolerant_design.analysis.workspace.estimate import estimate_workspace
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult
from fault_tolerant_design.analysis.workspace.setup import WorkspaceCloud, workspace_cloud
from fault_tolerant_design.report.base import ReportContext

__all__ = ["workspace_estimate"]


def _cloud(
    ctx: ReportContext, label: str, robot: TaskSource, seed: int, n_cloud: int
) -> WorkspaceCloud:
    return ctx.shared.get(
        ("workspace-cloud", label, seed, n_cloud),
        lambda: workspace_cloud(robot, n_cloud=n_cloud, seed=seed),
    )


def workspace_estimate(
    ctx: ReportContext,
    robot: TaskSource,
    *,
    seed: int,
    n_points: int,
    n_cloud: int,
    label: str | None = None,
    effort: int = 1,
    measure: str = "k",
    search: SearchMode = "converged",
    progress: Callable[[int], None] | None = None,
) -> WorkspaceResult:
    """:func:`~fault_tolerant_design.analysis.workspace.estimate.estimate_workspace` of one arm,
    computed once per run; estimates with the same ``label``, ``seed`` and ``n_cloud`` share
    one cloud.

    Args:
        ctx: The report context (its ``shared`` results).
        robot: The arm (a catalog name, or a DH table with a ``label``).
        seed: The derived seed of the estimate (its cloud and points).
        n_points: Monte Carlo points.
        n_cloud: Cloud size.
        label: What names the arm in the key (default: ``robot``, a name).
        effort: Search effort multiplier.
        measure: The local measure (``"k"`` or ``"relative-manipulability"``).
        search: ``"converged"`` or ``"reference"``.
        progress: Called with the points finished (not called when the result is reused).

    Returns:
        The complete estimate.

    Raises:
        InvalidArgumentError: If ``robot`` is not a name and no ``label`` is given.
    """
    from fault_tolerant_design.errors import InvalidArgumentError

    if label is None:
        if not isinstance(robot, str):
            raise InvalidArgumentError("a shared estimate of an unnamed arm needs a label", robot)
        label = robot
    key = ("workspace", label, seed, n_points, n_cloud, effort, measure, search)

    def compute() -> WorkspaceResult:
        return estimate_workspace(
            robot, n_points=n_points, n_cloud=n_cloud, seed=seed, effort=effort,
            measure=measure,  # type: ignore[arg-type]
            search=search, cloud=_cloud(ctx, label, robot, seed, n_cloud), progress=progress,
        )  # fmt: skip

    if progress is not None and key in ctx.shared:
        progress(n_points)  # reused: the step is done
    return ctx.shared.get(key, compute)
