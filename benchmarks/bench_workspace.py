#!/usr/bin/env python3
"""Benchmark: W_K of one arm with 10^4 Monte Carlo points (Section 6.4), lockstep vs per point.

Usage: python benchmarks/bench_workspace.py [--robot NAME] [--points N] [--cloud M] [--naive K]

Runs the full estimate (cloud, maximum reach, IK, manifold tracing) once with every point of a
chunk advanced in lockstep, then a naive baseline in the same run: the same kernels called for
one point at a time on the first K points, extrapolated to N. Prints the wall times and ratio.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.analysis.workspace import setup as WC


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robot", default="positioning_table8")
    p.add_argument("--points", type=int, default=10_000)
    p.add_argument("--cloud", type=int, default=200_000)
    p.add_argument("--naive", type=int, default=150, help="points for the per-point baseline")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)

    t0 = time.perf_counter()
    res = W.estimate_workspace(args.robot, n_points=args.points, n_cloud=args.cloud, seed=args.seed)
    t_lock = time.perf_counter() - t0

    cloud = WC.workspace_cloud(args.robot, n_cloud=args.cloud, seed=args.seed)
    pts = res.points[: args.naive]
    t0 = time.perf_counter()
    for x in pts:
        WCh.evaluate_points(cloud, x[None], threshold=res.gamma * res.k_max)
    t_naive = (time.perf_counter() - t0) / len(pts) * args.points

    lo, hi = res.W_K_ci95_pct
    print(
        f"bench_workspace: {args.robot}, N={res.n_points} points, cloud {res.n_cloud}, "
        f"{res.n_starts} starts, seed {res.seed}, {os.cpu_count()} cores"
    )
    print(
        f"  lockstep: {t_lock:.1f} s total  (W_K = {res.W_K_pct:.2f} +- {res.W_K_stderr_pct:.2f} %, "
        f"95 % {lo:.2f}..{hi:.2f}; V_r = {res.V_r:.1f} +- {res.V_r_stderr:.1f} m^3; "
        f"R_max = {res.R_max:.3f} m)"
    )
    print(f"  naive per-point loop (first {len(pts)} points, extrapolated to N): {t_naive:.1f} s")
    print(f"  speed-up lockstep / naive: {t_naive / t_lock:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
