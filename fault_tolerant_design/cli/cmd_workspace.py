"""``ftd workspace ROBOT``: Monte Carlo reachable volume V_r and fault-tolerant fraction W_K.

``ftd workspace ROBOT [--points N] [--cloud M] [--gamma G] [--k-max X] [--measure M]
[--effort E] [--effort-check] [--search converged|reference] [--seed S] [--chunk-size C] [--json] [--figure FILE] [--workers N |
--scheduler ADDRESS] [--checkpoint DIR | --resume DIR] [--limits FILE | --ignore-limits]``
(Section 6.4; execution options: :mod:`fault_tolerant_design.cli.execution_options`). Ctrl-C
abandons the chunks in flight and prints the estimate of the points finished so far, with its
sample count. ``--effort-check`` adds ``effort_check``: ``[{"effort", "W_K_pct", "W_K_se"}]``
for efforts 1, 2 and 4 on the same points and seed. ``--measure relative-manipulability``
maximises that measure over the manifolds instead of K; the threshold is ``gamma X`` with ``X``
its value at the design configuration unless ``--k-max X`` is given (JSON ``measure``,
``k_max``). ``--search reference`` seeds each point from its five nearest cloud configurations
only, as Section 6.4.2 did, to reproduce the printed figures (biased low; JSON ``search``).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from fault_tolerant_design.analysis.selfmotion.search_options import SEARCH_MODES
from fault_tolerant_design.core.local_measures import LOCAL_MEASURES, check_measure
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import check_output_file

from .common import add_seed_option, positive_float, positive_int, progress_bar, unit_interval
from .execution_options import (
    add_execution_options,
    execution_config,
    execution_progress,
    finish_estimate,
    last_until_interrupt,
)
from .limit_options import add_limit_options, apply_limit_options, limits_summary

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
    from fault_tolerant_design.analysis.workspace.result import WorkspaceResult


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "workspace",
        help="Monte Carlo reachable volume and fault-tolerant workspace fraction W_K (Sec. 6.4)",
        description="Estimate the reachable volume V_r and the fraction W_K of it where the best "
        "K over all self-motion manifolds is >= gamma * K_max, for a 4-joint spatial positioning "
        "arm (Section 6.4). With --measure relative-manipulability the same rule applies to that "
        "measure, its reference value taken at the design configuration unless --k-max is given. "
        "Seeded; prints standard errors and 95 %% intervals.",
    )
    p.add_argument(
        "robot",
        metavar="ROBOT",
        help="catalog name (e.g. positioning_table8), URDF file or example-robot-data name",
    )
    p.add_argument(
        "--points",
        type=positive_int,
        default=10_000,
        metavar="N",
        help="Monte Carlo points (default 10000)",
    )
    p.add_argument(
        "--cloud",
        type=positive_int,
        default=200_000,
        metavar="M",
        help="random configurations (default 200000)",
    )
    _add_threshold_options(p)
    p.add_argument(
        "--effort",
        type=positive_int,
        default=1,
        metavar="E",
        help="manifold-search effort multiplier: seed cap and confirmations per point (default 1)",
    )
    p.add_argument(
        "--effort-check",
        action="store_true",
        help="repeat the run at 1x, 2x and 4x effort on the same points and print the three W_K",
    )
    p.add_argument(
        "--search",
        choices=SEARCH_MODES,
        default="converged",
        help="manifold search: converged (default: nearest seeds and restarts until every seed "
        "is explained) or reference (Section 6.4.2's 5 nearest cloud seeds per point, to "
        "reproduce the printed figures; biased low)",
    )
    add_seed_option(p)
    p.add_argument(
        "--figure", metavar="FILE", help="also write cross-sections of the estimate (PNG)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--chunk-size",
        type=positive_int,
        default=1000,
        metavar="C",
        help="points per chunk (default 1000): the unit of work, checkpoint and progress",
    )
    add_execution_options(p)
    add_limit_options(p)
    p.set_defaults(func=run)


def _add_threshold_options(p: argparse.ArgumentParser) -> None:
    """``gamma``, the reference value ``k_max`` and the measure they threshold."""
    p.add_argument(
        "--gamma",
        type=unit_interval,
        default=0.9,
        metavar="G",
        help="threshold fraction in (0, 1] (default 0.9)",
    )
    p.add_argument(
        "--k-max",
        type=positive_float,
        default=None,
        metavar="X",
        help="reference value of the measure: K_max for k (default 0.5, the reference's); for "
        "another measure default its value at the design configuration",
    )
    p.add_argument(
        "--measure",
        default="k",
        metavar="M",
        help=f"local measure maximised over the manifolds: {' or '.join(LOCAL_MEASURES)} "
        "(default k)",
    )


def _summary(r: WorkspaceResult, robot: str) -> str:
    lo, hi = r.W_K_ci95_pct
    vlo, vhi = r.V_r_ci95
    state = "" if r.complete else f"  (INTERRUPTED: {r.n_points} of {r.n_points_requested} points)"
    return "\n".join(
        [
            f"Workspace of {robot}{state}",
            f"  max reach R_max = {r.R_max:.4f} m; sampling ball radius {r.radius:.4f} m",
            f"  V_r = {r.V_r:.2f} +- {r.V_r_stderr:.2f} m^3 (95 %: {vlo:.2f} .. {vhi:.2f})",
            f"  W_K = {r.W_K_pct:.2f} +- {r.W_K_stderr_pct:.2f} % (95 %: {lo:.2f} .. {hi:.2f}), "
            f"{'K' if r.measure == 'k' else r.measure} >= {r.gamma} * {r.k_max:.6g}",
            f"  points {r.n_points}, reachable {r.n_reachable}, fault tolerant "
            f"{r.n_fault_tolerant}; cloud {r.n_cloud}, {r.search} search, effort {r.effort} "
            f"(<= {r.n_starts} seeds), "
            f"seed {r.seed}, {r.seconds:.1f} s",
            f"  manifolds per point {r.manifolds_per_point:.2f}; search capped at "
            f"{100 * r.capped_fraction:.1f} % of the points",
        ]
    )


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.selfmotion.objective import design_value
    from fault_tolerant_design.analysis.workspace.chunks import check_workspace_work
    from fault_tolerant_design.analysis.workspace.estimate import iter_workspace
    from fault_tolerant_design.analysis.workspace.setup import workspace_task
    from fault_tolerant_design.engine.loading import load_robot

    measure = check_measure(args.measure)  # a bad name lists the valid ones
    for effort in {args.effort, 4} if args.effort_check else {args.effort}:
        check_workspace_work(args.points, args.cloud, effort, args.chunk_size, args.search)
    if args.figure is not None:
        check_output_file(args.figure, "--figure")
    config = execution_config(args)
    robot = apply_limit_options(load_robot(args.robot), args)  # bad robots fail here, first
    task = workspace_task(robot)
    k_max = args.k_max
    if k_max is None and measure != "k":
        try:
            k_max = design_value(task, measure)
        except InvalidArgumentError as exc:
            raise InvalidArgumentError(f"{exc}; e.g. --k-max X", exc.value) from exc
    with execution_progress(args.points, "workspace points") as monitor:
        it = iter_workspace(
            task,
            n_points=args.points,
            n_cloud=args.cloud,
            gamma=args.gamma,
            k_max=k_max,
            effort=args.effort,
            seed=args.seed,
            chunk_size=args.chunk_size,
            measure=measure,
            search=args.search,
            execution=config,
            monitor=monitor,
        )
        drained = last_until_interrupt(it)

    def show(r: WorkspaceResult) -> dict[str, object] | str:
        if args.figure is not None and r.complete:
            from fault_tolerant_design.report.figures_positioning import plot_workspace_sections

            plot_workspace_sections(r, args.figure, title=f"{args.robot}")
        checks = _effort_check(task, args, r) if args.effort_check and r.complete else []
        if not args.json:
            return "\n".join(
                [_summary(r, args.robot)]
                + [
                    f"  effort {c['effort']}x: W_K = {c['W_K_pct']:.2f} +- {c['W_K_se']:.2f} %"
                    for c in checks
                ]
            )
        d = {**r.to_dict(), "robot": args.robot, "joint_limits": limits_summary(robot)}
        if checks:
            d["effort_check"] = checks
        if args.figure is not None and r.complete:
            d["figure"] = args.figure
        return d

    return finish_estimate(
        "workspace", drained, show, done=lambda r: f"{r.n_points} of {r.n_points_requested} points"
    )


def _effort_check(
    task: TaskKinematics, args: argparse.Namespace, main: WorkspaceResult
) -> list[dict[str, float]]:
    """W_K at 1x, 2x and 4x effort on the same points (the main run counts for its effort)."""
    from fault_tolerant_design.analysis.workspace.estimate import effort_check

    todo = [e for e in (1, 2, 4) if e != main.effort]
    with progress_bar(len(todo) * args.points, "effort check") as advance:
        runs = effort_check(
            task,
            todo,
            n_points=args.points,
            n_cloud=args.cloud,
            gamma=args.gamma,
            k_max=main.k_max,
            seed=args.seed,
            measure=check_measure(main.measure),
            search=args.search,
            progress=advance,
        )
    runs = sorted([*runs, main] if main.effort in (1, 2, 4) else runs, key=lambda r: r.effort)
    return [{"effort": r.effort, "W_K_pct": r.W_K_pct, "W_K_se": r.W_K_stderr_pct} for r in runs]
