"""Beyond the reference: joint limits (docs/engine.md). Panda and xArm7 with and without their limits.

The reference lets every joint turn freely; a real arm cannot. For the two example-robot-data
arms, each with its URDF limits and with ``--ignore-limits``
(:func:`~fault_tolerant_design.engine.limits.without_limits`):

* ``ftd analyze`` on the position and the full task: ``K`` over random configurations within
  the limits (mean +- standard error, 99 % quantile) and the best ``K`` by gradient ascent;
* full task only (a 1-D null space): the best ``K`` over all self-motion manifolds at poses of
  random in-limit configurations, the same poses with and without limits (the manifold stack of
  :mod:`~fault_tolerant_design.analysis.selfmotion.search`; with limits the manifolds are cut into
  open arcs at the limits).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fault_tolerant_design.analysis.joint_space import analyze
from fault_tolerant_design.analysis.selfmotion.search import max_k_on_manifolds
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.search_seeds import seed_cloud
from fault_tolerant_design.analysis.selfmotion.task import as_task
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.engine.limits import without_limits
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.report.base import ReportContext, Section

__all__ = ["section_joint_limits"]

ROBOTS = ("panda", "xarm7")
TASKS = ("position", "full")


def _manifold_max(robot: RobotModel, poses: np.ndarray, cloud: int, effort: int, seed: int) -> Any:
    task = as_task(robot, "full")
    opt = SearchOptions(
        effort=effort,
        trace=TraceOptions(step=0.05, min_step=1e-3, max_steps=3000, tolerance=1e-9,
                           corrector_iterations=4),
    )  # fmt: skip
    c = seed_cloud(task, cloud, seed=seed)
    return max_k_on_manifolds(task, poses, cloud=c, options=opt)


def _mean_se(x: np.ndarray) -> tuple[float, float]:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return float("nan"), float("nan")
    se = float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else float("nan")
    return float(x.mean()), se


def section_joint_limits(ctx: ReportContext) -> Section:
    """Panda and xArm7, position and full task, with and without joint limits."""
    n = 2000 if ctx.quick else 20000
    P, cloud = (4, 2000) if ctx.quick else (40, 20000)
    efforts = (2,) if ctx.quick else (2, 4)  # effort 1 misses short arcs near the limits
    rows: list[str] = []
    data: dict[str, Any] = {"samples": n, "poses": P, "cloud": cloud, "efforts": list(efforts)}
    with ctx.steps(len(ROBOTS) * (2 * len(TASKS) + 2 * len(efforts)), "joint limits") as advance:
        for name in ROBOTS:
            limited = load_robot(name)
            arms = {"URDF limits": limited, "ignored": without_limits(limited)}
            for task in TASKS:
                for label, arm in arms.items():
                    seed = ctx.derive_seed("limits", name, task, label)
                    r = analyze(arm, samples=n, seed=seed, task=task, starts=4)
                    rows.append(
                        f"| {name} | {task} | {label} | {r.K_mean:.4f} +- {r.K_mean_stderr:.2g} "
                        f"| {r.K_quantiles['0.99']:.4f} | {r.K_best:.4f} |"
                    )
                    data[f"{name}/{task}/{label}"] = {
                        "seed": seed,
                        "K_mean": r.K_mean,
                        "K_mean_stderr": r.K_mean_stderr,
                        "K_q99": r.K_quantiles["0.99"],
                        "K_best": r.K_best,
                    }
                    advance(1)
            pose_seed = ctx.derive_seed("limits", name, "poses")
            poses = as_task(limited, "full").point(limited.random_angles(P, seed=pose_seed))
            for label, arm in arms.items():
                for e in efforts:
                    seed = ctx.derive_seed("limits", name, "cloud", label)
                    res = _manifold_max(arm, poses, cloud, e, seed)
                    m, se = _mean_se(res.K_max)
                    rows.append(
                        f"| {name} | full, max K over manifolds at {P} poses (effort {e}) "
                        f"| {label} | {m:.4f} +- {se:.2g} | - | {np.nanmax(res.K_max):.4f} |"
                    )
                    data[f"{name}/manifolds/{label}/effort{e}"] = {
                        "pose_seed": pose_seed,
                        "cloud_seed": seed,
                        "K_max": [float(v) for v in res.K_max],
                        "reachable": int(res.reachable.sum()),
                        "open_manifolds": float(res.open_manifolds.mean()),
                        "capped": float(res.capped.mean()),
                    }
                    advance(1)
    table = "\n".join(
        [
            "| arm | task | joint limits | mean K +- s.e. | K 99 % | best K |",
            "| --- | --- | --- | --- | --- | --- |",
            *rows,
        ]
    )
    return Section(
        key="joint_limits",
        title="Beyond the reference: joint limits (Panda, xArm7)",
        text=(
            f"`ftd analyze ARM --task T --samples {n}` with the URDF limits and with "
            "`--ignore-limits` (bounded joints turn freely; full-turn joints are free in both). "
            f"Manifold rows: the best K over all self-motion manifolds (full pose, 1-D null "
            f"space) at the same {P} poses of random in-limit configurations, cloud {cloud}; "
            "with limits the manifolds end at the limits (open arcs), so the best K can only "
            "drop. 'best K' of a manifold row is the largest over the poses.\n\n" + table
        ),
        data=data,
    )
