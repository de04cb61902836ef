"""Report sections of the 7R design route (docs/design7r.md): synthesis and the equivalence study
(Section 7.2, 8.2, 6 x 8), all column orders (Section 7.4.1, Figure 32, Tables 13-15's R_max) and the
anthropomorphic sizing (Section 7.4.2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare

__all__ = ["section_anthropomorphic", "section_column_orders", "section_synthesis"]

_HALF4 = 0.5e-4
_BASIS4 = "half a unit of the printed 4th decimal"


def _study(ctx: ReportContext, joints: int, approach: str, starts: int) -> Any:
    from fault_tolerant_design.design.equivalence import synthesis_study

    with ctx.steps(starts, f"synthesis 6x{joints} {approach}") as advance:
        return synthesis_study(
            joints=joints,
            approach=approach,  # type: ignore[arg-type]
            starts=starts,
            seed=ctx.derive_seed("synthesis", joints, approach),
            progress=advance,
        )


def _synthesis_comparisons(s1: Any, s2: Any) -> list[Comparison]:
    p1, p2 = P.SYNTHESIS_7R["isotropy"], P.SYNTHESIS_7R["max-k"]
    e1, e2 = "eq (98) K (docs/errata.md)", "eq (99) f-sigma_6 (docs/errata.md)"
    b1, b2 = s1.best, s2.best
    return [
        compare("approach 1: K", round(b1.K, 6), p1["K"], _HALF4, _BASIS4, e1),
        compare(
            "approach 1: sigma_1", round(float(b1.sigma[0]), 6), p1["sigma_1"], _HALF4, _BASIS4
        ),
        compare(
            "approach 1: sigma_6", round(float(b1.sigma[-1]), 6), p1["sigma_6"], _HALF4, _BASIS4
        ),
        compare(
            "approach 2: f-sigma_6 (all f)",
            round(float(np.mean(b2.sigma_after_failure)), 6),
            p2["f_sigma_6"],
            _HALF4,
            _BASIS4,
            e2,
        ),
        compare(
            "approach 2: sigma_1", round(float(b2.sigma[0]), 6), p2["sigma_1"], _HALF4, _BASIS4
        ),
        compare(
            "approach 2: sigma_6", round(float(b2.sigma[-1]), 6), p2["sigma_6"], 1e-4, "1e-4", e2
        ),
        compare(
            "eq 6 bound for 6 x 7", round(s1.bound, 6), P.SYNTHESIS_7R["bound"], _HALF4, _BASIS4
        ),
    ]


def _eight_r(ctx: ReportContext, s8: Any) -> dict[str, Any]:
    """The best 6 x 8 optimum through DH, URDF and the joint-space analysis, beside 7r_eq98_min."""
    from fault_tolerant_design.analysis.joint_space import analyze
    from fault_tolerant_design.design.catalog import write_design
    from fault_tolerant_design.design.reach import max_reach
    from fault_tolerant_design.design.reference_designs import order_design
    from fault_tolerant_design.engine.loading import load_robot

    J = s8.best.jacobian
    des = order_design("8r_isotropy", "synthesized 6x8", J, tuple(range(1, 9)), 0.0, "issue 13")
    R = float(max_reach([des.dh]).R_max[0])
    des = order_design("8r_isotropy", "synthesized 6x8", J, tuple(range(1, 9)), R, "issue 13, 6x8")
    d = ctx.out_dir / "urdf_8r"
    d.mkdir(parents=True, exist_ok=True)
    paths = write_design(des, d)
    n = 1000 if ctx.quick else 10000
    seed = ctx.derive_seed("8r", "analyze")
    a8 = analyze(load_robot(str(paths[0])), samples=n, seed=seed, task="full")
    a7 = analyze("7r_eq98_min", samples=n, seed=seed, task="full")
    return {
        "urdf": str(paths[0].relative_to(ctx.out_dir)),
        "dh": des.dh.to_dict(),
        "R_max": R,
        "analyze_8r": a8.to_dict(),
        "analyze_7r_eq98_min": a7.to_dict(),
    }


def section_synthesis(ctx: ReportContext) -> Section:
    """Section 7.2 / 8.2: both approaches from random starts, families, 6 x 8."""
    st7 = 2 if ctx.quick else 8
    st8 = 1 if ctx.quick else 4
    s1 = _study(ctx, 7, "isotropy", st7)
    s2 = _study(ctx, 7, "max-k", st7)
    s81 = _study(ctx, 8, "isotropy", st8)
    s82 = _study(ctx, 8, "max-k", st8)
    comps = _synthesis_comparisons(s1, s2)
    eight = _eight_r(ctx, s81)
    lines = []
    for s in (s1, s2, s81, s82):
        Ks = [o.K for o in s.optima]
        sig = np.array([o.sigma for o in s.optima])
        line = (
            f"* 6 x {s.joints}, {s.approach}: {s.starts} starts (seed {s.seed}); K in "
            f"[{min(Ks):.6f}, {max(Ks):.6f}], sigma in [{sig.min():.4f}, {sig.max():.4f}] "
            f"(eq 6 bound {s.bound:.4f}); {len(s.clusters)} famil"
            f"{'y' if len(s.clusters) == 1 else 'ies'} J2 = Q J1 S "
            f"({', '.join(str(len(c.members)) for c in s.clusters)} members)."
        )
        if s.printed is not None:
            pc = s.printed
            line += (
                f" Best vs printed {pc.name} after the best Q, S: Frobenius distance "
                f"{pc.distance:.2e}, largest entry {pc.max_entry_error:.2e} (S = "
                f"{','.join(map(str, pc.columns))}); K {pc.K_best:.6f} vs the printed matrix's "
                f"{pc.K_printed:.6f} ({'higher' if pc.beats else 'not higher'})."
            )
        lines.append(line)
    a8, a7 = eight["analyze_8r"], eight["analyze_7r_eq98_min"]
    text = (
        "`ftd synthesize --rows 6 --joints N --approach isotropy|max-k`: SLSQP (approach 1) and "
        "trust-constr (approach 2, started from the approach-1 optimum of the same start) with "
        "analytic gradients.\n\n"
        + "\n".join(lines)
        + "\n\n6 x 8: isotropic revolute Jacobians exist (objective ~1e-16), so K reaches the eq 6 "
        "bound sqrt(2/3); every start lands on a different Gram matrix (a continuous family, as "
        f"Section 8.2 expects). The best one as an arm (`{eight['urdf']}`): R_max "
        f"{eight['R_max']:.3f} m; over {a8['samples']} random configurations mean K "
        f"{a8['K_mean']:.4f} +- {a8['K_mean_stderr']:.4f} (7r_eq98_min: {a7['K_mean']:.4f} +- "
        f"{a7['K_mean_stderr']:.4f}), K at the design point {a8['K_design']:.4f} (7R: "
        f"{a7['K_design']:.4f}), best K {a8['K_best']:.4f} (7R: {a7['K_best']:.4f})."
    )
    data = {
        s.approach + f"_6x{s.joints}": {
            "seed": s.seed,
            "best": s.best.to_dict(),
            "clusters": [c.to_dict() for c in s.clusters],
            "printed": None if s.printed is None else s.printed.to_dict(),
            "K": [o.K for o in s.optima],
        }
        for s in (s1, s2, s81, s82)
    }
    data["8r_arm"] = eight
    return Section(
        key="synthesis",
        title="Synthesis of optimal 6 x 7 and 6 x 8 revolute Jacobians (Sections 7.2, 8.2)",
        comparisons=tuple(comps),
        text=text,
        data=data,
    )


def _dh_markdown(dh: Any) -> str:
    rows = ["| i | alpha [deg] | a [m] | d [m] | theta [deg] |", "|---:|---:|---:|---:|---:|"]
    for i in range(dh.n):
        rows.append(
            f"| {i + 1} | {np.degrees(dh.alpha[i]):.0f} | {dh.a[i]:.2f} | {dh.d[i]:.3f} | "
            f"{np.degrees(dh.theta[i]):.0f} |"
        )
    return "\n".join(rows)


def _table13(dh: Any) -> list[Comparison]:
    t = P.TABLE_13
    basis = "one unit of the last printed digit (four entries differ by one unit; docs/errata.md)"
    comps = []
    for key, unit, tol in (
        ("alpha", "deg", 1.0),
        ("theta", "deg", 1.0),
        ("a", "m", 0.01),
        ("d", "m", 0.01),
    ):
        ours = getattr(dh, key)
        if unit == "deg":
            diff = wrap_angle(np.degrees(ours) - np.array(t[key + "_deg"]), period=360.0)
        else:
            diff = ours - np.array(t[key])
        item = f"Table 13 from the sweep: max abs({key} - printed) [{unit}]"
        ours_max = round(float(np.max(np.abs(diff))), 3 if unit == "deg" else 4)
        comps.append(compare(item, ours_max, 0.0, tol, basis))
    return comps


def _order_comparisons(jac: str, s: Any) -> tuple[list[Comparison], str]:
    """Comparisons and one text line for the sweep of one Jacobian."""
    comps: list[Comparison] = []
    pub = P.COLUMN_ORDERS_7R[jac]
    ident = s.index_of(tuple(range(1, 8)))
    comps.append(
        compare(f"{jac}: designs", len(s.R_max), P.COLUMN_ORDERS_7R["designs"], 0, "exact")
    )
    tied_min = [tuple(int(c) for c in s.orders[i]) for i in s.ties["min"]]
    ours_min = (
        pub["min"] if pub["min"] in tied_min else tuple(int(c) for c in s.orders[s.min_index])
    )
    comps.append(
        compare(
            f"{jac}: min-R_max order (ties within 1e-6 m count)",
            ",".join(map(str, ours_min)),
            ",".join(map(str, pub["min"])),
            None,
            "exact",
            "" if jac == "eq98" else "eq (99) min order (docs/errata.md)",
        )
    )
    comps.append(
        compare(
            f"{jac}: max-R_max order",
            ",".join(str(int(c)) for c in s.orders[s.max_index]),
            ",".join(map(str, pub["max"])),
            None,
            "exact",
        )
    )
    for label, idx, printed in (
        ("min", s.min_index, pub["R_min"]),
        ("mid (the printed order 1..7)", ident, pub["R_mid"]),
        ("max", s.max_index, None),
    ):
        comps.append(
            compare(
                f"{jac}: R_max of the {label} arm [m]",
                round(float(s.R_max[idx]), 4),
                printed,
                0.05,
                "one printed decimal: half a unit",
            )
        )
    line = (
        f"* ({jac[2:]}): min {s.R_max[s.min_index]:.6f} m at "
        f"{','.join(str(int(c)) for c in s.orders[s.min_index])} ({len(s.ties['min'])} tied), "
        f"median {s.R_max[s.median_index]:.6f} m at "
        f"{','.join(str(int(c)) for c in s.orders[s.median_index])}, max "
        f"{s.R_max[s.max_index]:.6f} m at {','.join(str(int(c)) for c in s.orders[s.max_index])}; "
        f"the printed order 1..7: {s.R_max[ident]:.4f} m. "
        + (
            f"Printed min order {','.join(map(str, pub['min']))}: "
            f"{s.R_max[s.index_of(pub['min'])]:.6f} m."
        )
    )
    return comps, line


def section_column_orders(ctx: ReportContext) -> Section:
    """Section 7.4.1: all 7! orders of (98) and (99), Figure 32, the min/mid/max arms."""
    from fault_tolerant_design.core.jacobians import named_jacobian
    from fault_tolerant_design.design.column_orders import order_designs, sweep_column_orders
    from fault_tolerant_design.report.figures_design7r import plot_figure_32

    sweeps = {}
    for jac in ("eq98", "eq99"):
        with ctx.steps(5040, f"column orders of {jac}") as advance:
            sweeps[jac] = sweep_column_orders(
                named_jacobian(jac), seed=ctx.derive_seed("orders", jac), progress=advance
            )
    fig = plot_figure_32(
        {f"({j[2:]})": s.R_max for j, s in sweeps.items()}, ctx.figure_path("figure_32.png")
    )
    comps: list[Comparison] = []
    data: dict[str, Any] = {}
    text = [
        "`ftd permutations eq98|eq99`: every column order through the DH solver; R_max = max |p| "
        "over joint space (a shared 2048-point cloud, then a saddle-free Newton ascent from the 6 "
        "farthest points of each design, batched over designs; doubling both moves no R_max by "
        "1e-9). Ties: R_max within 1e-6 m."
    ]
    for jac, s in sweeps.items():
        c, line = _order_comparisons(jac, s)
        comps += c
        text.append(line)
        data[jac] = {k: v for k, v in s.to_dict().items() if k != "designs"}
        data[jac]["R_max_sorted"] = np.sort(s.R_max).tolist()
    J98 = named_jacobian("eq98")
    s98 = sweeps["eq98"]
    t13, t14 = order_designs(
        J98,
        [
            tuple(int(c) for c in s98.orders[s98.min_index]),
            tuple(int(c) for c in s98.orders[s98.max_index]),
        ],
    )
    comps += _table13(t13)
    text.append("\nTable 13 (min arm of (98), from the sweep):\n\n" + _dh_markdown(t13))
    text.append(
        "\nTable 14 (max arm of (98), from the sweep; withheld in the reference):\n\n"
        + _dh_markdown(t14)
    )
    data["table13"], data["table14"] = t13.to_dict(), t14.to_dict()
    return Section(
        key="column_orders",
        title="All 7! column orders: maximum reach (Section 7.4.1, Figure 32, Tables 13-14)",
        comparisons=tuple(comps),
        text="\n".join(text),
        figures=(str(fig.relative_to(ctx.out_dir)),),
        data=data,
    )


def section_anthropomorphic(ctx: ReportContext) -> Section:
    """Section 7.4.2: eq 113 sizing, eq 115 d7 sweep, eq 125, PA-10."""
    from fault_tolerant_design.analysis.anthropomorphic import anthropomorphic_study
    from fault_tolerant_design.report.figures_design7r import plot_d7_sweep, plot_sizing

    cfg = (2000, 2000, 8) if ctx.quick else (100_000, 200_000, 256)
    with ctx.steps(cfg[0] + 21, "anthropomorphic sizing + d7 sweep") as advance:
        st = anthropomorphic_study(
            configurations=cfg[0],
            cloud=cfg[1],
            starts=cfg[2],
            seed=ctx.derive_seed("anthropomorphic"),
            progress=lambda _s, k: advance(k),
        )
    out = st.to_dict()
    s, d = st.sizing, st.d7
    f1 = plot_sizing(
        s.a, s.d7, s.sigma_mean, s.sigma_stderr, s.target, ctx.figure_path("sizing_eq113.png")
    )
    f2 = plot_d7_sweep(d.d7, d.K, d.K_half, ctx.figure_path("d7_sweep_eq115.png"))
    pub = P.ANTHROPOMORPHIC
    err = "Section 7.4.2 sizing and d7 sweep (docs/errata.md)"
    comps = [
        compare("sizing (eq 113): chosen a", out["chosen_a"], pub["a"], 0.0, "exact"),
        compare(
            "sizing (eq 113): chosen d7",
            out["chosen_sizing_d7"],
            pub["sizing_d7"],
            0.0,
            "exact",
            err,
        ),
        compare("d7 sweep (eq 115): chosen d7", out["chosen_d7"], pub["d7"], 0.0, "exact", err),
        compare(
            "d7 sweep (eq 115): best K", round(out["K"], 5), pub["K"], 1e-3, "1e-3 (issue 13)", err
        ),
        compare(
            "K at the printed eq 125 pose",
            round(out["K_eq125"], 6),
            P.MODIFIED_ARM_K,
            _HALF4,
            _BASIS4,
            "Table 18 / eq 125 K (docs/errata.md)",
        ),
    ]
    text = (
        f"`ftd anthropomorphic --configurations {cfg[0]} --cloud {cfg[1]} --starts {cfg[2]}` "
        f"(seed {s.seed}). Eq 113: mean sigma_ave over {s.configurations} shared configurations "
        f"(standard errors <= {float(np.max(s.sigma_stderr)):.4f}); target sigma_ave of (98) = "
        f"{s.target:.4f}; closest: a = {out['chosen_a']:g}, d7 = {out['chosen_sizing_d7']:g} "
        f"({s.sigma_mean[s.chosen]:.4f}); a = 2, d7 = 1 gives "
        f"{float(s.sigma_mean[(s.a == 2.0) & np.isclose(s.d7, 1.0)][0]):.4f}. Eq 115 (a = "
        f"{d.a:g}): K + I ascent from the {d.starts} cloud configurations with the largest K; best "
        f"K {out['K']:.5f} at d7 = {out['chosen_d7']:g}, q = "
        + ", ".join(f"{x:.0f}" for x in out["q_deg"])
        + f" deg; at half effort (independent cloud) the best d7 is "
        f"{float(d.d7[int(np.argmax(d.K_half))]):g}. PA-10: sigma_ave {out['pa10']['sigma_mean']:.4f}, "
        f"K {out['pa10']['K_best']:.2e} at best (structurally 0)."
    )
    return Section(
        key="anthropomorphic",
        title="Sizing the modified anthropomorphic arm (Section 7.4.2, eqs 113, 115)",
        comparisons=tuple(comps),
        text=text,
        figures=(str(f1.relative_to(ctx.out_dir)), str(f2.relative_to(ctx.out_dir))),
        data=out,
    )
