#!/usr/bin/env python3
"""Benchmark: ``ftd reproduce --quick`` serial against ``--workers N``, alternated.

Usage: python benchmarks/bench_reproduce.py [--workers N] [--repeat R] [--only SECTIONS]
       [--seed S] [--out DIR] [--json]

Runs the report ``R`` times serially and ``R`` times with ``--workers N``, alternating (serial,
parallel, serial, ...) so that both see the same background load, each as its own ``ftd``
process: wall time, the CPU time of the process and its workers, the load average before and
after, and the sum of the section times of ``timings.json``. The serial run is the baseline:
``ratio_wall`` is its median wall time over the parallel one's (> 1: the parallel run is
faster). ``identical`` says whether every ``results.json`` is byte-identical to the first
serial run's (the contract of ``--workers``).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _run(out: Path, workers: int, args: argparse.Namespace) -> dict[str, Any]:
    cmd = [sys.executable, "-m", "fault_tolerant_design", "reproduce", "--quick", "--out", str(out)]
    cmd += ["--seed", str(args.seed), "--workers", str(workers)]
    if args.only:
        cmd += ["--only", args.only]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    load0, cpu0, t0 = os.getloadavg()[0], _cpu_children(), time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    wall, cpu = time.perf_counter() - t0, _cpu_children() - cpu0
    if p.returncode != 0:
        raise SystemExit(f"bench_reproduce: {' '.join(cmd)} failed: {p.stderr.strip()[-500:]}")
    timings = json.loads((out / "timings.json").read_text())
    return {
        "workers": workers,
        "wall_s": round(wall, 2),
        "cpu_s": round(cpu, 2),
        "sections_s": round(sum(timings.values()), 2),
        "load_average": [round(load0, 2), round(os.getloadavg()[0], 2)],
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--only", default=None, help="comma-separated section keys (default: all)")
    p.add_argument("--seed", type=int, default=20260101)
    p.add_argument("--out", default=None, help="keep the reports here (default: a temp dir)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    base = Path(args.out or tempfile.mkdtemp(prefix="bench_reproduce_"))
    runs: list[dict[str, Any]] = []
    reference: bytes | None = None
    identical = True
    for i in range(args.repeat):
        for w in (1, args.workers):
            out = base / f"run{i}_w{w}"
            runs.append(_run(out, w, args))
            data = (out / "results.json").read_bytes()
            reference = data if reference is None else reference
            identical = identical and data == reference
    serial = statistics.median(r["wall_s"] for r in runs if r["workers"] == 1)
    par = statistics.median(r["wall_s"] for r in runs if r["workers"] == args.workers)
    result = {
        "command": "ftd reproduce --quick" + (f" --only {args.only}" if args.only else ""),
        "cores": os.cpu_count(),
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "runs": runs,
        "seconds_serial": serial,
        "seconds_parallel": par,
        "ratio_wall": round(serial / par, 3),
        "identical": identical,
        "reports": str(base),
    }
    if args.json:
        print(json.dumps(result))
    else:
        for r in runs:
            print(
                f"workers {r['workers']}: {r['wall_s']:7.1f} s wall, {r['cpu_s']:7.1f} s CPU, "
                f"sections {r['sections_s']:7.1f} s, load {r['load_average']}"
            )
        print(f"serial / parallel wall: {result['ratio_wall']}; identical: {identical}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
