"""Design-family searches on the Monte Carlo workspace: the Chapter 6 beta family (Section 6.5).

* :func:`evaluate_design` -- the workspace estimate of one family member ``beta``;
* :func:`search_group8` -- the best group-8 arm (all twists ``+-90`` degrees): a coarse grid over
  ``beta_1`` and the eight branches, refinement of the best, a final estimate. Every arm uses
  the same seed (common random numbers).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Unpack

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.analysis.workspace.estimate import WorkspaceOptions, estimate_workspace
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult
from fault_tolerant_design.design.positioning import positioning_design
from fault_tolerant_design.design.robot_groups import group8_arms
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import finite_float, positive_count

__all__ = ["Group8Search", "evaluate_design", "search_group8"]


def evaluate_design(beta: ArrayLike, **kwargs: Unpack[WorkspaceOptions]) -> WorkspaceResult:
    """:func:`estimate_workspace` of the Chapter 6 family member ``beta``.

    Args:
        beta: ``(beta_1, ..., beta_4)`` [rad].
        **kwargs: The keyword arguments of
            :func:`~fault_tolerant_design.analysis.workspace.chunks.workspace_setup`.

    Returns:
        The estimate for the arm of :func:`~fault_tolerant_design.design.positioning.positioning_design`.

    Raises:
        InvalidArgumentError: On a bad ``beta`` or bad keyword arguments.
    """
    return estimate_workspace(positioning_design(beta).dh, **kwargs)


@dataclass(frozen=True)
class Group8Search:
    """The search for the best group-8 arm (all twists ``+-90`` degrees) over ``beta_1``.

    Attributes:
        beta_deg: The best arm's ``(beta_1, ..., beta_4)`` [deg].
        branch: Its ``(k_2, k_3, k_4)`` of eqs 84-86.
        result: Its final estimate (``n_points`` points).
        grid: Every coarse and refined evaluation: ``(beta_1 [deg], branch, W_K)``.
        seed: The seed (common random numbers: every arm uses it).
    """

    beta_deg: tuple[float, float, float, float]
    branch: tuple[int, int, int]
    result: WorkspaceResult
    grid: tuple[tuple[float, tuple[int, int, int], float], ...]
    seed: int


def search_group8(
    *,
    beta1_step_deg: float = 10.0,
    n_points_coarse: int = 600,
    n_points: int = 2000,
    n_cloud: int = 50_000,
    refine_top: int = 3,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> Group8Search:
    """Maximise ``W_K`` over group 8: ``beta_1`` in ``[0, 180)`` and the eight branches.

    A coarse grid (``beta_1_step_deg``) with ``n_points_coarse`` points per arm, then the
    ``refine_top`` best (``beta_1``, branch) pairs are re-searched along ``beta_1`` at a quarter
    of the step within one coarse step on either side, and the winner is evaluated with ``n_points`` points. Every evaluation uses the same seed
    (common random numbers), which makes the comparisons between arms less noisy.

    Args:
        beta1_step_deg: Coarse grid step [deg], in ``(0, 180]``.
        n_points_coarse: Points per arm in the search.
        n_points: Points of the final estimate.
        n_cloud: Cloud size per arm.
        refine_top: Arms refined after the coarse grid.
        seed: Random seed (``None``: the default seed).
        progress: Called with 1 after every evaluated arm.

    Returns:
        The search result.

    Raises:
        InvalidArgumentError: On a bad step, count or seed.
    """
    n_points_coarse = positive_count(n_points_coarse, "n_points_coarse")
    n_points = positive_count(n_points, "n_points")
    n_cloud = positive_count(n_cloud, "n_cloud")
    finite_float(beta1_step_deg, "beta1_step_deg", minimum=0.0, maximum=180.0, open_minimum=True)
    refine_top = positive_count(refine_top, "refine_top")
    seed_used = resolve_seed(seed)
    grid: list[tuple[float, tuple[int, int, int], float]] = []
    cache: dict[tuple[float, tuple[int, int, int]], float] = {}

    def run(b1: float, only: tuple[int, int, int] | None = None) -> None:
        b1 = round(b1 % 180.0, 9)
        for arm in group8_arms(math.radians(b1)):
            assert arm.branch is not None
            key = (b1, arm.branch)
            if only is not None and arm.branch != only:
                continue
            if key in cache:
                continue
            r = evaluate_design(arm.beta, n_points=n_points_coarse, n_cloud=n_cloud, seed=seed_used)
            w = -1.0 if math.isnan(r.W_K) else r.W_K
            cache[key] = w
            grid.append((b1, arm.branch, w))
            if progress is not None:
                progress(1)

    for b1 in np.arange(0.0, 180.0, beta1_step_deg):
        run(float(b1))
    top = sorted(cache.items(), key=lambda kv: -kv[1])[:refine_top]
    fine = beta1_step_deg / 4.0
    for (b1, branch), _w in top:
        for off in (-3, -2, -1, 1, 2, 3):
            run(b1 + off * fine, branch)
    (b1, branch), _ = max(cache.items(), key=lambda kv: kv[1])
    arm = next(a for a in group8_arms(math.radians(b1)) if a.branch == branch)
    final = evaluate_design(arm.beta, n_points=n_points, n_cloud=n_cloud, seed=seed_used)
    return Group8Search(arm.beta_deg, branch, final, tuple(grid), seed_used)
