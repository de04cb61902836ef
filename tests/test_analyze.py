"""`analyze` / `ftd analyze`: quantiles, critical joints, structural reasons, JSON keys."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.analysis.joint_space import analyze
from fault_tolerant_design.cli import main
from fault_tolerant_design.engine.model import RobotModel
from tests.test_model import MODIFIED_ARM

ROOT = Path(__file__).parents[1]


@pytest.mark.slow  # over 20 s (10^4 samples, gradient ascent)
def test_modified_arm_design_and_best():
    rob = RobotModel.from_dh(MODIFIED_ARM, name="modified_arm")
    res = analyze(rob, samples=2000, seed=1, starts=4, iterations=60)
    assert res.K_design is not None and abs(res.K_design - 0.3668) <= 5e-4
    # ascent starts include the design configuration, so the best is at least K_design
    assert res.K_best >= res.K_design - 1e-12
    assert not res.zero_everywhere and res.reason is None
    assert sum(res.critical_joint_counts.values()) >= res.samples


def test_cli_modified_arm_K_design(capsys):
    # Done-when: K_design = 0.3668 +- 0.0005 (Table 18 prints 0.3672 for integer-degree angles;
    # docs/errata.md). In-process (a subprocess would compile the kernels again).
    assert main(["analyze", "modified_arm", "--samples", "500", "--starts", "2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert abs(d["K_design"] - 0.3668) <= 5e-4
    assert d["dof"] == 7 and len(d["q_best_rad"]) == 7 and d["K_best"] >= d["K_design"] - 1e-12


def test_pa10_zero_everywhere_joint4_critical():
    # Section 7.4.2: the PA-10's elbow (joint 4) is the only joint that changes the
    # shoulder-wrist distance; locking it leaves a rank-5 Jacobian. 10^4 samples as the issue asks.
    res = analyze("pa10", samples=10_000, seed=4)
    assert res.K_quantiles["1.0"] <= 1e-12
    assert res.zero_everywhere and res.rank_deficient_failures == [[4]]
    assert res.critical_joint_counts[4] == res.samples
    assert "joint 4" in (res.reason or "") and "rank at most 5" in (res.reason or "")


def test_planar_catalog_uses_sidecar_task():
    res = analyze("planar3r_1", samples=500, seed=1, starts=1, iterations=10)
    assert res.task == "planar" and res.task_dim == 2
    assert res.K_design is not None and abs(res.K_design - 1 / np.sqrt(3)) < 1e-9  # eq 32


def test_six_dof_full_task_reason_and_position_task():
    res = analyze("ur5", samples=500, seed=2, starts=2)
    assert res.zero_everywhere and res.K_quantiles["1.0"] == 0.0
    assert "only 5 remain" in (res.reason or "")
    pos = analyze("ur5", samples=500, seed=2, task="position", starts=2, iterations=20)
    assert pos.K_quantiles["0.5"] > 0 and not pos.zero_everywhere
    kin = analyze("kinova", samples=300, seed=2, starts=1)
    assert kin.zero_everywhere and "only 5 remain" in (kin.reason or "")


def test_cli_json_keys():
    # one real `python -m fault_tolerant_design` run: stdout is exactly one JSON object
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


def test_urdf_path_reads_catalog_sidecar():
    res = analyze(str(ROOT / "urdf" / "modified_arm.urdf"), samples=200, seed=1, starts=0)
    assert res.K_design is not None and abs(res.K_design - 0.3668) <= 5e-4


def test_cli_bad_failures_is_one_line_error(capsys):
    assert main(["analyze", "panda", "--failures", "7", "--samples", "10"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "failures" in err[0]
