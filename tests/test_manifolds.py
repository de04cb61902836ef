"""Self-motion manifold tracing and null-space maximisation (Appendix B of the reference).

The arms here use the closed-form planar adapter of ``tests/_planar_closed_form.py`` (tests only;
the production path uses the engine's ``Kinematics``), with the link lengths of Table 2.
"""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.all_manifolds import find_all_manifolds
from fault_tolerant_design.analysis.selfmotion.ik import project as project_to_task
from fault_tolerant_design.analysis.selfmotion.maximize import maximize_on_manifold
from fault_tolerant_design.analysis.selfmotion.objective import kept_failure_sets
from fault_tolerant_design.analysis.selfmotion.trace_options import END_THRESHOLD
from fault_tolerant_design.analysis.selfmotion.traces import trace_manifolds
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index, sigma_after_failure
from fault_tolerant_design.errors import InvalidArgumentError
from tests._planar_closed_form import PlanarArm, design_configuration

LS, LL = np.sqrt(2 / 3), np.sqrt(2)
ARM3 = PlanarArm([LS, LL, LS])  # planar3r_3 of Table 2: (L_s, L_l, L_s)


def random_cloud(arm, count, seed):
    Q = arm.random_angles(count, seed)
    return Q, arm.point(Q)


def _start(arm, d, seed=0):
    Q, _ = random_cloud(arm, 50, seed=seed)
    pr = project_to_task(arm, Q, [d, 0.0])
    return pr.configurations[pr.converged][0]


def test_project_to_task_converges_to_1e12():
    Q, _ = random_cloud(ARM3, 200, seed=1)
    pr = project_to_task(ARM3, Q, [1.2, 0.3])
    assert pr.converged.mean() > 0.95
    err = np.linalg.norm(ARM3.position(pr.configurations[pr.converged]) - [1.2, 0.3], axis=1)
    assert err.max() <= 1e-12


def test_trace_closes_with_exact_samples_and_batched_K():
    q0 = _start(ARM3, 1.0)
    (tr,) = trace_manifolds(ARM3, q0[None], [[1.0, 0.0]], failures=1)
    assert tr.closed and tr.end_reasons == ()
    assert len(tr.K) > 50
    # closure: the last sample is within one step of the start (angles modulo 2 pi)
    assert np.linalg.norm(wrap_angle(tr.configurations[-1] - tr.configurations[0])) < 0.031
    # end-point error <= 1e-9 along the whole trace (the requirement)
    err = np.linalg.norm(ARM3.position(tr.configurations) - [1.0, 0.0], axis=1)
    assert err.max() <= 1e-9 and tr.max_position_error <= 1e-9
    # K at the traced samples equals the batched K of the measures module
    np.testing.assert_allclose(
        tr.K, fault_tolerance_index(ARM3.jacobian(tr.configurations), 1), rtol=0, atol=1e-14
    )
    # consecutive samples are at most one step apart, and the manifold is a loop in joint space
    steps = np.linalg.norm(np.diff(tr.configurations, axis=0), axis=1)
    assert steps.max() <= 0.03 * 1.01
    assert tr.length == pytest.approx(steps.sum(), rel=0.02)
    assert tr.K_max >= tr.K.max()


def test_lockstep_equals_one_at_a_time():
    starts = np.array([_start(ARM3, d) for d in (0.7, 2.1)])
    targets = [[0.7, 0.0], [2.1, 0.0]]
    together = trace_manifolds(ARM3, starts, targets)
    for j in range(2):
        (alone,) = trace_manifolds(ARM3, starts[j : j + 1], targets[j : j + 1])
        np.testing.assert_allclose(alone.configurations, together[j].configurations, atol=1e-12)
        assert alone.K_max == pytest.approx(together[j].K_max, abs=1e-12)


def test_point_with_two_manifolds_yields_both():
    # For (L_s, L_l, L_s) at d = 0.1: |a1 - d| > |a2 - a3| and a1 + d < a2 + a3, so the
    # admissible q3 form two disjoint intervals (q3 > 0 and q3 < 0): two closed manifolds.
    (ms,) = find_all_manifolds(ARM3, [[0.1, 0.0]], starts=8, seed=3)
    assert len(ms.traces) == 2
    assert all(tr.closed for tr in ms.traces)
    a, b = ms.traces
    gap = np.linalg.norm(wrap_angle(a.configurations[:, None] - b.configurations[None]), axis=-1)
    assert gap.min() > 0.5  # disjoint
    signs = {int(np.sign(np.median(wrap_angle(tr.configurations[:, 2])))) for tr in ms.traces}
    assert signs == {-1, 1}
    # Section 4.5: for d < a1 / sqrt(2) the best sigma_2 with joint 3 locked is d itself
    (only3,) = find_all_manifolds(ARM3, [[0.1, 0.0]], starts=8, seed=3, only=[[3]])
    assert len(only3.traces) == 2
    assert only3.K_max == pytest.approx(0.1, abs=1e-9)


def test_single_manifold_and_early_stop():
    (ms,) = find_all_manifolds(ARM3, [[1.0, 0.0]], starts=6, seed=4)
    assert len(ms.traces) == 1  # duplicates merged
    (stop,) = find_all_manifolds(ARM3, [[1.0, 0.0]], starts=6, seed=4, threshold=0.3)
    assert stop.reached_threshold and stop.K_max >= 0.3
    assert sum(len(tr.K) for tr in stop.traces) < sum(len(tr.K) for tr in ms.traces)


def test_open_manifold_at_joint_limits():
    q0 = _start(ARM3, 1.0)
    lo, hi = q0 - 0.4, q0 + 0.4
    (tr,) = trace_manifolds(ARM3, q0[None], [[1.0, 0.0]], lower=lo, upper=hi)
    assert not tr.closed
    assert tr.end_reasons == ("joint_limit", "joint_limit")
    assert np.all(tr.configurations >= lo) and np.all(tr.configurations <= hi)
    # the path is continuous across the start (backward branch reversed, then forward)
    assert np.linalg.norm(np.diff(tr.configurations, axis=0), axis=1).max() <= 0.0301


def test_design_point_of_eq32_is_on_its_manifold_with_optimal_K():
    q, a = design_configuration(named_jacobian("eq32"))
    arm = PlanarArm(a)  # (L_l, L_l, L_s), Fig 7
    x = arm.position(q[None])[0]
    (tr,) = trace_manifolds(arm, q[None], x[None])
    assert tr.closed
    assert tr.K[0] == pytest.approx(1 / np.sqrt(3), abs=1e-12)  # eq 34
    # Fig 7: this arm has a configuration with K larger than the optimum at the design point
    assert tr.K_max > 1 / np.sqrt(3) + 0.01


def test_maximize_2d_null_space_improves_and_stays_on_point():
    La = np.sqrt(1 - 1 / np.sqrt(2))
    arm = PlanarArm([La, La, La, 1 / np.sqrt(2)])  # robot 1 of Table 3
    Q, _ = random_cloud(arm, 64, seed=5)
    X = arm.position(Q)
    k0 = fault_tolerance_index(arm.jacobian(Q), 2)
    res = maximize_on_manifold(arm, Q, X, failures=2)
    assert np.all(res.K >= k0 - 1e-12)
    assert res.position_error.max() <= 1e-9
    np.testing.assert_allclose(
        res.sigma_after_failure, sigma_after_failure(arm.jacobian(res.configurations), 2)
    )
    # result is a local maximum: random small moves on the manifold do not increase K
    rng = np.random.default_rng(0)
    P = project_to_task(
        arm, res.configurations + 1e-3 * rng.standard_normal(res.configurations.shape), X
    )
    kp = fault_tolerance_index(arm.jacobian(P.configurations), 2)
    assert np.all(kp <= res.K + 1e-9)


def test_maximize_1d_matches_section_4_5():
    # only joint 3 locked: max sigma_2 = a1 / sqrt(2) whenever |a2 - a3| <= d <= a2 + a3
    starts = np.array([_start(ARM3, 1.3, seed=s) for s in range(4)])
    (tr,) = trace_manifolds(ARM3, starts[:1], [[1.3, 0.0]], only=[[3]])
    res = maximize_on_manifold(ARM3, tr.q_max[None], [[1.3, 0.0]], only=[[3]])
    assert res.K[0] == pytest.approx(LS / np.sqrt(2), abs=1e-10)
    assert tr.K_max == pytest.approx(LS / np.sqrt(2), abs=1e-10)
    # the optimum puts the tool equally far from the base and from joint 2 (Section 4.5)
    q = tr.q_max
    p2 = LS * np.array([np.cos(q[0]), np.sin(q[0])])
    assert np.linalg.norm(ARM3.position(q[None])[0] - p2) == pytest.approx(1.3, abs=1e-5)


def test_argument_errors():
    with pytest.raises(InvalidArgumentError):
        trace_manifolds(PlanarArm([1, 1, 1, 1]), np.zeros((1, 4)))  # 2-D null space
    with pytest.raises(InvalidArgumentError):
        kept_failure_sets(3, 1, [[4]])
    with pytest.raises(InvalidArgumentError):
        project_to_task(ARM3, np.zeros((2, 4)), [1.0, 0.0])
    with pytest.raises(InvalidArgumentError):
        maximize_on_manifold(PlanarArm([1, 1, 1, 1, 1]), np.zeros((1, 5)))


def test_module_all_sorted_and_lazy():
    import subprocess
    import sys

    from fault_tolerant_design.analysis.planar import global_analysis as planar_analysis
    from fault_tolerant_design.analysis.selfmotion import (
        ik,
        maximize,
        objective,
        search,
        task,
        tracer,
    )
    from fault_tolerant_design.report import plot_planar as plotting

    mods = (tracer, maximize, search, objective, task, ik, planar_analysis)
    for mod in (*mods, plotting):
        assert list(mod.__all__) == sorted(mod.__all__)
        for name in mod.__all__:
            assert hasattr(mod, name)
    code = (
        "import sys, fault_tolerant_design.analysis.selfmotion.tracer, fault_tolerant_design.analysis.planar.global_analysis,"
        " fault_tolerant_design.analysis.selfmotion.search, fault_tolerant_design.analysis.selfmotion.ik,"
        " fault_tolerant_design.report.plot_planar;"
        "print(','.join(m for m in ('matplotlib', 'numba', 'pinocchio') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_full_pose_manifold_of_7r_eq98_holds_the_pose_and_closes():
    """Issue 11: the 6-D task manifold of 7r_eq98 through its design pose (pose held to 1e-9)."""
    from fault_tolerant_design.analysis.selfmotion.task import as_task
    from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
    from fault_tolerant_design.analysis.selfmotion.tracer import trace
    from fault_tolerant_design.engine.loading import load_robot

    robot = load_robot("7r_eq98")
    task = as_task(robot, "full")
    q = np.asarray(robot.design_q)[None]
    X = task.point(q)
    b = trace(task, q, X, options=TraceOptions(step=0.03), record=True)
    assert b.closed[0] and tuple(b.end_codes[0]) == (0, 0)
    Qs, Ks = b.samples[0]
    assert len(Qs) > 100
    e, _ = task.residual(Qs, np.repeat(X, len(Qs), axis=0))
    assert np.abs(e[:, :3]).max() <= 1e-9  # position [m]
    assert np.abs(e[:, 3:]).max() <= 1e-9  # orientation [rad]
    for q_s in Qs[::100]:  # Pinocchio's own FK agrees
        T = robot.transform_tool_to_base(q_s)
        np.testing.assert_allclose(T[:3, 3], X[0, :3], atol=1e-9)
        np.testing.assert_allclose(T[:3, :3].ravel(), X[0, 3:], atol=1e-9)
    # closure: the last sample is one accepted step (<= 1.5 h: h plus the corrector's
    # largest stray h / 2) from the first, angles modulo 2 pi
    assert np.linalg.norm(wrap_angle(Qs[-1] - Qs[0])) <= 1.5 * 0.03
    # the design point is optimal (K = 0.519614 for the printed eq 98; the catalog arm is its
    # nearest exact revolute Jacobian, residual 9.4e-5, hence 2e-5): no sample beats it
    assert Ks[0] == pytest.approx(0.519614, abs=2e-5)
    assert Ks.max() <= Ks[0] + 1e-9


def test_search_dedups_by_identity_and_reports_counts():
    """Two manifolds at d = 0.1 (see above): seeds on either are confirmations, not new ones."""
    from fault_tolerant_design.analysis.selfmotion.search import search_manifolds
    from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions

    Q, _ = random_cloud(ARM3, 400, seed=7)
    target = np.array([[0.1, 0.0]])
    pr = project_to_task(ARM3, Q[:40], np.repeat(target, 40, 0))
    seeds = pr.configurations[None]
    valid = pr.converged[None]
    res = search_manifolds(ARM3, target, seeds, valid, options=SearchOptions(confirmations=40))
    assert res.manifolds[0] == 2 and res.traces[0] <= res.manifolds[0] + 2
    # every valid seed after the one that found the second manifold confirms a known one
    assert 0 < res.confirmations[0] < valid.sum()
    assert res.capped[0]  # 40 confirmations cannot be met by 40 seeds: the cap is reported
    ok = search_manifolds(ARM3, target, seeds, valid, options=SearchOptions(confirmations=3))
    assert not ok.capped[0] and ok.confirmations[0] == res.confirmations[0] >= 3
    assert ok.K_max[0] == pytest.approx(res.K_max[0], abs=1e-12)


@pytest.mark.parametrize("measure", ["k", "relative-manipulability"])
def test_compiled_tracer_equals_numpy_lockstep_on_full_pose(measure):
    """The compiled loop behind trace() (full pose, one-failure K or relative manipulability,
    the latter as min_f |t_f| of the null vector) and the numpy path agree."""
    from fault_tolerant_design.analysis.selfmotion import tracer as M
    from fault_tolerant_design.analysis.selfmotion.objective import failure_objective
    from fault_tolerant_design.analysis.selfmotion.task import as_task
    from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
    from fault_tolerant_design.analysis.selfmotion.tracer import compiled_route
    from fault_tolerant_design.engine.loading import load_robot

    robot = load_robot("7r_eq98")
    task = as_task(robot, "full")
    Q0 = robot.random_angles(3, seed=4)
    opt = TraceOptions(step=0.05, min_step=1e-3, tolerance=1e-9, corrector_iterations=4)
    probes = robot.random_angles(3 * 5, seed=5).reshape(3, 5, 7)
    probes[:, 0] = Q0  # each start is a probe of its own trace
    obj = failure_objective(task, measure=measure)
    assert compiled_route(task, obj)
    thr = 0.25  # stops one or two of the three traces early, for either measure
    c = M.trace(task, Q0, options=opt, probes=probes, threshold=thr, objective=obj)
    p = M.trace(task, Q0, options=opt, probes=probes, threshold=thr, objective=obj, record=True)
    assert 0 < np.sum(c.end_codes == END_THRESHOLD) < 6
    np.testing.assert_array_equal(c.steps, p.steps)
    np.testing.assert_array_equal(c.closed, p.closed)
    np.testing.assert_array_equal(c.end_codes, p.end_codes)
    np.testing.assert_array_equal(c.probes_hit, p.probes_hit)
    assert c.probes_hit[:, 0].all()
    np.testing.assert_allclose(c.K_max, p.K_max, atol=1e-12)
    np.testing.assert_allclose(c.length, p.length, rtol=1e-9)
    np.testing.assert_allclose(c.start, p.start, atol=1e-12)
