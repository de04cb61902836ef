"""``ftd reproduce [--out DIR] [--quick] [--seed S] [--only SECTIONS]``."""

from __future__ import annotations

import argparse

from fault_tolerant_design.errors import InvalidArgumentError

from .common import add_seed_option, new_bar, progress_bar


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "reproduce",
        help="regenerate the reference's tables and figures beside the published values",
        description="Regenerate every table and figure of the reference that the toolkit "
        "computes, beside the published values, into DIR (report.md, report.html, results.json, "
        "figures/, urdf/, viewer/).",
    )
    p.add_argument("--out", default="report", metavar="DIR", help="output directory (report/)")
    p.add_argument("--quick", action="store_true", help="small samples (what CI runs)")
    add_seed_option(p, "base seed")
    p.add_argument("--only", default=None, metavar="SECTIONS", help="comma-separated section keys")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.io import check_output_dir
    from fault_tolerant_design.report.runner import reproduce, section_names

    only = None
    if args.only is not None:
        only = [s.strip() for s in args.only.split(",") if s.strip()]
        if not only:
            raise InvalidArgumentError(
                f"--only {args.only!r} names no section; valid: {', '.join(section_names())}",
                args.only,
            )
        unknown = [s for s in only if s not in section_names()]
        if unknown:
            raise InvalidArgumentError(
                f"--only: unknown section(s) {', '.join(unknown)}; valid: "
                f"{', '.join(section_names())}",
                unknown,
            )
    check_output_dir(args.out, "--out")
    total = len(only) if only else len(section_names())
    with new_bar(total, "reproduce") as bar:
        started: list[str] = []

        def progress(key: str) -> None:
            if started:
                bar.update(1)
            started.append(key)
            bar.set_postfix_str(key)

        res = reproduce(
            args.out,
            quick=args.quick,
            seed=args.seed,
            only=only,
            progress=progress,
            progress_factory=progress_bar,
        )
        bar.update(1)
    print(
        f"report written to {res.out_dir}/report.md: {res.n_items} published values reproduced, "
        f"{res.n_within} within tolerance, {res.n_differing} differing (docs/errata.md), "
        f"{res.n_withheld} withheld by the reference"
    )
    if res.errata:
        print("differing items explained in the errata: " + "; ".join(res.errata))
    print(f"total {sum(res.seconds.values()):.0f} s")
    return 0
