"""``ftd positioning-design`` and ``ftd positioning-groups``: the beta family of Chapter 6.

``ftd positioning-design B1 B2 B3 B4 [--convention away|positive] [--json] [--urdf FILE]``
``ftd positioning-groups [--evaluate] [--points N] [--cloud M] [--seed S] [--figures DIR] [--json]``
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import check_output_dir, check_output_file

from .common import (
    add_seed_option,
    dh_table_lines,
    emit_json,
    finite_numbers,
    positive_int,
    progress_bar,
)

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.design_search import Group8Search
    from fault_tolerant_design.analysis.workspace.result import WorkspaceResult
    from fault_tolerant_design.design.robot_groups import RobotGroup


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "positioning-design",
        help="J_omega and DH parameters of the positioning arm beta_1..beta_4 (Chapter 6)",
        description="The member (beta_1, ..., beta_4) [deg] of the family of optimally "
        "fault-tolerant 4R positioning arms with J_v of eq 46: J_omega (eqs 52, 66, 73, 74) and "
        "the DH parameters (DH-from-Jacobian solver, tool frame of eqs 77-78).",
    )
    p.add_argument("beta", nargs=4, metavar="B", help="beta_1 .. beta_4 [deg]")
    p.add_argument(
        "--convention",
        choices=("away", "positive"),
        default="away",
        help="DH sign convention (default 'away': a_i >= 0, as in Table 8)",
    )
    p.add_argument("--urdf", metavar="FILE", help="also write the arm as URDF")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_design)

    g = sub.add_parser(
        "positioning-groups",
        help="robot groups of Table 6 (twists in {+-90, 0, 180}); --evaluate ranks them by W_K",
        description="The eight robot groups of Table 6 with their physically distinct arms "
        "(mirror images identified). --evaluate estimates W_K and the maximum reach of every arm "
        "of groups 4-7 and searches group 8 over beta_1 for the best arm.",
    )
    g.add_argument("--evaluate", action="store_true", help="estimate W_K and R_max of the arms")
    g.add_argument(
        "--points",
        type=positive_int,
        default=None,
        metavar="N",
        help="with --evaluate: Monte Carlo points per arm (default 2000; the group-8 search uses "
        "N/4 per arm)",
    )
    g.add_argument(
        "--cloud",
        type=positive_int,
        default=None,
        metavar="M",
        help="with --evaluate: cloud size per arm (default 100000)",
    )
    add_seed_option(g, "with --evaluate: random seed")
    g.add_argument("--figures", metavar="DIR", help="write Figs 16-17 (alpha_1, a_1) as PNG")
    g.add_argument("--json", action="store_true", help="print one JSON object")
    g.set_defaults(func=run_groups)


def run_design(args: argparse.Namespace) -> int:
    from fault_tolerant_design.design.positioning import positioning_design

    if args.urdf is not None:
        check_output_file(args.urdf, "--urdf")
    beta_deg = np.array(finite_numbers(args.beta, "beta", " (give beta_1 .. beta_4 in degrees)"))
    des = positioning_design(np.deg2rad(beta_deg), convention=args.convention)
    sol = des.solution
    if args.urdf is not None:
        from fault_tolerant_design.design.urdf import dh_to_urdf
        from fault_tolerant_design.io import atomic_write_text

        name = Path(args.urdf).stem or "positioning_arm"
        source = {
            "reference": "Chapter 6, eqs 46, 52, 66, 73, 74",
            "beta_deg": beta_deg.tolist(),
            "convention": sol.convention,
        }
        atomic_write_text(args.urdf, dh_to_urdf(des.dh, name, source=source))
    d = des.dh.to_dict()
    if args.json:
        emit_json(
            {
                "beta_deg": beta_deg.tolist(),
                "J_omega": des.j_omega.tolist(),
                **d,  # alpha_deg, a, d, theta_deg
                "convention": sol.convention,
                "residual": sol.residual,
                **({"urdf": str(args.urdf)} if args.urdf is not None else {}),
            }
        )
        return 0
    lines = [f"Positioning arm beta = ({', '.join(f'{b:g}' for b in beta_deg)}) deg", "  J_omega:"]
    for row in des.j_omega:
        lines.append("    " + "  ".join(f"{x:9.5f}" for x in row))
    lines.append(f"  DH parameters ({sol.convention} convention):")
    lines.extend(dh_table_lines(d))
    if args.urdf is not None:
        lines.append(f"  URDF written to {args.urdf} (design q = theta)")
    print("\n".join(lines))
    return 0


def _robot_entry(beta_deg: tuple[float, ...], res: WorkspaceResult | None) -> dict[str, Any]:
    from fault_tolerant_design.design.positioning import positioning_design

    dh = positioning_design(np.deg2rad(beta_deg)).dh
    out: dict[str, Any] = {
        "alpha_deg": [round(float(x), 9) + 0.0 for x in np.rad2deg(dh.alpha)],
        "beta_deg": list(beta_deg),
    }
    if res is not None:
        out["W_K_pct"] = res.W_K_pct
        out["W_K_stderr_pct"] = res.W_K_stderr_pct
        out["W_K_ci95_pct"] = list(res.W_K_ci95_pct)
        out["R_max"] = res.R_max
        out["V_r"] = res.V_r
        out["n_points"] = res.n_points
        out["seed"] = res.seed
    return out


def _evaluate_groups(
    groups: list[RobotGroup], args: argparse.Namespace
) -> tuple[dict[tuple[float, ...], WorkspaceResult], Group8Search]:
    """W_K of every arm of the finite groups, and the group-8 search (with a progress bar)."""
    from fault_tolerant_design.analysis.design_search import evaluate_design, search_group8

    n_arms = sum(len(g.arms) for g in groups if g.size)
    total = n_arms + _GROUP8_EVALUATIONS
    results: dict[tuple[float, ...], WorkspaceResult] = {}
    with progress_bar(total, "arms") as advance:
        for g in groups:
            for arm in g.arms if g.size else ():
                results[arm.beta_deg] = evaluate_design(
                    arm.beta, n_points=args.points, n_cloud=args.cloud, seed=args.seed
                )
                advance(1)
        g8 = search_group8(
            n_points_coarse=max(50, args.points // 4),
            n_points=args.points,
            n_cloud=min(args.cloud, 50_000),
            seed=args.seed,
            progress=advance,
        )
        advance(max(0, total - n_arms - len(g8.grid)))  # the search's count is not known ahead
    return results, g8


def _group_entry(
    g: RobotGroup,
    args: argparse.Namespace,
    results: dict[tuple[float, ...], WorkspaceResult],
    g8: Group8Search | None,
) -> dict[str, Any]:
    """One group's JSON entry (its arms, with W_K when evaluated)."""
    entry: dict[str, Any] = {
        "group": g.group,
        "axes": g.axes_text,
        "size": "inf" if g.size is None else g.size,
    }
    if g.size is None and g8 is not None:
        entry["robots"] = [_robot_entry(g8.beta_deg, g8.result)]
        entry["search"] = {
            "beta1_free": True,
            "evaluations": len(g8.grid),
            "points_per_search_arm": max(50, args.points // 4),
            "best_branch": list(g8.branch),
        }
    elif g.size is None:
        entry["robots"] = [_robot_entry(a.beta_deg, None) for a in g.arms]
        entry["beta1_free"] = True
    else:
        entry["robots"] = [_robot_entry(a.beta_deg, results.get(a.beta_deg)) for a in g.arms]
        if args.evaluate:
            entry["robots"].sort(key=lambda r: -r["W_K_pct"])
    return entry


def _group_lines(out_groups: list[dict[str, Any]], evaluated: bool) -> list[str]:
    lines = []
    for e in out_groups:
        lines.append(f"Group {e['group']} {e['axes']}: size {e['size']}")
        if e["size"] == "inf" and not evaluated:
            lines.append(
                "  (one-parameter family in beta_1; the eight branches at beta_1 = 30 deg)"
            )
        for r in e["robots"]:
            s = (
                f"  alpha = ({', '.join(f'{x:g}' for x in r['alpha_deg'])}) deg, "
                f"beta = ({', '.join(f'{x:g}' for x in r['beta_deg'])}) deg"
            )
            if "W_K_pct" in r:
                lo, hi = r["W_K_ci95_pct"]
                s += (
                    f", W_K = {r['W_K_pct']:.1f} % (95 %: {lo:.1f}..{hi:.1f}), "
                    f"R_max = {r['R_max']:.3f} m"
                )
            lines.append(s)
    return lines


_GROUP8_EVALUATIONS = 8 * 18 + 3 * 6  # the coarse grid and the refinement of search_group8


def _check_group_options(args: argparse.Namespace) -> None:
    """Refuse options that only --evaluate reads, fill their defaults, and check the whole
    evaluation's work (every arm, the group-8 search) before any of it starts."""
    given = [f"--{o}" for o in ("points", "cloud", "seed") if getattr(args, o) is not None]
    if given and not args.evaluate:
        verb, it = ("is", "it") if len(given) == 1 else ("are", "them")
        raise InvalidArgumentError(
            f"{', '.join(given)} {verb} only read with --evaluate; add --evaluate or drop {it}",
            given[0],
        )
    args.points = 2000 if args.points is None else args.points
    args.cloud = 100_000 if args.cloud is None else args.cloud
    if args.evaluate:
        from fault_tolerant_design.analysis.workspace.chunks import check_workspace_work
        from fault_tolerant_design.design.robot_groups import robot_groups

        arms = sum(len(g.arms) for g in robot_groups() if g.size)
        check_workspace_work(args.points, args.cloud, 1, 1000, arms=arms + _GROUP8_EVALUATIONS)


def run_groups(args: argparse.Namespace) -> int:
    from fault_tolerant_design.design.robot_groups import robot_groups, twist_combinations
    from fault_tolerant_design.report.figures_positioning import plot_link_parameters

    _check_group_options(args)
    if args.figures is not None:
        check_output_dir(args.figures, "--figures")
    groups = list(robot_groups())
    figures: list[str] = []
    if args.figures is not None:
        figures = [str(p) for p in plot_link_parameters(args.figures)]
    results, g8 = _evaluate_groups(groups, args) if args.evaluate else ({}, None)
    out_groups = [_group_entry(g, args, results, g8) for g in groups]
    if args.json:
        doc: dict[str, Any] = {"groups": out_groups, "combinations": twist_combinations()}
        if figures:
            doc["figures"] = figures
        emit_json(doc)
        return 0
    lines = _group_lines(out_groups, args.evaluate)
    lines.extend(f"figure written: {f}" for f in figures)
    print("\n".join(lines))
    return 0
