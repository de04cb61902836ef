"""`analyze` / `ftd analyze`: quantiles, critical joints, structural reasons, JSON keys."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from fault_tolerant_design.analysis import analyze
from fault_tolerant_design.cli import main
from fault_tolerant_design.model import RobotModel
from tests.test_model import MODIFIED_ARM

ROOT = Path(__file__).parents[1]


def test_modified_arm_design_and_best():
    rob = RobotModel.from_dh(MODIFIED_ARM, name="modified_arm")
    res = analyze(rob, samples=2000, seed=1, starts=4, iterations=60)
    assert res.K_design is not None and abs(res.K_design - 0.3668) <= 5e-4
    # ascent starts include the design configuration, so the best is at least K_design
    assert res.K_best >= res.K_design - 1e-12
    assert not res.zero_everywhere and res.reason is None
    assert sum(res.critical_joint_counts.values()) >= res.samples


def test_six_dof_full_task_reason_and_position_task():
    res = analyze("ur5", samples=500, seed=2, starts=2)
    assert res.zero_everywhere and res.K_quantiles["1.0"] == 0.0
    assert "only 5 remain" in (res.reason or "")
    pos = analyze("ur5", samples=500, seed=2, task="position", starts=2, iterations=20)
    assert pos.K_quantiles["0.5"] > 0 and not pos.zero_everywhere


def test_cli_json_keys():
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "fault_tolerant_design",
            "analyze",
            "kinova",
            "--task",
            "position",
            "--samples",
            "300",
            "--seed",
            "3",
            "--starts",
            "2",
            "--json",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    d = json.loads(out.stdout)
    for key in (
        "dof",
        "K_design",
        "K_quantiles",
        "K_best",
        "q_best_rad",
        "critical_joint_counts",
        "samples",
        "seed",
    ):
        assert key in d
    assert d["dof"] == 6 and d["K_design"] is None and d["samples"] == 300 and d["seed"] == 3
    assert set(d["K_quantiles"]) == {"0.5", "0.9", "0.99", "1.0"}
    assert set(d["critical_joint_counts"]) == {str(j) for j in range(1, 7)}
    assert np.isfinite(d["K_best"]) and d["K_best"] >= d["K_quantiles"]["1.0"] - 1e-12


def test_cli_bad_robot_is_one_line_error(capsys):
    assert main(["analyze", "no_such_robot_xyz", "--samples", "10"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no_such_robot_xyz" in err[0]
