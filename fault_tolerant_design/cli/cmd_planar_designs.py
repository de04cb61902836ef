"""``ftd planar-designs JAC [--json]``: the distinct planar arms of a planar Jacobian."""

from __future__ import annotations

import argparse

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES, load_jacobian
from fault_tolerant_design.core.signed_permutations import signed_permutation_count
from fault_tolerant_design.design.planar_designs import MAX_PLANAR_JOINTS, planar_designs

from .common import emit_json, progress_bar


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "planar-designs",
        help="the physically distinct planar arms of a 2 x n Jacobian (Tables 2 and 3)",
        description="Apply all n! 2^n signed column permutations to a planar Jacobian and list "
        "the physically distinct arms (equal link lengths = same arm; base rotations and mirror "
        "images are the same arm): link lengths, design joint angles, reach and the signed "
        "permutations yielding each. eq32 is numbered as Table 2, eq41 as Table 3.",
    )
    p.add_argument(
        "jac",
        metavar="JAC",
        help=f"built-in name ({', '.join(JACOBIAN_NAMES)}) or a .npy/.csv/.json file (2 x n)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _length(x: float, width: int = 7) -> str:
    """A length [m]: 4 decimals, or 4 significant digits far from 1 (1e308, 1e-308 scalings)."""
    return f"{x:{width}.4f}" if x == 0 or 1e-3 <= abs(x) < 1e4 else f"{x:{width}.4g}"


def run(args: argparse.Namespace) -> int:
    J = load_jacobian(args.jac)
    n_cols = J.shape[1]
    if J.shape[0] == 2 and 2 <= n_cols <= MAX_PLANAR_JOINTS:
        with progress_bar(signed_permutation_count(n_cols), "signed permutations") as advance:
            designs = planar_designs(J, progress=advance)
    else:
        designs = planar_designs(J)  # raises the library's error for a wrong shape
    if args.json:
        emit_json({"jacobian": args.jac, "designs": [d.to_dict() for d in designs]})
        return 0
    n = J.shape[1]
    total = sum(len(d.permutations) for d in designs)
    wa, wt = 8 * n - 1, 9 * n - 1
    lines = [
        f"Jacobian {args.jac}: 2 x {n}, {total} signed permutations -> {len(designs)} distinct "
        "planar arm(s)",
        f"  {'#':>3}  {'from':<16} {'link lengths a_i [m]':>{wa}}  "
        f"{'theta_i [deg]':>{wt}}  {'reach [m]':>9}  perms  configs",
    ]
    for d in designs:
        a = " ".join(_length(x) for x in d.link_lengths)
        t = " ".join(f"{x:8.2f}" for x in d.theta_deg)
        lines.append(
            f"  {d.number:>3}  {d.label:<16} {a:<{wa}}  {t:<{wt}}  {_length(d.reach, 9)}  "
            f"{len(d.permutations):>5}  {len(d.configurations):>7}"
        )
    lines.append(
        "  perms: signed column permutations giving the arm; configs: its distinct design\n"
        "  configurations (up to base rotation and mirror image). --json lists them."
    )
    print("\n".join(lines))
    return 0
