"""Benchmark the manifold stack: a 7R full-pose self-motion manifold, and a planar max-K curve.

1. ``7r_eq98``, full 6-D task: ``M`` manifolds (through the poses of ``M`` random
   configurations) traced by :func:`fault_tolerant_design.analysis.selfmotion.tracer.trace` (its
   compiled loop) with ``K`` (or ``--measure relative-manipulability``) at every step; the figure is wall and CPU time per manifold. Baseline in the same run:
   one manifold stepped from Python one configuration at a time (Pinocchio FK and frame
   Jacobian, SVD null vector, pseudoinverse corrector with ``pin.log3``, seven SVDs for ``K``),
   timed on its first steps and scaled to the mean step count of the lockstep manifolds.
2. A planar 4R max-K curve at 200 distances, against one distance at a time.

    .venv/bin/python benchmarks/bench_manifolds.py [--arm7 7r_eq98] [--manifolds M] [--step H]
        [--measure k|relative-manipulability] [--skip-planar] [--json]

``--json`` prints one object: ``ms_per_manifold`` (wall, 7R full pose, the measure at each step),
``ratio_python`` (CPU of the Python-stepped baseline over the compiled loop), the planar figures
and ``load_average``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fault_tolerant_design.analysis.planar.curve import max_k_curve, reach_limits  # noqa: E402
from fault_tolerant_design.analysis.selfmotion.objective import failure_objective  # noqa: E402
from fault_tolerant_design.analysis.selfmotion.task import as_task  # noqa: E402
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions  # noqa: E402
from fault_tolerant_design.analysis.selfmotion.tracer import trace  # noqa: E402
from fault_tolerant_design.engine.loading import load_robot  # noqa: E402


def _naive_steps(robot, q0: np.ndarray, steps: int, h: float, measure: str = "k") -> float:
    """Seconds per step of a plain Python predictor-corrector on one manifold."""
    import pinocchio as pin

    model, data, fid = robot.model, robot.model.createData(), robot.tool_frame_id
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def fk_j(q):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        return data.oMf[fid].copy(), pin.getFrameJacobian(model, data, fid, frame)

    M0, J = fk_j(q0)
    q, t = q0.copy(), np.linalg.svd(J)[2][-1]
    t0 = time.process_time()
    for _ in range(steps):
        q = q + h * t
        for _ in range(3):
            M, J = fk_j(q)
            e = np.concatenate(
                [M0.translation - M.translation, pin.log3(M0.rotation @ M.rotation.T)]
            )
            q = q + np.linalg.pinv(J) @ e
        M, J = fk_j(q)
        tn = np.linalg.svd(J)[2][-1]
        t = tn if tn @ t >= 0 else -tn
        sv = [np.linalg.svd(np.delete(J, j, axis=1), compute_uv=False) for j in range(7)]
        if measure == "k":
            min(s[-1] for s in sv)
        else:  # relative manipulability: prod sigma(^f J) / prod sigma(J)
            min(np.prod(s) for s in sv) / np.prod(np.linalg.svd(J, compute_uv=False))
    return (time.process_time() - t0) / steps


def bench_7r(arm: str, M: int, step: float, measure: str = "k") -> dict[str, float]:
    robot = load_robot(arm)
    task = as_task(robot, "full")
    obj = failure_objective(task, measure=measure)  # type: ignore[arg-type]
    opt = TraceOptions(step=step, min_step=1e-3, max_steps=20_000, tolerance=1e-9,
                       corrector_iterations=4)  # fmt: skip
    Q0 = robot.random_angles(M, seed=1)
    trace(task, Q0[:2], options=opt, objective=obj)  # warm up / compile
    t0, c0 = time.perf_counter(), time.process_time()
    b = trace(task, Q0, options=opt, objective=obj)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    ok = b.start_ok
    mean_steps = float(b.steps[ok].mean())
    per_step_naive = _naive_steps(robot, Q0[0], 150, step, measure)
    per_manifold = wall / ok.sum()
    cpu_manifold = cpu / ok.sum()
    naive = per_step_naive * mean_steps
    return {
        "manifolds": int(ok.sum()),
        "closed_fraction": float(b.closed[ok].mean()),
        "mean_steps": mean_steps,
        "ms_per_manifold": 1e3 * per_manifold,
        "cpu_ms_per_manifold": 1e3 * cpu_manifold,
        "cpu_us_per_step": 1e6 * cpu_manifold / mean_steps,
        "cpu_ms_per_manifold_python_steps": 1e3 * naive,
        "ratio_cpu": naive / cpu_manifold,
    }


def bench_planar(arm: str, n: int, n_naive: int) -> dict[str, float]:
    task = as_task(arm, "planar")
    _, reach = reach_limits(task)
    d = np.linspace(0.0, reach, n + 2)[1:-1]
    k = task.dof - 2
    max_k_curve(task, d[:2], failures=k, sweeps=0)  # warm up
    t0 = time.perf_counter()
    max_k_curve(task, d, failures=k, seed=1)
    wall = time.perf_counter() - t0
    sub = d[:: max(1, len(d) // n_naive)][:n_naive]
    t1 = time.perf_counter()
    for x in sub:
        max_k_curve(task, [x], failures=k, seed=1)
    naive = (time.perf_counter() - t1) / len(sub) * len(d)
    return {"s_curve": wall, "s_one_at_a_time": naive, "ratio": naive / wall}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--arm7", default="7r_eq98")
    ap.add_argument("--manifolds", type=int, default=64)
    ap.add_argument("--step", type=float, default=0.05, help="tracing step [rad]")
    ap.add_argument("--planar", default="planar4r_14")
    ap.add_argument("--distances", type=int, default=200)
    ap.add_argument("--skip-planar", action="store_true")
    ap.add_argument("--measure", default="k", choices=["k", "relative-manipulability"])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    load_start = list(os.getloadavg())
    r = bench_7r(args.arm7, args.manifolds, args.step, args.measure)
    p = None if args.skip_planar else bench_planar(args.planar, args.distances, 8)
    if args.json:
        out = {
            "arm7": args.arm7,
            "measure": args.measure,
            "step_rad": args.step,
            **r,
            "ratio_python": r["ratio_cpu"],
            **({} if p is None else {f"planar_{k}": v for k, v in p.items()}),
            "load_average": {"start": load_start, "end": list(os.getloadavg())},
        }
        print(json.dumps(out))
        return
    print(
        f"{args.arm7} full pose, {args.measure}, step {args.step} rad: {r['manifolds']} manifolds, "
        f"{100 * r['closed_fraction']:.0f} % closed, {r['mean_steps']:.0f} steps each: "
        f"{r['ms_per_manifold']:.1f} ms wall, {r['cpu_ms_per_manifold']:.1f} ms CPU per manifold "
        f"({r['cpu_us_per_step']:.1f} us CPU per step); stepping from Python: "
        f"{r['cpu_ms_per_manifold_python_steps']:.1f} ms CPU; ratio {r['ratio_cpu']:.1f}x"
    )
    if p is not None:
        print(
            f"{args.planar}: max-K curve at {args.distances} distances {p['s_curve']:.2f} s, "
            f"one distance at a time {p['s_one_at_a_time']:.2f} s, ratio {p['ratio']:.1f}x"
        )
    print(f"load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
