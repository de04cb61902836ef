"""Null-space tools: projector/pseudoinverse identities, DLS (eqs 126-127), IK (eq 128), eq 115/130."""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.core.nullspace import (
    ascend_in_nullspace,
    damped_least_squares,
    gradient_projection_rate,
    nullspace_basis,
    nullspace_projector,
    project_gradient,
    pseudoinverse,
    solve_ik,
    solve_ik_position,
)
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError
from tests.test_model import MODIFIED_ARM


@pytest.fixture(scope="module")
def J():
    return np.random.default_rng(0).normal(size=(50, 6, 7))


def test_pseudoinverse_and_projector_identities(J):
    Jp = pseudoinverse(J)
    assert np.allclose(J @ Jp @ J, J, atol=1e-12)
    P = nullspace_projector(J)
    assert np.allclose(P, np.eye(7) - Jp @ J, atol=1e-12)
    assert np.allclose(P @ P, P, atol=1e-12) and np.allclose(J @ P, 0, atol=1e-12)
    N = nullspace_basis(J)
    assert np.allclose(N @ np.swapaxes(N, 1, 2), P, atol=1e-12)


def test_projector_rank_deficient():
    A = np.array([[1.0, 0, 0], [2.0, 0, 0]])  # rank 1 -> 2-D null space
    P = nullspace_projector(A)
    assert np.isclose(np.trace(P), 2.0)


def test_dls_minimises_eq127(J):
    x = np.random.default_rng(1).normal(size=(50, 6))
    lam = 0.1
    q = damped_least_squares(J, x, lam)
    # normal equations of ||x - J q||^2 + lam ||q||^2: (J^T J + lam I) q = J^T x
    lhs = (np.swapaxes(J, 1, 2) @ J + lam * np.eye(7)) @ q[..., None]
    assert np.allclose(lhs[..., 0], (np.swapaxes(J, 1, 2) @ x[..., None])[..., 0], atol=1e-10)
    assert np.allclose(damped_least_squares(J, x, 0.0), (pseudoinverse(J) @ x[..., None])[..., 0])
    with pytest.raises(InvalidArgumentError):
        damped_least_squares(J, x, -1.0)


def test_gradient_projection(J):
    g = np.random.default_rng(2).normal(size=(50, 7))
    d = project_gradient(J, g)
    assert np.allclose((J @ d[..., None])[..., 0], 0, atol=1e-12)
    x = np.random.default_rng(3).normal(size=(50, 6))
    r = gradient_projection_rate(J, x, g)
    assert np.allclose((J @ r[..., None])[..., 0], x, atol=1e-10)


def test_ik_pose_and_position():
    kin = Kinematics("panda")
    rob = kin.robot
    T = rob.random_angles(20, seed=1)
    p, R = kin.forward(T)
    Q0 = T + np.random.default_rng(2).normal(scale=0.3, size=T.shape)
    res = solve_ik(kin, Q0, p, R, max_iterations=300)
    assert res.converged.all()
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
