"""Beyond the reference: pluggable local measures (docs/core.md). The Table 8 arm under K and under
relative manipulability.

The reference optimises ``K``; its Chapter 2 notes that any local measure defines an optimal
Jacobian the same way. For the globally optimal positioning arm of Section 6
(``positioning_table8``, beta = (30, 330, 0, 300) degrees) this section runs the workspace
estimate of Section 6.4 (:func:`~fault_tolerant_design.analysis.workspace.estimate.estimate_workspace`)
once per measure, on the same cloud and Monte Carlo points (the Table 8 section's seed and
sample sizes, so the ``K`` row is that section's estimate, computed once per run and the cloud
drawn once: :mod:`~fault_tolerant_design.report.shared`):

* ``k``: the best ``K`` over all self-motion manifolds ``>= 0.9 K_max`` (``K_max = 1/2``);
* ``relative-manipulability``: the best ``min_f prod sigma(^f J) / prod sigma(J)`` over all
  manifolds ``>= 0.9`` times its value at the design configuration.

Each estimate is repeated at twice the search effort on the same points. Not a published
number: there is nothing to compare with, so the section has no comparisons.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fault_tolerant_design.analysis.selfmotion.task import as_task
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult
from fault_tolerant_design.core.local_measures import LOCAL_MEASURES, local_measure
from fault_tolerant_design.report.base import ReportContext, Section
from fault_tolerant_design.report.shared import workspace_estimate

__all__ = ["ARM", "SETTINGS", "section_measures"]

#: The Table 8 arm's catalog name.
ARM = "positioning_table8"
#: Monte Carlo settings (quick, full): the Table 8 section's sample sizes
#: (``sections_workspace._ws_settings(main=True)``), and the efforts run.
SETTINGS: dict[bool, dict[str, Any]] = {
    True: {"n_points": 400, "n_cloud": 5000, "efforts": (1, 2)},
    False: {"n_points": 10000, "n_cloud": 100000, "efforts": (1, 2)},
}


def _row(name: str, design: float, runs: list[WorkspaceResult]) -> str:
    r = runs[0]
    others = ", ".join(f"{x.W_K_pct:.2f} +- {x.W_K_stderr_pct:.2f} ({x.effort}x)" for x in runs[1:])
    return (
        f"| {name} | {design:.6f} | {r.gamma:g} x {r.k_max:.6f} | "
        f"{r.W_K_pct:.2f} +- {r.W_K_stderr_pct:.2f} | {others or '-'} | "
        f"{r.V_r:.1f} +- {r.V_r_stderr:.1f} | {r.manifolds_per_point:.2f} | "
        f"{100 * r.capped_fraction:.1f} |"
    )


def _data(design: float, runs: list[WorkspaceResult]) -> dict[str, Any]:
    return {
        "design_value": design,
        "runs": [
            {
                "effort": r.effort,
                "W_pct": r.W_K_pct,
                "W_stderr_pct": r.W_K_stderr_pct,
                "V_r": r.V_r,
                "V_r_stderr": r.V_r_stderr,
                "R_max": r.R_max,
                "n_points": r.n_points,
                "n_reachable": r.n_reachable,
                "n_fault_tolerant": r.n_fault_tolerant,
                "manifolds_per_point": r.manifolds_per_point,
                "capped_fraction": r.capped_fraction,
                "gamma": r.gamma,
                "k_max": r.k_max,
                "measure": r.measure,
            }
            for r in runs
        ],
    }


def section_measures(ctx: ReportContext) -> Section:
    """The Table 8 arm: design value, fault-tolerant workspace and ``V_r`` under each measure."""
    st = SETTINGS[ctx.quick]
    seed = ctx.derive_seed("table8")  # the Table 8 section's cloud and points
    task = as_task(ARM, "position")
    dq = task.kinematics.robot.design_q  # type: ignore[attr-defined]
    J = task.jacobian(np.asarray(dq, dtype=np.float64)[None])
    rows: list[str] = []
    data: dict[str, Any] = {
        "robot": ARM,
        "seed": seed,
        "n_points": st["n_points"],
        "n_cloud": st["n_cloud"],
    }
    efforts = st["efforts"]
    with ctx.steps(len(LOCAL_MEASURES) * len(efforts) * st["n_points"], "measures") as advance:
        for name in LOCAL_MEASURES:
            design = float(local_measure(J, name)[0])
            runs = [
                workspace_estimate(
                    ctx,
                    ARM,
                    seed=seed,
                    n_points=st["n_points"],
                    n_cloud=st["n_cloud"],
                    effort=e,
                    measure=name,
                    progress=advance,
                )
                for e in efforts
            ]
            rows.append(_row(name, design, runs))
            data[name] = _data(design, runs)
    table = "\n".join(
        [
            "| measure | at the design point | threshold | W [%] +- s.e. | at more effort "
            "| V_r [m^3] +- s.e. | manifolds per point | capped [%] |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |",
            *rows,
        ]
    )
    return Section(
        key="measures",
        title="Beyond the reference: the Table 8 arm under K and relative manipulability",
        text=(
            f"`ftd workspace {ARM} --measure M --points {st['n_points']} --cloud "
            f"{st['n_cloud']} --seed {seed}` for M = k and relative-manipulability: the same "
            "cloud and points as the Table 8 section (the k row is its estimate). W is the "
            "share of the reachable workspace where the best value of the measure over all "
            "self-motion manifolds is >= 0.9 times the reference value: K_max = 1/2 for K, the "
            "value at the design configuration for relative manipulability "
            "(min_f prod sigma(^f J) / prod sigma(J)). With one locked joint and a 1-D null "
            "space the ratio after locking joint f is |n_f|, n the unit null vector, so it is at "
            "most 1/sqrt(n) = 1/2, attained only by an optimally fault-tolerant Jacobian: the "
            "Table 8 design point is a global maximum of both measures. V_r (eq 83) does not "
            "depend on the measure. 'at more effort': the same estimate with twice the seeds "
            "and confirmations per point. Not a published figure.\n\n" + table
        ),
        data=data,
    )
