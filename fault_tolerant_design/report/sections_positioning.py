"""Report sections for the positioning arms of Chapter 6: Tables 5 and 6 (the beta family's
twist constraints and DH parameters) and Figs 16, 17 (K over the family, the arms drawn).
"""

from __future__ import annotations

import numpy as np

from fault_tolerant_design.design.robot_groups import robot_groups
from fault_tolerant_design.design.twist_constraints import parallel_beta_pairs
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import (
    Comparison,
    ReportContext,
    Section,
    compare,
)
from fault_tolerant_design.report.figures import plot_contour
from fault_tolerant_design.report.figures_positioning import (
    link_parameter_grid,
)

__all__ = [
    "section_figs_16_17",
    "section_table_5",
    "section_table_6",
]


# --------------------------------------------------------------------------- Tables 5, 6
def section_table_5(ctx: ReportContext) -> Section:
    """Table 5: beta pairs making alpha_i = 0 or 180 degrees."""
    comps = []
    data = {}
    for (i, alpha), pub in P.TABLE_5.items():
        ours = parallel_beta_pairs(i, alpha)
        ours_r = sorted((round(a) % 360, round(b) % 360) for a, b in ours)
        pub_s = sorted(pub)
        holds = all(p in ours_r for p in pub_s)
        data[f"{i},{alpha}"] = ours
        comps.append(
            Comparison(
                f"i = {i}, alpha_{i} = {alpha}: (beta_{i}, beta_{i + 1}) [deg]",
                ", ".join(f"({a}, {b})" for a, b in ours_r),
                ", ".join(f"({a}, {b})" for a, b in pub_s),
                None,
                holds,
                "every printed pair is among ours (for i = 1 the table lists one of the two "
                "mirror-image pairs)",
            )
        )
    return Section(
        key="table5",
        title="Table 5: beta pairs for parallel consecutive axes",
        comparisons=tuple(comps),
        text="`positioning.parallel_beta_pairs`: both unit normals of the plane of v_i, v_{i+1}.",
        data=data,
    )


def section_table_6(ctx: ReportContext) -> Section:
    """Table 6: sizes of the eight robot groups."""
    comps = []
    data = {}
    for g in robot_groups():
        pub = P.TABLE_6_SIZES[g.group]
        comps.append(
            compare(
                f"group {g.group} {g.axes_text}: size",
                "infinite" if g.size is None else g.size,
                "infinite" if pub is None else pub,
                0 if pub is not None and g.size is not None else None,
                "exact count (group 8: a one-parameter family in beta_1)",
            )
        )
        data[str(g.group)] = {
            "axes": g.axes_text,
            "size": g.size,
            "arms": [a.to_dict() for a in g.arms],
        }
    return Section(
        key="table6",
        title="Table 6: robot groups of the positioning family",
        comparisons=tuple(comps),
        text="`ftd positioning-groups`: every combination of alpha_1..alpha_3 in "
        "{+-90, 0, 180} degrees, mirror images identified.",
        data=data,
    )


# --------------------------------------------------------------------------- Figs 16, 17
def section_figs_16_17(ctx: ReportContext) -> Section:
    """Figs 16, 17: alpha_1 and a_1 over (beta_1, beta_2)."""
    step = 15.0 if ctx.quick else 5.0
    with ctx.steps(1, "Figs 16-17: DH over (beta_1, beta_2)") as advance:
        b1, b2, alpha, a1 = link_parameter_grid(step)
        advance(1)
    f16 = plot_contour(
        b1,
        b2,
        alpha,
        ctx.figure_path("fig16_alpha1_beta.png"),
        xlabel="beta_1 [deg]",
        ylabel="beta_2 [deg]",
        zlabel="alpha_1 [deg]",
        title="Fig 16: link twist alpha_1 over (beta_1, beta_2)",
    )
    f17 = plot_contour(
        b1,
        b2,
        a1,
        ctx.figure_path("fig17_a1_beta.png"),
        xlabel="beta_1 [deg]",
        ylabel="beta_2 [deg]",
        zlabel="a_1 [m]",
        title="Fig 17: link length a_1 over (beta_1, beta_2)",
    )
    return Section(
        key="figs16_17",
        title="Figs 16-17: alpha_1 and a_1 of the positioning family over (beta_1, beta_2)",
        text=f"`positioning_figures.link_parameter_grid` on a {step:g}-degree grid (DH solver, "
        "'positive' convention so alpha_1 is in [0, 180]); the reference prints no values.",
        figures=(ctx.relative(f16), ctx.relative(f17)),
        data={
            "beta1_deg": b1,
            "beta2_deg": b2,
            "alpha1_deg": np.round(alpha, 8),
            "a1": np.round(a1, 8),
        },
    )
