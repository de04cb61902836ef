"""Where robot models come from: a DH table (engine/dh_model) and example-robot-data
(engine/example_robots); plus the small symmetric eigen-solver of the compiled kernels
(core/_eigh) and the shared array aliases (arrays)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from fault_tolerant_design import arrays
from fault_tolerant_design.core import _eigh
from fault_tolerant_design.design.dh import DHTable, dh_jacobian, dh_tool_pose
from fault_tolerant_design.engine.dh_model import DHModel, dh_model
from fault_tolerant_design.engine.example_robots import EXAMPLE_ROBOTS, example_robot
from fault_tolerant_design.errors import ModelError, UnknownNameError

# -- dh_model ---------------------------------------------------------------------------------


def _tool(model: pin.Model, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    data = model.createData()
    fid = model.getFrameId("tool")
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = np.array(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED))
    return data.oMf[fid].homogeneous, J


def test_dh_model_reproduces_the_dh_kinematics():
    dh = DHTable(alpha=[0.5, -1.0, 0.3], a=[1.0, 0.4, 0.2], d=[0.1, 0.0, -0.3], theta=[0.2, 0, 1])
    out = dh_model(dh, "arm3")
    assert isinstance(out, DHModel) and out.limits is None  # all revolute: the model's [-pi, pi]
    m = out.model
    assert m.name == "arm3" and (m.nq, m.nv) == (3, 3)
    assert list(m.names)[1:] == ["joint1", "joint2", "joint3"]
    assert all(m.existFrame(f) for f in ("link1", "link2", "link3", "tool"))
    np.testing.assert_array_equal(out.design_q, dh.theta)
    for q in np.random.default_rng(4).uniform(-math.pi, math.pi, (3, 3)):
        T, J = _tool(m, q)
        np.testing.assert_allclose(T, dh_tool_pose(dh, q), atol=1e-12)
        np.testing.assert_allclose(J, dh_jacobian(dh, q), atol=1e-12)


def test_dh_model_with_a_prismatic_joint():
    dh = DHTable(
        alpha=[math.pi / 2, 0.0, 0.0],
        a=[0.0, 0.5, 0.3],
        d=[0.2, 0.7, 0.0],
        theta=[0.0, 0.4, 0.0],
        joint_types=("revolute", "prismatic", "revolute"),
    )
    out = dh_model(dh, "rpr")
    assert out.model.joints[2].shortname() == "JointModelPZ"
    np.testing.assert_array_equal(out.design_q, [0.0, 0.7, 0.0])  # theta, d, theta
    assert out.limits is not None
    lo, hi = out.limits
    np.testing.assert_array_equal(lo, -hi)
    assert hi[0] == hi[2] == math.pi and 0 < hi[1] < math.inf
    q = np.array([0.3, 0.9, -0.2])
    T, J = _tool(out.model, q)
    np.testing.assert_allclose(T, dh_tool_pose(dh, q), atol=1e-12)
    np.testing.assert_allclose(J, dh_jacobian(dh, q), atol=1e-12)


class _Table:
    def __init__(self, **kw: object) -> None:
        self.__dict__.update(kw)


@pytest.mark.parametrize(
    "table, phrase",
    [
        (object(), "not a DH table"),
        (_Table(alpha=[0, 1], a=[1, 1], d=[0], theta=[0, 0]), "must have the same length >= 1"),
        (_Table(alpha=[], a=[], d=[], theta=[]), "must have the same length >= 1"),
        (_Table(alpha=[math.nan], a=[1], d=[0], theta=[0]), "non-finite entries"),
        (_Table(alpha=["x"], a=[1], d=[0], theta=[0]), "not a DH table"),
        (
            _Table(alpha=[0, 0], a=[1, 1], d=[0, 0], theta=[0, 0], joint_types=("revolute",)),
            "joint_types must have 2 entries",
        ),
    ],
)
def test_dh_model_refuses_malformed_tables(table, phrase):
    with pytest.raises(ModelError, match=phrase) as info:
        dh_model(table, "x")  # type: ignore[arg-type]
    assert info.value.value is table


# -- example_robots ---------------------------------------------------------------------------


def test_example_robot_panda():
    r = example_robot("panda")
    assert r.tool_frame == EXAMPLE_ROBOTS["panda"] == "panda_hand_tcp"
    assert r.model.name == "panda" and r.model.nq == 9  # the fingers are still there
    assert isinstance(r.urdf, Path) and r.urdf.is_file() and r.urdf.suffix == ".urdf"
    assert all(Path(p).is_dir() for p in r.package_dirs)
    assert r.reference_q is not None and r.reference_q.shape == (9,)


def test_example_robot_tool_frame_rules():
    assert example_robot("panda", "panda_link7").tool_frame == "panda_link7"
    # An explicit frame is kept even when absent (the model builder names it in its error).
    assert example_robot("panda", "no_such_frame").tool_frame == "no_such_frame"


def test_example_robot_unknown_name_lists_the_known_arms():
    with pytest.raises(UnknownNameError) as info:
        example_robot("robbie")
    msg = str(info.value)
    assert msg.startswith("no example-robot-data robot 'robbie'; known arms: ")
    assert all(name in msg for name in EXAMPLE_ROBOTS) and info.value.value == "robbie"


def test_example_robot_refuses_a_free_flyer():
    from example_robot_data.robots_loader import ROBOTS

    flyer = next(n for n, loader in ROBOTS.items() if getattr(loader, "free_flyer", False))
    with pytest.raises(ModelError, match="is not a fixed-base URDF arm") as info:
        example_robot(flyer)
    assert info.value.value == flyer


# -- core/_eigh -------------------------------------------------------------------------------


@pytest.mark.parametrize("m", [1, 2, 3, 6, 7])
def test_eigh_small_against_numpy(m):
    rng = np.random.default_rng(m)
    B = rng.standard_normal((m, m))
    S = B @ B.T
    if m > 2:  # a zero eigenvalue (a rank-deficient Gram matrix, as after a joint failure)
        S[0, :] = S[:, 0] = 0.0
    a = np.zeros((m + 1, m + 1))
    a[1:, 1:] = S
    d, e = np.zeros(m + 1), np.zeros(m + 1)
    _eigh.eigh_small(a, d, e, m)
    w, V = d[1:], a[1:, 1:]
    np.testing.assert_allclose(np.sort(w), np.linalg.eigvalsh(S), atol=1e-10)
    np.testing.assert_allclose(V.T @ V, np.eye(m), atol=1e-12)  # orthonormal eigenvectors
    np.testing.assert_allclose(S @ V, V * w, atol=1e-10)


# -- arrays -----------------------------------------------------------------------------------


def test_array_aliases():
    from numpy.typing import NDArray

    assert arrays.FloatArray == NDArray[np.float64]
    assert arrays.IntArray == NDArray[np.int64]
    assert arrays.BoolArray == NDArray[np.bool_]
