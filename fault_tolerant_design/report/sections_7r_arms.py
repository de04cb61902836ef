"""Report sections for the 7R arms of Chapter 7: Tables 11 and 13 (DH parameters of the arms from
eq 98), the modified anthropomorphic arm (eq 125) and the PA-10.
"""

from __future__ import annotations

import numpy as np

from fault_tolerant_design.analysis.joint_space import analyze
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import (
    ReportContext,
    Section,
    compare,
    dh_comparisons,
)

__all__ = [
    "section_modified_arm",
    "section_pa10",
    "section_table_11",
    "section_table_13",
]


# --------------------------------------------------------------------------- Tables 11, 13
_TABLE_13_ERRATA = {
    "alpha_3": "Table 13 alpha_3 (docs/errata.md)",
    "a_4": "Table 13 a_4 (docs/errata.md)",
    "d_6": "Table 13 d_6 (docs/errata.md)",
    "d_7": "Table 13 d_7 (docs/errata.md)",
}


def section_table_11(ctx: ReportContext) -> Section:
    """Table 11: DH parameters of the robot from eq (98)."""
    sol = dh_from_jacobian(named_jacobian("eq98"))
    return Section(
        key="table11",
        title="Table 11: DH parameters of the robot from eq (98)",
        comparisons=tuple(dh_comparisons("Table 11", sol.dh, P.TABLE_11)),
        text="`ftd dh eq98` (away convention; the printed 4-decimal Jacobian projected onto the "
        f"nearest exact revolute one, residual {sol.residual:.2g}).",
        data={"dh": sol.dh.to_dict(), "residual": sol.residual},
    )


def section_table_13(ctx: ReportContext) -> Section:
    """Table 13: the min robot from eq (98), columns 1,2,5,7,4,3,6."""
    cols = P.TABLE_13["columns"]
    sol = dh_from_jacobian(named_jacobian("eq98"), columns=[int(c) for c in cols])
    return Section(
        key="table13",
        title="Table 13: DH parameters of the min robot from eq (98)",
        comparisons=tuple(dh_comparisons("Table 13", sol.dh, P.TABLE_13, _TABLE_13_ERRATA)),
        text="`ftd dh eq98 --columns 1,2,5,7,4,3,6`. Four entries differ from the rounded value "
        "by one unit of the last printed digit (alpha_3, a_4, d_6, d_7); the reference's table "
        "was presumably computed from a more precise (98) (docs/errata.md, "
        "docs/errata.md).",
        data={"dh": sol.dh.to_dict(), "residual": sol.residual, "columns": [int(c) for c in cols]},
    )


# --------------------------------------------------------------------------- Chapter 7 arms
def section_modified_arm(ctx: ReportContext) -> Section:
    """The modified anthropomorphic arm: K at eq (125) versus the printed 0.3672."""
    from scipy.optimize import minimize

    robot = load_robot("modified_arm")
    kin = Kinematics(robot, task="full")
    q0 = np.asarray(robot.design_q, dtype=np.float64)
    K0 = float(kin.fault_tolerance(q0[None])[0])
    comps = dh_comparisons("Table 18", catalog_dh("modified_arm"), P.TABLE_18)
    comps.append(
        compare(
            "K at eq (125) (integer-degree angles)",
            round(K0, 6),
            P.MODIFIED_ARM_K,
            0.5e-4,
            "K: half a unit of the printed 4th decimal",
            "Table 18 / eq 125 K (docs/errata.md)",
        )
    )
    half = np.radians(0.5)

    def neg_k(x: np.ndarray) -> float:
        return -float(kin.fault_tolerance(x[None])[0])

    opt = minimize(
        neg_k,
        q0,
        method="Powell",
        bounds=list(zip(q0 - half, q0 + half, strict=True)),
        options={"xtol": 1e-6, "ftol": 1e-10, "maxfev": 1000 if ctx.quick else 6000},
    )
    K_box = -float(opt.fun)
    shift = np.degrees(opt.x - q0)
    return Section(
        key="modified_arm",
        title="Modified anthropomorphic arm (Table 18, eq 125)",
        comparisons=tuple(comps),
        text=(
            "K (one failure, full 6-D task) of the catalog arm `modified_arm` at the printed "
            f"design angles of eq (125): {K0:.4f}. The printed 0.3672 belongs to the unrounded "
            "optimum: the best K with every angle within half a degree of eq (125) "
            f"(Powell search) is {K_box:.4f}, at offsets "
            f"({', '.join(f'{s:+.2f}' for s in shift)}) degrees, so rounding the angles to "
            "integer degrees explains the difference."
        ),
        data={
            "K_eq125": K0,
            "K_best_within_half_degree": K_box,
            "offset_deg": shift,
            "design_q_rad": q0,
        },
    )


def section_pa10(ctx: ReportContext) -> Section:
    """The PA-10: K = 0 everywhere, the elbow (joint 4) critical."""
    n = 1000 if ctx.quick else 10000
    seed = ctx.derive_seed("pa10")
    with ctx.steps(n, "PA-10: K over random configurations") as advance:
        res = analyze("pa10", samples=n, seed=seed, task="full", progress=advance)
    pub = P.PA10
    always = sorted({j for fs in res.rank_deficient_failures for j in fs})
    comps = [
        compare(
            f"max K over {n} random configurations",
            float(res.K_quantiles["1.0"]),
            pub["K"],
            1e-12,
            "K = 0: round-off 1e-12",
        ),
        compare(
            "K at the Fig 36 pose",
            None if res.K_design is None else float(res.K_design),
            pub["K"],
            1e-12,
            "K = 0: round-off 1e-12",
        ),
        compare(
            "joints whose loss is rank-deficient at every sample",
            ", ".join(str(j) for j in always),
            str(pub["critical_joint"]),
            None,
            "exact",
        ),
    ]
    counts = {str(k): int(v) for k, v in res.critical_joint_counts.items()}
    return Section(
        key="pa10",
        title="PA-10 (Table 16): structurally fault intolerant",
        comparisons=tuple(comps),
        text=(
            f"`ftd analyze pa10 --samples {n}` (full 6-D task, seed {seed}). Reason: "
            f"{res.reason or '-'} Critical-joint counts: "
            + ", ".join(f"{k}: {v}" for k, v in counts.items())
            + "."
        ),
        data={
            "samples": n,
            "seed": seed,
            "K_quantiles": res.K_quantiles,
            "K_design": res.K_design,
            "zero_everywhere": res.zero_everywhere,
            "reason": res.reason,
            "rank_deficient_failures": res.rank_deficient_failures,
            "critical_joint_counts": counts,
            "max_sigma_after_failure": res.max_sigma_after_failure,
        },
    )
