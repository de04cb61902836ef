"""``ftd map``: the JSON contract, the files, the refusals (one line, exit 2, before any work),
identical maps on 2 workers and after a kill and ``--resume`` (real subprocesses).

Tolerances: identity tests are exact (the JSON text without ``timings``, every map array).
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.analysis.maps import FaultToleranceMap

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT_S = 600  # generous: a loaded 2-core machine
SMALL = ["map", "positioning_table8", "--resolution", "1.5", "--cloud", "4000", "--seed", "5"]
CONTRACT = ("robot", "task", "resolution", "n_voxels", "n_reachable", "fault_tolerant_fraction",
            "worst_joint_counts", "seed", "files")  # fmt: skip


def _ftd(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=TIMEOUT_S,
    )  # fmt: skip


def _without_timings(stdout: str) -> tuple[str, dict]:
    d = json.loads(stdout)
    timings = d.pop("timings")
    return json.dumps(d, indent=2), timings


def test_json_contract_and_files(tmp_path: Path) -> None:
    h5, npz, png = tmp_path / "m.h5", tmp_path / "m.npz", tmp_path / "m.png"
    r = _ftd(*SMALL, "--json", "--out", str(h5), "--out", str(npz), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert list(d)[: len(CONTRACT)] == list(CONTRACT)
    assert d["robot"] == "positioning_table8" and d["task"] == "position" and d["seed"] == 5
    assert d["resolution"] == 1.5 and d["n_voxels"] == 8**3
    f = d["fault_tolerant_fraction"]
    assert 0 <= f["value"] <= 1 and f["se"] > 0
    assert set(d["worst_joint_counts"]) <= {"joint_1", "joint_2", "joint_3", "joint_4"}
    assert d["files"] == [str(h5), str(npz), str(png)]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    m = FaultToleranceMap.read(str(h5))
    assert int(m.reachable.sum()) == d["n_reachable"]
    assert m.worst_joint_counts() == d["worst_joint_counts"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--resolution", "0"], "--resolution"),
        (["--resolution", "0.0005"], "23514 x 23514 x 23514 grid"),  # the bound of 5.88 m
        (["--out", "/nonexistent-dir/x/m.h5"], "--out"),
        (["--out", "m.txt"], "unknown format; valid extensions: .h5, .hdf5, .npz"),
        (["--failures", "2"], "exceeds the redundancy"),
        (["--task", "full"], "fewer than the 6 rows of the full task"),
    ],
)
def test_bad_input_is_one_line(extra: list[str], message: str) -> None:
    r = _ftd(*SMALL, *extra)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and r.stdout == ""
    assert r.stderr.strip().count("\n") <= 1  # argparse adds its usage line for option types


def test_two_locks_on_the_fiber_search_is_one_line() -> None:
    r = _ftd("map", "7r_eq98_min", "--task", "position", "--failures", "2")
    assert r.returncode == 2 and "one locked joint only" in r.stderr
    assert r.stderr.strip().count("\n") == 0


def _maps_equal(a: FaultToleranceMap, b: FaultToleranceMap) -> None:
    for k in ("reachable", "K", "fault_tolerant", "worst_set", "witness", "quaternions",
              "pose_reached", "pose_K", "reach_index", "ft_index"):  # fmt: skip
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)


@pytest.mark.slow
def test_two_workers_and_kill_resume_give_the_same_map(tmp_path: Path) -> None:
    # a 13^3 grid, about 21 chunks of 40 voxels
    args = [*SMALL[:2], "--resolution", "0.9", "--cloud", "4000", "--seed", "5", "--json"]
    args += ["--chunk-size", "40"]
    ref = _ftd(*args, "--out", str(tmp_path / "ref.npz"))
    assert ref.returncode == 0, ref.stderr
    j_ref, _ = _without_timings(ref.stdout)
    n_chunks = json.loads(ref.stdout)["timings"]["n_chunks"]
    assert n_chunks >= 10

    two = _ftd(*args, "--workers", "2", "--out", str(tmp_path / "two.npz"))
    assert two.returncode == 0, two.stderr
    j_two, t_two = _without_timings(two.stdout)
    assert j_two == j_ref.replace("ref.npz", "two.npz") and t_two["n_workers"] == 2
    _maps_equal(FaultToleranceMap.read(str(tmp_path / "two.npz")),
                FaultToleranceMap.read(str(tmp_path / "ref.npz")))  # fmt: skip

    ck = tmp_path / "ck"
    cmd = [sys.executable, "-m", "fault_tolerant_design", *args, "--checkpoint", str(ck)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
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
    killed_at = len(list(ck.glob("chunk-*.bin")))
    assert 3 <= killed_at < n_chunks
    res = _ftd(*args, "--resume", str(ck), "--out", str(tmp_path / "res.npz"))
    assert res.returncode == 0, res.stderr
    j_res, t_res = _without_timings(res.stdout)
    assert j_res == j_ref.replace("ref.npz", "res.npz")
    assert t_res["chunks_loaded"] >= killed_at
    _maps_equal(FaultToleranceMap.read(str(tmp_path / "res.npz")),
                FaultToleranceMap.read(str(tmp_path / "ref.npz")))  # fmt: skip
