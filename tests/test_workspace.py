"""Monte Carlo workspace (Section 6.4): kernels, V_r, W_K, Table 7/8 numbers, CLI.

Monte Carlo tolerances: the reference prints W_K to 1 % and V_r to 2 significant figures from
its own 10^4-point runs; the tests use a few hundred points and allow ``3.5`` of *our* standard
errors plus the printed precision.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fault_tolerant_design.analysis.design_search import beta as DS
from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.objective import failure_objective
from fault_tolerant_design.analysis.selfmotion.task import as_task
from fault_tolerant_design.analysis.selfmotion.tracer import null_vector
from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.analysis.workspace import setup as WC
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.design import positioning as P
from fault_tolerant_design.design import robot_groups as RG
from fault_tolerant_design.errors import InvalidArgumentError, ModelError

ROOT = Path(__file__).resolve().parents[1]
TABLE8_DH = P.positioning_design(np.deg2rad(P.TABLE8_BETA_DEG)).dh


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, (5, 4), elements=st.floats(-7, 7)))
def test_workspace_K_route_matches_measures(Q):
    """The K the workspace traces with (the engine's compiled route) vs SVD of the Jacobian."""
    task = as_task(TABLE8_DH)
    J = task.jacobian(Q)
    np.testing.assert_allclose(
        failure_objective(task)(Q, J), fault_tolerance_index(J, method="svd"), atol=1e-9, rtol=0
    )


def test_engine_task_matches_dh_model():
    """The workspace task of a DH table (the engine) agrees with the DH model of dh.py."""
    from fault_tolerant_design.design.dh import dh_joint_frames, dh_tool_pose

    task = as_task(TABLE8_DH)
    assert (task.task_dim, task.dof) == (3, 4)
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 4))
    A = Q + TABLE8_DH.theta  # engine angles are absolute DH joint variables
    e, J = task.residual(A, np.zeros((len(A), 3)))
    x = -e
    np.testing.assert_allclose(x, dh_tool_pose(TABLE8_DH, A)[:, :3, 3], atol=1e-12)
    F = dh_joint_frames(TABLE8_DH, A)
    z, o = F[:, :-1, :3, 2], F[:, :-1, :3, 3]
    J_dh = np.swapaxes(np.cross(z, x[:, None, :] - o), -1, -2)  # z_i x (p - o_i)
    np.testing.assert_allclose(J, J_dh, atol=1e-12)
    np.testing.assert_allclose(task.point(A), x, atol=1e-15)
    np.testing.assert_allclose(task.jacobian(A), J, atol=1e-15)
    # null vector by signed minors
    n = null_vector(J)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, n), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    # a catalog name goes through the engine as well
    cat = as_task("positioning_table8")
    assert (cat.task_dim, cat.dof) == (3, 4)
    assert np.all(np.isfinite(cat.point(A)))


def test_position_ik_converges_to_reachable_targets():
    task = as_task(TABLE8_DH)
    rng = np.random.default_rng(1)
    Qt = rng.uniform(-np.pi, np.pi, (200, 4))
    X = task.point(Qt)
    Q0 = Qt + rng.normal(0, 0.3, Qt.shape)
    kw = {"damping": 1e-6, "max_step": None, "max_error": 0.65}  # the workspace's IK settings
    pr = project(task, Q0, X, tolerance=1e-10, max_iterations=100, **kw)
    Q, err = pr.configurations, pr.error
    assert np.mean(err <= 1e-10) > 0.97
    np.testing.assert_allclose(task.point(Q)[err <= 1e-10], X[err <= 1e-10], atol=1e-9)
    far = np.array([[20.0, 0.0, 0.0]])  # beyond the reach: no convergence
    e2 = project(task, np.zeros((1, 4)), far, max_iterations=30, **kw).error
    assert e2[0] > 1.0


def test_task_max_reach_table8():
    """Max reach 5.5 m (printed to 0.1 m)."""
    cloud = WC.workspace_cloud(TABLE8_DH, n_cloud=20_000, seed=3)
    assert cloud.R_max == pytest.approx(5.5, abs=0.05)
    # the boundary: the Jacobian is singular there (sigma_3 small relative to ||J||)
    R, q = WC.task_max_reach(cloud.task, cloud.configurations, cloud.positions)
    J = cloud.task.jacobian(q[None])[0]
    s = np.linalg.svd(J, compute_uv=False)
    assert s[-1] / s[0] < 1e-3
    assert np.linalg.norm(cloud.task.point(q[None])[0]) == pytest.approx(R, abs=1e-9)


def test_tracer_finds_the_manifold_maximum():
    """Max K on the traced manifolds >= the best of 1500 random configurations IK'd onto the
    point (minus the refinement's sampling error)."""
    cloud = WC.workspace_cloud(TABLE8_DH, n_cloud=30_000, seed=4)
    rng = np.random.default_rng(9)
    pts = WC.uniform_ball(12, 0.9 * cloud.R_max, seed=9)
    s = WCh.evaluate_points(cloud, pts, threshold=None, effort=2)
    reach, kmax = s.reachable, s.K_max
    assert reach.sum() >= 4
    task = cloud.task
    for x, k in zip(pts[reach], kmax[reach], strict=True):
        Q0 = rng.uniform(-np.pi, np.pi, (1500, 4))
        pr = project(task, Q0, x, damping=1e-6, max_step=None, max_error=0.65, max_iterations=60)
        ok = pr.error <= 1e-8
        sampled = fault_tolerance_index(task.jacobian(pr.configurations[ok])).max()
        assert k >= sampled - 6e-3
        assert k <= 0.5 * math.sqrt(3) + 1e-9  # sanity: <= sqrt(3/4) * ... bounded


def test_design_point_is_fault_tolerant():
    """The tool point at the design configuration has K = K_max = 1/2 on its manifold."""
    cloud = WC.workspace_cloud(TABLE8_DH, n_cloud=5_000, seed=1)
    x = cloud.task.point(TABLE8_DH.theta[None])  # engine angles: the design is theta
    s = WCh.evaluate_points(cloud, x, threshold=None)
    reach, k = s.reachable, s.K_max
    # K has a kink at its maximum; the refined sampling (step 0.005 rad) resolves it to ~1e-3
    assert reach[0] and k[0] >= 0.5 - 1e-3
    assert k[0] <= 0.5 + 1e-9  # K_max = 1/2 is the global optimum (eq 48)


def _check_mc(res, W_pct, reach_m, V=None):
    """Published values within 3.5 standard errors + printed precision."""
    assert res.R_max == pytest.approx(reach_m, abs=0.05)
    assert abs(res.W_K_pct - W_pct) <= 3.5 * res.W_K_stderr_pct + 1.0
    lo, hi = res.W_K_ci95_pct
    assert lo < res.W_K_pct < hi
    if V is not None:
        assert abs(res.V_r - V) <= 3.5 * res.V_r_stderr + 5.0


def test_table8_arm_volume_and_wk():
    """V_r = 560 m^3, max reach 5.5 m, W_K = 75 % (Section 6.5.5)."""
    res = DS.evaluate_design(np.deg2rad(P.TABLE8_BETA_DEG), n_points=700, n_cloud=40_000, seed=11)
    _check_mc(res, 75.0, 5.5, V=560.0)
    assert res.complete and res.n_points == 700 and res.seed == 11
    assert res.n_fault_tolerant <= res.n_reachable <= res.n_points


@pytest.mark.parametrize("group", [4, 5, 6, 7])
def test_table7_rows(group):
    """Table 7: W_K [%] and max reach [m] of the best arm of each group."""
    published = {6: (67, 3.92), 4: (59, 5.19), 7: (48, 3.93), 5: (30, 4.96)}
    res = DS.evaluate_design(
        np.deg2rad(P.TABLE7_BETA_DEG[group]), n_points=450, n_cloud=30_000, seed=5
    )
    _check_mc(res, *published[group])


def test_seeded_and_chunked_identical():
    kw = {"n_points": 60, "n_cloud": 4_000, "seed": 21}
    a = W.estimate_workspace(TABLE8_DH, **kw)
    parts = list(W.iter_workspace(TABLE8_DH, chunk_size=25, **kw))
    b = parts[-1]
    assert [p.n_points for p in parts] == [25, 50, 60]
    assert [p.complete for p in parts] == [False, False, True]
    assert a.n_reachable == b.n_reachable and a.n_fault_tolerant == b.n_fault_tolerant
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.max_K, b.max_K)
    c = W.estimate_workspace(TABLE8_DH, n_points=5, n_cloud=4_000, seed=22)
    assert not np.array_equal(a.points[:5], c.points)


def test_bad_arguments():
    with pytest.raises(InvalidArgumentError):
        W.estimate_workspace(TABLE8_DH, n_points=0)
    with pytest.raises(InvalidArgumentError):
        W.estimate_workspace(TABLE8_DH, gamma=1.5)
    with pytest.raises(InvalidArgumentError):
        W.estimate_workspace(TABLE8_DH, gamma=0.0)
    with pytest.raises(InvalidArgumentError):
        W.estimate_workspace(TABLE8_DH, k_max=-1.0)
    with pytest.raises(ModelError):  # planar 3R: task dimension / joint count mismatch
        W.estimate_workspace("planar3r_1", n_points=5, n_cloud=10)


def test_group8_search_logic(monkeypatch):
    """The search finds the maximiser of a known W_K landscape (grid, refinement, argmax)."""
    calls = []

    def fake(beta, n_points, **kw):
        b = np.rad2deg(beta)
        w = math.cos(math.radians(b[0] - 37.5)) ** 2 * (1.0 if b[3] > 200 else 0.5)
        calls.append((float(b[0]), n_points))
        return type("R", (), {"W_K": w, "n_points": n_points})()

    monkeypatch.setattr(DS, "evaluate_design", fake)
    s = DS.search_group8(beta1_step_deg=30.0, n_points_coarse=10, n_points=99, refine_top=2, seed=2)
    assert len(calls) == 6 * 8 + 2 * 6 + 1 and calls[-1][1] == 99
    assert s.beta_deg[0] == pytest.approx(37.5) and s.beta_deg[3] > 200
    assert s.beta_deg in {a.beta_deg for a in RG.group8_arms(math.radians(37.5))}
    assert s.seed == 2 and s.result.n_points == 99
    with pytest.raises(InvalidArgumentError):
        DS.search_group8(beta1_step_deg=0.0)


# --------------------------------------------------------------------------- CLI


def _ftd(*args):
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=170,
    )


def test_cli_workspace_json_and_figure(tmp_path):
    fig = tmp_path / "fig23.png"
    r = _ftd(
        "workspace", "positioning_table8", "--points", "150", "--cloud", "5000", "--seed", "3",
        "--json", "--figure", str(fig),
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    for k in (
        "R_max", "V_r", "V_r_stderr", "W_K_pct", "W_K_stderr_pct", "n_points", "n_reachable",
        "n_fault_tolerant", "seed", "timings",
    ):  # fmt: skip
        assert k in d
    assert d["n_points"] == 150 and d["seed"] == 3
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "args",
    [
        ("--points", "0"),
        ("--points", "x"),
        ("--cloud", "-5"),
        ("--gamma", "0"),
        ("--gamma", "1.5"),
    ],
)
def test_cli_workspace_bad_options(args):
    r = _ftd("workspace", "positioning_table8", *args)
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_cli_workspace_bad_robots(tmp_path):
    r = _ftd("workspace", "planar3r_1", "--points", "5", "--cloud", "10")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    bad = tmp_path / "prismatic.urdf"
    bad.write_text(
        '<robot name="p"><link name="a"/><link name="b"/>'
        '<joint name="j" type="prismatic"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    r = _ftd("workspace", str(bad), "--points", "5", "--cloud", "10")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_cli_workspace_interrupt_prints_partial(monkeypatch, capsys):
    """Ctrl-C after the first chunk: the partial estimate with its sample count, exit 130."""
    from fault_tolerant_design import cli

    real = WCh.evaluate_points
    calls = {"n": 0}

    def flaky(*a, **k):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(WCh, "evaluate_points", flaky)
    rc = cli.main(
        ["workspace", "positioning_table8", "--points", "1500", "--cloud", "4000", "--json"]
    )
    out = capsys.readouterr()
    assert rc == 130
    d = json.loads(out.out)
    assert d["n_points"] == 1000 and d["n_points_requested"] == 1500 and not d["complete"]
    assert "partial estimate from 1000 of 1500 points" in out.err


def test_cli_workspace_six_dimensional_arm_points_to_volumes():
    r = _ftd("workspace", "7r_eq98", "--points", "5", "--cloud", "10")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert "six-dimensional" in r.stderr and "ftd volumes" in r.stderr


def test_cli_workspace_effort_check_contract():
    """Issue 14's JSON contract: effort_check = [{effort, W_K_pct, W_K_se}] for 1, 2, 4 on the
    same points; the plain keys stay, plus manifolds_per_point and capped_fraction."""
    r = _ftd(
        "workspace", "positioning_table8", "--points", "40", "--cloud", "3000", "--seed", "4",
        "--effort-check", "--json",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [c["effort"] for c in d["effort_check"]] == [1, 2, 4]
    for c in d["effort_check"]:
        assert set(c) == {"effort", "W_K_pct", "W_K_se"}
        assert 0 <= c["W_K_pct"] <= 100 and c["W_K_se"] >= 0
    assert d["effort_check"][0]["W_K_pct"] == pytest.approx(d["W_K_pct"])  # the main run is 1x
    assert d["manifolds_per_point"] >= 1 and 0 <= d["capped_fraction"] <= 1
    plain = json.loads(
        _ftd(
            "workspace",
            "positioning_table8",
            "--points",
            "40",
            "--cloud",
            "3000",
            "--seed",
            "4",
            "--json",
        ).stdout
    )
    assert "effort_check" not in plain and plain["W_K_pct"] == pytest.approx(d["W_K_pct"])
