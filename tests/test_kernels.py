"""Batched engine vs Pinocchio (<= 1e-10), vs measures, and analytic derivatives vs FD."""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.core.measures import fault_tolerance_index, sigma_after_failure
from fault_tolerant_design.design.catalog import catalog_names
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from tests.test_model import MODIFIED_ARM, TWO_LINK_URDF

#: A 7-joint arm with three prismatic joints (Kinematics' Pinocchio route).
MIXED_ARM = DHTable.from_degrees(
    [-90, 90, 30, 90, -60, 90, 0],
    [0.1, 0.5, 0.3, 0.2, 0.4, 0.1, 0.2],
    [0.3, 0.4, -0.2, 0.5, 0.1, 0.6, 0.2],
    [0, 20, 40, 60, 80, 100, 120],
    ["revolute", "prismatic", "revolute", "prismatic", "revolute", "prismatic", "revolute"],
)

ERD_ARMS = ["panda", "xarm7", "kinova", "ur5", "talos_arm"]


def _robot(name):
    if name == "modified_arm_dh":
        return RobotModel.from_dh(MODIFIED_ARM, name="modified_arm")
    if name == "two_link":
        return RobotModel.from_urdf(TWO_LINK_URDF, "tool")
    if name == "mixed_dh":
        return RobotModel.from_dh(MIXED_ARM, name="mixed")
    return load_robot(name)


@pytest.mark.parametrize("name", [*ERD_ARMS, "modified_arm_dh", "two_link", "mixed_dh"])
def test_matches_pinocchio(name):
    _check_against_pinocchio(_robot(name), 40)


def test_matches_pinocchio_on_every_catalog_arm():
    names = catalog_names()
    assert len(names) >= 32 and {"modified_arm", "pa10", "7r_eq98"} <= set(names)
    for name in names:
        _check_against_pinocchio(load_robot(name), 6)


def _check_against_pinocchio(robot, count):
    kin = Kinematics(robot, "full")
    Q = robot.random_angles(count, seed=11)
    J = kin.jacobian(Q)
    T = kin.transform_tool_to_base(Q)
    D = kin.jacobian_derivative(Q[:4])
    for i, q in enumerate(Q):
        assert np.abs(J[i] - robot.jacobian(q)).max() <= 1e-10
        assert np.abs(T[i] - robot.transform_tool_to_base(q)).max() <= 1e-10
    for i, q in enumerate(Q[:4]):
        assert np.abs(D[i] - robot.jacobian_derivative(q)).max() <= 1e-10


@pytest.mark.parametrize(
    ("name", "task"),
    [("panda", "full"), ("kinova", "position"), ("xarm7", "position"), ("mixed_dh", "full")],
)
def test_K_agrees_with_measures(name, task):
    robot = _robot(name)
    kin = Kinematics(robot, task)
    Q = robot.random_angles(300, seed=5)
    J = kin.jacobian(Q)
    for k in (1, 2):
        if kin.n - k < kin.m:
            continue
        assert np.abs(kin.fault_tolerance(Q, k) - fault_tolerance_index(J, k)).max() <= 1e-10
        assert np.abs(kin.sigma_after_failure(Q, k) - sigma_after_failure(J, k)).max() <= 1e-10


def test_prismatic_models_take_the_pinocchio_route():
    """The DH, URDF and Pinocchio kinematics of a mixed arm agree (1e-10); the compiled
    description is refused with a message naming the prismatic joints."""
    from fault_tolerant_design.design.dh import dh_jacobian, dh_tool_pose
    from fault_tolerant_design.design.urdf import dh_to_urdf

    from_dh = _robot("mixed_dh")
    from_urdf = RobotModel.from_urdf(dh_to_urdf(MIXED_ARM, "mixed"), "tool")
    assert from_dh.prismatic.tolist() == list(MIXED_ARM.prismatic)
    Q = from_dh.random_angles(8, seed=3)
    for robot in (from_dh, from_urdf):
        kin = Kinematics(robot, "full")
        J = kin.jacobian(Q)
        T = kin.transform_tool_to_base(Q)
        for i, q in enumerate(Q):
            assert np.abs(J[i] - dh_jacobian(MIXED_ARM, q)).max() <= 1e-10
            assert np.abs(T[i] - dh_tool_pose(MIXED_ARM, q)).max() <= 1e-10
        with pytest.raises(ModelError, match=r"prismatic joint.*revolute joints only"):
            kin.describe()
    np.testing.assert_allclose(from_dh.design_q, MIXED_ARM.design_q)


def test_full_task_six_dof_has_zero_K():
    kin = Kinematics("ur5", "full")
    Q = kin.robot.random_angles(10, seed=1)
    K, g = kin.fault_tolerance_and_gradient(Q)
    assert np.all(K == 0) and np.all(g == 0)


def _fd(f, Q, h=1e-6):
    n = Q.shape[1]
    E = np.eye(n)
    return np.stack([(f(Q + h * E[i]) - f(Q - h * E[i])) / (2 * h) for i in range(n)], axis=1)


@pytest.mark.parametrize(
    ("name", "task", "k"),
    [
        ("modified_arm_dh", "full", 1),
        ("modified_arm", "full", 1),
        ("7r_eq98", "full", 1),
        ("7r_eq98", "position", 2),
        ("planar4r_1", "planar", 2),
        ("panda", "full", 1),
        ("xarm7", "full", 1),
        ("panda", "position", 2),
        ("kinova", "position", 1),
        ("mixed_dh", "full", 1),
        ("mixed_dh", "position", 2),
        ("mixed_positioning_rprp", "position", 1),
    ],
)
def test_gradients_match_finite_differences(name, task, k):
    robot = _robot(name)
    kin = Kinematics(robot, task)
    Q = robot.random_angles(30, seed=7)
    res = kin.fault_tolerance_details(Q, k)

    def K_svd(X):  # reference K through SVD of the Jacobian (no Gram-route noise in the FD)
        return fault_tolerance_index(kin.jacobian(X), k, method="svd")

    FD = _fd(K_svd, Q)
    sig = np.sort(res.sigma_after_failure, axis=1)
    clear = (sig[:, 1] - sig[:, 0] > 1e-4) & (sig[:, 0] > 1e-3)  # away from ties and K = 0
    assert clear.sum() >= 10
    rel = np.abs(FD - res.gradient).max(axis=1) / np.abs(FD).max(axis=1)
    assert rel[clear].max() <= 1e-6

    _I, gI = kin.isotropy_and_gradient(Q)
    FDI = _fd(kin.isotropy, Q)
    relI = np.abs(FDI - gI).max(axis=1) / np.abs(FDI).max(axis=1)
    assert relI.max() <= 1e-6


def test_ties_use_min_norm_subgradient():
    # The modified arm at its design point: compare the two smallest failure values; force a
    # tie by a huge tolerance and check the result is a convex combination of active gradients.
    robot = _robot("modified_arm_dh")
    kin = Kinematics(robot, "full")
    q = robot.design_q[None, :]
    res = kin.fault_tolerance_details(q, 1, tie_tolerance=0.5)
    assert res.ties[0]
    act = res.sigma_after_failure[0] <= res.K[0] + 0.5 * res.sigma_after_failure[0].max()
    grads = []
    for f in np.flatnonzero(act):
        grads.append(kin._grad_svd(kin.jacobian_world_aligned(q), np.array([[f]]))[0])
    G = np.array(grads)
    # min-norm element: its inner product with every active gradient is >= its squared norm
    x = res.gradient[0]
    assert np.all(G @ x >= x @ x - 1e-6 * max(1.0, np.abs(G).max() ** 2))
    assert np.linalg.norm(x) <= np.linalg.norm(G, axis=1).min() + 1e-9


def test_single_configuration_and_bad_input():
    kin = Kinematics("panda", "position")
    q = np.zeros(7)
    assert kin.tool_position(q).shape == (3,)
    assert kin.jacobian(q).shape == (3, 7)
    assert np.ndim(kin.fault_tolerance(q)) == 0
    with pytest.raises(InvalidArgumentError):
        kin.jacobian(np.zeros((2, 5)))
    with pytest.raises(InvalidArgumentError):
        Kinematics("panda", "bogus")  # type: ignore[arg-type]


def test_kinova_accepts_pinocchio_q():
    kin = Kinematics("kinova", "position")
    a = kin.robot.random_angles(6, seed=2)
    q = kin.robot.angles_to_q(a)
    assert np.allclose(kin.tool_position(q), kin.tool_position(a), atol=1e-12)
    A = kin.joint_angles(q)  # the public accessor: (N, n) angles, converted from (N, nq)
    assert A.shape == (6, kin.n) and np.allclose(A, a, atol=1e-12)
    assert kin.joint_angles(a[0]).shape == (1, kin.n)
    assert not np.shares_memory(kin.joint_angles(a), a)  # a new array, never a view
    with pytest.raises(InvalidArgumentError):
        kin.joint_angles(np.full((2, kin.n), np.nan))


def test_one_task_type():
    from typing import get_args

    from fault_tolerant_design.engine.forward import Task

    assert get_args(Task) == ("planar", "position", "full")
    assert [Kinematics("panda", t).m for t in get_args(Task)] == [2, 3, 6]
    with pytest.raises(InvalidArgumentError) as e:
        Kinematics("panda", "auto")  # type: ignore[arg-type]
    assert "planar, position, full" in str(e.value)


def test_planar_task_rows():
    kin = Kinematics("panda", "planar")
    Q = kin.robot.random_angles(3, seed=0)
    assert np.allclose(kin.jacobian(Q), Kinematics("panda").jacobian(Q)[:, :2])


def test_small_values_have_svd_accuracy():
    # pa10: locking joint 4 leaves a rank-5 Jacobian, so its sigma is ~eps ||J||; other sets are
    # O(1). The Gram route alone would give ~sqrt(eps) ||J|| ~ 1e-8 here.
    kin = Kinematics("pa10")
    Q = kin.robot.random_angles(200, seed=9)
    S = kin.sigma_after_failure(Q)
    ref = sigma_after_failure(kin.jacobian(Q), 1, method="svd")
    assert np.abs(S - ref).max() <= 1e-12
    assert S[:, 3].max() <= 1e-14


def test_near_singular_configurations_agree_with_svd():
    # configurations approaching a rank drop of the modified arm (joint 4 -> 0 stretches the arm)
    rob = load_robot("modified_arm")
    kin = Kinematics(rob)
    Q = np.repeat(rob.design_q[None], 8, axis=0)
    Q[:, 3] = np.array([1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 0.0])
    S = kin.sigma_after_failure(Q)
    ref = sigma_after_failure(kin.jacobian(Q), 1, method="svd")
    assert np.abs(S - ref).max() <= 1e-12


def _near_ties(kin, Q0, Q1):
    """Points on the segments ``Q0 -> Q1`` where the critical joint changes (bisection to
    ~1e-15 rad): two failures attain ``K`` there to about ``1e-15 ||J||``."""
    crit = lambda Q: np.argmin(kin.sigma_after_failure(Q), axis=1)  # noqa: E731
    lo, hi = np.zeros(len(Q0)), np.ones(len(Q0))
    c0 = crit(Q0)
    keep = c0 != crit(Q1)
    Q0, Q1, lo, hi, c0 = Q0[keep], Q1[keep], lo[keep], hi[keep], c0[keep]
    for _ in range(52):
        mid = 0.5 * (lo + hi)
        same = crit(Q0 + mid[:, None] * (Q1 - Q0)) == c0
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return Q0 + lo[:, None] * (Q1 - Q0)


@pytest.mark.parametrize(
    ("name", "task"),
    [("modified_arm", "full"), ("modified_arm", "position"), ("positioning_table8", "position"),
     ("pa10", "full"), ("panda", "full")],
)  # fmt: skip
def test_k_alone_equals_the_minimum_over_failures(name, task):
    # fault_tolerance() takes the K-alone kernel, which settles most failures without a secular
    # solve (core/_min_failure_k.py); it must return the minimum of the per-failure kernel's
    # values bit for bit, on random, tied (critical joint switching), near-singular (angles at
    # multiples of pi/2, perturbed by 1e-9) and singular inputs; and SVD's value to 1e-12
    # (the kernel's accuracy; these arms have ||J|| of order 1).
    kin = Kinematics(load_robot(name), task)
    rng = np.random.default_rng(4)
    Q = kin.robot.random_angles(1200, seed=4)
    grid = rng.integers(-2, 3, size=(400, kin.n)) * (np.pi / 2)
    Q = np.vstack(
        [Q, _near_ties(kin, Q[:200], Q[200:400]), grid, grid + 1e-9 * rng.standard_normal(grid.shape)]
    )  # fmt: skip
    K = kin.fault_tolerance(Q)
    S = kin.sigma_after_failure(Q)
    assert np.array_equal(K, S.min(axis=1))
    ref = sigma_after_failure(kin.jacobian(Q), 1, method="svd").min(axis=1)
    assert np.abs(K - ref).max() <= 1e-12


def test_isotropy_zero_when_fewer_joints_than_rows():
    kin = Kinematics("planar3r_1", "full")  # 3 joints, 6 rows
    I, g = kin.isotropy_and_gradient(np.zeros((2, 3)))
    assert np.all(I == 0) and np.all(g == 0)


def test_threaded_path_equals_serial_path():
    kin = Kinematics("modified_arm")
    Q = kin.robot.random_angles(3000, seed=12)  # >= 2048: blocks run on threads
    K, g = kin.fault_tolerance_and_gradient(Q)
    parts = [kin.fault_tolerance_and_gradient(Q[i : i + 1000]) for i in range(0, 3000, 1000)]
    assert np.array_equal(K, np.concatenate([p[0] for p in parts]))
    assert np.array_equal(g, np.concatenate([p[1] for p in parts]))
    assert np.array_equal(
        kin.jacobian(Q), np.concatenate([kin.jacobian(Q[:1000]), kin.jacobian(Q[1000:])])
    )


def test_generated_jacobi_is_current_and_accurate():
    # core/_jacobi.py is generated by tools/gen_jacobi.py; the lane Jacobi must reproduce
    # LAPACK's eigenvalues and give an orthonormal eigenbasis, also for repeated eigenvalues
    # (isotropic J) and rank-deficient Gram matrices.
    import subprocess
    import sys
    from pathlib import Path

    from fault_tolerant_design.core import _jacobi

    root = Path(__file__).resolve().parents[1]
    gen = subprocess.run([sys.executable, str(root / "tools" / "gen_jacobi.py"), "--check"])
    assert gen.returncode == 0, "core/_jacobi.py is out of date: run tools/gen_jacobi.py"
    rng = np.random.default_rng(3)
    L = _jacobi.L
    for m in _jacobi.JACOBI_SIZES:
        A = rng.standard_normal((L, m, m + 1))
        A[1] = np.linalg.qr(rng.standard_normal((m + 1, m + 1)))[0][:m]  # isotropic
        A[2, :, -1] = A[2, :, 0]
        A[2, -1] = A[2, 0]  # rank deficient
        A[3] = 0.0
        G = A @ np.swapaxes(A, 1, 2)
        GL = np.ascontiguousarray(np.moveaxis(G, 0, -1))
        U = np.empty_like(GL)
        lam = np.empty((m, L))
        _jacobi.jacobi_lanes(GL, U, lam, np.empty(L), np.empty(L))
        U, lam = np.moveaxis(U, -1, 0), lam.T
        np.testing.assert_allclose(np.sort(lam, 1), np.linalg.eigvalsh(G), atol=1e-13)
        np.testing.assert_allclose(
            U @ np.swapaxes(U, 1, 2), np.broadcast_to(np.eye(m), G.shape), atol=1e-14
        )
        np.testing.assert_allclose((U * lam[:, None, :]) @ np.swapaxes(U, 1, 2), G, atol=1e-13)


def test_lane_sincos_matches_libm():
    # The kernels compute cos/sin of the joint angles themselves (fdlibm reduction + kernels).
    from fault_tolerant_design.engine import _batched_kinematics

    rng = np.random.default_rng(4)
    x = np.concatenate(
        [rng.uniform(-7, 7, 4000), rng.uniform(-1e4, 1e4, 4000), np.arange(-8, 9) * np.pi / 4]
    )
    Q = x.reshape(-1, 1)
    L = _batched_kinematics.L
    C, S = np.empty((1, L)), np.empty((1, L))
    cs = []
    for base in range(0, len(Q), L):
        _batched_kinematics._load(Q, base, min(L, len(Q) - base), C, S)
        cs.append(np.stack([C[0], S[0]])[:, : min(L, len(Q) - base)])
    c, s = np.concatenate(cs, axis=1)
    assert np.abs(c - np.cos(x)).max() <= 3e-16
    assert np.abs(s - np.sin(x)).max() <= 3e-16
    with pytest.raises(InvalidArgumentError):
        Kinematics("panda").jacobian(np.full(7, 2e5))


@pytest.mark.parametrize(("name", "task"), [("modified_arm", "full"), ("kinova", "position")])
def test_relative_manipulability_gradient_matches_finite_differences(name, task):
    from fault_tolerant_design.core.local_measures import relative_manipulability_after_failure

    kin = Kinematics(name, task)
    Q = kin.robot.random_angles(30, seed=8)
    r, g = kin.local_measure_and_gradient(Q, "relative-manipulability")
    np.testing.assert_allclose(kin.local_measure(Q, "relative-manipulability"), r, atol=1e-14)
    FD = _fd(lambda X: kin.local_measure(X, "relative-manipulability"), Q)
    v = np.sort(relative_manipulability_after_failure(kin.jacobian(Q)), axis=1)
    clear = (v[:, 1] - v[:, 0] > 1e-4) & (v[:, 0] > 1e-3)  # away from ties and zero
    assert clear.sum() >= 10
    rel = np.abs(FD - g).max(axis=1) / np.abs(FD).max(axis=1)
    assert rel[clear].max() <= 1e-6
    with pytest.raises(InvalidArgumentError):
        kin.local_measure_and_gradient(Q, "relative-manipulability", k=2)


def test_one_joint_prismatic_arm():
    """A single prismatic joint (Pinocchio returns (6,) Jacobians for nv = 1)."""
    urdf = (
        '<robot name="p"><link name="a"/><link name="b"/>'
        '<joint name="j" type="prismatic"><parent link="a"/><child link="b"/>'
        '<axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    robot = RobotModel.from_urdf(urdf, "b")
    kin = Kinematics(robot, "full")
    Q = np.array([[0.0], [0.25], [0.75]])
    np.testing.assert_allclose(kin.jacobian(Q), np.tile([[0, 0, 1, 0, 0, 0]], (3, 1))[..., None])
    np.testing.assert_allclose(kin.tool_position(Q)[:, 2], Q[:, 0], atol=1e-15)
