"""IK projection and engine-facing IK (eqs 126-128), null-space ascent (eqs 115/130), tasks."""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.ascent import ascend_in_nullspace
from fault_tolerant_design.analysis.selfmotion.ik import project, solve_ik, solve_ik_position
from fault_tolerant_design.analysis.selfmotion.task import as_task, rotation_log
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError
from tests.test_model import MODIFIED_ARM


def test_ik_pose_and_position():
    # free joints: the perturbed starts leave the Panda's limits and the nearest solution of
    # some rows lies outside them (the IK clamps to the robot's limits, tested below)
    from fault_tolerant_design.engine.limits import within_limits, without_limits

    limited = Kinematics("panda")
    kin = Kinematics(without_limits(limited.robot))
    rob = kin.robot
    T = limited.robot.random_angles(20, seed=1)
    p, R = kin.forward(T)
    Q0 = T + np.random.default_rng(2).normal(scale=0.3, size=T.shape)
    res = solve_ik(kin, Q0, p, R, max_iterations=300)
    assert res.converged.all()
    lim = solve_ik(limited, Q0, p, R, max_iterations=300)
    assert within_limits(lim.q, limited.robot.lower, limited.robot.upper).all()
    assert lim.converged.sum() >= 15  # a solution inside exists for all; most are found
    p2, R2 = kin.forward(res.q)
    assert np.abs(p2 - p).max() < 1e-9 and np.abs(R2 - R).max() < 1e-8
    kp = Kinematics(rob, "position")
    res = solve_ik_position(kp, Q0, p)
    assert res.converged.all() and np.abs(kp.tool_position(res.q) - p).max() < 1e-9


def test_ascent_keeps_task_point_and_improves_K():
    rob = RobotModel.from_dh(MODIFIED_ARM)
    kin = Kinematics(rob)
    Q = rob.random_angles(10, seed=5)
    a = ascend_in_nullspace(kin, Q, "K", max_iterations=40)
    assert np.all(a.best_value >= a.initial_value)
    assert np.mean(a.best_value > a.initial_value + 1e-3) > 0.5
    p0, R0 = kin.forward(Q)
    p1, R1 = kin.forward(a.best_q)
    assert np.abs(p1 - p0).max() < 1e-7 and np.abs(R1 - R0).max() < 1e-7


def test_design_point_is_local_max_of_K_plus_I():
    # Section 7.4.2: the design (125) was found by maximising K + I on the self-motion manifold;
    # from the printed integer-degree angles the ascent gains almost nothing (< 1e-3).
    rob = RobotModel.from_dh(MODIFIED_ARM)
    kin = Kinematics(rob)
    a = ascend_in_nullspace(kin, rob.design_q[None], "K+I", max_iterations=60)
    assert 0 <= a.best_value[0] - a.initial_value[0] < 1e-3


def test_rotation_log_matches_pinocchio():
    import pinocchio as pin

    rng = np.random.default_rng(4)
    w = rng.normal(size=(40, 3))
    w[:10] *= np.pi / np.linalg.norm(w[:10], axis=1, keepdims=True) * 0.999999  # near pi
    w[10:15] *= 1e-9  # near identity
    R = np.array([pin.exp3(v) for v in w])
    ours = rotation_log(R)
    ref = np.array([pin.log3(r) for r in R])
    np.testing.assert_allclose(ours, ref, atol=1e-9)


def test_full_pose_task_residual_and_point():
    task = as_task("7r_eq98", "full")
    assert (task.task_dim, task.point_dim, task.dof) == (6, 12, 7)
    Q = task.random_angles(5, seed=1)
    X = task.point(Q)
    e, J = task.residual(Q, X)
    assert np.abs(e).max() < 1e-12 and J.shape == (5, 6, 7)
    # the orientation error is the base-frame rotation vector: a small joint step dq gives
    # e ~ -J dq to first order (linear and angular rows alike)
    dq = 1e-6 * np.random.default_rng(2).normal(size=Q.shape)
    e2, _ = task.residual(Q + dq, X)
    np.testing.assert_allclose(e2, -np.einsum("nij,nj->ni", J, dq), atol=1e-10)
    with pytest.raises(InvalidArgumentError):
        as_task("7r_eq98", "orientation")  # type: ignore[arg-type]
    with pytest.raises(InvalidArgumentError):
        as_task(task, "position")


def test_project_full_pose_converges():
    task = as_task("7r_eq98", "full")
    Qt = task.random_angles(30, seed=3)
    X = task.point(Qt)
    Q0 = Qt + np.random.default_rng(5).normal(scale=0.2, size=Qt.shape)
    pr = project(task, Q0, X, tolerance=1e-12)
    assert pr.converged.mean() > 0.9
    e, J = task.residual(pr.configurations[pr.converged], X[pr.converged])
    assert np.abs(e).max() <= 1e-12
    np.testing.assert_allclose(pr.jacobian[pr.converged], J, atol=1e-14)
    with pytest.raises(InvalidArgumentError):
        project(task, Q0, X, gain=0.0)
    with pytest.raises(InvalidArgumentError):
        project(task, Q0[:, :6], X)


def test_wrap_angle_range():
    a = np.array([-np.pi, np.pi, 3 * np.pi, -7.0, 0.0])
    w = wrap_angle(a)
    assert np.all((w >= -np.pi) & (w < np.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(a), atol=1e-15)
