#!/usr/bin/env python3
"""Benchmark: one workspace job in-process, on a 1-worker and on a 2-worker local Dask cluster.

Usage: python benchmarks/bench_execution.py [--robot NAME] [--points N] [--cloud M]
       [--chunk-size C] [--overhead-chunks K]

1. The same seeded ``ftd workspace`` job (``estimate_workspace``) in-process (the baseline),
   with ``ExecutionConfig(workers=1)`` and with ``workers=2``: wall time, the cluster start-up
   part of it, and the ratio against in-process; the results are checked to be identical.
2. The overhead per chunk: a job of ``K`` chunks that do (almost) nothing, in-process and on a
   2-worker cluster (cluster start-up excluded).
3. The break-even job size: with cluster start-up ``S``, in-process chunk time per point ``t``
   and the measured 2-worker speed-up ``s`` of the chunk phase (per-chunk overhead included, at
   this chunk size), the cluster pays off for ``N`` points when ``N t > S + N t / s``, i.e.
   ``N > S / (t (1 - 1/s))``. The cloud (set-up) is built on the client in every backend.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

import fault_tolerant_design.execution as E
from fault_tolerant_design.analysis.workspace import estimate as W


def _noop_chunk(ctx: None, index: int, rng: np.random.Generator) -> E.Partial:
    return {"x": rng.random(1)}


def _overhead(n_chunks: int, workers: int | None) -> tuple[float, float]:
    """(seconds of the chunk phase, start-up seconds) of a do-nothing job (shutdown excluded)."""
    job = E.ChunkedJob("noop", 1, (1,) * n_chunks, {}, None, _noop_chunk)
    _, tm = E.run_chunked(job, E.ExecutionConfig(workers=workers))
    return tm.seconds_execution - tm.seconds_startup, tm.seconds_startup


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--robot", default="positioning_table8")
    p.add_argument("--points", type=int, default=2000)
    p.add_argument("--cloud", type=int, default=50_000)
    p.add_argument("--chunk-size", type=int, default=250)
    p.add_argument("--overhead-chunks", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)
    kw = {
        "n_points": args.points,
        "n_cloud": args.cloud,
        "seed": args.seed,
        "chunk_size": args.chunk_size,
    }
    print(
        f"bench_execution: {args.robot}, N={args.points} points in chunks of {args.chunk_size}, "
        f"cloud {args.cloud}, seed {args.seed}, {os.cpu_count()} cores, "
        f"load average {os.getloadavg()[0]:.2f} at start"
    )
    W.estimate_workspace(args.robot, n_points=4, n_cloud=500, seed=0)  # imports, numba caches
    rows = []
    ref = None
    for label, workers in (("in-process", None), ("1 worker", 1), ("2 workers", 2)):
        t0 = time.perf_counter()
        res = W.estimate_workspace(args.robot, execution=E.ExecutionConfig(workers=workers), **kw)
        wall = time.perf_counter() - t0
        startup = float(res.timings["seconds_startup"])
        chunks = float(res.timings["seconds_execution"]) - startup
        if ref is None:
            ref = res
        same = bool(
            np.array_equal(ref.max_K, res.max_K, equal_nan=True)
            and np.array_equal(ref.points, res.points)
        )
        rows.append((label, wall, float(res.timings["seconds_setup"]), startup, chunks, same))
    base, base_chunks = rows[0][1], rows[0][4]
    for label, wall, setup, startup, chunks, same in rows:
        print(
            f"  {label:>10}: {wall:7.2f} s wall = set-up {setup:5.2f}"
            f" s + cluster start-up {startup:5.2f} s + chunks {chunks:6.2f} s; "
            f"{base / wall:5.2f}x in-process wall, chunk phase {base_chunks / chunks:5.2f}x; "
            f"identical: {same}"
        )
    k = args.overhead_chunks
    t_in, _ = _overhead(k, None)
    t_cl, s_cl = _overhead(k, 2)
    print(
        f"  overhead per chunk ({k} do-nothing chunks): in-process {1e3 * t_in / k:.3f} ms, "
        f"2 workers {1e3 * t_cl / k:.3f} ms (start-up {s_cl:.2f} s and shutdown excluded)"
    )
    start2, chunks2 = rows[2][3], rows[2][4]
    speedup = base_chunks / chunks2
    per_point = base_chunks / args.points
    if speedup > 1:
        n_even = start2 / (per_point * (1.0 - 1.0 / speedup))
        print(
            f"  break-even (2 workers, chunk phase {speedup:.2f}x, start-up {start2:.2f} s): "
            f"N > {n_even:,.0f} points (> {n_even * per_point:.0f} s of in-process chunk time)"
        )
    else:
        print(
            f"  break-even: none at this load (2-worker chunk phase {speedup:.2f}x in-process: "
            "the 2 cores are busy), the cluster only adds start-up"
        )
    print(f"  load average at end: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
