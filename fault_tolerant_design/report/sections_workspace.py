"""Report sections of the Monte Carlo fault-tolerant workspace: Table 7 (the beta family ranked by
``W_K``) and Table 8 with eqs 90-91 (the optimal positioning arm, its Jacobians, ``V_r`` and ``W_K``).

They use :func:`fault_tolerant_design.analysis.workspace.estimate.estimate_workspace` with seeds derived
from the report's seed and record the seed, the sample counts and the standard errors.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.search_options import SearchMode
from fault_tolerant_design.analysis.workspace.result import WorkspaceResult
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.core.jacobians import are_equivalent, named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
from fault_tolerant_design.design.positioning import family_jacobian, j_omega, positioning_design
from fault_tolerant_design.design.robot_groups import GroupArm, robot_groups
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import (
    Comparison,
    ReportContext,
    Section,
    compare,
    dh_comparisons,
)
from fault_tolerant_design.report.figures import draw_spatial_arms
from fault_tolerant_design.report.figures_positioning import (
    plot_workspace_sections,
)
from fault_tolerant_design.report.shared import workspace_estimate

__all__ = [
    "section_table_7",
    "section_table_8",
]


# --------------------------------------------------------------------------- Monte Carlo
def _ws_settings(ctx: ReportContext, *, main: bool) -> dict[str, int]:
    if ctx.quick:
        return {"n_points": 400 if main else 80, "n_cloud": 5000 if main else 2000}
    return {"n_points": 10000 if main else 1000, "n_cloud": 100000 if main else 20000}


def _workspace(
    ctx: ReportContext,
    robot: DHTable | str,
    seed: int,
    st: dict[str, int],
    advance: Callable[[int], None] | None = None,
    search: SearchMode = "converged",
    label: str | None = None,
) -> WorkspaceResult:
    """The estimate of ``robot`` (named by ``label`` if a DH table), computed once per run."""
    return workspace_estimate(
        ctx, robot, seed=seed, n_points=st["n_points"], n_cloud=st["n_cloud"], label=label,
        search=search, progress=advance,
    )  # fmt: skip


def _ws_data(r: WorkspaceResult) -> dict[str, Any]:
    return {
        "R_max": r.R_max,
        "V_r": r.V_r,
        "V_r_stderr": r.V_r_stderr,
        "W_K_pct": 100 * r.W_K,
        "W_K_stderr_pct": 100 * r.W_K_stderr,
        "n_points": r.n_points,
        "n_reachable": r.n_reachable,
        "n_fault_tolerant": r.n_fault_tolerant,
        "n_cloud": r.n_cloud,
        "n_starts": r.n_starts,
        "gamma": r.gamma,
        "k_max": r.k_max,
        "seed": r.seed,
    }


_WK_ERRATA = "W_K with a converged manifold search (docs/errata.md, Table 7)"


def _wk_compare(item: str, r: WorkspaceResult, pub: float) -> Comparison:
    se = 100 * r.W_K_stderr
    c = compare(
        item,
        round(100 * r.W_K, 4),
        pub,
        round(0.5 + 3 * se, 4),
        "W_K: half a unit of the printed integer % plus 3 Monte Carlo standard errors of ours",
    )
    return replace(c, errata=_WK_ERRATA) if c.holds is False and r.search == "converged" else c


def _reference_wk(
    ctx: ReportContext,
    item: str,
    robot: DHTable | str,
    seed: int,
    st: dict[str, int],
    pub: float,
    label: str | None = None,
) -> tuple[Comparison, dict[str, Any]]:
    """W_K by the reference's own search (five nearest cloud seeds per point, no polish) on
    the same cloud and points as the converged run: the procedure behind the printed value."""
    r = _workspace(ctx, robot, seed, st, search="reference", label=label)
    data = {"W_K_pct": 100 * r.W_K, "W_K_stderr_pct": 100 * r.W_K_stderr, "n_starts": r.n_starts}
    return _wk_compare(f"{item}, the reference's search", r, pub), data


def _family_dh(beta_deg: ArrayLike) -> DHTable:
    return positioning_design(np.radians(beta_deg)).dh


def _table_7_row(
    ctx: ReportContext, group: int, settings: dict[str, int]
) -> tuple[list[Comparison], dict[str, Any], DHTable]:
    """One row of Table 7: the printed beta's arm, its twists, W_K and max reach."""
    alpha_pub, beta_pub, wk_pub, reach_pub = P.TABLE_7[group]
    dh = _family_dh(beta_pub)
    seed = ctx.derive_seed("table7", group)
    arm = f"positioning beta={tuple(beta_pub)}"
    r = _workspace(ctx, dh, seed, settings, label=arm)
    item = f"group {group}: W_K [%]"
    ref_comp, ref_data = _reference_wk(ctx, item, dh, seed, settings, wk_pub, arm)
    alpha_deg = wrap_angle(np.degrees(dh.alpha), period=360.0, upper=True)
    alpha = tuple(round(float(x)) for x in alpha_deg)
    same_twists = tuple(abs(x) for x in alpha) == tuple(abs(x) for x in alpha_pub)
    comps = [
        Comparison(
            f"group {group}: |alpha| [deg]",
            str(tuple(abs(x) for x in alpha)),
            str(tuple(abs(x) for x in alpha_pub)),
            None,
            same_twists,
            "twist magnitudes exact (signs: see the text)",
        ),
        _wk_compare(f"group {group}: W_K [%]", r, wk_pub),
        ref_comp,
        compare(
            f"group {group}: max reach [m]",
            round(r.R_max, 4),
            reach_pub,
            0.05,
            "max reach: 0.05 m (the farthest cloud points driven to the boundary)",
        ),
    ]
    data = {"beta_deg": beta_pub, "alpha_deg": alpha, "dh": dh.to_dict(), **_ws_data(r)}
    data["reference_search"] = ref_data
    return comps, data, dh


def _table_7_ranking(
    ctx: ReportContext,
    group: int,
    arms: Sequence[GroupArm],
    settings: dict[str, int],
    advance: Callable[[int], None],
) -> tuple[list[dict[str, Any]], str]:
    """Every arm of one group ranked by W_K; returns the ranking and the report's table row."""
    ranked = []
    for arm in arms:
        seed = ctx.derive_seed("table7-rank", group, arm.beta_deg)
        label = f"positioning beta={tuple(arm.beta_deg)}"
        r = _workspace(ctx, _family_dh(arm.beta_deg), seed, settings, label=label)
        ranked.append((100 * r.W_K, 100 * r.W_K_stderr, arm.beta_deg, r.R_max, seed))
        advance(1)
    ranked.sort(key=lambda t: -t[0])
    best = ranked[0]
    pub_beta = P.TABLE_7[group][1]
    pub_entry = next((t for t in ranked if tuple(t[2]) == tuple(pub_beta)), None)
    row = (
        f"| {group} | {tuple(int(x) for x in best[2])} | {best[0]:.1f} +- {best[1]:.1f} | "
        f"{pub_beta} | "
        + ("" if pub_entry is None else f"{pub_entry[0]:.1f} +- {pub_entry[1]:.1f}")
        + " |"
    )
    data = [
        {"W_K_pct": w, "W_K_stderr_pct": s, "beta_deg": b, "R_max": rm, "seed": sd}
        for w, s, b, rm, sd in ranked
    ]
    return data, row


def _table_7_text(
    ctx: ReportContext, main: dict[str, int], rank: dict[str, int], rows: list[str]
) -> str:
    return (
        "W_K = share of the reachable workspace where the best K over all self-motion "
        "manifolds is >= 0.9 K_max (K_max = 1/2), by `ftd workspace` (Section 6.4): "
        f"{main['n_points']} Monte Carlo points and a cloud of {main['n_cloud']} configurations "
        "per Table 7 arm; seeds, counts and standard errors are in results.json. Each arm is "
        "also run with the reference's own search on the same points (`ftd workspace "
        "--search reference`: the five nearest cloud seeds per point, each manifold's best "
        "traced sample, no polish): that procedure gives the printed values, while the "
        "converged search finds manifolds it misses (docs/errata.md). The DH solver's "
        "default ('away') convention gives alpha_1 = +90 for group 6 where Table 7 prints -90 "
        "(the sign of x_1; docs/errata.md), so twist magnitudes are compared.\n\n"
        + (
            "The ranking of all 32 arms of groups 4-7 runs without --quick.\n\n"
            if ctx.quick
            else f"All arms of groups 4-7 ranked with {rank['n_points']} points each "
            "(Appendix D's values are not printed in the text):\n\n"
        )
        + "| group | best beta [deg] | its W_K [%] | Table 7 beta | its W_K [%] |\n"
        "| ---: | --- | ---: | --- | ---: |\n" + "\n".join(rows)
    )


def section_table_7(ctx: ReportContext) -> Section:
    """Table 7: the best arm of groups 4-7 (W_K, max reach) and Fig 21; all 32 arms ranked."""
    main = _ws_settings(ctx, main=True)
    rank = _ws_settings(ctx, main=False)
    comps: list[Comparison] = []
    data: dict[str, Any] = {"rows": {}, "ranking": {}, "settings": main, "ranking_settings": rank}
    dhs, labels, best_rows = [], [], []
    groups = {g.group: g for g in robot_groups() if g.group in (4, 5, 6, 7)}
    if ctx.quick:  # the ranking of all 32 arms runs with the default sample sizes only
        groups = {}
    n_rank = sum(len(g.arms) for g in groups.values())
    with ctx.steps(4 + n_rank, "Table 7: W_K of groups 4-7") as advance:
        for group in P.TABLE_7:
            row_comps, data["rows"][str(group)], dh = _table_7_row(ctx, group, main)
            comps += row_comps
            dhs.append(dh)
            labels.append(f"group {group}: beta = {P.TABLE_7[group][1]}")
            advance(1)
        for group, g in groups.items():
            data["ranking"][str(group)], row = _table_7_ranking(ctx, group, g.arms, rank, advance)
            best_rows.append(row)
    fig = draw_spatial_arms(
        dhs, labels, ctx.figure_path("fig21_table7_arms.png"), title="Fig 21: Table 7 arms"
    )
    return Section(
        key="table7",
        title="Table 7: best arms of robot groups 4-7 (and Fig 21)",
        comparisons=tuple(comps),
        text=_table_7_text(ctx, main, rank, best_rows),
        figures=(ctx.relative(fig),),
        data=data,
    )


# --------------------------------------------------------------------------- Table 8, eqs 90-91
def _table_8_jacobians(beta: NDArray[np.float64]) -> tuple[list[Comparison], DHTable, DHTable]:
    """Eqs (90)-(91) and Table 8's DH parameters, from J(beta) and from the printed eq (91)."""
    err90 = float(np.max(np.abs(j_omega(beta) - np.array(P.EQ_90_J_OMEGA))))
    J = family_jacobian(beta)
    J91 = named_jacobian("eq91")
    same = are_equivalent(J, J91)
    comps = [
        compare(
            "eq (90): max |J_omega(beta) - printed J_omega|",
            err90,
            0.0,
            1e-12,
            "exact symbolic entries (round-off 1e-12)",
        ),
        Comparison(
            "eq (91) is J(beta) in a rotated base frame (equal Gram matrices)",
            "yes" if same else "no",
            "yes",
            None,
            same,
            "Gram matrices equal to 1e-9",
        ),
        compare(
            "K of the positional rows of eq (91)",
            round(float(fault_tolerance_index(J91[:3])), 9),
            P.NAMED_JACOBIAN_K["eq46"]["K"],
            0.5e-4,
            "K: half a unit of the printed 4th decimal",
        ),
    ]
    dh = dh_from_jacobian(J).dh
    comps += dh_comparisons("Table 8 from J(beta)", dh, P.TABLE_8, exact_lengths=True)
    dh91 = dh_from_jacobian(J91).dh
    comps += dh_comparisons("Table 8 from eq (91)", dh91, P.TABLE_8, exact_lengths=True)
    return comps, dh, dh91


def _table_8_global(r: WorkspaceResult) -> list[Comparison]:
    """Section 6.5.5's global figures of the Table 8 arm: W_K, max reach, V_r."""
    g = P.TABLE_8_ARM_GLOBAL
    return [
        _wk_compare("W_K [%]", r, g["W_K_pct"]),
        compare(
            "max reach [m]",
            round(r.R_max, 4),
            g["R_max"],
            0.05,
            "max reach: half a unit of the printed 1st decimal",
        ),
        compare(
            "reachable volume V_r [m^3]",
            round(r.V_r, 3),
            g["V_r"],
            round(5.0 + 3 * r.V_r_stderr, 3),
            "V_r: half a unit of the printed 2 significant digits (5 m^3) plus 3 standard errors",
        ),
    ]


def section_table_8(ctx: ReportContext) -> Section:
    """Table 8 and eqs 90-91: the globally optimal positioning arm; Figs 22, 23."""
    comps, dh, dh91 = _table_8_jacobians(np.radians(P.TABLE_8["beta_deg"]))
    st = _ws_settings(ctx, main=True)
    seed = ctx.derive_seed("table8")
    with ctx.steps(st["n_points"], "Table 8 arm: V_r and W_K") as advance:
        r = _workspace(ctx, "positioning_table8", seed, st, advance)
    comps += _table_8_global(r)
    wk = P.TABLE_8_ARM_GLOBAL["W_K_pct"]
    ref_comp, ref_data = _reference_wk(ctx, "W_K [%]", "positioning_table8", seed, st, wk)
    comps.insert(len(comps) - 2, ref_comp)  # beside the converged W_K
    fig22 = draw_spatial_arms(
        [catalog_dh("positioning_table8")],
        ["Table 8 arm at its design pose"],
        ctx.figure_path("fig22_table8_arm.png"),
        title="Fig 22",
    )
    fig23 = plot_workspace_sections(
        r,
        ctx.figure_path("fig23_table8_workspace.png"),
        slab=0.12 if ctx.quick else 0.06,
        title="Fig 23: Table 8 arm",
    )
    return Section(
        key="table8",
        title="Table 8, eqs (90)-(91): the globally optimal positioning arm (and Figs 22-23)",
        comparisons=tuple(comps),
        text=(
            "beta = (30, 330, 0, 300) degrees: J_omega (eq 90), its DH parameters from J(beta) "
            "and from the printed eq (91) (`ftd dh eq91`), and the global figures of Section "
            f"6.5.5 by `ftd workspace positioning_table8` ({r.n_points} points, cloud "
            f"{r.n_cloud}, seed {r.seed}; W_K = {100 * r.W_K:.2f} +- {100 * r.W_K_stderr:.2f} %, "
            f"V_r = {r.V_r:.1f} +- {r.V_r_stderr:.1f} m^3). theta_4 is "
            "180 - atan(1/sqrt 2) = 144.74 degrees, printed as 145 (docs/errata.md)."
        ),
        figures=(ctx.relative(fig22), ctx.relative(fig23)),
        data={
            "dh_from_beta": dh.to_dict(),
            "dh_from_eq91": dh91.to_dict(),
            **_ws_data(r),
            "reference_search": ref_data,
        },
    )
