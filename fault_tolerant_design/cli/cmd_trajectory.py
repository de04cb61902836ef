"""``ftd trajectory ROBOT``: K along a straight tool path through the design point (Sec. 7.3.4.4).

``ftd trajectory ROBOT [--axis x|y|z] [--span A:B] [--step DS] [--seed S] [--limits FILE |
--ignore-limits] [--json]`` prints, for the search over all self-motion manifolds, gradient
projection and the pseudoinverse (each from the design configuration), ``K`` and the joint
displacement between adjacent path points, within the URDF joint limits (docs/engine.md).
"""

from __future__ import annotations

import argparse
import math
import re

from .common import add_seed_option, emit_json, positive_float
from .limit_options import add_limit_options, apply_limit_options, limits_summary


def _span(text: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not A:B (two numbers)") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= 0 <= hi and lo < hi):
        raise argparse.ArgumentTypeError(f"{text!r} must satisfy A <= 0 <= B and A < B")
    return lo, hi


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "trajectory",
        help="K along a straight tool path through the design point (Sec. 7.3.4.4, Fig. 30)",
        description="Maximum K and joint displacement along a straight tool path at constant "
        "orientation through the design point, by the search over all self-motion manifolds, "
        "gradient projection and the pseudoinverse (all from the design configuration).",
    )
    # "--span -6:8" must read as a value, not as an option: widen argparse's negative-number test.
    p._negative_number_matcher = re.compile(r"^-\d*\.?\d+(:-?\d*\.?\d+)?$")
    p.add_argument("robot", metavar="ROBOT", help="catalog name or URDF of a 7-joint arm")
    p.add_argument("--axis", choices=("x", "y", "z"), default="y", help="base axis (default y)")
    p.add_argument(
        "--span",
        type=_span,
        default=(-6.0, 8.0),
        metavar="A:B",
        help="path range [m] around the design point (default -6:8)",
    )
    p.add_argument(
        "--step",
        type=positive_float,
        default=0.05,
        metavar="DS",
        help="spacing of path points [m] (default 0.05)",
    )
    add_seed_option(p, "cloud seed")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_limit_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.volumes.trajectory import trace_trajectory
    from fault_tolerant_design.engine.loading import load_robot

    robot = apply_limit_options(load_robot(args.robot), args)  # bad robots fail here, first
    r = trace_trajectory(robot, axis=args.axis, span=args.span, ds=args.step, seed=args.seed)
    if args.json:
        emit_json({**r.to_dict(), "joint_limits": limits_summary(robot)})
        return 0
    print(
        f"K along the {r.axis} axis through the design point of {r.robot} "
        f"(x_D = {r.design_position.round(3).tolist()} m)"
    )
    print(f"  {'s [m]':>7} " + " ".join(f"{t[:10]:>10} {'|dq|':>6}" for t in r.K))
    for i, s in enumerate(r.s):
        cells = " ".join(f"{r.K[t][i]:10.4f} {r.joint_step_rad[t][i]:6.3f}" for t in r.K)
        print(f"  {s:7.2f} {cells}")
    return 0
