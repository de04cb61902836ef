"""K along a straight path (Section 7.3.4.4, Figure 30): techniques, joint steps, CLI contract."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from fault_tolerant_design.analysis.volumes.trajectory import manifold_switch, trace_trajectory
from fault_tolerant_design.errors import InvalidArgumentError


@pytest.fixture(scope="module")
def path():
    return trace_trajectory("7r_eq98", axis="y", span=(-1.0, 1.0), ds=0.5, n_cloud=20_000, seed=3)


def test_design_point_has_the_design_K(path) -> None:
    i0 = int(np.argmin(np.abs(path.s)))
    for t in ("gradient", "pseudoinverse"):
        # K of the robot from (98) at its design configuration: 0.5196 (Section 7.2, 4 decimals).
        assert path.K[t][i0] == pytest.approx(0.5196, abs=5e-5)
        assert path.joint_step_rad[t][i0] == 0.0
    # The search over the design pose's manifolds can only do better (the catalog arm's design
    # configuration is within 2e-4 of the maximum on its manifold).
    assert 0.5196 - 5e-5 <= path.K["manifolds"][i0] <= 0.5196 + 1e-3


def test_global_search_dominates_the_local_techniques(path) -> None:
    # Max over all manifolds >= any configuration the local techniques reach (same pose);
    # 1e-3: the search polishes maxima to that accuracy.
    m, g, p = (np.nan_to_num(path.K[t], nan=-1) for t in ("manifolds", "gradient", "pseudoinverse"))
    assert np.all(m >= g - 1e-3)
    # Within +-1 m the ascent improves on the bare pseudoinverse (Figure 30).
    assert np.all(g >= p - 1e-9)
    # Joint steps are positive off the design point.
    assert np.all(path.joint_step_rad["pseudoinverse"][path.s != 0] > 0)


def test_manifold_switch_reports_the_largest_jump(path) -> None:
    sw = manifold_switch("7r_eq98", path)
    assert sw.joint_displacement_rad == pytest.approx(np.nanmax(path.joint_step_rad["manifolds"]))
    assert sw.tool_deviation_m >= 0.0


def test_bad_axis_and_span() -> None:
    with pytest.raises(InvalidArgumentError, match="axis"):
        trace_trajectory("7r_eq98", axis="w")
    with pytest.raises(InvalidArgumentError, match="span"):
        trace_trajectory("7r_eq98", span=(1.0, 2.0))


def test_cli_contract_and_negative_span() -> None:
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "fault_tolerant_design",
            "trajectory",
            "7r_eq98",
            "--axis",
            "y",
            "--span",
            "-0.2:0.2",
            "--step",
            "0.2",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["s"] == pytest.approx([-0.2, 0.0, 0.2])
    for t in ("manifolds", "gradient", "pseudoinverse"):
        assert len(d[t]["K"]) == 3 and len(d[t]["joint_step_rad"]) == 3


@pytest.mark.slow
def test_figure_29_pose_has_one_manifold_by_independent_ik() -> None:
    # Figure 29 shows five manifolds at the design pose + 4 m along y; for our robot of (98) the
    # manifold stack finds one, and 1000 random-start full-pose IK solutions (an independent
    # check sharing no code with the tracer) all lie on it (docs/errata.md).
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik
    from fault_tolerant_design.analysis.volumes.trajectory import manifolds_along_axis
    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.loading import load_robot

    traces = manifolds_along_axis("7r_eq98", starts=32, cloud_size=50_000, seed=1)
    assert len(traces) == 1
    m = load_robot("7r_eq98")
    kin = Kinematics(m, "full")
    x, R = kin.forward(m.design_q)
    Q0 = np.random.default_rng(0).uniform(-np.pi, np.pi, (1000, 7))
    ik = solve_ik(kin, Q0, x + np.array([0.0, 4.0, 0.0]), R, max_iterations=300, tolerance=1e-8)
    q = ik.q[ik.converged]
    assert len(q) > 500
    d = np.abs(((q[:, None, :] - traces[0][None]) + np.pi) % (2 * np.pi) - np.pi)
    assert np.linalg.norm(d, axis=2).min(axis=1).max() < 0.05  # the trace's step is 0.02-0.05 rad
