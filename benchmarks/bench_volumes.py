#!/usr/bin/env python3
"""Benchmark: one Table 15 column (four volumes of one arm at +-2 points), batched vs one at a time.

Usage: python benchmarks/bench_volumes.py [--robot NAME] [--target-ci X] [--naive K] [--seed S]
    [--json]

Runs Algorithm A to the target 95 % half-width with chunks of 64 samples evaluated together
(the manifold search, IK and fiber ascent advance every sample of a chunk in lockstep), then the
same computation one sample at a time (chunks of one sample) on K samples, extrapolated to the
same sample count. Prints both wall times, the ratio and the load average; ``--json`` prints one
object instead (``seconds_column``, ``ratio_one_at_a_time``, ``load_average``, ...).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fault_tolerant_design.analysis.volumes import chunks as VC
from fault_tolerant_design.analysis.volumes import estimate as V
from fault_tolerant_design.analysis.volumes import result as VE
from fault_tolerant_design.analysis.volumes import setup as VS
from fault_tolerant_design.execution import job as CJ


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover
        return "n/a"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--robot", default="7r_eq98_min")
    p.add_argument("--target-ci", type=float, default=2.0)
    p.add_argument("--cloud", type=int, default=200_000)
    p.add_argument("--naive", type=int, default=32, help="samples for the one-at-a-time baseline")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    load_start = list(os.getloadavg())
    say = (lambda *a, **k: None) if args.json else print

    say(f"bench_volumes: {args.robot}, load average at start {_load()}, {os.cpu_count()} cores")
    t0 = time.perf_counter()
    ctx = VS.prepare_volumes(args.robot, algorithm="A", n_cloud=args.cloud, seed=args.seed)
    t_setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = list(V.iter_volumes(ctx, target_ci=args.target_ci))[-1]
    t_batch = time.perf_counter() - t0

    one = VC.VolumeContext(**{**ctx.__dict__, "chunk_points": 1})
    t0 = time.perf_counter()
    for i in range(args.naive):
        V.volume_chunk(one, i, CJ.chunk_rng(one.seed, i))
    t_naive = (time.perf_counter() - t0) / args.naive * res.points

    pct = ", ".join(f"{k} {res.pct[k]:.1f} +- {res.ci95_pct[k]:.1f}" for k in VE.VOLUME_KEYS)
    say(f"  setup (cloud {args.cloud}, R_max {res.R_max:.3f} m): {t_setup:.1f} s")
    say(f"  batched: {res.points} samples in {t_batch:.1f} s  ({pct} %; seed {res.seed})")
    say(
        f"  one sample at a time ({args.naive} samples, extrapolated to {res.points}): "
        f"{t_naive:.1f} s"
    )
    say(f"  speed-up batched / one-at-a-time: {t_naive / t_batch:.1f}x; load average {_load()}")
    if args.json:
        out = {
            "robot": args.robot,
            "target_ci": args.target_ci,
            "samples": res.points,
            "seconds_setup": t_setup,
            "seconds_column": t_batch,
            "seconds_one_at_a_time": t_naive,
            "ratio_one_at_a_time": t_naive / t_batch,
            "pct": {k: res.pct[k] for k in VE.VOLUME_KEYS},
            "ci95_pct": {k: res.ci95_pct[k] for k in VE.VOLUME_KEYS},
            "seed": res.seed,
            "load_average": {"start": load_start, "end": list(os.getloadavg())},
        }
        print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
