"""DHTable and the batched DH forward kinematics / Jacobian (checked by finite differences)."""

import numpy as np
import pytest

from fault_tolerant_design.design.dh import (
    DHTable,
    dh_jacobian,
    dh_joint_frames,
    dh_link_transform,
    dh_tool_pose,
)
from fault_tolerant_design.errors import DHError, InvalidArgumentError


def _random_dh(rng, n):
    return DHTable(
        alpha=rng.uniform(-np.pi, np.pi, n),
        a=rng.uniform(-1, 1, n),
        d=rng.uniform(-1, 1, n),
        theta=rng.uniform(-np.pi, np.pi, n),
    )


def _rot(axis, ang):
    c, s = np.cos(ang), np.sin(ang)
    R = np.eye(4)
    i, j = {"x": (1, 2), "z": (0, 1)}[axis]
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
    return R


def _trans(x, y, z):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def test_link_transform_is_rz_tz_tx_rx():
    al, a, d, th = 0.3, 0.7, -0.4, 1.1
    expected = _rot("z", th) @ _trans(0, 0, d) @ _trans(a, 0, 0) @ _rot("x", al)
    np.testing.assert_allclose(dh_link_transform(al, a, d, th), expected, atol=1e-15)


def test_degrees_round_trip_and_dict():
    dh = DHTable.from_degrees([-90, 90, 0], [0, 2, 0], [0, 0, 1.1], [0, 23, 132])
    np.testing.assert_allclose(dh.alpha, np.deg2rad([-90, 90, 0]))
    again = DHTable.from_dict(dh.to_dict())
    np.testing.assert_allclose(again.theta, dh.theta, atol=1e-15)
    assert dh.n == 3
    assert dh == DHTable(dh.alpha, dh.a, dh.d, dh.theta)
    assert "n=3" in repr(dh)
    assert DHTable([0.0], [1.0], [0.0]).theta.tolist() == [0.0]


def test_invalid_tables_raise():
    with pytest.raises(DHError, match="expected 2"):
        DHTable([0, 0], [1], [0, 0])
    with pytest.raises(DHError, match="non-finite"):
        DHTable([0, np.nan], [1, 1], [0, 0])
    with pytest.raises(DHError, match="at least one joint"):
        DHTable([], [], [])
    with pytest.raises(DHError, match="lacks"):
        DHTable.from_dict({"a": [1]})


def test_design_configuration_is_theta_and_batching():
    rng = np.random.default_rng(1)
    dh = _random_dh(rng, 5)
    Q = rng.uniform(-3, 3, (4, 3, 5))
    F = dh_joint_frames(dh, Q)
    assert F.shape == (4, 3, 6, 4, 4)
    np.testing.assert_allclose(F[..., 0, :, :], np.broadcast_to(np.eye(4), (4, 3, 4, 4)))
    J = dh_jacobian(dh, Q)
    assert J.shape == (4, 3, 6, 5)
    np.testing.assert_allclose(J[2, 1], dh_jacobian(dh, Q[2, 1]), atol=1e-14)
    # q is the DH joint angle: no q is the design configuration q = theta
    np.testing.assert_allclose(dh_jacobian(dh), dh_jacobian(dh, dh.theta), atol=0)
    moved = dh.with_theta(Q[0, 0])
    np.testing.assert_allclose(dh_tool_pose(moved), dh_tool_pose(dh, Q[0, 0]), atol=1e-14)
    with pytest.raises(InvalidArgumentError, match=r"\(\.\.\., 5\)"):
        dh_jacobian(dh, np.zeros(4))
    with pytest.raises(InvalidArgumentError, match="frame"):
        dh_jacobian(dh, frame="world")  # type: ignore[arg-type]


def test_jacobian_matches_finite_differences():
    # Central differences of the tool pose, step 1e-6: truncation error ~1e-12, rounding ~1e-10.
    rng = np.random.default_rng(2)
    dh = _random_dh(rng, 6)
    q = rng.uniform(-3, 3, 6)
    J = dh_jacobian(dh, q)
    h = 1e-6
    for i in range(6):
        e = np.zeros(6)
        e[i] = h
        Tp, Tm = dh_tool_pose(dh, q + e), dh_tool_pose(dh, q - e)
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ dh_tool_pose(dh, q)[:3, :3].T
        w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
        np.testing.assert_allclose(J[:3, i], v, atol=1e-8)
        np.testing.assert_allclose(J[3:, i], w, atol=1e-8)


def test_tool_frame_jacobian_is_rotated_base_jacobian():
    rng = np.random.default_rng(3)
    dh = _random_dh(rng, 7)
    q = rng.uniform(-3, 3, (5, 7))
    R = dh_tool_pose(dh, q)[..., :3, :3]
    Jb = dh_jacobian(dh, q, frame="base")
    Jt = dh_jacobian(dh, q, frame="tool")
    Rt = np.swapaxes(R, -1, -2)
    np.testing.assert_allclose(Jt[..., :3, :], Rt @ Jb[..., :3, :], atol=1e-14)
    np.testing.assert_allclose(Jt[..., 3:, :], Rt @ Jb[..., 3:, :], atol=1e-14)
    # Gram matrices do not depend on the frame.
    np.testing.assert_allclose(
        np.swapaxes(Jt, -1, -2) @ Jt, np.swapaxes(Jb, -1, -2) @ Jb, atol=1e-12
    )


def test_planar_chain_matches_eq8():
    # Planar 3R (alpha = d = 0): rows x, y of the Jacobian are eq (8).
    a = np.array([0.7, 1.1, 0.4])
    th = np.array([0.3, -1.2, 2.0])
    J = dh_jacobian(DHTable(np.zeros(3), a, np.zeros(3), th))
    c = np.cumsum(th)
    expected = np.array(
        [
            [-(a * np.sin(c))[k:].sum() for k in range(3)],
            [(a * np.cos(c))[k:].sum() for k in range(3)],
        ]
    )
    np.testing.assert_allclose(J[:2], expected, atol=1e-15)
    np.testing.assert_allclose(J[2], 0, atol=1e-15)
    np.testing.assert_allclose(J[5], 1, atol=1e-15)


def test_one_meaning_of_q_for_dh_urdf_and_engine():
    # q is the DH joint angle everywhere: dh.py, the URDF joint values and RobotModel.from_dh
    # agree at the same q (Pinocchio against the closed form, 1e-12), and the design is q = theta.
    import pinocchio as pin

    from fault_tolerant_design.design.urdf import dh_to_urdf
    from fault_tolerant_design.engine.model import RobotModel

    rng = np.random.default_rng(11)
    dh = _random_dh(rng, 6)
    robot = RobotModel.from_dh(dh)
    urdf = RobotModel.from_pinocchio(pin.buildModelFromXML(dh_to_urdf(dh, "arm")), "tool")
    np.testing.assert_array_equal(robot.design_q, dh.theta)
    for q in [dh.theta, *rng.uniform(-np.pi, np.pi, (3, 6))]:
        np.testing.assert_allclose(robot.transform_tool_to_base(q), dh_tool_pose(dh, q), atol=1e-12)
        np.testing.assert_allclose(urdf.transform_tool_to_base(q), dh_tool_pose(dh, q), atol=1e-12)
        np.testing.assert_allclose(robot.jacobian(q), dh_jacobian(dh, q), atol=1e-12)
