"""``ftd synthesize``: optimal revolute Jacobians from seeded random starts (Section 7.2, 8.2).

``ftd synthesize [--rows M | --task NAME] --joints N --approach isotropy|max-k [--starts N]
[--seed S] [--method auto|SLSQP|trust-constr] [--json]``
"""

from __future__ import annotations

import argparse

from fault_tolerant_design.design.equivalence import synthesis_study
from fault_tolerant_design.design.synthesis import APPROACHES, METHODS, TASK_ROWS
from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError

from .common import add_seed_option, emit_json, positive_int, progress_bar


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "synthesize",
        help="synthesise optimally fault-tolerant revolute Jacobians (eqs 98, 99; 6 x 8 too)",
        description="Find m x n Jacobians whose columns are revolute (m = 6: ||v|| = ||w|| = 1, "
        "v . w = 0) by approach 1 (closest to isotropic, eq 98) or approach 2 (max K with equal "
        "post-failure values and equal null-space row norms, eq 99) from seeded random starts; "
        "cluster the optima into families J2 = Q J1 S and compare with the printed matrices.",
    )
    p.add_argument("--rows", type=int, default=None, help="task rows m: 2, 3 or 6 (default 6)")
    p.add_argument(
        "--task", default=None, help=f"task name instead of --rows: {', '.join(TASK_ROWS)}"
    )
    p.add_argument("--joints", type=int, default=7, help="joints n > m (default 7)")
    p.add_argument(
        "--approach", default="isotropy", help=f"{' | '.join(APPROACHES)} (default isotropy)"
    )
    p.add_argument("--starts", type=positive_int, default=8, help="random starts (default 8)")
    add_seed_option(p, "seed of the starts")
    p.add_argument("--method", default="auto", help=f"{' | '.join(METHODS)} (default auto)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _rows(args: argparse.Namespace) -> int:
    """Task rows from ``--rows`` or ``--task`` (both: they must agree)."""
    if args.task is None:
        return 6 if args.rows is None else int(args.rows)
    if args.task not in TASK_ROWS:
        raise UnknownNameError(
            f"unknown task {args.task!r}; valid: {', '.join(TASK_ROWS)}", args.task
        )
    want = TASK_ROWS[args.task]
    if args.rows is not None and args.rows != want:
        raise InvalidArgumentError(
            f"--rows {args.rows} and --task {args.task} ({want} rows) contradict each other; "
            "give one of them",
            args.rows,
        )
    return want


def run(args: argparse.Namespace) -> int:
    rows = _rows(args)
    if args.approach not in APPROACHES:
        raise UnknownNameError(
            f"unknown approach {args.approach!r}; valid: {', '.join(APPROACHES)}", args.approach
        )
    with progress_bar(max(int(args.starts), 0), "starts") as advance:
        st = synthesis_study(
            rows=rows,
            joints=args.joints,
            approach=args.approach,
            starts=args.starts,
            seed=args.seed,
            method=args.method,
            progress=advance,
        )
    if args.json:
        emit_json(st.to_dict())
        return 0
    b = st.best
    lines = [
        f"{rows} x {args.joints}, approach {args.approach}, {st.starts} starts (seed {st.seed}):",
        f"  best K = {b.K:.6f} (eq 6 bound {st.bound:.6f}); sigma "
        + ", ".join(f"{s:.4f}" for s in b.sigma),
        f"  objective {b.objective:.6g}, constraint residual {b.residual:.2e}",
        f"  {len(st.clusters)} famil{'y' if len(st.clusters) == 1 else 'ies'} of optima "
        "(J2 = Q J1 S): " + ", ".join(str(len(c.members)) for c in st.clusters),
    ]
    if st.printed is not None:
        pc = st.printed
        lines.append(
            f"  vs printed {pc.name} (K {pc.K_printed:.4f}): aligned distance {pc.distance:.2e} "
            f"(max entry {pc.max_entry_error:.2e}), columns {','.join(map(str, pc.columns))}"
        )
    print("\n".join(lines))
    return 0
