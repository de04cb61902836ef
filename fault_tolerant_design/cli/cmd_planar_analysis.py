"""``ftd planar-analysis ARM``: max K versus distance and the Table 4 figures of a planar arm."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from .common import add_seed_option, emit_json, positive_int, progress_bar

#: Largest --distances COUNT (each distance costs a local optimisation from several starts).
MAX_DISTANCES = 100_000


def _distances(text: str) -> tuple[float, float, int]:
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not START:STOP:COUNT (e.g. 0.05:2.3:200)"
        ) from None
    if not (math.isfinite(a) and math.isfinite(b) and 0 < a < b) or n < 3:
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 < START < STOP and COUNT >= 3")
    if n > MAX_DISTANCES:
        raise argparse.ArgumentTypeError(
            f"{text!r}: COUNT {n} is more than {MAX_DISTANCES} distances; ask for fewer"
        )
    return a, b, n


def _failure_set(text: str) -> list[int]:
    try:
        js = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a list of joint numbers") from None
    if not js:
        raise argparse.ArgumentTypeError("empty failure set")
    return js


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "planar-analysis",
        help="max K versus distance from the base and Table 4 figures of a planar arm",
        description="Global fault tolerance of a planar 3R/4R arm (Sections 4.4, 5.4): the best K "
        "over all configurations at each distance from the base, sigma_2 of every failure set at "
        "the maximiser, the fault-tolerant share of the workspace area (max K >= K at the design "
        "configuration), joint motion per metre along the max-K configurations and the "
        "algorithmic singularities.",
    )
    p.add_argument("arm", metavar="ARM", help="catalog name (e.g. planar4r_14) or planar URDF")
    p.add_argument(
        "--failures",
        type=positive_int,
        default=None,
        metavar="K",
        help="simultaneously locked joints (default n - 2: 1 for 3R, 2 for 4R)",
    )
    p.add_argument(
        "--only-failure",
        type=_failure_set,
        action="append",
        default=None,
        metavar="LIST",
        help="optimise only this failure set, 1-based joints, e.g. 3 or 1,4 (repeatable)",
    )
    p.add_argument(
        "--distances",
        type=_distances,
        default=None,
        metavar="START:STOP:COUNT",
        help="distance grid [m] (default: 200 points across the workspace)",
    )
    add_seed_option(p, "seed of the random start cloud")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE.png", default=None, help="write the curve as PNG")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.planar.global_analysis import (
        analyze_planar,
        load_planar_task,
    )
    from fault_tolerant_design.io import check_output_file

    if args.plot is not None:
        check_output_file(args.plot, "--plot")
    task, q_d, name = load_planar_task(args.arm)
    dist: Any = 200
    if args.distances is not None:
        a, b, n = args.distances
        dist = np.linspace(a, b, n)
    with progress_bar(5, f"planar-analysis {name}") as advance:
        res = analyze_planar(
            task,
            q_d,
            failures=args.failures,
            only=args.only_failure,
            distances=dist,
            seed=args.seed,
            progress=advance,
        )
    if args.plot:
        from fault_tolerant_design.report.plot_planar import plot_planar_analysis

        plot_planar_analysis(res, args.plot, title=f"{name}: max K versus distance")
    if args.json:
        emit_json(res.to_dict())
        return 0
    c = res.curve
    lines = [
        f"{name}: {task.dof} joints, {c.failures} locked, "
        f"{len(c.distance)} distances in [{c.distance[0]:.4g}, {c.distance[-1]:.4g}] m",
        f"  reach {res.reach:.4f} m (inner radius {res.inner_radius:.4g} m), design distance "
        f"{res.design_distance:.4f} m, K_design {res.K_design:.6g}",
        f"  fault-tolerant workspace {res.ft_workspace_pct:.2f} % of the area "
        f"({res.ft_workspace_pct_by_distance:.2f} % of the distance range)",
    ]
    if res.ft_smaller_piece_pct is not None:
        lines.append(f"  split; piece containing the design point {res.ft_smaller_piece_pct:.2f} %")
    jm = res.joint_motion_deg_per_m
    lines.append("  joint motion " + ("-" if jm is None else f"{jm:.1f} deg/m"))
    if res.algorithmic_singularities:
        lines.append(
            "  algorithmic singularities at "
            + ", ".join(f"{s:.4f}" for s in res.algorithmic_singularities)
            + " m; before the first: "
            + f"{res.ft_workspace_pct_before_singularity:.2f} %, "
            + (
                "-"
                if res.joint_motion_before_singularity is None
                else f"{res.joint_motion_before_singularity:.1f} deg/m"
            )
        )
    print("\n".join(lines))
    return 0
