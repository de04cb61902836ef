"""``ftd volumes ROBOT``: six-dimensional workspace volumes of a 7-joint arm (Section 7.3.4).

``ftd volumes ROBOT [--algorithm A|B] [--points N | --target-ci X] [--orientations N_o]
[--k-threshold G] [--technique T] [--seed S] [--json] [--workers N | --scheduler ADDRESS]
[--checkpoint DIR | --resume DIR]`` (execution options:
:mod:`fault_tolerant_design.cli.execution_options`). Prints V_r, V_FT3d, V_6d and V_FT as
absolute values and as percentages of their maxima with 95 % intervals. Ctrl-C prints the
estimate of the chunks finished so far, labelled partial.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from fault_tolerant_design.core.local_measures import LOCAL_MEASURES
from fault_tolerant_design.errors import InvalidArgumentError

from .common import (
    add_seed_option,
    nonnegative_float,
    nonnegative_int,
    positive_float,
    positive_int,
)
from .execution_options import (
    add_execution_options,
    execution_config,
    execution_progress,
    finish_estimate,
    last_until_interrupt,
)
from .limit_options import add_limit_options, apply_limit_options, limits_summary

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.volumes.result import VolumeResult

_UNITS = {"V_r": "m^3", "V_FT3d": "m^3", "V_6d": "m^3 rad^3", "V_FT": "m^3 rad^3"}


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "volumes",
        help="6-D workspace volumes V_r, V_FT3d, V_6d, V_FT of a 7-joint arm (Sec. 7.3.4)",
        description="Monte Carlo estimate of the reachable and fault-tolerant 3-D and 6-D "
        "workspace volumes of a 7-joint spatial arm (Algorithms A and B of Section 7.3.4), as "
        "absolute values and percentages of their maxima, with 95 %% intervals. Seeded.",
    )
    p.add_argument(
        "robot", metavar="ROBOT", help="catalog name, URDF file or example-robot-data name"
    )
    _add_sample_options(p)
    _add_k_options(p)
    _add_search_options(p)
    add_seed_option(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_limit_options(p)
    add_execution_options(p)
    p.set_defaults(func=run)


def _add_sample_options(p: argparse.ArgumentParser) -> None:
    """The algorithm and the sample sizes."""
    p.add_argument(
        "--algorithm",
        choices=("A", "B"),
        default="B",
        help="A: direct 6-D sampling; B: positions x orientations (default B)",
    )
    size = p.add_mutually_exclusive_group()
    size.add_argument(
        "--points",
        type=positive_int,
        default=None,
        metavar="N",
        help="positions N_p (Algorithm A: 6-D samples); default 256",
    )
    size.add_argument(
        "--target-ci",
        type=positive_float,
        default=None,
        metavar="X",
        help="stop when every 95 %% half-width is <= X percentage points, or at the sample cap "
        "of 200000 positions (the result then says the target was missed); a target the cap "
        "cannot reach is refused",
    )
    p.add_argument(
        "--orientations",
        type=positive_int,
        default=None,
        metavar="N_o",
        help="orientations per position for Algorithm B (default 8; Algorithm A has one)",
    )


def _add_k_options(p: argparse.ArgumentParser) -> None:
    """The threshold, the measure and the technique maximising it."""
    p.add_argument(
        "--k-threshold",
        type=nonnegative_float,
        default=0.2,
        metavar="G",
        help="K threshold (default 0.2 = gamma K_max of the reference; 0 means K > 0)",
    )
    p.add_argument(
        "--measure",
        default="k",
        metavar="M",
        help=f"local measure thresholded in place of K: {' or '.join(LOCAL_MEASURES)} "
        "(default k; --k-threshold then applies to it)",
    )
    p.add_argument(
        "--technique",
        choices=("manifolds", "gradient", "pseudoinverse"),
        default="manifolds",
        help="how K is maximised (Table 12; default manifolds)",
    )


def _add_search_options(p: argparse.ArgumentParser) -> None:
    """The effort of the searches and the sizes of their clouds."""
    p.add_argument(
        "--starts",
        type=positive_int,
        default=None,
        metavar="S",
        help="cloud seeds per pose (default 8)",
    )
    p.add_argument(
        "--effort",
        type=positive_int,
        default=None,
        metavar="E",
        help="effort multiplier of every search: the manifold search, the 4-D fiber seeds and "
        "the fiber cloud (default 1; 2 must not move a result)",
    )
    p.add_argument(
        "--fiber-starts",
        type=nonnegative_int,
        default=None,
        metavar="S",
        help="seeds per position for the 4-D fiber search of V_FT3d (default 128; 0: only the "
        "sampled orientations, as the reference)",
    )
    p.add_argument(
        "--fiber-cloud",
        type=positive_int,
        default=None,
        metavar="F",
        help="random configurations the fiber search ranks by K (default 1000000)",
    )
    p.add_argument(
        "--cloud",
        type=positive_int,
        default=200_000,
        metavar="M",
        help="random configurations for seeds and R_max (default 200000)",
    )


def summary(r: VolumeResult) -> str:
    """Human-readable lines for a :class:`VolumeResult`."""
    state = "" if r.complete else "  (PARTIAL: interrupted)"
    if r.complete and r.target_reached is False:
        state = (
            f"  (STOPPED at the sample cap of {r.points} positions: a 95 % half-width is "
            f"{r.max_ci95_pct:.3g} points, above --target-ci {r.target_ci:g})"
        )
    thr = "K > 0" if r.k_threshold <= 0 else f"K >= {r.k_threshold:g}"
    lines = [
        f"6-D volumes of {r.robot}{state}",
        f"  R_max = {r.R_max:.3f} m; sampling ball radius {r.radius:.3f} m; {thr}; "
        f"algorithm {r.algorithm}, technique {r.technique}",
    ]
    for k, unit in _UNITS.items():
        lines.append(
            f"  {k:<7}= {r.volumes[k]:10.1f} +- {r.ci95[k]:8.1f} {unit:<10} "
            f"{r.pct[k]:6.1f} +- {r.ci95_pct[k]:4.1f} %"
        )
    lines.append(
        f"  points {r.points} x orientations {r.orientations}, starts {r.n_starts}, "
        f"seed {r.seed}, {r.seconds:.1f} s (intervals: 95 %)"
    )
    return "\n".join(lines)


#: Options only the manifold technique reads (the local techniques start from the design
#: configuration), with their defaults; and the default of --orientations (Algorithm B only).
_SEARCH_DEFAULTS = {"starts": 8, "effort": 1, "fiber_starts": 128, "fiber_cloud": 1_000_000}
_ORIENTATIONS = 8


def _check_read_options(args: argparse.Namespace) -> None:
    """Refuse options the chosen algorithm or technique would ignore; fill in the defaults."""
    if args.algorithm == "A" and args.orientations is not None:
        raise InvalidArgumentError(
            "--orientations is only read by --algorithm B (Algorithm A samples one orientation "
            "per position); drop it or use --algorithm B",
            args.orientations,
        )
    given = [k for k in _SEARCH_DEFAULTS if getattr(args, k) is not None]
    if args.technique != "manifolds" and given:
        names = ", ".join("--" + k.replace("_", "-") for k in given)
        raise InvalidArgumentError(
            f"{names} only tune{'s' if len(given) == 1 else ''} the manifold search; "
            f"--technique {args.technique} starts from the design configuration and ignores "
            f"{'it' if len(given) == 1 else 'them'}",
            given[0],
        )
    for k, v in _SEARCH_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, v)
    if args.orientations is None:
        args.orientations = _ORIENTATIONS


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
    from fault_tolerant_design.analysis.volumes.setup import (
        MAX_ADAPTIVE_POINTS,
        check_target_ci,
        check_volume_work,
        prepare_volumes,
    )
    from fault_tolerant_design.engine.loading import load_robot

    _check_read_options(args)
    points = (args.points or 256) if args.target_ci is None else None
    if args.target_ci is not None:
        check_target_ci(args.target_ci)
    check_volume_work(  # every option's product, before the robot, the clouds or a worker
        MAX_ADAPTIVE_POINTS if points is None else points,
        n_orientations=args.orientations,
        n_cloud=args.cloud,
        n_starts=args.starts,
        effort=args.effort,
        fiber_starts=args.fiber_starts,
        fiber_cloud=args.fiber_cloud,
        chunk_points=256,
        algorithm=args.algorithm,
        technique=args.technique,
    )
    config = execution_config(args)
    robot = apply_limit_options(load_robot(args.robot), args)  # bad robots fail here, first
    ctx = prepare_volumes(
        robot,
        algorithm=args.algorithm,
        n_orientations=args.orientations,
        k_threshold=args.k_threshold,
        technique=args.technique,
        n_cloud=args.cloud,
        n_starts=args.starts,
        effort=args.effort,
        fiber_starts=args.fiber_starts,
        fiber_cloud=args.fiber_cloud,
        measure=args.measure,  # prepare_volumes refuses a bad name, listing the valid ones
        chunk_points=-(-points // -(-points // 256)) if points is not None else 256,
        seed=args.seed,
    )
    total = None if points is None else -(-points // ctx.chunk_points) * ctx.chunk_points
    with execution_progress(total, "volumes") as monitor:
        drained = last_until_interrupt(
            iter_volumes(
                ctx, points=points, target_ci=args.target_ci, execution=config, monitor=monitor
            )
        )

    def show(r: VolumeResult) -> dict[str, object] | str:
        return {**r.to_dict(), "joint_limits": limits_summary(robot)} if args.json else summary(r)

    return finish_estimate("volumes", drained, show, done=lambda r: f"{r.points} positions")
