"""The serial chain of a Pinocchio model (engine/chain) and one configuration on it
(engine/configuration): reduction, tool frames, limits, angle arrays, joint frames, Jacobians."""

from __future__ import annotations

import math

import example_robot_data as erd
import numpy as np
import pinocchio as pin
import pytest
from fuzz_inputs import GOOD, planar3r_urdf

from fault_tolerant_design.engine import chain as C
from fault_tolerant_design.engine.configuration import (
    Configuration,
    pinocchio_reference_frame,
)
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.urdf_input import build_model
from fault_tolerant_design.errors import InvalidArgumentError, ModelError, UnknownNameError
from fault_tolerant_design.validation import MAX_JOINT_ANGLE


@pytest.fixture(scope="module")
def planar():
    """The planar 3R arm with unit links of tests/fuzz_inputs.py (tool 1 m beyond joint 3)."""
    return build_model(GOOD)


@pytest.fixture(scope="module")
def panda():
    return erd.load("panda").model


# -- chain ------------------------------------------------------------------------------------


def test_frame_id_and_unknown_frame(planar):
    assert planar.frames[C.frame_id(planar, "tool")].name == "tool"
    with pytest.raises(UnknownNameError) as info:
        C.frame_id(planar, "flange")
    msg = str(info.value)
    assert msg.startswith("no frame 'flange' in model 'arm'; frames: universe, ")
    assert "tool" in msg and info.value.value == "flange"


def test_panda_fingers_are_locked_and_the_tcp_found(panda):
    tool = C.default_tool_frame(panda)
    assert tool == "panda_hand_tcp"
    assert [panda.names[j] for j in C.locked_joints(panda, tool)] == [
        "panda_finger_joint1",
        "panda_finger_joint2",
    ]
    arm = C.serial_chain(panda, tool)
    assert arm.nq == arm.nv == 7
    assert list(arm.names)[1:] == [f"panda_joint{i}" for i in range(1, 8)]
    lo, hi = C.angle_limits(arm)
    np.testing.assert_allclose(lo[[0, 3, 5]], [-2.8973, -3.0718, -0.0175])
    np.testing.assert_allclose(hi[[0, 3, 5]], [2.8973, -0.0698, 3.7525])


def test_a_chain_without_locked_joints_is_returned_as_is(planar):
    assert C.locked_joints(planar, "tool") == []
    assert C.serial_chain(planar, "tool") is planar
    assert C.default_tool_frame(planar) == "tool"


def test_serial_chain_refuses_a_frame_no_joint_moves(planar):
    with pytest.raises(ModelError, match=r"^frame 'link0' is not moved by any joint$") as info:
        C.serial_chain(planar, "link0")
    assert info.value.value == "link0"
    with pytest.raises(UnknownNameError, match="no frame 'nope'"):
        C.serial_chain(planar, "nope")


def test_serial_chain_refuses_a_joint_that_is_not_1dof():
    text = planar3r_urdf(**{"2": {"type": "planar", "lo": None}})
    model = build_model(text)
    with pytest.raises(ModelError) as info:
        C.serial_chain(model, "tool")
    assert "joint 'joint2' of type JointModelPlanar is not a 1-DoF revolute or prismatic" in str(
        info.value
    )
    assert info.value.value == "joint2"


def test_default_tool_frame_refuses_a_hand_only_model():
    text = (
        '<robot name="gripper"><link name="palm"/><link name="f"/>'
        '<joint name="finger_joint" type="revolute"><parent link="palm"/><child link="f"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    with pytest.raises(ModelError, match=r"^model 'gripper' has no arm joints$") as info:
        C.default_tool_frame(build_model(text))
    assert info.value.value == "gripper"


def test_angle_limits_defaults_and_reversed_limits():
    text = planar3r_urdf(**{"1": {"type": "continuous", "lo": None}})
    model = build_model(text)
    assert (model.nq, model.nv) == (4, 3)  # a continuous joint is (cos, sin)
    lo, hi = C.angle_limits(model)
    np.testing.assert_array_equal(lo, [-math.pi, -3, -3])
    np.testing.assert_array_equal(hi, [math.pi, 3, 3])
    bad = build_model(GOOD)
    bad.lowerPositionLimit[1], bad.upperPositionLimit[1] = 1.0, 0.5
    with pytest.raises(ModelError, match=r"joint 'joint2' has limits lower 1 >= upper 0\.5") as e:
        C.angle_limits(bad)
    assert e.value.value == "joint2"


def test_reduced_angles_reads_continuous_joints_from_cos_sin(panda):
    text = planar3r_urdf(**{"1": {"type": "continuous", "lo": None}})
    full = build_model(text)
    a = 2.5
    q_full = np.array([math.cos(a), math.sin(a), 0.3, -0.4])
    np.testing.assert_allclose(C.reduced_angles(full, full, q_full), [a, 0.3, -0.4])
    arm = C.serial_chain(panda, "panda_hand_tcp")
    q = np.arange(panda.nq) * 0.1
    np.testing.assert_array_equal(C.reduced_angles(panda, arm, q), q[:7])


def test_vector():
    np.testing.assert_array_equal(C.vector([1, 2, 3], 3, "q0"), [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(C.vector([[1], [2]], 2, "q0"), [1.0, 2.0])  # flattened
    with pytest.raises(
        InvalidArgumentError, match=r"^q0 must be 3 finite numbers; got shape \(2,\)$"
    ):
        C.vector([1, 2], 3, "q0")
    with pytest.raises(InvalidArgumentError, match="q0 has a non-finite entry"):
        C.vector([1, math.nan, 3], 3, "q0")


def test_angle_array():
    X = np.zeros((4, 3))
    assert C.angle_array(X, 3) is X  # float64: not copied
    assert C.angle_array([[0, 1, 2]], 3).dtype == np.float64
    with pytest.raises(
        InvalidArgumentError,
        match=r"expected joint arrays with last dimension 3; got shape \(4, 2\)",
    ) as info:
        C.angle_array(np.zeros((4, 2)), 3)
    assert info.value.value == (4, 2)
    with pytest.raises(InvalidArgumentError, match=r"got shape \(\)"):
        C.angle_array(1.0, 1)
    X[2, 1] = math.nan
    with pytest.raises(InvalidArgumentError, match=r"joint angles must be finite; entry \(2, 1\)"):
        C.angle_array(X, 3)
    with pytest.raises(InvalidArgumentError, match=r"within \+-1e\+06 rad; got 2e\+06") as info:
        C.angle_array([0.0, 2 * MAX_JOINT_ANGLE, 0.0], 3)
    assert info.value.value == 2 * MAX_JOINT_ANGLE
    C.angle_array([0.0, MAX_JOINT_ANGLE, 0.0], 3)  # the bound itself is accepted


def test_convert_configurations(planar):
    X = np.random.default_rng(3).uniform(-3, 3, (5, 2, 3))
    same = C.convert_configurations(planar, X, "integrate")
    np.testing.assert_array_equal(same, X)
    assert same is not X  # a copy when nq == nv
    cont = build_model(planar3r_urdf(**{"1": {"type": "continuous", "lo": None}}))
    Q = C.convert_configurations(cont, X, "integrate")
    assert Q.shape == (5, 2, 4)
    np.testing.assert_allclose(Q[..., 0] ** 2 + Q[..., 1] ** 2, 1.0)
    back = C.convert_configurations(cont, Q, "difference")
    np.testing.assert_allclose(back, X, atol=1e-12)  # |angles| < pi: the round trip is exact


def test_reduced_visual_model(tmp_path, planar):
    path = tmp_path / "arm.urdf"
    path.write_text(GOOD)
    visual = C.reduced_visual_model(path, (), "tool", planar)
    assert isinstance(visual, pin.GeometryModel) and visual.ngeoms == 0  # no <visual> in GOOD
    assert C.reduced_visual_model(path, (), "no_such_frame", planar) is None
    assert C.reduced_visual_model(tmp_path / "none.urdf", (), "tool", planar) is None


# -- configuration ----------------------------------------------------------------------------


def test_reference_frame_names():
    assert pinocchio_reference_frame("world") == pin.WORLD
    assert pinocchio_reference_frame("local") == pin.LOCAL
    assert pinocchio_reference_frame("local_world_aligned") == pin.LOCAL_WORLD_ALIGNED
    with pytest.raises(InvalidArgumentError) as info:
        pinocchio_reference_frame("base")
    assert str(info.value) == (
        "unknown reference frame 'base'; valid: local, local_world_aligned, world"
    )
    assert info.value.value == "base"


def test_configuration_frames_of_the_planar_arm(planar):
    a = np.array([0.0, 0.0, 0.0])
    cfg = Configuration.at(planar, a.copy(), a)
    assert not cfg.q.flags.writeable and not cfg.angles.flags.writeable
    assert cfg.angles is not a
    origins, axes = cfg.joint_frames()
    np.testing.assert_allclose(origins, [[0, 0, 0], [1, 0, 0], [2, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(axes, np.tile([0, 0, 1.0], (3, 1)), atol=1e-15)
    np.testing.assert_allclose(cfg.frame_placement("tool").translation, [3, 0, 0], atol=1e-15)
    # eq (8) at q = 0: dx/dq = 0, dy/dq_i = 3 - i (distance to the tool); omega_z = 1.
    J = cfg.frame_jacobian("tool", "local_world_aligned")
    np.testing.assert_allclose(J[:2], [[0, 0, 0], [3, 2, 1]], atol=1e-15)
    np.testing.assert_allclose(J[5], [1, 1, 1], atol=1e-15)
    # world: the velocity of the point at the world origin, p_i x omega = (0, -x_i, 0).
    Jw = cfg.frame_jacobian("tool", "world")
    np.testing.assert_allclose(Jw[1], [0, -1, -2], atol=1e-15)
    with pytest.raises(InvalidArgumentError, match="unknown reference frame 'tool'"):
        cfg.frame_jacobian("tool", "tool")  # type: ignore[arg-type]
    with pytest.raises(UnknownNameError, match="no frame 'hand'"):
        cfg.frame_placement("hand")
    q = np.array([math.pi / 2, 0.0, 0.0])
    turned = Configuration.at(planar, q.copy(), q)
    np.testing.assert_allclose(turned.frame_placement("tool").translation, [0, 3, 0], atol=1e-12)


def test_joint_frames_give_a_prismatic_joint_its_sliding_direction():
    text = planar3r_urdf(**{"2": {"type": "prismatic", "axis": "1 0 0", "lo": "-1", "hi": "1"}})
    model = build_model(text)
    a = np.array([0.3, 0.2, 0.0])
    _, axes = Configuration.at(model, a.copy(), a).joint_frames()
    np.testing.assert_allclose(axes[1], [math.cos(0.3), math.sin(0.3), 0.0], atol=1e-12)
    np.testing.assert_allclose(axes[[0, 2]], [[0, 0, 1], [0, 0, 1]], atol=1e-12)


@pytest.mark.parametrize("frame", ["local_world_aligned", "world", "local"])
def test_jacobian_derivative_matches_finite_differences(panda, frame):
    arm = C.serial_chain(panda, "panda_hand_tcp")
    q = np.random.default_rng(8).uniform(-1, 1, 7)
    H = Configuration.at(arm, q.copy(), q).frame_jacobian_derivative("panda_hand_tcp", frame)
    assert H.shape == (6, 7, 7)
    h = 1e-6
    for i in range(7):
        e = np.zeros(7)
        e[i] = h
        Jp = Configuration.at(arm, q + e, q + e).frame_jacobian("panda_hand_tcp", frame)
        Jm = Configuration.at(arm, q - e, q - e).frame_jacobian("panda_hand_tcp", frame)
        np.testing.assert_allclose(H[:, :, i], (Jp - Jm) / (2 * h), atol=1e-7)


def test_pinocchio_reference_methods_of_a_robot():
    robot = load_robot("planar3r_1")
    q = robot.design_q
    T = robot.transform_tool_to_base(q)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[3], [0, 0, 0, 1])
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    J = robot.jacobian(q)
    np.testing.assert_allclose(J, robot.jacobian(q, "local_world_aligned", robot.tool_frame))
    assert robot.jacobian_derivative(q).shape == (6, 3, 3)
    with pytest.raises(
        InvalidArgumentError, match=r"^expected one configuration \(3,\); got \(2, 3\)$"
    ) as info:
        robot.configuration(np.zeros((2, 3)))
    assert info.value.value == (2, 3)
    with pytest.raises(UnknownNameError, match="no frame 'flange'"):
        robot.jacobian(q, frame="flange")
    with pytest.raises(InvalidArgumentError, match="valid: local, local_world_aligned, world"):
        robot.jacobian_derivative(q, "body")  # type: ignore[arg-type]
