"""``ftd workspace`` on the execution layer, as real subprocesses (issue 16 "Done when").

- the same seeded job in-process and on a 2-worker LocalCluster: byte-identical JSON once the
  ``timings`` key is removed;
- a run killed with SIGKILL after some chunks, resumed: exactly the uninterrupted result;
- ``--resume`` with changed parameters: refused with one line;
- a corrupt checkpoint chunk: detected (checksum) and recomputed.

Clusters bind to 127.0.0.1 on ports the OS picks; every one is closed by the run or the test.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
JOB = ["workspace", "positioning_table8", "--cloud", "4000", "--seed", "13", "--json"]
TIMEOUT_S = 600  # generous: a loaded 2-core machine


def _ftd(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
        env=env,
    )


def _without_timings(stdout: str) -> tuple[str, dict]:
    """The JSON text with the ``timings`` entry removed (byte comparison), and the timings."""
    d = json.loads(stdout)
    timings = d.pop("timings")
    return json.dumps(d, indent=2), timings


@pytest.mark.slow
def test_local_cluster_gives_byte_identical_json():
    args = [*JOB, "--points", "160", "--chunk-size", "40"]
    a = _ftd(*args)
    assert a.returncode == 0, a.stderr
    b = _ftd(*args, "--workers", "2")
    assert b.returncode == 0, b.stderr
    ja, ta = _without_timings(a.stdout)
    jb, tb = _without_timings(b.stdout)
    assert ja == jb
    assert ta["backend"] == "in-process" and tb["backend"] == "local-cluster"
    assert tb["n_workers"] == 2 and tb["chunks_computed"] == 4


@pytest.mark.slow
def test_running_scheduler_via_env_gives_byte_identical_json():
    """``FTD_SCHEDULER`` points the run at an already running cluster (here one started by the
    test, two worker processes on 127.0.0.1, closed at the end)."""
    from distributed import LocalCluster

    args = [*JOB, "--points", "80", "--chunk-size", "40"]
    a = _ftd(*args)
    assert a.returncode == 0, a.stderr
    with LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=":0"
    ) as cluster:
        env = {**os.environ, "FTD_SCHEDULER": cluster.scheduler_address}
        b = _ftd(*args, env=env)
    assert b.returncode == 0, b.stderr
    ja, _ = _without_timings(a.stdout)
    jb, tb = _without_timings(b.stdout)
    assert ja == jb and tb["backend"] == "scheduler" and tb["n_workers"] == 2


def test_unreachable_scheduler_is_one_line():
    env = {**os.environ, "DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "2s"}
    r = _ftd(*JOB, "--points", "10", "--scheduler", "tcp://127.0.0.1:9", env=env)
    assert r.returncode == 2
    assert r.stderr.startswith("ftd workspace: error: cannot reach the Dask scheduler")
    assert r.stderr.strip().count("\n") == 0


@pytest.mark.slow
def test_sigkill_resume_corrupt_and_refusal(tmp_path):
    args = [*JOB, "--points", "600", "--chunk-size", "25"]  # 24 chunks
    n_chunks = 24
    ref = _ftd(*args)
    assert ref.returncode == 0, ref.stderr
    ck = tmp_path / "ck"
    proc = subprocess.Popen(
        [sys.executable, "-m", "fault_tolerant_design", *args, "--checkpoint", str(ck)],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + TIMEOUT_S
        while len(list(ck.glob("chunk-*.bin"))) < 3 and time.monotonic() < deadline:
            assert proc.poll() is None, "the run ended before it could be killed"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    killed_at = len(list(ck.glob("chunk-*.bin")))
    assert 3 <= killed_at < n_chunks
    assert not list(ck.glob(".*.tmp"))  # atomic writes leave no half-written chunk visible

    res = _ftd(*args, "--resume", str(ck))
    assert res.returncode == 0, res.stderr
    j_ref, _ = _without_timings(ref.stdout)
    j_res, t_res = _without_timings(res.stdout)
    assert j_res == j_ref
    assert t_res["chunks_loaded"] >= killed_at
    assert t_res["chunks_loaded"] + t_res["chunks_computed"] == n_chunks

    # a corrupt chunk is detected by its checksum and recomputed: same result, one warning
    p = ck / "chunk-000004.bin"
    data = bytearray(p.read_bytes())
    data[len(data) // 2] ^= 0xFF
    p.write_bytes(bytes(data))
    again = _ftd(*args, "--resume", str(ck))
    assert again.returncode == 0, again.stderr
    j_again, t_again = _without_timings(again.stdout)
    assert j_again == j_ref
    assert t_again["chunks_corrupt"] == [4] and t_again["chunks_computed"] == 1
    assert "checkpoint chunks 4 failed their checksum and were recomputed" in again.stderr

    # changed parameters: refused with one line naming them
    bad = _ftd(*[a if a != "13" else "14" for a in args], "--resume", str(ck))
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.strip().count("\n") == 0
    assert "seed (checkpoint 13, this run 14)" in bad.stderr


@pytest.mark.slow
def test_permutations_and_volumes_same_json_on_a_local_cluster(tmp_path):
    """``ftd permutations`` and ``ftd volumes`` through the execution options: the in-process
    JSON equals the 2-worker one and the resumed one (timings aside), and equals the library's
    in-process sweep."""
    import numpy as np

    from fault_tolerant_design.core.jacobians import load_jacobian
    from fault_tolerant_design.design.column_orders import sweep_column_orders

    perm = ["permutations", "eq98", "--limit", "600", "--seed", "4", "--json"]
    a = _ftd(*perm)
    assert a.returncode == 0, a.stderr
    b = _ftd(*perm, "--workers", "2")
    assert b.returncode == 0, b.stderr
    ja, _ = _without_timings(a.stdout)
    jb, tb = _without_timings(b.stdout)
    assert ja == jb and tb["n_workers"] == 2 and tb["n_chunks"] == 3
    ref = sweep_column_orders(load_jacobian("eq98"), limit=600, seed=4).to_dict()
    got = json.loads(ja)
    assert got["max"] == json.loads(json.dumps(ref["max"]))
    assert np.allclose(
        [d["R_max"] for d in got["designs"]], [d["R_max"] for d in ref["designs"]], rtol=0, atol=0
    )

    vol = ["volumes", "modified_arm", "--algorithm", "A", "--points", "8", "--cloud", "3000",
           "--technique", "pseudoinverse", "--seed", "5", "--json"]  # fmt: skip
    ck = tmp_path / "vol"
    c = _ftd(*vol, "--checkpoint", str(ck))
    assert c.returncode == 0, c.stderr
    d = _ftd(*vol, "--workers", "2")
    assert d.returncode == 0, d.stderr
    e = _ftd(*vol, "--resume", str(ck))
    assert e.returncode == 0, e.stderr
    jc, _ = _without_timings(c.stdout)
    jd, td = _without_timings(d.stdout)
    je, te = _without_timings(e.stdout)
    assert jc == jd == je and td["backend"] == "local-cluster"
    assert te["chunks_loaded"] == te["n_chunks"] and te["chunks_computed"] == 0
