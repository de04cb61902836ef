"""Report sections of Chapter 7's global analysis: Tables 12, 15, 19, trajectories, Appendix F.

Each function takes a :class:`~fault_tolerant_design.report.runner.ReportContext` and returns a
:class:`~fault_tolerant_design.report.runner.Section`. Monte Carlo settings depend on
``ctx.quick`` (:data:`SETTINGS`); every volume carries its 95 % interval, the points, the
orientations per position and the seed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare

__all__ = [
    "SETTINGS",
    "section_appendix_f",
    "section_table_12",
    "section_table_15",
    "section_table_19",
    "section_trajectories",
]

#: Monte Carlo settings (quick, full). ``points``: Algorithm A samples (``None``: adaptive to
#: ``target_ci``); ``b_points`` x ``b_orient``: Algorithm B; ``t15_points``: Table 15 (``0``: R_max
#: only); ``t12_*``: Table 12 (Algorithm B); ``ds`` path step [m]; ``fig29_starts`` seeds.
SETTINGS: dict[bool, dict[str, Any]] = {
    True: {
        "points": 32,
        "b_points": 8,
        "b_orient": 4,
        "cloud": 10_000,
        "fiber": 8,
        "fiber_cloud": 20_000,
        "ds": 2.0,
        "t15_points": 0,
        "t12_points": 8,
        "t12_orient": 4,
        "fig29_starts": 8,
        "axes_span": 2.0,
        "chunk": 64,
    },
    False: {
        "points": None,
        "target_ci": 2.0,
        "b_points": 512,
        "b_orient": 16,
        "cloud": 200_000,
        "fiber": 128,
        "fiber_cloud": 1_000_000,
        "ds": 0.05,
        "t15_points": None,
        "t12_points": 256,
        "t12_orient": 64,
        "fig29_starts": 200,
        "axes_span": 3.0,
        "chunk": 256,
    },
}
_KEYS = ("V_r", "V_FT3d", "V_6d", "V_FT")
_ERRATA = {
    ("7r_eq98_min", "V_FT3d"): "Table 19, V_FT3d of the min robot of (98): the printed value "
    "counts only sampled orientations, a lower bound (docs/errata.md)",
}


def _run(
    ctx: ReportContext,
    robot: str,
    label: str,
    *,
    algorithm: str = "A",
    technique: str = "manifolds",
    k_threshold: float = 0.2,
    points: int | None = None,
    target_ci: float | None = None,
    orientations: int | None = None,
) -> Any:
    """A volume estimate, computed once per run (``ctx.shared``): the same ``label`` and options
    name the same estimate, whichever section asks (the seed derives from them)."""
    key = ("volumes", robot, label, algorithm, technique, k_threshold, points, target_ci,
           orientations)  # fmt: skip
    return ctx.shared.get(
        key,
        lambda: _compute(ctx, robot, label, algorithm, technique, k_threshold, points, target_ci,
                         orientations),
    )  # fmt: skip


def _compute(
    ctx: ReportContext,
    robot: str,
    label: str,
    algorithm: str,
    technique: str,
    k_threshold: float,
    points: int | None,
    target_ci: float | None,
    orientations: int | None,
) -> Any:
    """The volume estimate that :func:`_run` names."""
    from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
    from fault_tolerant_design.analysis.volumes.setup import prepare_volumes

    s = SETTINGS[ctx.quick]
    b = algorithm == "B"
    vc = prepare_volumes(
        robot,
        algorithm=algorithm,
        n_orientations=(orientations or s["b_orient"]) if b else 1,
        k_threshold=k_threshold,
        technique=technique,
        n_cloud=s["cloud"],
        fiber_starts=s["fiber"],
        fiber_cloud=s["fiber_cloud"],
        chunk_points=max(1, s["chunk"] // (orientations or s["b_orient"])) if b else s["chunk"],
        seed=ctx.derive_seed("volumes", label, robot, algorithm, technique, k_threshold),
    )
    if points is None and target_ci is None:
        points = s["b_points"] if b else (s["points"] or 4096)
    last = None
    with ctx.steps(points or 0, f"volumes {robot} {technique}") as advance:
        for res in iter_volumes(vc, points=points, target_ci=target_ci):
            advance(res.points - (last.points if last else 0))
            last = res
    return last


def _reach_comparison(robot: str, R_max: float, pub: Any) -> list[Comparison]:
    """The R_max row (none where the reference withholds R_max)."""
    if pub.get("R_max") is None:
        return []
    return [compare(f"{robot} R_max [m]", round(R_max, 2), pub["R_max"], 0.05, "printed to 0.1 m")]


def _volume_comparisons(robot: str, r: Any, pub: Any) -> list[Comparison]:
    out = _reach_comparison(robot, r.R_max, pub)
    for k in _KEYS:
        tol = max(r.ci95_pct[k], 3.0)
        out.append(
            compare(
                f"{robot} {k} [%]",
                round(r.pct[k], 1),
                pub.get(k),
                round(tol, 1),
                f"95 % interval +-{r.ci95_pct[k]:.1f} ({r.points} pts, seed {r.seed}) or 3 points",
                errata=_ERRATA.get((robot, k), ""),
            )
        )
    return out


def _data(r: Any) -> dict[str, Any]:
    d = r.to_dict()
    d.pop("timings", None)  # wall time and backend: not part of the result
    return d


def _table_19_run(ctx: ReportContext, robot: str) -> Any:
    """Algorithm A on one arm of Table 19; Table 15's row of the same arm is this estimate."""
    s = SETTINGS[ctx.quick]
    return _run(ctx, robot, "table19", points=s["points"], target_ci=s.get("target_ci"))


def _fig_34_run(ctx: ReportContext, robot: str) -> Any:
    """Algorithm B, manifolds, K >= 0.2 (Figures 34, 35); Appendix F's plots of the same arm
    with the same technique and threshold are this estimate."""
    return _run(ctx, robot, "fig34", algorithm="B")


def section_table_19(ctx: ReportContext) -> Section:
    """Table 19 (min robot of (98) vs modified arm) and Figures 26, 34, 35."""
    from fault_tolerant_design.report.figures_volumes import plot_convergence, plot_volume_cloud

    comps: list[Comparison] = []
    data: dict[str, Any] = {}
    for robot in ("7r_eq98_min", "modified_arm"):
        r = _table_19_run(ctx, robot)
        comps += _volume_comparisons(robot, r, P.TABLE_19[robot])
        data[robot] = _data(r)
        if robot == "7r_eq98_min":
            f26 = plot_convergence(r, ctx.figure_path("fig26_convergence.png"))
    rb = _fig_34_run(ctx, "7r_eq98_min")
    f34 = plot_volume_cloud(
        rb,
        ctx.figure_path("fig34_ft_volume.png"),
        "FT",
        "min robot of (98): K >= 0.2 orientation volume",
    )
    f35 = plot_volume_cloud(
        rb,
        ctx.figure_path("fig35_reach_volume.png"),
        "reach",
        "min robot of (98): reachable orientation volume",
    )
    data["fig34_35_algorithm_B"] = _data(rb)
    rel = [str(p.relative_to(ctx.out_dir)) for p in (f26, f34, f35)]
    return Section(
        key="table19",
        title="Table 19: min robot of (98) vs the modified anthropomorphic arm",
        comparisons=tuple(comps),
        figures=tuple(rel),
        data=data,
        text="Algorithm A (direct 6-D sampling), K of the full 6 x 7 Jacobian, threshold 0.2 "
        "(the reference's gamma K_max, gamma ~ 0.4 of K = 0.5196). Percentages of "
        "4/3 pi R_max^3 (x pi^2). See docs/volumes.md for the search and docs/errata.md.",
    )


def section_table_15(ctx: ReportContext) -> Section:
    """Table 15: the six arms (min / mid / max R_max of (98) and (99))."""
    s = SETTINGS[ctx.quick]
    comps: list[Comparison] = []
    data: dict[str, Any] = {}
    for robot, pub in P.TABLE_15.items():
        if robot in P.TABLE_19:  # the same arm and estimate as Table 19's row: computed once
            r = _table_19_run(ctx, robot)
            if s["t15_points"] == 0:  # quick: R_max only (the volumes need the full run)
                comps += _reach_comparison(robot, r.R_max, pub)
                data[robot] = {"R_max": r.R_max, "seed": r.seed}
            else:
                comps += _volume_comparisons(robot, r, pub)
                data[robot] = _data(r)
            continue
        if s["t15_points"] == 0:
            from fault_tolerant_design.analysis.volumes.setup import prepare_volumes

            vc = prepare_volumes(
                robot,
                n_cloud=s["cloud"],
                fiber_cloud=s["fiber_cloud"],
                seed=ctx.derive_seed("t15", robot),
            )
            comps += _reach_comparison(robot, vc.R_max, pub)
            data[robot] = {"R_max": vc.R_max, "seed": vc.seed}
            continue
        r = _run(ctx, robot, "table15", points=s["t15_points"], target_ci=s.get("target_ci"))
        comps += _volume_comparisons(robot, r, pub)
        data[robot] = _data(r)
    return Section(
        key="table15",
        title="Table 15: workspace volumes of six 7R arms",
        comparisons=tuple(comps),
        data=data,
        text="Algorithm A, K >= 0.2; withheld entries are reported without comparison. The min "
        "robot of (98) is Table 19's arm: its row is Table 19's estimate (computed once).",
    )


def section_table_12(ctx: ReportContext) -> Section:
    """Table 12: V_FT3d and V_FT6d of the robot of (98) for the three K maximisers."""
    s = SETTINGS[ctx.quick]
    comps: list[Comparison] = []
    data: dict[str, Any] = {}
    vals: dict[str, Any] = {}
    for tech, pub in P.TABLE_12.items():
        r = _run(
            ctx,
            "7r_eq98",
            "table12",
            algorithm="B",
            technique=tech,
            points=s["t12_points"],
            orientations=s["t12_orient"],
        )
        vals[tech] = r
        data[tech] = _data(r)
        for k in ("V_FT3d", "V_FT"):
            comps.append(
                compare(
                    f"{tech} {k} [{'m^3' if k == 'V_FT3d' else 'm^3 rad^3'}]",
                    round(r.volumes[k]),
                    pub[k],
                    round(max(r.ci95[k], 0.05 * pub[k])),
                    f"95 % interval ({r.points} pts, seed {r.seed}) or 5 %",
                    errata=(
                        "Table 12: V_FT3d of the local techniques depends on N_o (docs/errata.md)"
                        if tech != "manifolds"
                        else _ERRATA[("7r_eq98_min", "V_FT3d")]
                        if k == "V_FT3d"
                        else ""
                    ),
                )
            )
    for k in ("V_FT3d", "V_FT"):
        v = [vals[t].volumes[k] for t in ("manifolds", "gradient", "pseudoinverse")]
        order = "holds" if v[0] >= v[1] >= v[2] else "fails"
        comps.append(
            compare(
                f"ordering manifolds >= gradient >= pseudoinverse, {k}",
                order,
                "holds",
                None,
                "Table 12's ordering",
            )
        )
    return Section(
        key="table12",
        title="Table 12: K maximisation techniques (robot of (98))",
        comparisons=tuple(comps),
        data=data,
        text="Algorithm B, K >= 0.2; gradient and pseudoinverse start at the design "
        "configuration. V_FT3d counts a position when the technique finds K >= 0.2 at one of its "
        "N_o sampled orientations or on its position-only task, so for the local techniques it "
        "grows with N_o (the reference used N_o = 1000; see docs/volumes.md).",
    )


def section_trajectories(ctx: ReportContext) -> Section:
    """Figures 30, 31 (robot of (98), y axis) and 38 (modified arm, three axes)."""
    from fault_tolerant_design.analysis.volumes.trajectory import (
        manifold_switch,
        manifolds_along_axis,
        trace_trajectory,
    )
    from fault_tolerant_design.report import figures_volumes as F

    s = SETTINGS[ctx.quick]
    seed = ctx.derive_seed("trajectory")
    tr = trace_trajectory(
        "7r_eq98", axis="y", span=(-6.0, 8.0), ds=s["ds"], n_cloud=s["cloud"], seed=seed
    )
    sw = manifold_switch("7r_eq98", tr)
    figs = [
        F.plot_trajectory(tr, ctx.figure_path("fig30_trajectory_y.png")),
        F.plot_manifold_switch(tr, sw, ctx.figure_path("fig31_manifold_switch.png")),
    ]
    axes = [
        trace_trajectory(
            "modified_arm",
            axis=a,
            span=(-s["axes_span"], s["axes_span"]),
            ds=s["ds"],
            techniques=("manifolds",),
            n_cloud=s["cloud"],
            seed=seed,
        )
        for a in ("x", "y", "z")
    ]
    figs.append(F.plot_trajectory_axes(axes, ctx.figure_path("fig38_modified_axes.png")))
    traces = manifolds_along_axis(
        "7r_eq98", distance=4.0, starts=s["fig29_starts"], cloud_size=s["cloud"], seed=seed
    )
    figs.append(
        F.plot_manifold_sizes(
            traces,
            ctx.figure_path("fig29_manifolds_y4.png"),
            "robot of (98), design pose + 4 m along y",
        )
    )
    kmax = max(float(np.nanmax(a.K["manifolds"])) for a in axes)
    comps = [
        compare(
            "modified arm: max K along x, y, z = K at the design point (0.3672)",
            round(kmax, 4),
            P.MODIFIED_ARM_K,
            0.01,
            "Figure 38; search lower bound",
        )
    ]
    return Section(
        key="trajectories",
        title="K along straight paths (Figures 30, 31, 38)",
        comparisons=tuple(comps),
        figures=tuple(str(p.relative_to(ctx.out_dir)) for p in figs),
        data={
            "fig30": tr.to_dict(),
            "fig31": sw.__dict__,
            "seed": seed,
            "fig29_manifolds": len(traces),
        },
        text=f"Largest joint jump of the manifold technique: {sw.joint_displacement_rad:.2f} rad "
        f"between {sw.s_from:.2f} and {sw.s_to:.2f} m, tool {sw.tool_deviation_m:.2f} m off the "
        "line (the reference: 3.7 rad, 2.7 m between 1.50 and 1.55 m). Figure 29: "
        f"{len(traces)} distinct manifolds at the design pose + 4 m along y (the reference "
        "found five).",
    )


def section_appendix_f(ctx: ReportContext) -> Section:
    """Appendix F: four volume plots per arm (gradient K > 0.2, K > 0; manifolds K > 0.2, reach)."""
    from fault_tolerant_design.report.figures_volumes import plot_volume_cloud

    arms = ("7r_eq98_min",) if ctx.quick else (*P.TABLE_15, "modified_arm")
    figs = []
    last: Any = None
    for robot in arms:
        for tech, thr, which, tag in (
            ("gradient", 0.2, "FT", "grad_k02"),
            ("gradient", 0.0, "FT", "grad_k0"),
            ("manifolds", 0.2, "FT", "manif_k02"),
            ("manifolds", 0.2, "reach", "reach"),
        ):
            if which == "reach":
                r = last
            elif robot == "7r_eq98_min" and (tech, thr) == ("manifolds", 0.2):
                r = last = _fig_34_run(ctx, robot)  # Figure 34's estimate
            else:
                r = _run(ctx, robot, "appF", algorithm="B", technique=tech, k_threshold=thr)
                last = r
            thr_s = "K > 0" if thr == 0 else f"K >= {thr:g}"
            figs.append(
                plot_volume_cloud(
                    r,
                    ctx.figure_path(f"appF_{robot}_{tag}.png"),
                    which,
                    f"{robot}: {tech}, {thr_s}" if which == "FT" else f"{robot}: reachable",
                )
            )
    return Section(
        key="appendix_f",
        title="Appendix F: six-dimensional volume plots",
        figures=tuple(str(p.relative_to(ctx.out_dir)) for p in figs),
        text="Algorithm B positions coloured by orientation volume [% of pi^2].",
    )
