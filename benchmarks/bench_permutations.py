"""Benchmark of the all-column-orders sweep (Section 7.4.1): batched over designs vs one at a time.

    python benchmarks/bench_permutations.py [--jac eq98] [--single 100] [--json]

* ``s_sweep``     -- wall time of ``sweep_column_orders(J)``: all n! orders through the DH solver
  and the maximum-reach search, batched over designs (chunks of 256);
* ``s_dh``        -- of that, the DH solutions alone (5040 ``dh_from_jacobian`` calls);
* ``ms_single``   -- per design, ``max_reach([table])`` called once per design (same cloud,
  same candidates, same refinement; no batching over designs), on ``--single`` designs;
* ``ms_batched``  -- per design, the batched reach search (``s_sweep - s_dh``) / n!;
* ``ratio`` = ``ms_single / ms_batched``; ``max_abs_diff``: the two R_max agree.

Also prints the load average (``os.getloadavg``) beside the timings.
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

from fault_tolerant_design.core.jacobians import load_jacobian
from fault_tolerant_design.design.column_orders import order_designs, sweep_column_orders
from fault_tolerant_design.design.reach import max_reach


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jac", default="eq98")
    ap.add_argument("--single", type=int, default=100, help="designs timed one at a time")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    J = load_jacobian(args.jac)
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    sweep = sweep_column_orders(J)
    s_sweep = time.perf_counter() - t0
    orders = [tuple(int(c) for c in o) for o in sweep.orders]
    t0 = time.perf_counter()
    tables = order_designs(J, orders)
    s_dh = time.perf_counter() - t0
    pick = np.linspace(0, len(orders) - 1, args.single).astype(int)
    t0 = time.perf_counter()
    single = np.array([max_reach([tables[i]]).R_max[0] for i in pick])
    ms_single = 1e3 * (time.perf_counter() - t0) / len(pick)
    ms_batched = 1e3 * max(s_sweep - s_dh, 1e-9) / len(orders)
    out = {
        "jacobian": args.jac,
        "designs": len(orders),
        "s_sweep": s_sweep,
        "s_dh": s_dh,
        "ms_single": ms_single,
        "ms_batched": ms_batched,
        "ratio": ms_single / ms_batched,
        "s_single_extrapolated": ms_single * len(orders) / 1e3 + s_dh,
        "max_abs_diff": float(np.max(np.abs(single - sweep.R_max[pick]))),
        "loadavg_start": load0,
        "loadavg_end": os.getloadavg(),
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for k, v in out.items():
            print(f"{k:>22}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
