"""``ftd permutations JAC [--limit N] [--urdf-dir DIR] [--write SPEC] [--seed S] [--json]
[--workers N | --scheduler ADDRESS] [--checkpoint DIR | --resume DIR]``.

Every column order of a 6 x n revolute Jacobian through the DH solver and the maximum-reach search
(Section 7.4.1, Figure 32); the min / median / max designs chosen by the data, ties as ties.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES, load_jacobian
from fault_tolerant_design.design.catalog import write_design
from fault_tolerant_design.design.column_order_runs import run_column_order_sweep
from fault_tolerant_design.design.column_orders import (
    MAX_ORDERS,
    MAX_UNLIMITED_JOINTS,
    ColumnOrderSweep,
    order_count,
)
from fault_tolerant_design.design.dh_from_jacobian import nearest_revolute_jacobian
from fault_tolerant_design.design.reference_designs import order_design
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.io import check_output_dir

from .common import add_seed_option, emit_json, positive_int
from .execution_options import (
    add_execution_options,
    execution_config,
    execution_progress,
    warn_corrupt_chunks,
)

_CHOICES = ("min", "median", "max", "ties", "all")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "permutations",
        help="all n! column orders of a Jacobian as arms, ordered by maximum reach (Figure 32)",
        description="Solve the DH parameters of every column order of a 6 x n revolute Jacobian "
        "(Chapter 3), find each arm's maximum reach R_max (dense cloud, then local "
        "maximisation, batched over designs) and report the min / median / max designs.",
    )
    p.add_argument(
        "jac",
        metavar="JAC",
        help=f"6 x n Jacobian: built-in name ({', '.join(JACOBIAN_NAMES)}) or a .npy/.csv/.json "
        "file",
    )
    p.add_argument(
        "--limit",
        type=positive_int,
        metavar="N",
        help=f"sweep only the first N orders (required for n > {MAX_UNLIMITED_JOINTS}; at most "
        f"{MAX_ORDERS})",
    )
    add_seed_option(p, "seed of the configuration cloud")
    p.add_argument(
        "--urdf-dir", metavar="DIR", help="write the selected designs as URDF + sidecar to DIR"
    )
    p.add_argument(
        "--write",
        metavar="SPEC",
        default="min,median,max",
        help="with --urdf-dir: comma-separated subset of min, median, max, ties (every design "
        "tied with them), all (default min,median,max)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_execution_options(p)
    p.set_defaults(func=run)


def _selection(spec: str) -> list[str]:
    tokens = [t for t in spec.replace(" ", "").split(",") if t]
    bad = [t for t in tokens if t not in _CHOICES]
    if bad or not tokens:
        raise InvalidArgumentError(
            f"--write {spec!r}: unknown item(s) {bad}; valid: {', '.join(_CHOICES)}", spec
        )
    return tokens


def _picked(tokens: list[str], s: ColumnOrderSweep) -> list[tuple[str, int]]:
    out: dict[int, str] = {}
    for t in tokens:
        if t == "all":
            for i in range(len(s.R_max)):
                out.setdefault(i, "order")
        elif t == "ties":
            for k in ("min", "median", "max"):
                for i in s.ties[k]:
                    out.setdefault(i, f"{k}_tie")
        else:
            out[s.chosen(t)] = t
    return [(label, i) for i, label in sorted(out.items())]


def run(args: argparse.Namespace) -> int:
    J = load_jacobian(args.jac)
    n = J.shape[1]
    if args.limit is not None or n <= MAX_UNLIMITED_JOINTS:
        order_count(n, args.limit)  # too many orders: refused before the solver runs
    nearest_revolute_jacobian(J)  # not revolute: error before any work
    tokens = _selection(args.write) if args.urdf_dir else []
    out_dir = None
    if args.urdf_dir is not None:  # refuse an unwritable place before the work
        out_dir = check_output_dir(args.urdf_dir, "--urdf-dir")
    if out_dir is not None and not out_dir.is_dir():
        raise InputFileError(
            f"--urdf-dir {str(out_dir)!r} is not an existing directory", str(out_dir)
        )
    if args.limit is None and n > MAX_UNLIMITED_JOINTS:
        raise InvalidArgumentError(
            f"{n} columns have {math.factorial(n)} orders; pass --limit N for n > "
            f"{MAX_UNLIMITED_JOINTS}",
            n,
        )
    total = order_count(n, args.limit)  # at most MAX_ORDERS, before any worker or cloud
    config = execution_config(args)
    with execution_progress(total, "column orders") as monitor:
        sweep, timings = run_column_order_sweep(
            J, limit=args.limit, seed=args.seed, execution=config, monitor=monitor
        )
    warn_corrupt_chunks("permutations", timings.to_dict())
    stem = Path(args.jac).stem if args.jac not in JACOBIAN_NAMES else args.jac
    written: list[str] = []
    if out_dir is not None:
        for label, i in _picked(tokens, sweep):
            order = [int(c) for c in sweep.orders[i]]
            name = f"{stem}_" + "-".join(map(str, order))
            note = f"ftd permutations {args.jac}: {label} R_max of {len(sweep.R_max)} orders"
            des = order_design(name, stem, J, order, float(sweep.R_max[i]), note)
            written.extend(str(p) for p in write_design(des, out_dir))
    if args.json:
        out = sweep.to_dict()
        out["written"] = written
        out["timings"] = timings.to_dict()
        emit_json(out)
        return 0
    lines = [f"{len(sweep.R_max)} column orders of {args.jac} (seed {sweep.seed}):"]
    for k in ("min", "median", "max"):
        e = sweep.entry(sweep.chosen(k))
        ties = len(sweep.ties[k])
        lines.append(
            f"  {k:>6}: R_max = {e['R_max']:.6f} m, order {','.join(map(str, e['order']))}"
            + (f" ({ties} designs tied within {sweep.tie_tolerance:g} m)" if ties > 1 else "")
        )
    if written:
        lines.append(f"  wrote {len(written)} files to {out_dir}")
    print("\n".join(lines))
    return 0
