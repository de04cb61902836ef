"""RobotModel: construction from every source, tool frames, limits, q <-> angles, Pinocchio traps."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InputFileError, UnknownNameError

DEG = np.pi / 180

# Table 18 of the reference (modified anthropomorphic arm, optimised design).
MODIFIED_ARM = SimpleNamespace(
    alpha=np.array([-90, 90, -90, 90, -90, 90, 0]) * DEG,
    a=np.array([0, 2, 0, 2, 0, 0, 0.0]),
    d=np.array([0, 0, 0, 0, 0, 0, 1.1]),
    theta=np.array([0, 23, 132, 316, 307, 273, 114]) * DEG,
)

TWO_LINK_URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="finger_link"/>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0" rpy="0.3 0.2 0.1"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="finger_joint" type="prismatic"><parent link="l2"/><child link="finger_link"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/>
    <origin xyz="0.4 0.1 0"/></joint>
</robot>
"""


def test_from_dh_modified_arm_design_K():
    # Table 18 prints K = 0.3672 for the integer-degree angles; the mathematics gives 0.36675
    # (docs/errata.md). Tolerance 5e-4 = the acceptance band around 0.3668.
    robot = RobotModel.from_dh(MODIFIED_ARM, name="modified_arm")
    assert robot.nv == 7 and robot.tool_frame == "tool"
    J = robot.jacobian(robot.design_q)
    assert abs(float(fault_tolerance_index(J)) - 0.3668) <= 5e-4


def test_dh_forward_kinematics_matches_dh_product():
    robot = RobotModel.from_dh(MODIFIED_ARM)
    q = np.random.default_rng(0).uniform(-3, 3, 7)
    T = np.eye(4)
    for i in range(7):
        c, s = np.cos(q[i]), np.sin(q[i])
        ca, sa = np.cos(MODIFIED_ARM.alpha[i]), np.sin(MODIFIED_ARM.alpha[i])
        Rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        L = np.array(
            [
                [1, 0, 0, MODIFIED_ARM.a[i]],
                [0, ca, -sa, 0],
                [0, sa, ca, MODIFIED_ARM.d[i]],
                [0, 0, 0, 1],
            ]
        )
        T = T @ Rz @ L
    assert np.allclose(robot.transform_tool_to_base(q), T, atol=1e-12)


def test_urdf_string_reduces_fingers_and_reads_limits():
    robot = RobotModel.from_urdf(TWO_LINK_URDF, "tool")
    assert robot.joint_names == ("j1", "j2")
    assert np.allclose(robot.lower, [-1, -2]) and np.allclose(robot.upper, [1, 2])
    assert robot.design_q is None


def test_urdf_default_tool_frame_skips_finger():
    robot = RobotModel.from_urdf(TWO_LINK_URDF)
    assert robot.tool_frame == "tool"


def test_urdf_file(tmp_path):
    p = tmp_path / "arm.urdf"
    p.write_text(TWO_LINK_URDF)
    assert load_robot(str(p), "tool").nv == 2
    with pytest.raises(InputFileError):
        RobotModel.from_urdf(tmp_path / "missing.urdf")


def test_unknown_names_raise():
    with pytest.raises(UnknownNameError):
        load_robot("no_such_robot_xyz")
    with pytest.raises(UnknownNameError):
        RobotModel.from_urdf(TWO_LINK_URDF, "no_such_frame")


def test_prismatic_in_tool_chain_is_a_joint():
    robot = RobotModel.from_urdf(TWO_LINK_URDF, "finger_link")
    assert robot.prismatic.tolist() == [False, False, True]
    J = robot.jacobian(np.array([0.3, -0.2, 0.05]))
    np.testing.assert_allclose(J[3:, 2], 0.0)
    np.testing.assert_allclose(np.linalg.norm(J[:3, 2]), 1.0)
    assert (robot.lower[2], robot.upper[2]) == (0.0, 0.1)
    _, axes = robot.configuration(np.array([0.3, -0.2, 0.05])).joint_frames()
    np.testing.assert_allclose(axes[2], J[:3, 2], atol=1e-12)  # the sliding direction


@pytest.mark.parametrize(
    ("name", "dof", "nq", "frame"),
    [
        ("panda", 7, 7, "panda_hand_tcp"),
        ("xarm7", 7, 7, "link_eef"),
        ("kinova", 6, 9, "j2s6s200_end_effector"),
        ("ur5", 6, 6, "tool0"),
        ("talos_arm", 6, 6, "wrist_left_ft_tool_link"),
    ],
)
def test_example_robot_data(name, dof, nq, frame):
    robot = load_robot(name)
    assert (robot.nv, robot.nq, robot.tool_frame) == (dof, nq, frame)
    assert np.all(robot.lower < robot.upper)


def test_kinova_angles_roundtrip_and_integrate():
    robot = load_robot("kinova")
    a = robot.random_angles(5, seed=3)
    q = robot.angles_to_q(a)
    assert q.shape == (5, 9)
    back = robot.q_to_angles(q)
    # unbounded joints come back wrapped to (-pi, pi]
    assert np.allclose(np.cos(back - a), 1.0) and np.allclose(np.sin(back - a), 0.0, atol=1e-12)
    q0 = pin.neutral(robot.model)
    assert np.allclose(q[0], pin.integrate(robot.model, q0, a[0]))


def test_from_pinocchio_entry_point():
    import example_robot_data as erd

    model = erd.load("ur5").model
    robot = RobotModel.from_pinocchio(model, "tool0")
    assert robot.nv == 6 and robot.source == "pinocchio"


def test_kinematic_hessian_layout_matches_finite_differences():
    robot = load_robot("panda")
    q = robot.random_angles(1, seed=4)[0]
    H = robot.jacobian_derivative(q)
    h = 1e-6
    E = np.eye(robot.nv)
    FD = np.stack(
        [(robot.jacobian(q + h * E[i]) - robot.jacobian(q - h * E[i])) / (2 * h) for i in range(7)],
        axis=-1,
    )
    assert np.abs(H - FD).max() < 1e-8  # central differences, h = 1e-6: error ~1e-10


def test_configuration_is_read_only():
    robot = load_robot("ur5")
    cfg = robot.configuration(np.zeros(6))
    with pytest.raises(ValueError):
        cfg.q[0] = 1.0
    assert np.allclose(
        cfg.frame_placement("tool0").homogeneous, robot.transform_tool_to_base(np.zeros(6))
    )
