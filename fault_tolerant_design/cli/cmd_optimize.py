"""``ftd optimize FAMILY --objective NAME [--objective NAME:min ...] [--jacobian JAC]
[--task FILE] [--budget N] [--seed S] [--out DIR] [--study FILE | --resume STUDY] [--json]
[--workers N | --scheduler ADDRESS]``.

Multi-objective design search over a design family (:mod:`fault_tolerant_design.analysis.design_search`):
the Pareto front of real arms, every candidate in an optuna SQLite study. ``--out DIR`` writes
``front.json``, ``front.csv``, ``candidates.json``, ``candidates.csv``, ``study.db``, the Pareto
plot ``front.png`` (two or more objectives) and each candidate's URDF + sidecar under
``DIR/urdf/``.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES

from .common import (
    add_seed_option,
    emit_json,
    nonnegative_float,
    nonnegative_int,
    positive_int,
    progress_bar,
)
from .execution_options import add_execution_options, execution_config

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.design_search import Family, OptimizationResult

_FAMILIES = ("planar", "column-orders", "positioning")
_OBJECTIVES = ("ft", "ft3d", "reach", "motion", "size", "k-design", "coverage")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "optimize",
        help="multi-objective design search over a design family: the Pareto front of arms",
        description="Search a design family (planar: the distinct planar arms of a 2 x n "
        "Jacobian; column-orders: the n! column orders of a 6 x n Jacobian as DH arms; positioning: "
        "the beta family of 4R positioning arms of Chapter 6) for the "
        "Pareto front of the named objectives, each maximised unless written NAME:min. Seeded "
        "(the same seed gives the same front at any --workers); every evaluation is kept in an "
        "optuna SQLite study that --resume continues.",
    )
    p.add_argument("family", metavar="FAMILY", help=f"design family: {', '.join(_FAMILIES)}")
    p.add_argument(
        "--objective",
        action="append",
        metavar="NAME",
        required=True,
        help=f"objective ({', '.join(_OBJECTIVES)}), maximised unless NAME:min; repeat for several",
    )
    p.add_argument(
        "--jacobian",
        metavar="JAC",
        default=None,
        help=f"the family's Jacobian: built-in name ({', '.join(JACOBIAN_NAMES)}) or a "
        ".npy/.csv/.json file (default: eq41 for planar, eq98 for column-orders; positioning: eq46)",
    )
    p.add_argument(
        "--task",
        metavar="FILE",
        default=None,
        help="JSON task file with a region (box, sphere or points; positioning only): ft is "
        "then the fault-tolerant share of the region",
    )
    p.add_argument("--budget", type=positive_int, default=100, metavar="N",
                   help="most candidates to evaluate (default 100)")  # fmt: skip
    p.add_argument("--batch", type=positive_int, default=16, metavar="N",
                   help="candidates per proposal batch (default 16; the front depends on it)")  # fmt: skip
    p.add_argument("--fidelity", type=nonnegative_int, default=None, metavar="R",
                   help="fidelity level of the front (default: the family's)")  # fmt: skip
    p.add_argument("--min-fidelity", type=nonnegative_int, default=None, metavar="R",
                   help="first level of every candidate (successive halving; default 0 for "
                   "the Monte Carlo ft of column-orders and positioning, else --fidelity)")  # fmt: skip
    p.add_argument("--tie-tolerance", type=nonnegative_float, default=1e-5, metavar="X",
                   help="objective differences counted as ties on the front (default 1e-5)")  # fmt: skip
    add_seed_option(p, "seed of the search and of every candidate's evaluation")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write tables, URDFs and the study (DIR/study.db) to DIR")  # fmt: skip
    p.add_argument("--urdf", choices=("all", "front", "none"), default="all",
                   help="with --out: URDF + sidecar for every candidate (default), the front "
                   "or none")  # fmt: skip
    store = p.add_mutually_exclusive_group()
    store.add_argument("--study", metavar="FILE", default=None,
                       help="new SQLite study file (default DIR/study.db with --out, else "
                       "in memory)")  # fmt: skip
    store.add_argument("--resume", dest="resume_study", metavar="STUDY", default=None,
                       help="continue the study in this SQLite file (same settings)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_execution_options(p, checkpoints=False)
    p.set_defaults(func=run)


def _name(result: OptimizationResult, number: int) -> str:
    return f"{result.family.replace('-', '_')}_{number:04d}"


def _write_urdfs(result: OptimizationResult, fam: Family, out: Path, which: str) -> dict[int, str]:
    from fault_tolerant_design.design.catalog import write_design
    from fault_tolerant_design.design.reference_designs import ReferenceDesign

    if which == "none":
        return {}
    folder = out / "urdf"
    folder.mkdir(exist_ok=True)
    picked = result.front if which == "front" else result.candidates
    paths: dict[int, str] = {}
    for c in picked:
        source = {
            "family": result.family,
            "jacobian": result.jacobian,
            "design": c.design,
            "objectives": {k: v.to_dict() for k, v in c.objectives.items()},
            "method": "analysis.design_search.optimize",
        }
        design = ReferenceDesign(_name(result, c.number), fam.dh(c.params), fam.task, source)
        paths[c.number] = str(write_design(design, folder)[0])
    return paths


def _csv(result: OptimizationResult, cands: Any, on_front: set[int]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = [o.name for o in result.objectives]
    w.writerow(["number", "index", "batch", "rung", "front", "design",
                *[x for n in names for x in (n, f"{n}_se")]])  # fmt: skip
    for c in cands:
        row: list[Any] = [c.number, c.index, c.batch, c.rung, int(c.number in on_front)]
        row.append(" ".join(f"{k}={v}" for k, v in c.design.items()))
        for n in names:
            v = c.objectives[n]
            row += ["" if math.isnan(v.value) else repr(v.value), "" if v.se is None else v.se]
        w.writerow(row)
    return buf.getvalue()


def _write_tables(result: OptimizationResult, out: Path, obj: dict[str, Any]) -> None:
    from fault_tolerant_design.io import atomic_write_json, atomic_write_text

    on_front = {c.number for c in result.front}
    atomic_write_json(out / "front.json", obj)
    atomic_write_json(out / "candidates.json", [c.to_dict() for c in result.candidates])
    atomic_write_text(out / "front.csv", _csv(result, result.front, on_front))
    atomic_write_text(out / "candidates.csv", _csv(result, result.candidates, on_front))


def _lines(result: OptimizationResult) -> list[str]:
    labels = [o.label for o in result.objectives]
    lines = [
        f"{result.family} ({result.jacobian}): {result.n_evaluated} candidates evaluated "
        f"(budget {result.budget}, seed {result.seed}, fidelity {result.min_rung}..{result.rung}, "
        f"{result.n_promoted} promotions); front of {len(result.front)} for {', '.join(labels)}",
    ]
    for c in result.front:
        vals = "  ".join(
            f"{k}={v.value:.6g}" + ("" if not v.se else f"±{v.se:.2g}")
            for k, v in c.objectives.items()
        )
        design = " ".join(
            f"{k}={v}" for k, v in c.design.items() if k in ("order", "number", "label")
        )
        lines.append(f"  #{c.number:<5} {design:<32} {vals}")
    lines.append(f"  study: {result.study or 'in memory (use --out or --study to keep it)'}")
    if result.note:
        lines.append(f"  note: {result.note}")
    return lines


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.design_search import load_task, make_family, optimize
    from fault_tolerant_design.io import check_output_dir

    out = check_output_dir(args.out, "--out") if args.out is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    config = execution_config(args)
    region = load_task(args.task) if args.task is not None else None
    fam = make_family(args.family, args.jacobian, region)
    storage = args.resume_study or args.study
    if storage is None and out is not None:
        storage = str(out / "study.db")
    total = args.budget if fam.pool_size is None else min(args.budget, fam.pool_size)
    with progress_bar(total, "candidates") as advance:
        result = optimize(
            fam, args.objective, budget=args.budget, seed=args.seed, batch=args.batch,
            rung=args.fidelity, min_rung=args.min_fidelity, tie_tolerance=args.tie_tolerance,
            storage=storage, resume=args.resume_study is not None,
            execution=config if config.backend != "in-process" else None, progress=advance,
        )  # fmt: skip
    obj = result.to_dict()
    urdfs = _write_urdfs(result, fam, out, args.urdf) if out is not None else {}
    for entry in obj["front"]:
        entry["urdf"] = urdfs.get(entry["number"])
    if out is not None:
        if len(result.objectives) >= 2:
            from fault_tolerant_design.report.figures_optimize import plot_front

            obj["plot"] = str(plot_front(result, out / "front.png"))
        _write_tables(result, out, obj)
    if args.json:
        emit_json(obj)
    else:
        print("\n".join(_lines(result)))
    return 0
