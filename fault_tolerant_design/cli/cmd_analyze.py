"""``ftd analyze ROBOT``: fault tolerance of an arm over its joint space."""

from __future__ import annotations

import argparse

from .common import emit_json, positive_int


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
    p.add_argument("--seed", type=int, default=None, metavar="S", help="random seed")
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
        "--starts", type=int, default=8, metavar="M", help="gradient-ascent starts (default 8)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.joint_space import analyze
    from fault_tolerant_design.core.measures import failure_sets
    from fault_tolerant_design.engine.model import load_robot

    from .common import progress_bar

    robot = load_robot(args.robot, args.tool_frame)  # errors before any progress bar
    failure_sets(robot.nv, args.failures)  # validates --failures
    with progress_bar(args.samples, "sampling K") as advance:
        res = analyze(
            robot,
            samples=args.samples,
            seed=args.seed,
            failures=args.failures,
            task=args.task,
            starts=max(0, args.starts),
            progress=advance,
        )
    if args.json:
        emit_json(res.to_dict())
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
    print("\n".join(lines))
    return 0
