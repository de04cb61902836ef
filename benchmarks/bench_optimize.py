"""Benchmark of ``ftd optimize``: evaluations per minute per family and the time to the front.

    python benchmarks/bench_optimize.py [--budget 504] [--skip-planar] [--positioning-budget 16]
        [--json]

* ``column-orders`` (eq 98): the search for the largest (``reach``) and the smallest
  (``reach:min``) R_max with ``--budget`` evaluations; ``evals_per_min``, the evaluation at which
  the final front was first complete (``evals_to_front``) and the seconds to it
  (``s_to_front``, from the per-batch timestamps). Naive baseline in the same run: the
  exhaustive sweep of all 5040 orders (``sweep_column_orders``); ``ratio_exhaustive`` =
  ``s_exhaustive / s_to_front``; ``found``: the search's optimum equals the sweep's (ties
  within 1e-5 m).
* ``planar`` (eq 41, ``ft`` maximised, ``reach:min``): every one of the 14 arms with successive
  halving (level 0 first, the members within the promotion slack of the front at level 1)
  against the baseline of every arm at level 1; ``evals_per_min``, ``ratio_halving`` =
  baseline seconds / halving seconds, ``same_front``.
* ``positioning`` (eq 46, ``ft`` = W_K maximised, ``size:min``): ``--positioning-budget``
  candidates proposed by optuna's TPE sampler, W_K at level 0 (40 points) with the members within
  the promotion slack at level 1 (150 points); ``evals_per_min``, ``n_promoted``. Its baseline is
  the candidates' level-1 evaluation alone (``s_level1_only``, every candidate at level 1 with
  the same proposals is not run: it would change the proposals), so no ratio is given.

Prints the load average (``os.getloadavg``) at the start and the end.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

from fault_tolerant_design.analysis.design_search import evaluate_all, optimize
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.column_orders import sweep_column_orders


def _timed(fn, *args, **kwargs):
    stamps: list[tuple[int, float]] = []
    done = [0]
    t0 = time.perf_counter()

    def progress(n: int) -> None:
        done[0] += n
        stamps.append((done[0], time.perf_counter() - t0))

    res = fn(*args, progress=progress, **kwargs)
    return res, time.perf_counter() - t0, stamps


def _column_orders(budget: int) -> dict[str, object]:
    t0 = time.perf_counter()
    sweep = sweep_column_orders(named_jacobian("eq98"))
    s_exh = time.perf_counter() - t0
    out: dict[str, object] = {"s_exhaustive": s_exh, "designs": len(sweep.R_max)}
    for obj, target in (("reach", sweep.R_max.max()), ("reach:min", sweep.R_max.min())):
        res, s, stamps = _timed(optimize, "column-orders", [obj], budget=budget)
        first = max(c.number for c in res.front) + 1
        s_front = next(t for n, t in stamps if n >= first)
        best = res.front[0].objectives["reach"].value
        out[obj] = {
            "n_evaluated": res.n_evaluated,
            "s_total": s,
            "evals_per_min": 60 * res.n_evaluated / s,
            "evals_to_front": first,
            "s_to_front": s_front,
            "ratio_exhaustive": s_exh / s_front,
            "front": [c.design["order"] for c in res.front],
            "found": bool(abs(best - target) <= 1e-5),
        }
    return out


def _planar() -> dict[str, object]:
    objs = ["ft", "reach:min"]
    t0 = time.perf_counter()
    base = evaluate_all("planar", objs, rung=1)
    s_base = time.perf_counter() - t0
    res, s, _ = _timed(optimize, "planar", objs, budget=14, rung=1, min_rung=0, batch=4, initial=4)
    return {
        "n_evaluated": res.n_evaluated,
        "n_promoted": res.n_promoted,
        "s_halving": s,
        "s_baseline_level1": s_base,
        "evals_per_min": 60 * res.n_evaluated / s,
        "evals_per_min_level1": 60 * base.n_evaluated / s_base,
        "ratio_halving": s_base / s,
        "same_front": [c.index for c in res.front] == [c.index for c in base.front],
        "front_numbers": [c.design["number"] for c in res.front],
    }


def _positioning(budget: int) -> dict[str, object]:
    res, s, _ = _timed(optimize, "positioning", ["ft", "size:min"], budget=budget, batch=4)
    best = res.front[0].objectives["ft"]
    return {
        "n_evaluated": res.n_evaluated,
        "n_promoted": res.n_promoted,
        "s_total": s,
        "evals_per_min": 60 * res.n_evaluated / s,
        "front_size": len(res.front),
        "best_ft_pct": best.value,
        "best_ft_se": best.se,
        "best_beta_deg": res.front[0].design["beta_deg"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, default=504)
    ap.add_argument("--skip-planar", action="store_true")
    ap.add_argument("--positioning-budget", type=int, default=16)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    load0 = os.getloadavg()
    optimize("column-orders", ["reach"], budget=2, batch=2)  # warm-up (imports, compiled kernels)
    out: dict[str, object] = {"column-orders": _column_orders(args.budget)}
    if not args.skip_planar:
        out["planar"] = _planar()
    out["positioning"] = _positioning(args.positioning_budget)
    out["loadavg_start"] = load0
    out["loadavg_end"] = os.getloadavg()
    if args.json:
        print(json.dumps(out, indent=2, default=lambda x: np.asarray(x).tolist()))
    else:
        for k, v in out.items():
            print(f"{k:>14}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
