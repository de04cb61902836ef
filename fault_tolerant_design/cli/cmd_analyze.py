"""``ftd analyze ROBOT``: fault tolerance of an arm over its joint space."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any, cast

from .common import add_seed_option, emit_json, nonnegative_int, positive_int
from .limit_options import add_limit_options, apply_limit_options, limits_summary

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.joint_space import RobotAnalysis
    from fault_tolerant_design.core.local_measures import LocalMeasure
    from fault_tolerant_design.engine.forward import Task
    from fault_tolerant_design.engine.model import RobotModel


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "analyze",
        help="K at the design configuration, over random configurations, and its best value",
        description="Fault tolerance of a robot arm: K at the design configuration (if known), "
        "the distribution of K over random configurations within the joint limits, how often "
        "each joint is critical, the best K by gradient ascent from the best samples and, when "
        "K is zero everywhere, the structural reason.",
    )
    p.add_argument(
        "robot",
        metavar="ROBOT",
        help="catalog name, URDF file, or example-robot-data name (panda, xarm7, kinova, ur5, ...)",
    )
    p.add_argument("--samples", type=positive_int, default=10_000, metavar="N")
    add_seed_option(p)
    p.add_argument(
        "--failures", type=positive_int, default=1, metavar="K", help="locked joints (default 1)"
    )
    p.add_argument(
        "--task",
        choices=("full", "position", "planar"),
        default=None,
        help="task space: full 6-D, positional 3-D, or planar x, y (default: the catalog "
        "sidecar's task, else full)",
    )
    p.add_argument("--tool-frame", default=None, metavar="NAME", help="tool frame of the arm")
    p.add_argument(
        "--starts",
        type=nonnegative_int,
        default=8,
        metavar="M",
        help="gradient-ascent starts (default 8; 0: none)",
    )
    p.add_argument(
        "--measure",
        default="k",
        metavar="M",
        help="local measure: k (default; the full study) or relative-manipulability (its "
        "distribution over the same samples and at the design configuration, next to K)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_limit_options(p)
    p.set_defaults(func=run)


def _measure_summary(
    res: RobotAnalysis, robot: RobotModel, name: LocalMeasure, failures: int
) -> dict[str, Any]:
    """The measure over the study's own samples (same seed) and at the design configuration."""
    import numpy as np

    from fault_tolerant_design.analysis.joint_space import QUANTILES
    from fault_tolerant_design.engine.kinematics import Kinematics

    kin = Kinematics(robot, cast("Task", res.task))
    v = kin.local_measure(robot.random_angles(res.samples, res.seed), name, failures)
    dq = robot.design_q
    return {
        "design": None if dq is None else float(kin.local_measure(dq[None], name, failures)[0]),
        "mean": float(v.mean()),
        "mean_stderr": float(v.std(ddof=1) / np.sqrt(v.size)) if v.size > 1 else 0.0,
        "quantiles": {f"{q:g}": float(np.quantile(v, q)) for q in QUANTILES},
    }


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.joint_space import analyze
    from fault_tolerant_design.core.local_measures import check_measure
    from fault_tolerant_design.core.measures import failure_sets
    from fault_tolerant_design.engine.loading import load_robot

    from .common import progress_bar

    name = check_measure(args.measure)  # a bad name lists the valid ones
    robot = apply_limit_options(load_robot(args.robot, args.tool_frame), args)  # errors first
    failure_sets(robot.nv, args.failures)  # validates --failures
    with progress_bar(args.samples, "sampling K") as advance:
        res = analyze(
            robot,
            samples=args.samples,
            seed=args.seed,
            failures=args.failures,
            task=args.task,
            starts=args.starts,
            progress=advance,
        )
    extra = (
        {}
        if name == "k"
        else _measure_summary(res, robot, cast("LocalMeasure", name), args.failures)
    )
    if args.json:
        emit_json(
            {
                **res.to_dict(),
                "measure": name,
                "joint_limits": limits_summary(robot),
                **({"measure_summary": extra} if extra else {}),
            }
        )
        return 0
    q = res.K_quantiles
    lines = [
        f"{res.robot}: {res.dof} joints, tool frame {res.tool_frame!r}, {res.task} task "
        f"({res.task_dim} rows), {res.failures} locked joint(s)",
        "  K at the design configuration: "
        + ("unknown (no design configuration)" if res.K_design is None else f"{res.K_design:.6g}"),
        f"  K over {res.samples} random configurations (seed {res.seed}): "
        f"mean {res.K_mean:.4g} +- {res.K_mean_stderr:.2g}, median {q['0.5']:.4g}, "
        f"90% {q['0.9']:.4g}, 99% {q['0.99']:.4g}, max {q['1.0']:.4g}",
        f"  best K by gradient ascent: {res.K_best:.6g} at q = ["
        + ", ".join(f"{x:.4f}" for x in res.q_best_rad)
        + "] rad",
        "  critical joint counts: "
        + ", ".join(f"{j}: {c}" for j, c in res.critical_joint_counts.items()),
    ]
    if res.zero_everywhere:
        lines.append(f"  K = 0 at every sample: {res.reason}")
    if extra:
        eq = extra["quantiles"]
        lines.append(
            f"  {name} at the design configuration: "
            + ("unknown" if extra["design"] is None else f"{extra['design']:.6g}")
            + f"; over the same samples: mean {extra['mean']:.4g} +- {extra['mean_stderr']:.2g}, "
            f"median {eq['0.5']:.4g}, 90% {eq['0.9']:.4g}, max {eq['1']:.4g}"
        )
    print("\n".join(lines))
    return 0
