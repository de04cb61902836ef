"""Report sections for the spatial arms: Tables 5-8, 11, 13, eqs 90-91, Figs 16, 17, 21-23, the
modified anthropomorphic arm and the PA-10.

Monte Carlo sections (Table 7, the Table 8 arm's ``V_r`` and ``W_K``) use
:func:`fault_tolerant_design.analysis.workspace.estimate_workspace` with seeds derived from the report's
seed and record the seed, the sample counts and the standard errors.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.joint_space import analyze
from fault_tolerant_design.analysis.workspace import estimate_workspace
from fault_tolerant_design.analysis.workspace_result import WorkspaceResult
from fault_tolerant_design.core.jacobians import are_equivalent, named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
from fault_tolerant_design.design.positioning import family_jacobian, j_omega, positioning_design
from fault_tolerant_design.design.robot_groups import GroupArm, robot_groups
from fault_tolerant_design.design.twist_constraints import parallel_beta_pairs
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare
from fault_tolerant_design.report.figures import draw_spatial_arms, plot_contour
from fault_tolerant_design.report.figures_positioning import (
    link_parameter_grid,
    plot_workspace_sections,
)

__all__ = [
    "section_figs_16_17",
    "section_modified_arm",
    "section_pa10",
    "section_table_5",
    "section_table_6",
    "section_table_7",
    "section_table_8",
    "section_table_11",
    "section_table_13",
]


def _rel(ctx: ReportContext, p: Path) -> str:
    return str(p.relative_to(ctx.out_dir))


def _wrap_deg(x: float) -> float:
    """Angle in (-180, 180] degrees."""
    y = (float(x) + 180.0) % 360.0 - 180.0
    return 180.0 if y == -180.0 else y


def _decimals(v: float) -> int:
    text = repr(float(v))
    return len(text.split(".")[1]) if "." in text and not text.endswith(".0") else 0


def _dh_comparisons(
    label: str,
    dh: DHTable,
    table: dict[str, Any],
    errata: dict[str, str] | None = None,
    *,
    exact_lengths: bool = False,
) -> list[Comparison]:
    """Entry-by-entry comparison of a DH table with a printed one (angles mod 360).

    ``exact_lengths``: the printed lengths are exact symbolic values (Table 8), compared to 1e-9.
    """
    errata = errata or {}
    out = []
    alpha = np.degrees(dh.alpha)
    theta = np.degrees(dh.theta)
    for i in range(dh.n):
        for key, ours_all, unit in (
            ("alpha", alpha, "deg"),
            ("a", dh.a, "m"),
            ("d", dh.d, "m"),
            ("theta", theta, "deg"),
        ):
            pub = float(table[key if unit == "m" else key + "_deg"][i])
            ours = float(ours_all[i])
            if unit == "deg":
                ours = pub + _wrap_deg(ours - pub)  # the representative nearest the printed one
                dec = 0
                basis = "angles: half a unit of the printed integer degree (mod 360)"
            elif exact_lengths:
                dec = 9
                basis = "lengths: exact symbolic values (sqrt 2, sqrt(3)/2, ...) to 1e-9"
            else:
                dec = max(2, _decimals(pub))
                basis = "lengths: half a unit of the last printed decimal"
            tol = 0.5 * 10.0**-dec if dec < 9 else 1e-9
            name = f"{key}_{i + 1}"
            out.append(
                compare(
                    f"{label}: {name} [{unit}]",
                    round(ours, 10),
                    pub,
                    tol,
                    basis,
                    errata.get(name, ""),
                )
            )
    return out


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
        figures=(_rel(ctx, f16), _rel(ctx, f17)),
        data={
            "beta1_deg": b1,
            "beta2_deg": b2,
            "alpha1_deg": np.round(alpha, 8),
            "a1": np.round(a1, 8),
        },
    )


# --------------------------------------------------------------------------- Monte Carlo
def _ws_settings(ctx: ReportContext, *, main: bool) -> dict[str, int]:
    if ctx.quick:
        return {"n_points": 400 if main else 80, "n_cloud": 5000 if main else 2000}
    return {"n_points": 10000 if main else 1000, "n_cloud": 100000 if main else 20000}


def _workspace(
    robot: RobotModel | DHTable | str,
    seed: int,
    st: dict[str, int],
    advance: Callable[[int], None] | None = None,
) -> WorkspaceResult:
    return estimate_workspace(robot, seed=seed, progress=advance, **st)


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


def _wk_compare(item: str, r: WorkspaceResult, pub: float) -> Comparison:
    se = 100 * r.W_K_stderr
    return compare(
        item,
        round(100 * r.W_K, 4),
        pub,
        round(0.5 + 3 * se, 4),
        "W_K: half a unit of the printed integer % plus 3 Monte Carlo standard errors of ours",
    )


def _family_dh(beta_deg: ArrayLike) -> DHTable:
    return positioning_design(np.radians(beta_deg)).dh


def _table_7_row(
    ctx: ReportContext, group: int, settings: dict[str, int]
) -> tuple[list[Comparison], dict[str, Any], DHTable]:
    """One row of Table 7: the printed beta's arm, its twists, W_K and max reach."""
    alpha_pub, beta_pub, wk_pub, reach_pub = P.TABLE_7[group]
    dh = _family_dh(beta_pub)
    r = _workspace(dh, ctx.derive_seed("table7", group), settings)
    alpha = tuple(round(_wrap_deg(x)) for x in np.degrees(dh.alpha))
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
        compare(
            f"group {group}: max reach [m]",
            round(r.R_max, 4),
            reach_pub,
            0.05,
            "max reach: 0.05 m (the farthest cloud points driven to the boundary)",
        ),
    ]
    data = {"beta_deg": beta_pub, "alpha_deg": alpha, "dh": dh.to_dict(), **_ws_data(r)}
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
        r = _workspace(_family_dh(arm.beta_deg), seed, settings)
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
        "per Table 7 arm; seeds, counts and standard errors are in results.json. The DH solver's "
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
        figures=(_rel(ctx, fig),),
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
    comps += _dh_comparisons("Table 8 from J(beta)", dh, P.TABLE_8, exact_lengths=True)
    dh91 = dh_from_jacobian(J91).dh
    comps += _dh_comparisons("Table 8 from eq (91)", dh91, P.TABLE_8, exact_lengths=True)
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
        r = _workspace("positioning_table8", seed, st, advance)
    comps += _table_8_global(r)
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
        figures=(_rel(ctx, fig22), _rel(ctx, fig23)),
        data={"dh_from_beta": dh.to_dict(), "dh_from_eq91": dh91.to_dict(), **_ws_data(r)},
    )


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
        comparisons=tuple(_dh_comparisons("Table 11", sol.dh, P.TABLE_11)),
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
        comparisons=tuple(_dh_comparisons("Table 13", sol.dh, P.TABLE_13, _TABLE_13_ERRATA)),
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
    comps = _dh_comparisons("Table 18", catalog_dh("modified_arm"), P.TABLE_18)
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
