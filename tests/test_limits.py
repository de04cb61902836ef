"""Joint limits: reading, the ``--limits`` override, ``--ignore-limits``, and the clamped IK."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.task import as_task, task_limits
from fault_tolerant_design.cli import main
from fault_tolerant_design.engine.limits import (
    bounded_limits,
    has_active_limits,
    read_limits,
    robot_limits,
    with_limits,
    within_limits,
    without_limits,
)
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError, UnknownNameError


def test_catalog_arms_have_no_active_limit_and_panda_has_its_urdf_limits():
    arm = load_robot("modified_arm")
    np.testing.assert_allclose(arm.lower, -2 * math.pi)  # the catalog keeps +-2 pi
    assert not has_active_limits(arm.lower, arm.upper)
    assert task_limits(as_task(arm, "full")) is None
    panda = load_robot("panda")
    lo, hi = bounded_limits(panda.lower, panda.upper)
    assert np.all(np.isfinite(lo)) and np.all(hi - lo < 2 * math.pi)
    assert abs(panda.upper[3] - -0.0698) < 1e-4  # panda_joint4 upper limit of the URDF
    free = without_limits(panda)
    assert not has_active_limits(free.lower, free.upper)
    np.testing.assert_allclose(free.lower, -math.pi)
    # ignoring limits leaves an arm without active limits as it is (same random cloud)
    np.testing.assert_array_equal(without_limits(arm).lower, arm.lower)
    np.testing.assert_array_equal(without_limits(arm).random_angles(5), arm.random_angles(5))


def test_with_limits_replaces_named_joints_only():
    arm = load_robot("modified_arm")
    r = with_limits(arm, {arm.joint_names[1]: [-0.5, 0.25]})
    assert r.lower[1] == -0.5 and r.upper[1] == 0.25
    np.testing.assert_array_equal(np.delete(r.lower, 1), np.delete(arm.lower, 1))
    Q = r.random_angles(1000, seed=2)
    assert within_limits(Q, r.lower, r.upper).all()
    assert Q[:, 1].min() >= -0.5 and Q[:, 1].max() <= 0.25
    with pytest.raises(UnknownNameError, match="joints: " + arm.joint_names[0]):
        with_limits(arm, {"elbow": [0, 1]})
    with pytest.raises(InvalidArgumentError, match="lower < upper"):
        with_limits(arm, {arm.joint_names[0]: [1, 1]})
    with pytest.raises(InvalidArgumentError, match="finite"):
        with_limits(arm, {arm.joint_names[0]: [0, float("inf")]})


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("not json", "not JSON"),
        ("[1, 2]", "must hold an object"),
        ('{"j": [1]}', "lower, upper"),
        ('{"j": [0, Infinity]}', "finite"),
        ('{"j": [2, 1]}', "lower < upper"),
        ('{"j": ["a", 1]}', "lower, upper"),
    ],
)
def test_read_limits_rejects_bad_files(tmp_path, text, match):
    f = tmp_path / "lim.json"
    f.write_text(text)
    with pytest.raises(InputFileError, match=match):
        read_limits(f)


def test_project_clamps_to_the_box_and_rejects_outside_solutions():
    arm = with_limits(load_robot("7r_eq98"), {"joint_2": [-0.3, 0.3], "joint_4": [0.2, 1.0]})
    task = as_task(arm, "position")
    box = task_limits(task)
    assert box is not None
    Q = load_robot("7r_eq98").random_angles(200, seed=5)
    targets = task.point(arm.random_angles(200, seed=6))
    free = project(task, Q, targets, tolerance=1e-10)
    lim = project(task, Q, targets, tolerance=1e-10, limits=box)
    assert within_limits(lim.configurations, *box).all()  # clamping keeps every row inside
    assert not within_limits(free.configurations[free.converged], *box).all()
    np.testing.assert_array_less(lim.error[lim.converged], 1e-10 + 1e-300)
    assert lim.converged.sum() > 0.3 * len(Q)  # most targets are still reached inside


def _cli_json(capsys, args):
    assert main(args) == 0
    return json.loads(capsys.readouterr().out)


def test_cli_limits_options(capsys, tmp_path):
    base = ["analyze", "planar3r_1", "--task", "planar", "--samples", "300", "--starts", "1"]
    a = _cli_json(capsys, [*base, "--json"])
    b = _cli_json(capsys, [*base, "--json", "--ignore-limits"])
    assert a == b  # an arm without active limits: --ignore-limits changes nothing
    assert all(v is None for v in a["joint_limits"].values())
    f = tmp_path / "lim.json"
    f.write_text(json.dumps({"joint_2": [0.2, 1.2]}))
    c = _cli_json(capsys, [*base, "--json", "--limits", str(f)])
    assert c["joint_limits"]["joint_2"] == [0.2, 1.2]
    assert 0.2 <= c["q_best_rad"][1] <= 1.2
    f.write_text(json.dumps({"elbow": [0.2, 1.2]}))
    for extra in (["--limits", str(f)], ["--limits", str(f), "--ignore-limits"]):
        assert main([*base, *extra]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1
    assert main([*base, "--limits", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert "elbow" in err and "joint_1, joint_2, joint_3" in err


def test_cli_volumes_limits_options(capsys, tmp_path):
    # ftd volumes takes the same limit options (issue 17 contract); a catalog arm has no active
    # limit, so --ignore-limits changes nothing, and a --limits file narrows the named joint.
    base = ["volumes", "modified_arm", "--technique", "pseudoinverse", "--points", "8"]
    base += ["--orientations", "2", "--cloud", "2000", "--json"]
    a = _cli_json(capsys, base)
    b = _cli_json(capsys, [*base, "--ignore-limits"])
    assert {k: v for k, v in a.items() if k != "timings"} == {
        k: v for k, v in b.items() if k != "timings"
    }
    assert all(v is None for v in a["joint_limits"].values())
    f = tmp_path / "lim.json"
    f.write_text(json.dumps({"joint_4": [-2.0, 2.0]}))
    c = _cli_json(capsys, [*base, "--limits", str(f)])
    assert c["joint_limits"]["joint_4"] == [-2.0, 2.0]
    assert main([*base, "--limits", str(f), "--ignore-limits"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not both" in err[0]


def test_cli_trajectory_limits_options(capsys, tmp_path):
    # ftd trajectory takes the same limit options (issue 17: "and the trajectory tools"); a
    # catalog arm has no active limit, so --ignore-limits changes nothing.
    base = ["trajectory", "modified_arm", "--span", "-0.5:0.5", "--step", "0.5", "--json"]
    a = _cli_json(capsys, base)
    b = _cli_json(capsys, [*base, "--ignore-limits"])
    assert a == b and all(v is None for v in a["joint_limits"].values())
    f = tmp_path / "lim.json"
    f.write_text(json.dumps({"joint_4": [-2.0, 2.0]}))
    c = _cli_json(capsys, [*base, "--limits", str(f)])
    assert c["joint_limits"]["joint_4"] == [-2.0, 2.0]


def test_no_catalog_arm_has_an_active_limit():
    """Why the figures are unchanged: every catalog arm's joints span a full turn, so the
    enforced box is empty (``task_limits`` is ``None``) and the stack runs the code path of
    the reference (no clamping, no limit ends); ``--ignore-limits`` leaves them as they are."""
    from fault_tolerant_design.design.catalog import catalog_names

    names = catalog_names()
    assert len(names) >= 32, names  # an empty catalog must fail, not pass vacuously
    for name in names:
        arm = load_robot(name)
        lo, hi = robot_limits(arm)
        # only a prismatic joint's stroke bounds a catalog arm (a slide cannot turn)
        np.testing.assert_array_equal(np.isfinite(lo) | np.isfinite(hi), arm.prismatic, name)
        np.testing.assert_array_equal(without_limits(arm).upper, arm.upper)
        if not arm.prismatic.any():
            assert task_limits(as_task(arm, "position")) is None


def test_report_section_joint_limits_quick(tmp_path):
    from fault_tolerant_design.report.base import ReportContext
    from fault_tolerant_design.report.sections import SECTIONS

    s = SECTIONS["joint_limits"](ReportContext(tmp_path, True, 0))
    rows = [r for r in s.text.splitlines() if r.startswith("| panda") or r.startswith("| xarm7")]
    assert len(rows) == 12  # 2 arms x (2 tasks x 2 limit modes + 2 manifold rows)
    d = s.data
    for arm in ("panda", "xarm7"):
        for task in ("position", "full"):
            a, b = d[f"{arm}/{task}/URDF limits"], d[f"{arm}/{task}/ignored"]
            assert a["seed"] != b["seed"] and np.isfinite([a["K_mean"], b["K_mean"]]).all()
            assert a["K_mean"] != b["K_mean"]  # both arms have active limits
        # poses of in-limit configurations are reachable within the limits; effort 2 finds
        # them all here (effort 1 misses a short arc of a Panda pose near two limits)
        m = d[f"{arm}/manifolds/URDF limits/effort2"]
        assert m["reachable"] == d["poses"]


def test_compiled_tracer_equals_numpy_lockstep_with_limits():
    """The compiled full-pose loop and the numpy path agree on limit ends and end points."""
    from fault_tolerant_design.analysis.selfmotion import tracer as M
    from fault_tolerant_design.analysis.selfmotion.objective import failure_objective
    from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
    from fault_tolerant_design.analysis.selfmotion.tracer import compiled_route

    arm = with_limits(load_robot("7r_eq98"), {"joint_2": [-0.6, 0.6], "joint_5": [-1.0, 1.0]})
    task = as_task(arm, "full")
    Q0 = arm.random_angles(4, seed=8)
    opt = TraceOptions(step=0.05, min_step=1e-3, tolerance=1e-9, corrector_iterations=4)
    assert compiled_route(task, failure_objective(task))
    c = M.trace(task, Q0, options=opt)
    p = M.trace(task, Q0, options=opt, record=True)  # numpy path
    np.testing.assert_array_equal(c.end_codes, p.end_codes)
    np.testing.assert_array_equal(c.steps, p.steps)
    assert (c.end_codes == 2).sum() >= 4  # limit ends occur
    np.testing.assert_allclose(c.end_configurations, p.end_configurations, atol=1e-9)
    np.testing.assert_allclose(c.K_max, p.K_max, atol=1e-12)
    box = task_limits(task)
    for Qs, _ in p.samples:
        assert within_limits(Qs, *box).all()
