"""Benchmark of the batched engine against the naive Pinocchio + SVD loop, in one run.

    python benchmarks/bench_engine.py [--robot modified_arm] [--n 100000] [--naive 2000] [--json]

Times per configuration (best of ``--repeat`` interleaved rounds, so that machine load affects
both sides alike):

* ``us_fk_j_k``  -- ``Kinematics.fault_tolerance(Q)``: FK + J + K (one failure) from joint angles
  (the K-alone kernel: most failures settled without a secular solve);
* ``us_fk_j_sig`` -- ``Kinematics.sigma_after_failure(Q)``: every failure's ``sigma_m`` (the
  per-failure kernel, what ``fault_tolerance`` cost before the K-alone kernel);
  ``ratio_every_failure = us_fk_j_sig / us_fk_j_k``;
* ``us_k_grad``  -- ``Kinematics.fault_tolerance_and_gradient(Q)``: K and grad K;
* ``us_naive``   -- Pinocchio ``computeJointJacobians`` + ``updateFramePlacements`` +
  ``getFrameJacobian`` and ``n`` ``np.linalg.svd`` calls in a Python loop (on ``--naive``
  configurations);
* ``ratio_naive`` = ``us_naive / us_fk_j_k``.

Also checks that the two K agree (``max_abs_diff``) and reports CPU times (``cpu_us_*``, summed
over threads), which other jobs on a shared machine disturb far less than wall times.

``--stages`` adds a single-thread CPU profile of the compiled kernels (``stage_cpu_us``): FK + J
from joint angles (cos/sin included), the whole FK + J + K kernel (K alone, ``fk_j_k``; every
failure's value, ``fk_j_k_every_failure``), the same with grad K, and the single-failure kernel of
``core._single_failure_k`` on given Jacobians split into Gram + eigendecomposition and the secular
solves.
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

from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot


def naive_K(robot, Q):  # type: ignore[no-untyped-def]
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    fid = robot.tool_frame_id
    n = robot.nv
    out = np.empty(len(Q))
    for i, q in enumerate(robot.angles_to_q(Q)):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        out[i] = min(np.linalg.svd(np.delete(J, f, axis=1), compute_uv=False)[-1] for f in range(n))
    return out


def stages(kin: Kinematics, Q: np.ndarray) -> dict[str, float]:
    """Single-thread CPU time per configuration of each compiled stage [us] (best of 3)."""
    from fault_tolerant_design.core import _jacobi, _single_failure_k
    from fault_tolerant_design.engine import _batched_kinematics

    N, n = Q.shape
    L = _batched_kinematics.L
    nblk = (N + L - 1) // L
    desc = kin._arm
    pos, rot, J6 = np.empty((N, 3)), np.empty((N, 3, 3)), np.empty((N, 6, n))
    K, SIG, LOW, GRAD = np.empty(N), np.empty((N, n)), np.empty(N, bool), np.empty((N, n))

    def cpu(fn) -> float:  # type: ignore[no-untyped-def]
        fn()
        best = float("inf")
        for _ in range(3):
            c = time.process_time()
            fn()
            best = min(best, time.process_time() - c)
        return 1e6 * best / N

    out = {
        "fk_j": cpu(lambda: _batched_kinematics.fk_range(0, nblk, N, Q, *desc, pos, rot, J6)),
        "fk_j_k": cpu(
            lambda: _batched_kinematics.k1_range(
                0, nblk, N, Q, *desc, tuple(kin.rows.tolist()), False, False, K, SIG, LOW, GRAD
            )
        ),
        "fk_j_k_every_failure": cpu(
            lambda: _batched_kinematics.k1_range(
                0, nblk, N, Q, *desc, tuple(kin.rows.tolist()), True, False, K, SIG, LOW, GRAD
            )
        ),
        "fk_j_k_grad": cpu(
            lambda: _batched_kinematics.k1_range(
                0, nblk, N, Q, *desc, tuple(kin.rows.tolist()), True, True, K, SIG, LOW, GRAD
            )
        ),
    }
    J = np.ascontiguousarray(J6[:, kin.rows])
    m = J.shape[1]
    OUT = np.empty((N, n))
    out["k_from_J"] = cpu(lambda: _single_failure_k.secular_batch(J, tuple(range(m)), OUT))
    G = np.ascontiguousarray(np.moveaxis(J @ np.swapaxes(J, 1, 2), 0, -1))  # (m, m, N)
    blocks = [np.ascontiguousarray(G[..., i : i + L]) for i in range(0, N - L + 1, L)]
    U, lam, off, dia = np.empty((m, m, L)), np.empty((m, L)), np.empty(L), np.empty(L)

    def eig() -> None:
        for B in blocks:
            _jacobi.jacobi_lanes(B.copy(), U, lam, off, dia)

    copy = cpu(lambda: [B.copy() for B in blocks])
    out["eigendecomposition"] = cpu(eig) - copy
    out["secular_and_rest"] = out["k_from_J"] - out["eigendecomposition"]
    return {k: round(v, 4) for k, v in out.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="modified_arm")
    ap.add_argument("--n", type=int, default=100_000, help="configurations in the batch")
    ap.add_argument("--naive", type=int, default=2000, help="configurations for the naive loop")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stages", action="store_true", help="single-thread profile of the kernels")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    robot = load_robot(args.robot)
    kin = Kinematics(robot, "full")
    Q = robot.random_angles(args.n, seed=args.seed)
    kin.fault_tolerance_and_gradient(Q[:16])  # compile / load the kernels
    kin.fault_tolerance(Q[:16])
    kin.fault_tolerance(Q[:4096])
    kin.sigma_after_failure(Q[:4096])

    t_k, t_g, t_n, t_s = [], [], [], []
    c_k, c_g, c_n, c_s = [], [], [], []
    for _ in range(args.repeat):
        t, c = time.perf_counter(), time.process_time()
        K = kin.fault_tolerance(Q)
        t_k.append((time.perf_counter() - t) / args.n)
        c_k.append((time.process_time() - c) / args.n)
        t, c = time.perf_counter(), time.process_time()
        S = kin.sigma_after_failure(Q)
        t_s.append((time.perf_counter() - t) / args.n)
        c_s.append((time.process_time() - c) / args.n)
        t, c = time.perf_counter(), time.process_time()
        kin.fault_tolerance_and_gradient(Q)
        t_g.append((time.perf_counter() - t) / args.n)
        c_g.append((time.process_time() - c) / args.n)
        t, c = time.perf_counter(), time.process_time()
        Kn = naive_K(robot, Q[: args.naive])
        t_n.append((time.perf_counter() - t) / args.naive)
        c_n.append((time.process_time() - c) / args.naive)
    us_k, us_g, us_n, us_s = (1e6 * min(x) for x in (t_k, t_g, t_n, t_s))
    cu_k, cu_g, cu_n, cu_s = (1e6 * min(x) for x in (c_k, c_g, c_n, c_s))
    res = {
        "n": int(args.n),
        "dof": int(robot.nv),
        "robot": robot.name,
        "us_fk_j_k": round(us_k, 4),
        "us_k_grad": round(us_g, 4),
        "us_naive": round(us_n, 3),
        "ratio_naive": round(us_n / us_k, 2),
        "us_fk_j_sig": round(us_s, 4),
        "ratio_every_failure": round(us_s / us_k, 3),
        "max_abs_diff": float(np.abs(K[: args.naive] - Kn).max()),
        "k_alone_equals_min_sigma": bool(np.array_equal(K, S.min(axis=1))),
        # CPU time per configuration (all threads): robust to other jobs on the machine; on an
        # idle machine the wall time of the threaded engine is about cpu / threads.
        "cpu_us_fk_j_k": round(cu_k, 4),
        "cpu_us_k_grad": round(cu_g, 4),
        "cpu_us_naive": round(cu_n, 3),
        "ratio_naive_cpu": round(cu_n / cu_k, 2),
        "cpu_us_fk_j_sig": round(cu_s, 4),
        "ratio_every_failure_cpu": round(cu_s / cu_k, 3),
        "threads": int(__import__("numba").get_num_threads()),
        "nproc": os.cpu_count(),
        "load_average": [round(x, 2) for x in os.getloadavg()],
    }
    if args.stages:
        res["stage_cpu_us"] = stages(kin, Q[: min(len(Q), 40_000)])
    if args.json:
        print(json.dumps(res))
    else:
        for k, v in res.items():
            print(f"{k:>14}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
