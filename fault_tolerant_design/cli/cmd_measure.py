"""``ftd measure JAC [--failures K] [--measure M] [--json]``: local fault tolerance of a Jacobian."""

from __future__ import annotations

import argparse

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES, load_jacobian
from fault_tolerant_design.core.local_measures import (
    LOCAL_MEASURES,
    check_measure,
    relative_manipulability_after_failure,
)
from fault_tolerant_design.core.measure_report import measure

from .common import emit_json, positive_int


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "measure",
        help="K, singular values and the optimality verdict of a Jacobian",
        description="Local fault tolerance of a Jacobian: K for k locked joints (eq 5), the value "
        "after every failure set, the critical set(s), singular values, isotropy, the bound of "
        "eq 6 and the optimality verdict.",
    )
    p.add_argument(
        "jac",
        metavar="JAC",
        help=f"built-in name ({', '.join(JACOBIAN_NAMES)}) or a .npy/.csv/.json file",
    )
    p.add_argument(
        "--failures",
        type=positive_int,
        default=1,
        metavar="K",
        help="simultaneously locked joints (default 1)",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        default=1e-6,
        help="relative tolerance of the verdict (default 1e-6)",
    )
    p.add_argument(
        "--measure",
        default="k",
        metavar="M",
        help=f"local measure to report: {' or '.join(LOCAL_MEASURES)} (default k); "
        "relative-manipulability is min over failure sets of prod sigma(^F J) / prod sigma(J)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    name = check_measure(args.measure)  # a bad name lists the valid ones
    J = load_jacobian(args.jac)
    rep = measure(J, args.failures, tolerance=args.tolerance)
    if name == "k":
        values = rep.sigma_after_failure
    else:
        values = relative_manipulability_after_failure(J, rep.failures)
    if args.json:
        emit_json(
            {
                **rep.to_dict(),
                "measure": name,
                "value": float(values.min()),
                "measure_after_failure": [float(v) for v in values],
            }
        )
        return 0
    m, n = rep.shape
    lines = [
        f"Jacobian {args.jac}: {m} x {n}, {rep.failures} locked joint(s)",
        f"  K = {rep.K:.6g}" + ("  (rank-deficient J)" if rep.rank_deficient else ""),
        "  singular values: " + ", ".join(f"{s:.6g}" for s in rep.sigma),
        f"  isotropy sigma_m/sigma_1 = {rep.isotropy:.6g}",
        "  bound sigma*sqrt((n-m)/n) = "
        + (
            f"{rep.bound:.6g}"
            if rep.bound is not None
            else (
                "undefined (the bound of eq 6 is for one failure)"
                if rep.failures > 1
                else "undefined (J is not isotropic)"
            )
        ),
        "  sigma_m after failure:",
    ]
    for fs, v in zip(rep.failure_sets.tolist(), rep.sigma_after_failure, strict=True):
        mark = "  <- critical" if tuple(fs) in rep.critical else ""
        lines.append(f"    locked {','.join(map(str, fs)):>8}: {v:.6g}{mark}")
    lines.append(
        f"  optimally fault tolerant: {'yes' if rep.optimal else 'no'} (criteria: isotropic, equal column "
        f"norms, equal null-space row norms; relative tolerance {rep.tolerance:g})"
    )
    lines.extend(f"    - {r}" for r in rep.reasons)
    if name != "k":
        lines.append(f"  {name} = {values.min():.6g} (worst over failure sets):")
        for fs, v in zip(rep.failure_sets.tolist(), values, strict=True):
            lines.append(f"    locked {','.join(map(str, fs)):>8}: {v:.6g}")
    print("\n".join(lines))
    return 0
