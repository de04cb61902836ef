"""``ftd reproduce [--out DIR] [--quick] [--seed S] [--only SECTIONS] [--workers N]``."""

from __future__ import annotations

import argparse
import time
from typing import Any

from fault_tolerant_design.errors import InvalidArgumentError

from .common import add_seed_option, new_bar, positive_int, progress_bar
from .execution_options import Terminated, sigterm_as_interrupt

#: ``--workers`` when not given: sections one after the other in this process.
DEFAULT_WORKERS = 1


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
    p.add_argument(
        "--workers",
        type=positive_int,
        default=DEFAULT_WORKERS,
        metavar="N",
        help="run the sections on N worker processes (results.json is the same for every N; "
        f"default {DEFAULT_WORKERS})",
    )
    p.set_defaults(func=run)


def _only(text: str | None) -> list[str] | None:
    """The ``--only`` keys, checked (one line naming the valid keys otherwise)."""
    from fault_tolerant_design.report.runner import section_names

    if text is None:
        return None
    only = [s.strip() for s in text.split(",") if s.strip()]
    if not only:
        raise InvalidArgumentError(
            f"--only {text!r} names no section; valid: {', '.join(section_names())}", text
        )
    unknown = [s for s in only if s not in section_names()]
    if unknown:
        raise InvalidArgumentError(
            f"--only: unknown section(s) {', '.join(unknown)}; valid: {', '.join(section_names())}",
            unknown,
        )
    return only


def _sections_bar(bar: Any) -> tuple[Any, Any]:
    """``(started, finished)`` callbacks: the bar counts finished sections and names the
    running ones."""
    running: list[str] = []

    def started(key: str) -> None:
        running.append(key)
        bar.set_postfix_str(", ".join(running))

    def finished(key: str) -> None:
        running.remove(key)
        bar.set_postfix_str(", ".join(running), refresh=False)
        bar.update(1)

    return started, finished


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.io import check_output_dir
    from fault_tolerant_design.report.runner import reproduce, section_names

    only = _only(args.only)
    check_output_dir(args.out, "--out")
    total = len(only) if only else len(section_names())
    t0 = time.perf_counter()
    with new_bar(total, "reproduce") as bar, sigterm_as_interrupt() as terminated:
        started, finished = _sections_bar(bar)
        try:
            res = reproduce(
                args.out,
                quick=args.quick,
                seed=args.seed,
                only=only,
                progress=started,
                progress_factory=progress_bar if args.workers == 1 else None,
                workers=args.workers,
                done=finished,
            )
        except KeyboardInterrupt as exc:
            if terminated() and not isinstance(exc, Terminated):
                raise Terminated(str(exc)) from None  # the runner caught SIGTERM's interrupt
            raise
    print(
        f"report written to {res.out_dir}/report.md: {res.n_items} published values reproduced, "
        f"{res.n_within} within tolerance, {res.n_differing} differing (docs/errata.md), "
        f"{res.n_withheld} withheld by the reference"
    )
    if res.errata:
        print("differing items explained in the errata: " + "; ".join(res.errata))
    wall = time.perf_counter() - t0
    print(f"total {wall:.0f} s ({sum(res.seconds.values()):.0f} s of sections, {args.workers} "
          f"worker{'s' if args.workers > 1 else ''})")  # fmt: skip
    return 0
