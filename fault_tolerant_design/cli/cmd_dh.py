"""``ftd dh``: DH parameters of an arm with a given Jacobian, or of an existing URDF arm.

``ftd dh JAC [--columns LIST] [--convention away|positive] [--tolerance X] [--json] [--urdf PATH]``
``ftd dh --from-urdf FILE --q LIST [--degrees] [--tool-frame NAME] [--json] [--urdf PATH]``
"""

from __future__ import annotations

import argparse

import numpy as np

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES, load_jacobian
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import check_output_file

from .common import dh_table_lines, emit_json, finite_numbers


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "dh",
        help="DH parameters of an arm with a given Jacobian (Chapter 3), optionally as URDF",
        description="Compute the Denavit-Hartenberg parameters of a revolute arm whose Jacobian "
        "at its design configuration equals JAC up to a rotation of the base frame (Chapter 3), "
        "or of an existing URDF arm at a configuration (--from-urdf).",
    )
    p.add_argument(
        "jac",
        metavar="JAC",
        nargs="?",
        help=f"6 x n Jacobian: built-in name ({', '.join(JACOBIAN_NAMES)}) or a .npy/.csv/.json "
        "file",
    )
    p.add_argument(
        "--columns",
        metavar="LIST",
        help="signed permutation applied to the columns first, e.g. 1,2,-5,7,4,3,6",
    )
    p.add_argument(
        "--convention",
        choices=("away", "positive"),
        default="away",
        help="sign of x_i: 'away' (Section 3.2.1, a_i >= 0; the reference's tables; default) or "
        "'positive' (Section 3.2.3, alpha_i >= 0)",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        default=None,
        metavar="X",
        help="largest accepted violation of ||w_i|| = 1 and v_i . w_i = 0 (default 1e-3); the "
        "nearest exact revolute Jacobian is solved",
    )
    p.add_argument("--from-urdf", metavar="FILE", help="read an existing serial revolute arm")
    p.add_argument(
        "--q", metavar="LIST", help="with --from-urdf: comma-separated joint values [rad]"
    )
    p.add_argument("--degrees", action="store_true", help="with --from-urdf: --q is in degrees")
    p.add_argument(
        "--tool-frame",
        metavar="NAME",
        help="with --from-urdf: tool frame (URDF link or joint name; default the last link)",
    )
    p.add_argument("--urdf", metavar="PATH", help="also write the arm as URDF to PATH")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _parse_q(text: str | None, degrees: bool) -> np.ndarray:
    if text is None:
        raise InvalidArgumentError("--from-urdf needs --q LIST (the joint values)", None)
    items = [t for t in text.replace(" ", "").split(",") if t != ""]
    q = np.array(finite_numbers(items, f"--q {text!r}", " (give comma-separated joint values)"))
    return np.deg2rad(q) if degrees else q


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.design.dh_from_jacobian import (
        DEFAULT_REVOLUTE_TOLERANCE,
        dh_from_jacobian,
    )

    tol = DEFAULT_REVOLUTE_TOLERANCE if args.tolerance is None else args.tolerance
    if args.urdf is not None:
        check_output_file(args.urdf, "--urdf")
    if args.from_urdf is not None:
        if args.jac is not None or args.columns is not None:
            raise InvalidArgumentError(
                "give either JAC (with --columns) or --from-urdf FILE --q LIST, not both", args.jac
            )
        from fault_tolerant_design.engine.urdf_dh import dh_from_urdf

        reading = dh_from_urdf(
            args.from_urdf,
            _parse_q(args.q, args.degrees),
            tool_frame=args.tool_frame,
            convention=args.convention,
            tolerance=tol,
        )
        sol = reading.solution
        source = {
            "urdf": str(args.from_urdf),
            "tool_frame": reading.tool_frame,
            "q_rad": reading.q.tolist(),
            "joints": list(reading.joint_names),
            "convention": sol.convention,
        }
        title = f"URDF {args.from_urdf} at q = {np.round(reading.q, 6).tolist()} rad, tool frame {reading.tool_frame}"
    else:
        if args.jac is None:
            raise InvalidArgumentError("give a Jacobian JAC or --from-urdf FILE --q LIST", None)
        for opt in ("q", "tool_frame", "degrees"):
            if getattr(args, opt) not in (None, False):
                raise InvalidArgumentError(
                    f"--{opt.replace('_', '-')} is only valid with --from-urdf", opt
                )
        J = load_jacobian(args.jac)
        sol = dh_from_jacobian(J, columns=args.columns, convention=args.convention, tolerance=tol)
        source = {
            "jacobian": str(args.jac),
            "columns": list(sol.columns),
            "convention": sol.convention,
            "residual": sol.residual,
        }
        title = f"Jacobian {args.jac}, columns {','.join(map(str, sol.columns))}"
    if args.urdf is not None:
        from pathlib import Path

        from fault_tolerant_design.design.urdf import dh_to_urdf
        from fault_tolerant_design.io import atomic_write_text

        name = Path(args.urdf).stem or "arm"
        atomic_write_text(args.urdf, dh_to_urdf(sol.dh, name, source=source))
    d = sol.dh.to_dict()
    if args.json:
        emit_json(
            {
                **d,  # alpha_deg, a, d, theta_deg
                "convention": sol.convention,
                "residual": sol.residual,
                "columns": list(sol.columns),
                **({"urdf": str(args.urdf)} if args.urdf is not None else {}),
            }
        )
        return 0
    lines = [
        f"DH parameters ({sol.convention} convention) of {title}",
        f"  residual to the nearest exact revolute Jacobian: {sol.residual:.3g}",
        *dh_table_lines(d),
    ]
    if "joint_types" in d:  # a mixed arm: prismatic joints' variable is d
        lines.append(f"  joint types: {', '.join(d['joint_types'])}")
    if args.urdf is not None:
        lines.append(f"  URDF written to {args.urdf} (design q = theta)")
    print("\n".join(lines))
    return 0
