"""DH -> URDF: Pinocchio reproduces the DH kinematics; yourdfpy and check_urdf accept the file."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.design.dh import DHTable, dh_jacobian, dh_tool_pose
from fault_tolerant_design.design.urdf import DEFAULT_JOINT_LIMIT, TOOL_FRAME, dh_to_urdf
from fault_tolerant_design.errors import InvalidArgumentError

CHECK_URDF = shutil.which("check_urdf") or str(Path(sys.executable).parent / "check_urdf")


def _pin_kinematics(model, q):
    data = model.createData()
    fid = model.getFrameId(TOOL_FRAME)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    Jl = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
    return data.oMf[fid].homogeneous, np.reshape(J, (6, -1)), np.reshape(Jl, (6, -1))


def _sample_dh(seed=5, n=7):
    rng = np.random.default_rng(seed)
    return DHTable(
        rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-1, 1, n),
        rng.uniform(-1, 1, n),
        rng.uniform(-np.pi, np.pi, n),
    )


@settings(max_examples=25, deadline=None)
@given(
    st.integers(1, 8),
    st.integers(0, 2**32 - 1),
)
def test_pinocchio_model_reproduces_dh_kinematics(n, seed):
    # URDF joint values = DH joint angles q (design q = theta): FK and Jacobians agree to 1e-10.
    rng = np.random.default_rng(seed)
    dh = DHTable(
        rng.choice([0.0, np.pi / 2, -np.pi / 2, 1.0], n) * rng.uniform(0.5, 1.5, n),
        rng.choice([0.0, 1.0], n) * rng.uniform(-2, 2, n),
        rng.choice([0.0, 1.0], n) * rng.uniform(-2, 2, n),
        rng.uniform(-np.pi, np.pi, n),
    )
    model = pin.buildModelFromXML(dh_to_urdf(dh, "random"))
    assert model.nq == n
    for q in rng.uniform(-np.pi, np.pi, (3, n)):
        T, J, Jl = _pin_kinematics(model, q)
        np.testing.assert_allclose(T, dh_tool_pose(dh, q), atol=1e-10)
        np.testing.assert_allclose(J, dh_jacobian(dh, q), atol=1e-10)
        np.testing.assert_allclose(Jl, dh_jacobian(dh, q, frame="tool"), atol=1e-10)


def test_file_is_accepted_by_three_parsers(tmp_path):
    dh = _sample_dh()
    path = tmp_path / "arm.urdf"
    path.write_text(dh_to_urdf(dh, "arm", source={"jacobian": "test", "columns": [1, -2]}))
    model, collision, visual = pin.buildModelsFromUrdf(str(path))
    assert model.nq == 7
    assert len(collision.geometryObjects) > 7 and len(visual.geometryObjects) > 7
    assert yourdfpy.URDF.load(str(path)).validate()
    out = subprocess.run([CHECK_URDF, str(path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "robot name is: arm" in out.stdout


def test_structure_limits_materials_and_source_comment():
    dh = _sample_dh(n=3)
    text = dh_to_urdf(dh, "arm", source={"jacobian": "eq98", "note": "x--y"}, joint_limit=2.5)
    model = pin.buildModelFromXML(text)
    np.testing.assert_allclose(model.upperPositionLimit, 2.5)
    np.testing.assert_allclose(model.lowerPositionLimit, -2.5)
    assert model.existFrame(TOOL_FRAME)
    assert text.count('type="revolute"') == 3 and text.count('type="fixed"') == 1
    assert text.count("<visual") == text.count("<collision") > 3
    assert "<material" in text and "<cylinder" in text
    comment = re.search(r"<!-- (.*) -->", text).group(1)
    assert "--" not in comment  # XML forbids "--" inside comments
    header = json.loads(comment.replace("- -", "--"))
    assert header["source"]["jacobian"] == "eq98"
    np.testing.assert_allclose(header["dh"]["a"], dh.a)
    assert DEFAULT_JOINT_LIMIT == pytest.approx(2 * np.pi)


def test_invalid_arguments():
    dh = _sample_dh(n=2)
    with pytest.raises(InvalidArgumentError, match="name"):
        dh_to_urdf(dh, "")
    with pytest.raises(InvalidArgumentError, match="joint_limit"):
        dh_to_urdf(dh, "x", joint_limit=0)
    with pytest.raises(InvalidArgumentError, match="radius"):
        dh_to_urdf(dh, "x", radius=-1)


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 8), st.integers(0, 2**32 - 1))
def test_round_trip_through_urdf_and_pinocchio(n, seed):
    # Random revolute chain at random q -> J -> DH -> URDF -> Pinocchio J at design_q = theta:
    # the Gram matrix is the original's (1e-9).
    from fault_tolerant_design.core.jacobians import gram
    from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian

    rng = np.random.default_rng(seed)
    arm = DHTable(
        rng.uniform(-np.pi, np.pi, n),
        rng.uniform(-1, 1, n),
        rng.uniform(-1, 1, n),
        rng.uniform(-np.pi, np.pi, n),
    )
    J = dh_jacobian(arm, rng.uniform(-np.pi, np.pi, n))
    sol = dh_from_jacobian(J)
    model = pin.buildModelFromXML(dh_to_urdf(sol.dh, "round_trip"))
    _, Jp, _ = _pin_kinematics(model, sol.dh.theta)
    np.testing.assert_allclose(gram(Jp), gram(J), atol=1e-9)


def test_geometry_sits_on_the_dh_frames(tmp_path):
    # The drawing follows the kinematics: joint cylinders on the axes z_{i-1} at o_{i-1}, offset
    # cylinders from o_{i-1} along z_{i-1} by d_i, common-normal cylinders along x_i ending at o_i.
    from fault_tolerant_design.design.dh import dh_joint_frames

    dh = _sample_dh(seed=8, n=5)
    path = tmp_path / "arm.urdf"
    path.write_text(dh_to_urdf(dh, "arm"))
    model, _, visual = pin.buildModelsFromUrdf(str(path))
    data, gdata = model.createData(), pin.GeometryData(visual)
    q = np.random.default_rng(9).uniform(-np.pi, np.pi, 5)
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, visual, gdata)
    F = dh_joint_frames(dh, q)
    seen = set()
    for k, obj in enumerate(visual.geometryObjects):
        M = gdata.oMg[k]
        # Pinocchio names shapes LINK_k in URDF order: axis, offset (if d_i != 0), normal (a_i).
        m = re.match(r"link_(\d+)_(\d+)$", obj.name)
        if not m:
            continue
        i = int(m.group(1))  # link i carries joint i (axis z_{i-1}) and the segments d_i, a_i
        kinds = (
            ["axis"]
            + ["offset"] * int(abs(dh.d[i - 1]) > 1e-9)
            + ["normal"] * int(abs(dh.a[i - 1]) > 1e-9)
        )
        kind = kinds[int(m.group(2))]
        seen.add(kind)
        o, z = F[i - 1, :3, 3], F[i - 1, :3, 2]
        axis = M.rotation[:, 2]
        if kind == "axis":
            np.testing.assert_allclose(M.translation, o, atol=1e-10)
            assert abs(abs(axis @ z) - 1) < 1e-10
        elif kind == "offset":
            np.testing.assert_allclose(M.translation, o + 0.5 * dh.d[i - 1] * z, atol=1e-10)
            assert abs(abs(axis @ z) - 1) < 1e-10
            assert obj.geometry.halfLength * 2 == pytest.approx(abs(dh.d[i - 1]))
        else:
            end = F[i, :3, 3]
            start = o + dh.d[i - 1] * z
            np.testing.assert_allclose(M.translation, 0.5 * (start + end), atol=1e-10)
            assert abs(abs(axis @ F[i, :3, 0]) - 1) < 1e-10
            assert obj.geometry.halfLength * 2 == pytest.approx(abs(dh.a[i - 1]))
    assert seen == {"axis", "offset", "normal"}
