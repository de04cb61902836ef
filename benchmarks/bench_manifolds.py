"""Benchmark: max-K curve of a 4R planar arm at 200 distances (issue 5: <= 30 s on this machine).

Prints the lockstep time against a naive baseline measured in the same run (the same algorithm
run one distance at a time, on a subset of distances, scaled to 200), for the engine kinematics
(catalog arm) and, for reference, the closed-form planar adapter of the tests.

    /work/main/.venv/bin/python benchmarks/bench_manifolds.py [ARM] [--distances N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fault_tolerant_design.analysis.manifolds import EngineTask  # noqa: E402
from fault_tolerant_design.analysis.planar_global import max_k_curve, reach_limits  # noqa: E402
from fault_tolerant_design.engine.kinematics import Kinematics  # noqa: E402
from fault_tolerant_design.engine.model import load_robot  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("arm", nargs="?", default="planar4r_14")
    ap.add_argument("--distances", type=int, default=200)
    ap.add_argument("--naive", type=int, default=8, help="distances timed one at a time")
    args = ap.parse_args()
    robot = load_robot(args.arm)
    task = EngineTask(Kinematics(robot, task="planar"))
    _, reach = reach_limits(task)
    d = np.linspace(0.0, reach, args.distances + 2)[1:-1]
    k = task.dof - 2
    max_k_curve(task, d[:2], failures=k, sweeps=0)  # compile / warm up
    t0, c0 = time.perf_counter(), time.process_time()
    curve = max_k_curve(task, d, failures=k, seed=1)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sub = d[:: max(1, len(d) // args.naive)][: args.naive]
    t1 = time.perf_counter()
    for x in sub:
        max_k_curve(task, [x], failures=k, seed=1)
    naive = (time.perf_counter() - t1) / len(sub) * len(d)
    print(
        f"{args.arm}: max-K curve at {len(d)} distances: {wall:.2f} s wall ({cpu:.2f} s CPU), "
        f"one distance at a time (scaled from {len(sub)}): {naive:.2f} s, "
        f"ratio {naive / wall:.1f}x; max K = {curve.K_max.max():.4f}"
    )


if __name__ == "__main__":
    main()
