#!/usr/bin/env python3
"""Benchmark: a fault-tolerance map (``ftd map``), batched vs one voxel at a time, extrapolated.

Usage: python benchmarks/bench_map.py [--robot panda] [--task full] [--resolution 0.2]
[--target 0.05] [--orientations 8] [--naive K] [--cloud M] [--fiber-cloud F] [--json]

Makes the map at ``--resolution`` with chunks of voxels evaluated together (the manifold search,
IK and fiber ascent advance every voxel of a chunk in lockstep), then ``--naive`` of the same
voxels one at a time (chunks of one voxel). The per-voxel time of the batched run times the
number of voxels within reach at ``--target`` resolution is the extrapolated time of the target
map on one worker (the per-voxel cost of a coarse grid stands for the fine one's: the same mix
of interior, boundary and unreachable centres, to the extent the coarse grid samples it).
Prints one JSON object with ``--json`` (times, the ratio one-at-a-time / batched, the load
average at the start and the end).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

from fault_tolerant_design.analysis.maps import iter_map, map_chunk, prepare_map, reach_grid
from fault_tolerant_design.execution import job as CJ


def _load() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return []


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--robot", default="panda")
    p.add_argument("--task", default="full", choices=("position", "full"))
    p.add_argument("--resolution", type=float, default=0.2, help="measured resolution [m]")
    p.add_argument("--target", type=float, default=0.05, help="extrapolated resolution [m]")
    p.add_argument("--orientations", type=int, default=8)
    p.add_argument("--k-threshold", type=float, default=None)
    p.add_argument("--cloud", type=int, default=200_000)
    p.add_argument("--fiber-cloud", type=int, default=1_000_000)
    p.add_argument("--naive", type=int, default=16, help="voxels of the one-at-a-time baseline")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)

    load0 = _load()
    t0 = time.perf_counter()
    ctx = prepare_map(
        args.robot, task=args.task, resolution=args.resolution,
        n_orientations=args.orientations, k_threshold=args.k_threshold, n_cloud=args.cloud,
        fiber_cloud=args.fiber_cloud, seed=args.seed,
    )  # fmt: skip
    t_setup = time.perf_counter() - t0
    map_chunk(replace(ctx, candidates=ctx.candidates[:1], chunk_size=1), 0, CJ.chunk_rng(0, 0))
    t0 = time.perf_counter()
    *_, m = iter_map(ctx)
    t_batch = time.perf_counter() - t0
    V = len(ctx.candidates)

    rng = np.random.default_rng(args.seed)
    pick = np.sort(rng.choice(V, size=min(args.naive, V), replace=False))
    one = replace(ctx, candidates=ctx.candidates[pick], chunk_size=1)
    t0 = time.perf_counter()
    for i in range(len(pick)):
        map_chunk(one, i, CJ.chunk_rng(one.seed, i))
    t_naive_voxel = (time.perf_counter() - t0) / len(pick)

    target = len(reach_grid(ctx.R_max, args.target).within(ctx.R_max))
    per_voxel = t_batch / V
    t = m.totals()
    out = {
        "robot": args.robot,
        "task": args.task,
        "resolution": args.resolution,
        "voxels_evaluated": V,
        "orientations": ctx.n_orientations,
        "cloud": args.cloud,
        "fiber_cloud": args.fiber_cloud,
        "seconds_setup": round(t_setup, 2),
        "seconds_batched": round(t_batch, 2),
        "seconds_per_voxel_batched": per_voxel,
        "seconds_per_voxel_one_at_a_time": t_naive_voxel,
        "ratio_one_at_a_time_over_batched": t_naive_voxel / per_voxel,
        "target_resolution": args.target,
        "target_voxels": target,
        "target_seconds_one_worker": per_voxel * target,
        "fault_tolerant_fraction": t.fault_tolerant_fraction,
        "load_average_start": load0,
        "load_average_end": _load(),
        "cores": os.cpu_count(),
    }
    if args.json:
        print(json.dumps(out))
    else:
        print("\n".join(f"{k}: {v}" for k, v in out.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
