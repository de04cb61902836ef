"""Prismatic joints in the DH type and the Chapter 3 solver (Section 8.2's extension)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.dh import DHTable, dh_jacobian
from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
from fault_tolerant_design.errors import DHError, NotRevoluteError

MIXED = DHTable.from_degrees(
    [90, 0, -90, 30],
    [0.1, 0.2, 0.3, 0.4],
    [0.1, 0.5, 0.2, -0.3],
    [10, 20, 30, 40],
    ["revolute", "prismatic", "revolute", "prismatic"],
)


def test_default_types_keep_revolute_dict():
    dh = DHTable.from_degrees([90, 0], [1, 2], [0, 0.5], [10, 20])
    assert dh.joint_types == ("revolute", "revolute")
    assert list(dh.to_dict()) == ["alpha_deg", "a", "d", "theta_deg"]
    np.testing.assert_array_equal(dh.design_q, dh.theta)


def test_mixed_table_dict_roundtrip_and_design_q():
    d = MIXED.to_dict()
    assert d["joint_types"] == list(MIXED.joint_types)
    back = DHTable.from_dict(d)
    assert back.joint_types == MIXED.joint_types
    np.testing.assert_allclose(back.d, MIXED.d)
    np.testing.assert_array_equal(MIXED.design_q, [MIXED.theta[0], 0.5, MIXED.theta[2], -0.3])
    assert MIXED != DHTable(MIXED.alpha, MIXED.a, MIXED.d, MIXED.theta)
    with pytest.raises(DHError, match="revolute, prismatic"):
        DHTable([0], [1], [0], [0], ["helical"])
    with pytest.raises(DHError, match="expected 1"):
        DHTable([0], [1], [0], [0], ["revolute", "prismatic"])


def test_prismatic_column_and_derivative():
    """Column (z, 0) of a prismatic joint; its variable d moves the tool along z (finite diff.)."""
    J = dh_jacobian(MIXED)
    np.testing.assert_allclose(J[3:, [1, 3]], 0.0)
    np.testing.assert_allclose(np.linalg.norm(J[:3, [1, 3]], axis=0), 1.0)
    from fault_tolerant_design.design.dh import dh_tool_pose

    q = MIXED.design_q
    h = 1e-7
    for i in range(4):
        dq = np.zeros(4)
        dq[i] = h
        dp = (dh_tool_pose(MIXED, q + dq)[:3, 3] - dh_tool_pose(MIXED, q - dq)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(dp, J[:3, i], atol=1e-7)


@pytest.mark.parametrize("convention", ["away", "positive"])
def test_solver_reproduces_mixed_jacobian(convention):
    J = dh_jacobian(MIXED)
    sol = dh_from_jacobian(J, convention=convention)
    assert sol.dh.joint_types == MIXED.joint_types
    J2 = dh_jacobian(sol.dh)
    R = sol.rotation
    np.testing.assert_allclose(J2, np.vstack([R @ J[:3], R @ J[3:]]), atol=1e-12)
    exact = dh_from_jacobian(J, convention=convention, exact=True)
    assert exact.dh == sol.dh or np.allclose(dh_jacobian(exact.dh), J2, atol=1e-12)


def test_all_prismatic_and_first_prismatic():
    J = np.zeros((6, 3))
    J[:3] = np.eye(3)
    sol = dh_from_jacobian(J)
    assert sol.dh.joint_types == ("prismatic",) * 3
    J2 = dh_jacobian(sol.dh)
    np.testing.assert_allclose(J2.T @ J2, np.eye(3), atol=1e-12)


def test_noisy_prismatic_column_is_projected():
    J = dh_jacobian(MIXED)
    J[3:, 1] = 1e-5
    J[:3, 1] *= 1 + 1e-5
    sol = dh_from_jacobian(J)
    assert sol.dh.joint_types[1] == "prismatic"
    assert 0 < sol.residual < 1e-4


def test_neither_column_names_column_and_forms():
    J = dh_jacobian(MIXED)
    J[:3, 1] *= 0.5
    with pytest.raises(
        NotRevoluteError, match=r"column 2 has omega = 0 but \|\|v\|\| = 0.5.*prismatic"
    ):
        dh_from_jacobian(J)
    J = dh_jacobian(MIXED)
    J[3:, 0] *= 0.5
    with pytest.raises(NotRevoluteError, match=r"column 1 .*revolute \(.*prismatic \(omega = 0"):
        dh_from_jacobian(J)
    with pytest.raises(NotRevoluteError, match="omega = 0"):
        dh_from_jacobian(named_jacobian("eq97"))
    J = dh_jacobian(MIXED)
    J[:3, 3] *= 1 + 1e-9
    with pytest.raises(NotRevoluteError, match="column 4 is not exactly"):
        dh_from_jacobian(J, exact=True)


# ---------------------------------------------------------------------------------------------
# The round trip Jacobian -> DH -> URDF -> Pinocchio Jacobian, on random mixed chains.


def _random_mixed_jacobian(seed: int, n: int, prismatic: list[bool]) -> np.ndarray:
    """Revolute columns: unit w, v perpendicular to w (|v| up to 2); prismatic: unit v, w = 0."""
    rng = np.random.default_rng(seed)
    J = np.zeros((6, n))
    for i in range(n):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        if prismatic[i]:
            J[:3, i] = u
        else:
            p = rng.uniform(-1.0, 1.0, 3)
            J[3:, i] = u
            J[:3, i] = np.cross(u, p)  # = w x (p' relative position): v . w = 0
    return J


def _pinocchio_jacobian_of(dh: DHTable) -> np.ndarray:
    from fault_tolerant_design.design.urdf import dh_to_urdf
    from fault_tolerant_design.engine.model import RobotModel

    robot = RobotModel.from_urdf(dh_to_urdf(dh, "roundtrip"), "tool")
    assert robot.prismatic.tolist() == dh.prismatic.tolist()
    return np.reshape(robot.jacobian(dh.design_q), (6, dh.n))  # (6,) for one joint


def _check_round_trip(J: np.ndarray, convention: str) -> None:
    sol = dh_from_jacobian(J, convention=convention, exact=True)
    Jp = _pinocchio_jacobian_of(sol.dh)
    # Gram matrices are invariant under a rotation of the base (1e-10: double-precision FK).
    np.testing.assert_allclose(Jp.T @ Jp, J.T @ J, atol=1e-10)
    prism = np.linalg.norm(J[3:], axis=0) == 0
    # Prismatic columns are translation-invariant: check their form directly.
    np.testing.assert_allclose(Jp[3:, prism], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(Jp[:3, prism], axis=0), 1.0, atol=1e-12)
    # ... and the arm's Jacobian is the input rotated (not only up to Gram).
    R = sol.rotation
    np.testing.assert_allclose(Jp, np.vstack([R @ J[:3], R @ J[3:]]), atol=1e-10)


@settings(max_examples=200, derandomize=True, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    types=st.lists(st.booleans(), min_size=1, max_size=8),
    convention=st.sampled_from(["away", "positive"]),
)
def test_round_trip_random_mixed_chains(seed, types, convention):
    _check_round_trip(_random_mixed_jacobian(seed, len(types), types), convention)


@pytest.mark.parametrize(
    "columns",
    [
        # parallel and coincident prismatic axes, a prismatic axis parallel to a revolute one,
        # a prismatic first and last joint, a revolute axis through the hand point
        [(1, 0, 0, 0, 0, 0), (1, 0, 0, 0, 0, 0), (0, 1, 0, 0, 0, 1)],
        [(0, 0, 1, 0, 0, 0), (0, 1, 0, 0, 0, 1), (0, 0, 1, 0, 0, 0)],
        [(0, 0, 0, 0, 0, 1), (0, 0, 1, 0, 0, 0), (1, 0, 0, 0, 1, 0), (0, 1, 0, 0, 0, 0)],
        [(0, 1, 0, 0, 0, 1), (0, 0, 1, 0, 0, 0), (0, 0, 1, 0, 0, 0), (1, 0, 0, 0, 0, 0)],
    ],
)
def test_round_trip_degenerate_mixed_chains(columns):
    J = np.array(columns, dtype=float).T
    for convention in ("away", "positive"):
        _check_round_trip(J, convention)
