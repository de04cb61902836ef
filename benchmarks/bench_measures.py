"""Benchmark: K for a stack of random 6 x 7 Jacobians, batched routes vs a naive Python loop.

The naive baseline is what one writes without the toolkit: for each Jacobian, for each locked
joint, ``np.linalg.svd`` of the remaining columns, take the minimum. It runs on a subset of the
stack (``--naive``) and is scaled per Jacobian; both are measured in the same run, so the ratio
is meaningful on a loaded machine. Every batched route is checked against the naive values.

    python benchmarks/bench_measures.py            # 10^5 Jacobians, table
    python benchmarks/bench_measures.py --json     # one JSON object
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.seeds import make_rng


def naive_K(J: np.ndarray) -> np.ndarray:
    """Per-Jacobian, per-failure SVD in Python loops (the baseline)."""
    n = J.shape[-1]
    keep = [[c for c in range(n) if c != f] for f in range(n)]
    out = np.empty(J.shape[0])
    for i in range(J.shape[0]):
        A = J[i]
        out[i] = min(np.linalg.svd(A[:, cols], compute_uv=False)[-1] for cols in keep)
    return out


def _best_time(fn, repeats: int) -> tuple[float, np.ndarray]:
    best = float("inf")
    result = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    assert result is not None
    return best, result


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, default=100_000, help="Jacobians in the stack (10^5)")
    p.add_argument("--naive", type=int, default=2_000, help="Jacobians for the naive loop")
    p.add_argument("--repeats", type=int, default=3, help="best of this many runs per route")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: DEFAULT_SEED)")
    p.add_argument("--no-numba", action="store_true", help="skip the compiled route")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)

    rng = make_rng(args.seed)
    J = rng.standard_normal((args.n, 6, 7))
    sub = J[: min(args.naive, args.n)]
    methods = ["auto", "gram", "svd"]
    compile_s = None
    if not args.no_numba:
        t0 = time.perf_counter()
        fault_tolerance_index(J[:8], 1, method="numba")  # compile (or load the cache) once
        compile_s = time.perf_counter() - t0
        methods.insert(0, "numba")
    # Interleave the routes round by round and keep each one's best time, so that a change in
    # machine load hits the baseline and the batched routes alike.
    best = dict.fromkeys(("naive", *methods), float("inf"))
    values: dict[str, np.ndarray] = {}
    for _ in range(args.repeats):
        t, values["naive"] = _best_time(lambda: naive_K(sub), 1)
        best["naive"] = min(best["naive"], t)
        for method in methods:
            t, values[method] = _best_time(
                lambda m=method: fault_tolerance_index(J, 1, method=m), 1
            )
            best[method] = min(best[method], t)
    per_naive = best["naive"] / sub.shape[0]
    rows = []
    for method in methods:
        per = best[method] / args.n
        rows.append(
            {
                "method": method,
                "total_s": best[method],
                "us_per_jacobian": per * 1e6,
                "speedup_vs_naive": per_naive / per,
                "max_abs_diff_vs_naive": float(
                    np.max(np.abs(values[method][: sub.shape[0]] - values["naive"]))
                ),
            }
        )
    result = {
        "jacobians": args.n,
        "shape": [6, 7],
        "failures": 1,
        "seed": args.seed,
        "naive_jacobians": int(sub.shape[0]),
        "naive_us_per_jacobian": per_naive * 1e6,
        "repeats": args.repeats,
        "numba_first_call_s": compile_s,
        "routes": rows,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(
        f"K of {args.n} random 6x7 Jacobians (one failure); naive loop on {sub.shape[0]}: "
        f"{per_naive * 1e6:.1f} us/Jacobian (best of {args.repeats} interleaved rounds)"
    )
    if compile_s is not None:
        print(f"  (numba: first call incl. compilation or cache load {compile_s:.1f} s, not timed)")
    print(f"  {'route':<8} {'total [s]':>10} {'us/Jacobian':>12} {'x naive':>8} {'max |dK|':>10}")
    for r in rows:
        print(
            f"  {r['method']:<8} {r['total_s']:>10.3f} {r['us_per_jacobian']:>12.2f} "
            f"{r['speedup_vs_naive']:>8.1f} {r['max_abs_diff_vs_naive']:>10.1e}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
