"""``ftd reproduce --workers N``: the same results.json as the serial run, shared computations
computed once, one-line errors and interruptions."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.report import sections_measures as SM
from fault_tolerant_design.report import sections_workspace as SS
from fault_tolerant_design.report.base import ReportContext, SharedResults
from fault_tolerant_design.report.parallel import COST_HINT, _priority, run_section
from fault_tolerant_design.report.runner import reproduce
from fault_tolerant_design.report.sections import SECTIONS, SHARES

ROOT = Path(__file__).resolve().parents[1]
#: Sections of well under a second each (with --quick): the parallel run costs the workers'
#: start-up, a few seconds.
FAST = ["jacobians", "table5", "table6", "table11", "table13", "modified_arm", "pa10"]


def test_shares_name_earlier_sections():
    order = list(SECTIONS)
    for key, producers in SHARES.items():
        for p in producers:
            assert order.index(p) < order.index(key), (p, key)


def test_cost_hints_name_sections():
    for quick in (True, False):
        assert set(COST_HINT[quick]) <= set(SECTIONS)
        assert all(v > 0 for v in COST_HINT[quick].values())


def test_sections_others_wait_for_start_first_then_the_longest():
    keys = ["jacobians", "table4", "table8", "measures", "planar3r"]
    order = sorted(keys, key=_priority(keys, True).__getitem__)
    assert order == ["table8", "planar3r", "table4", "measures", "jacobians"]
    assert _priority(["table8"], True)["table8"][0] == -COST_HINT[True]["table8"]  # none waits


def test_shared_results_compute_once_and_report_what_was_computed():
    calls: list[int] = []
    shared = SharedResults({("a",): 1})
    assert shared.get(("a",), lambda: calls.append(1) or 2) == 1  # handed in: not computed
    assert shared.get(("b",), lambda: calls.append(1) or 3) == 3
    assert shared.get(("b",), lambda: calls.append(1) or 4) == 3
    assert calls == [1] and shared.computed() == {("b",): 3} and shared.reused == [("a",), ("b",)]


def test_parallel_results_json_is_the_serial_one(tmp_path):
    serial = reproduce(tmp_path / "s", quick=True, only=FAST, workers=1)
    started: list[str] = []
    finished: list[str] = []
    par = reproduce(
        tmp_path / "p",
        quick=True,
        only=FAST,
        workers=2,
        progress=started.append,
        done=finished.append,
    )
    a = (tmp_path / "s" / "results.json").read_bytes()
    assert a == (tmp_path / "p" / "results.json").read_bytes()
    assert [s.key for s in par.sections] == FAST == [s.key for s in serial.sections]
    assert sorted(started) == sorted(finished) == sorted(FAST)
    timings = json.loads((tmp_path / "p" / "timings.json").read_text())
    assert set(timings) == set(FAST) and all(t >= 0 for t in timings.values())


def test_workers_is_checked(tmp_path):
    with pytest.raises(InvalidArgumentError, match="workers"):
        reproduce(tmp_path, quick=True, only=["jacobians"], workers=0)


def test_measures_reuses_the_table8_estimate_and_cloud(tmp_path, monkeypatch):
    """Handed forward (as the runner does, also across processes), the Table 8 estimate is the
    measures section's K row and its cloud serves every other row: neither is computed again."""
    small = {"n_points": 30, "n_cloud": 2000}
    monkeypatch.setattr(SS, "_ws_settings", lambda ctx, *, main: small)
    monkeypatch.setitem(SM.SETTINGS, True, {**small, "efforts": (1,)})
    ctx = ReportContext(tmp_path, True, 3)
    t8, _, computed = run_section("table8", ctx)
    kinds = sorted(k[0] for k in computed)
    assert kinds == ["workspace", "workspace", "workspace-cloud"]  # converged, reference; 1 cloud
    m, _, m_computed = run_section("measures", ctx, computed)
    assert all(k[0] == "workspace" and k[6] != "k" for k in m_computed)  # only the other measure
    k_row = m.data["k"]["runs"][0]
    assert (k_row["W_pct"], k_row["V_r"]) == (t8.data["W_K_pct"], t8.data["V_r"])
    alone, _, alone_computed = run_section("measures", ReportContext(tmp_path / "b", True, 3))
    assert alone.data == m.data  # computed alone: the same numbers
    assert len(alone_computed) == len(m_computed) + 2  # + the K estimate and the cloud


def _ftd(args: list[str], capfd) -> tuple[int, str, str]:
    rc = main([str(a) for a in args])
    out, err = capfd.readouterr()
    return rc, out, err


def test_unknown_section_is_one_line(capfd):
    rc, out, err = _ftd(["reproduce", "--only", "jacobians,nosuch", "--workers", "2"], capfd)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "nosuch" in err and "valid: jacobians" in err


@pytest.mark.parametrize("workers", [1, 2])
def test_a_section_error_is_one_line(tmp_path, capfd, workers):
    out_dir = tmp_path / "r"
    out_dir.mkdir()
    (out_dir / "figures").write_text("not a directory")  # Table 2 cannot write its figure
    args = ["reproduce", "--quick", "--out", out_dir, "--only", "jacobians,table2"]
    rc, out, err = _ftd([*args, "--workers", workers], capfd)
    assert rc in (1, 2) and out == "" and len(err.strip().splitlines()) == 1, err
    assert "ftd reproduce" in err and "figures" in err


@pytest.mark.parametrize(
    ("sig", "status", "workers"),
    [(signal.SIGINT, 130, 2), (signal.SIGTERM, 143, 2), (signal.SIGTERM, 143, 1)],
)
def test_an_interrupted_run_ends_with_one_line(tmp_path, sig, status, workers):
    """Ctrl-C reaches the whole process group (the workers ignore it), SIGTERM the main
    process: either ends the run with one line and writes the finished sections, marked partial."""
    out_dir = tmp_path / "r"
    cmd = [sys.executable, "-m", "fault_tolerant_design", "reproduce", "--quick"]
    cmd += ["--out", str(out_dir), "--only", "jacobians,planar3r,table4", "--workers", str(workers)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,
    )  # fmt: skip
    time.sleep(8)  # the workers are up and inside planar3r and table4 (tens of seconds each)
    if sig == signal.SIGINT:
        os.killpg(p.pid, sig)
    else:
        p.send_signal(sig)
    out, err = p.communicate(timeout=120)
    assert p.returncode == status, err
    assert out == "" and len(err.strip().splitlines()) == 1, err
    assert "partial report" in err
    results = json.loads((out_dir / "results.json").read_text())
    assert results["partial"] is True and "table4" in results["sections_not_run"]
