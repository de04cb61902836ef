"""Report sections of the planar global analyses: Figs 7-11 (the 3R arms), Section 4.5 (the flat
region) and Table 4 with Figs 13-15 (the 4R arms).

Each function takes a :class:`~fault_tolerant_design.report.base.ReportContext` and returns a
:class:`~fault_tolerant_design.report.base.Section`; the published numbers come from
:mod:`fault_tolerant_design.report.published`. The global analyses use
:func:`fault_tolerant_design.analysis.planar.global_analysis.analyze_planar` on the catalog arms
(``planar3r_1..4``, ``planar4r_1..14``) through the kinematics engine. Tables 2 and 3 (the
designs themselves) are in :mod:`~fault_tolerant_design.report.sections_planar_designs`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.planar.curve import max_k_curve
from fault_tolerant_design.analysis.planar.global_analysis import (
    PlanarAnalysis,
    analyze_planar,
    load_planar_task,
)
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare
from fault_tolerant_design.report.figures import (
    draw_planar_configurations,
    plot_curves,
)
from fault_tolerant_design.report.plot_planar import plot_planar_analysis, plot_planar_comparison

__all__ = [
    "section_4_5",
    "section_planar3r_global",
    "section_table_4",
]


_ROUND = 8  # decimals kept for curve data in results.json


def _settings(ctx: ReportContext, dof: int = 4) -> dict[str, Any]:
    """Sample sizes of the planar global analyses (3R arms trace manifolds: fewer distances)."""
    if ctx.quick:
        return {"distances": 14 if dof == 3 else 24, "starts": 2, "cloud_size": 1000}
    return {"distances": 200, "starts": 8, "cloud_size": 10000}


def _curve_data(res: PlanarAnalysis) -> dict[str, Any]:
    d = res.to_dict()
    for key in ("distance", "K_max", "K_local", "sigma_after_failure"):
        d[key] = np.round(np.asarray(d[key], dtype=np.float64), _ROUND).tolist()
    return d


# --------------------------------------------------------------------------- Figs 7-11
def section_planar3r_global(ctx: ReportContext) -> Section:
    """Figs 7-11: max K versus distance for the four 3R arms."""
    st = _settings(ctx, dof=3)
    figs: list[str] = []
    data: dict[str, Any] = {"settings": st}
    rows = []
    labels = ["(L_l, L_l, L_s)", "(L_s, L_s, L_s)", "(L_s, L_l, L_s)", "(L_l, L_s, L_s)"]
    comps: list[Comparison] = []
    # analyze_planar reports 5 progress units per arm (as in `ftd planar-analysis`).
    with ctx.steps(4 * 5, "planar 3R max-K curves") as advance:
        for k in range(4):
            name = f"planar3r_{k + 1}"
            task, q, _ = load_planar_task(name)
            seed = ctx.derive_seed("planar3r", name)
            res = analyze_planar(task, q, seed=seed, progress=advance, **st)
            fig = plot_planar_analysis(
                res,
                ctx.figure_path(f"fig{7 + k:02d}_{name}_maxK.png"),
                title=f"Fig {7 + k}: {name} {labels[k]}, max K versus distance",
                show_sigma=(k == 2),
            )
            figs.append(str(fig.relative_to(ctx.out_dir)))
            if k == 2:
                fig11 = plot_planar_analysis(
                    res,
                    ctx.figure_path("fig11_planar3r_3_sigma.png"),
                    title="Fig 11: (L_s, L_l, L_s), sigma_2 of every failure at the max-K pose",
                    show_sigma=True,
                )
                figs.append(str(fig11.relative_to(ctx.out_dir)))
            comps.append(
                compare(
                    f"{name} {labels[k]}: K at the design point",
                    round(res.K_design, 9),
                    P.NAMED_JACOBIAN_K["eq32"]["K"],
                    0.5e-5,
                    "half a unit of the 5th decimal of sqrt(1/3)",
                )
            )
            peak = float(np.max(res.curve.K_max))
            rows.append(
                f"| {name} {labels[k]} | {res.reach:.4f} | {res.K_design:.5f} | {peak:.5f} | "
                f"{res.ft_workspace_pct:.2f} |"
            )
            data[name] = {"seed": seed, **_curve_data(res)}
    text = (
        "Best K over all configurations at each distance from the base (Section 4.4; "
        f"{st['distances']} distances, {st['starts']} starts per distance, a cloud of "
        f"{st['cloud_size']} configurations; `ftd planar-analysis planar3r_N`). The reference "
        "prints no numbers for these curves; the shapes to compare are: Fig 7's arm exceeds "
        "sqrt(1/3) near the design point, Fig 8's peaks at the design point, Fig 9 is flat in "
        "the middle (Section 4.5), Fig 10 dips near distance 1.\n\n"
        "| arm | reach [m] | K at design | max over distance | fault-tolerant area [%] |\n"
        "| --- | ---: | ---: | ---: | ---: |\n" + "\n".join(rows)
    )
    return Section(
        key="planar3r",
        title="Figs 7-11: max K versus distance for the planar 3R arms",
        comparisons=tuple(comps),
        text=text,
        figures=tuple(figs),
        data=data,
    )


# --------------------------------------------------------------------------- Section 4.5
_FLAT = float(np.sqrt(1 / 3))
_FLAT_LEVEL = _FLAT - 1e-7  # a distance is in the flat region if max sigma_2 >= sqrt(1/3) - 1e-7


@dataclass(frozen=True)
class _FlatScan:
    """The Section 4.5 scan: distances [m] and max sigma_2 (sorted by distance), the region's
    edges [m] and the spacing [m] of the refined grids around them."""

    distance: NDArray[np.float64]
    sigma_2_max: NDArray[np.float64]
    edges: list[float]
    spacing: list[float]


@dataclass(frozen=True)
class _FlatSettings:
    """Sample sizes of the Section 4.5 scan: coarse and refined grid points, ascent starts and
    cloud size of ``max_k_curve``, and its seed."""

    n_coarse: int
    n_fine: int
    starts: int
    cloud: int
    seed: int


def _flat_region_scan(ctx: ReportContext, st: _FlatSettings) -> _FlatScan:
    """Max sigma_2 with joint 3 locked on a coarse grid, refined around each edge of the region."""
    n_fine, starts, cloud, seed = st.n_fine, st.starts, st.cloud, st.seed
    with ctx.steps(3, "Section 4.5 flat region") as advance:
        task, _, _ = load_planar_task("planar3r_3")

        def curve(d: NDArray[np.float64]) -> NDArray[np.float64]:
            c = max_k_curve(task, d, only=[[3]], starts=starts, cloud_size=cloud, seed=seed)
            return np.asarray(c.K_max, dtype=np.float64)

        d = np.linspace(0.3, 2.6, st.n_coarse)
        K = curve(d)
        advance(1)
        inside = np.flatnonzero(K >= _FLAT_LEVEL)
        edges: list[float] = []
        spacing = []
        all_d, all_k = [d], [K]
        if inside.size:
            lo, hi = int(inside[0]), int(inside[-1])
            for a, b, side in ((max(lo - 1, 0), lo, "lo"), (hi, min(hi + 1, len(d) - 1), "hi")):
                fine = np.linspace(d[a], d[b], n_fine)
                k_fine = curve(fine)
                ok = fine[k_fine >= _FLAT_LEVEL]
                all_d.append(fine)
                all_k.append(k_fine)
                if ok.size:
                    edges.append(float(ok.min() if side == "lo" else ok.max()))
                else:
                    edges.append(float(d[b] if side == "lo" else d[a]))
                spacing.append(float(fine[1] - fine[0]))
                advance(1)
    dd = np.concatenate(all_d)
    kk = np.concatenate(all_k)
    order = np.argsort(dd)
    return _FlatScan(dd[order], kk[order], edges, spacing)


def _flat_region_comparisons(scan: _FlatScan) -> tuple[list[Comparison], bool]:
    """The flat value and edges against Section 4.5; whether max sigma_2 is less outside."""
    pub = P.SECTION_4_5_FLAT
    dd, kk, edges = scan.distance, scan.sigma_2_max, scan.edges
    in_region = kk[(dd >= edges[0]) & (dd <= edges[1])] if len(edges) == 2 else kk[:0]
    value = float(np.mean(in_region)) if in_region.size else float("nan")
    comps = [
        compare(
            "max sigma_2 (joint 3 locked) over the flat region",
            round(value, 9),
            pub["value"],
            0.5e-4,
            "half a unit of the printed 4th decimal",
        )
    ]
    if len(edges) == 2:
        tol = max(scan.spacing) + 0.5e-4
        for name, ours, ref in (("start", edges[0], pub["d_min"]), ("end", edges[1], pub["d_max"])):
            comps.append(
                compare(
                    f"flat region {name} [m]",
                    round(ours, 6),
                    ref,
                    round(tol, 6),
                    "the refined distance-grid spacing plus half a printed unit",
                )
            )
    outside = kk[(dd < edges[0]) | (dd > edges[1])] if len(edges) == 2 else kk
    return comps, bool(np.all(outside < _FLAT_LEVEL))


def section_4_5(ctx: ReportContext) -> Section:
    """Section 4.5: flat region of max sigma_2 with joint 3 locked on (L_s, L_l, L_s)."""
    n_coarse, n_fine = (24, 9) if ctx.quick else (80, 21)
    starts, cloud = (4, 2000) if ctx.quick else (8, 10000)
    seed = ctx.derive_seed("section-4.5")
    scan = _flat_region_scan(ctx, _FlatSettings(n_coarse, n_fine, starts, cloud, seed))
    comps, strictly_less = _flat_region_comparisons(scan)
    dd, kk, edges, flat = scan.distance, scan.sigma_2_max, scan.edges, _FLAT
    fig = plot_curves(
        [dd],
        [kk],
        ["max sigma_2, joint 3 locked"],
        ctx.figure_path("sec4_5_flat_region.png"),
        xlabel="distance from the base [m]",
        ylabel="max sigma_2",
        title="Section 4.5: (L_s, L_l, L_s), only joint 3 locked",
        hlines=[(flat, "sqrt(1/3)")],
    )
    return Section(
        key="section4_5",
        title="Section 4.5: the flat region of (L_s, L_l, L_s) with joint 3 locked",
        comparisons=tuple(comps),
        text=(
            "Maximum over all configurations of sigma_2 after locking joint 3 "
            "(`ftd planar-analysis planar3r_3 --only-failure 3`), on a grid of "
            f"{n_coarse} distances refined with {n_fine} points around each edge. A distance is "
            "in the flat region when the maximum is at least sqrt(1/3) - 1e-7. Strictly less "
            f"outside the region: {'yes' if strictly_less else 'no'}."
        ),
        figures=(str(fig.relative_to(ctx.out_dir)),),
        data={
            "seed": seed,
            "distance": np.round(dd, _ROUND),
            "sigma_2_max": np.round(kk, _ROUND),
            "edges": edges,
            "strictly_less_outside": strictly_less,
            "starts": starts,
            "cloud_size": cloud,
        },
    )


# --------------------------------------------------------------------------- Table 4, Figs 13-15
def _table_4_analyses(
    ctx: ReportContext, st: dict[str, Any]
) -> tuple[list[PlanarAnalysis], dict[str, Any]]:
    """Run ``analyze_planar`` on the 14 planar 4R arms; returns the results and their data."""
    results = []
    data: dict[str, Any] = {"settings": st, "robots": {}}
    with ctx.steps(14 * 5, "Table 4: planar 4R analyses") as advance:
        for k in range(1, 15):
            name = f"planar4r_{k}"
            task, q, _ = load_planar_task(name)
            seed = ctx.derive_seed("table4", name)
            res = analyze_planar(task, q, seed=seed, progress=advance, **st)
            results.append(res)
            data["robots"][str(k)] = {"seed": seed, **_curve_data(res)}
    return results, data


def _table_4_motion(k: int, jm: float | None, motion: float | str | None) -> Comparison:
    """Table 4's joint-motion column of robot ``k`` ("-" where the region is empty)."""
    item = f"robot {k}: joint motion [deg/m]"
    if motion == "-":
        ours = "-" if jm is None else round(jm, 3)
        return compare(item, ours, "-", None, "joint motion: '-' where the region is empty")
    tol = None if not isinstance(motion, float) else round(0.05 * motion, 4)
    c = compare(
        item,
        None if jm is None else round(jm, 3),
        motion,
        tol,
        "joint motion: 5 % (the max-K configuration to follow is not unique; least-motion rule)",
    )
    return replace(c, errata="Table 4 joint motion (docs/errata.md)") if c.holds is False else c


def _table_4_row(k: int, res: PlanarAnalysis) -> tuple[list[Comparison], str]:
    """The comparisons of robot ``k`` against Table 4 and its row of the report's table."""
    reach, ft, motion = P.TABLE_4[k - 1]
    jm = res.joint_motion_deg_per_m
    comps = [
        compare(
            f"robot {k}: reach [m]",
            round(res.reach, 6),
            reach,
            0.005,
            "reach: half a unit of the printed 2nd decimal",
            "Table 4 reach of robots 7 and 8 (docs/errata.md)" if k in (7, 8) else "",
        ),
        compare(
            f"robot {k}: fault-tolerant workspace [%]",
            round(res.ft_workspace_pct, 4),
            ft,
            1.0,
            "FT workspace: 1 point (distance-grid resolution and the K >= K_design tie "
            "rule; docs/errata.md)",
        ),
        _table_4_motion(k, jm, motion),
    ]
    piece = "" if res.ft_smaller_piece_pct is None else f"{res.ft_smaller_piece_pct:.2f}"
    sing = ", ".join(f"{s:.3f}" for s in res.algorithmic_singularities)
    before = res.ft_workspace_pct_before_singularity
    row = (
        f"| {k} | {res.reach:.2f} | {res.ft_workspace_pct:.2f} | {piece} | "
        f"{'-' if jm is None else f'{jm:.1f}'} | {sing} | "
        f"{'' if before is None else f'{before:.2f}'} |"
    )
    return comps, row


def _fig_14_configurations(res: PlanarAnalysis) -> list[NDArray[np.float64]]:
    """Three max-K configurations along the x axis: design distance, middle, FT boundary."""
    idx = np.flatnonzero(np.all(np.isfinite(res.path), axis=1))
    if idx.size == 0:
        return []
    dist = res.curve.distance[idx]
    i0 = idx[int(np.argmin(np.abs(dist - res.design_distance)))]
    i2 = idx[-1]
    i1 = idx[int(np.argmin(np.abs(dist - 0.5 * (res.curve.distance[i0] + dist[-1]))))]
    return [res.path[i0], res.path[i1], res.path[i2]]


def _table_4_figures(ctx: ReportContext, results: list[PlanarAnalysis]) -> list[Path]:
    """Figs 13 (robots 1, 14), 14 (robots 9-11 at max-K poses) and 15 (robots 3-5)."""
    f13 = plot_planar_comparison(
        [results[0], results[13]],
        ["robot 1", "robot 14"],
        ctx.figure_path("fig13_planar4r_1_14.png"),
        title="Fig 13: max K (two failures) versus distance, robots 1 and 14",
    )
    f14 = draw_planar_configurations(
        [catalog_dh(f"planar4r_{k}") for k in (9, 10, 11)],
        [_fig_14_configurations(results[k - 1]) for k in (9, 10, 11)],
        [f"robot {k}" for k in (9, 10, 11)],
        ctx.figure_path("fig14_planar4r_9_10_11_poses.png"),
        legend=["design distance", "middle", "boundary of the FT region"],
        title="Fig 14: max-K configurations along the x axis (least-motion path)",
    )
    r3, r4, r5 = results[2], results[3], results[4]
    lo = max(0.0, r4.design_distance - 0.6)
    f15 = plot_curves(
        [r3.curve.distance, r4.curve.distance, r5.curve.distance, r5.curve.distance],
        [r3.curve.K_max, r4.curve.K_max, r5.curve.K_max, r5.K_local],
        ["robot 3", "robot 4", "robot 5", "robot 5, followed without jumps"],
        ctx.figure_path("fig15_planar4r_3_4_5.png"),
        xlabel="distance from the base [m]",
        ylabel="K (two failures)",
        title="Fig 15: robots 3, 4, 5 near the design point",
        styles=["-", "-", "-", "--"],
        xlim=(lo, r4.design_distance + 1.2),
    )
    return [f13, f14, f15]


def section_table_4(ctx: ReportContext) -> Section:
    """Table 4: global properties of the 14 planar 4R arms; Figs 13, 14, 15."""
    st = _settings(ctx)
    results, data = _table_4_analyses(ctx, st)
    comps: list[Comparison] = []
    rows = []
    for k, res in enumerate(results, 1):
        row_comps, row = _table_4_row(k, res)
        comps += row_comps
        rows.append(row)
    figs = _table_4_figures(ctx, results)
    text = (
        "`ftd planar-analysis planar4r_N` for every row (two simultaneous failures; "
        f"{st['distances']} distances, {st['starts']} starts, a cloud of {st['cloud_size']}). "
        "Fault-tolerant workspace: share of the annulus area where max K >= K at the design "
        "point (relative tolerance 1e-6); joint motion: least-motion path of max-K "
        "configurations (docs/manifolds.md).\n\n"
        "| robot | reach [m] | FT workspace [%] | smaller piece [%] | joint motion [deg/m] | "
        "algorithmic singularities [m] | FT % before the first |\n"
        "| ---: | ---: | ---: | ---: | ---: | --- | ---: |\n" + "\n".join(rows)
    )
    return Section(
        key="table4",
        title="Table 4: global properties of the planar 4R arms (and Figs 13-15)",
        comparisons=tuple(comps),
        text=text,
        figures=tuple(str(f.relative_to(ctx.out_dir)) for f in figs),
        data=data,
    )
