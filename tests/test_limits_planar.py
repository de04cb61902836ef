"""Joint limits in the manifold stack, checked against a brute force over joint space (issue 17).

A planar 3R arm with tight limits on joints 2 and 3 (joint 1 free): the fault-tolerant
workspace -- the best ``K`` over all self-motion manifolds within the limits, as a function of
the distance of the task point from the base -- from the production search
(:func:`~fault_tolerant_design.analysis.selfmotion.search.max_k_on_manifolds`) against a brute
force that shares no code with it: closed-form kinematics, an exact parametrisation of each
self-motion manifold, and ``numpy.linalg.svd``.

Why distance alone: with joint 1 free, rotating joint 1 rotates the task point and the Jacobian
together, so ``K`` and the distance ``|x|`` depend on ``(q2, q3)`` only; the manifold at ``x``
is the level set ``{(q2, q3) in box : |x(q2, q3)| = d}``. The brute force samples that level set
exactly: for each ``q3`` on a fine grid, ``q2`` solves ``|x| = d`` in closed form (two
branches), and for each ``q2`` on the grid ``q3`` does; the union of both families leaves no
gap longer than ``sqrt(2) * grid step`` in ``(q2, q3)`` (wherever one parametrisation is steep,
the other is flat).
"""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.search import max_k_on_manifolds
from fault_tolerant_design.analysis.selfmotion.search_options import SearchOptions
from fault_tolerant_design.analysis.selfmotion.task import as_task, task_limits
from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.analysis.selfmotion.tracer import trace
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.engine.limits import with_limits, without_limits
from fault_tolerant_design.engine.model import RobotModel

LENGTHS = np.array([np.sqrt(2 / 3), np.sqrt(2), np.sqrt(2 / 3)])  # planar3r_3 (Table 2)
LIMITS = {"joint2": (0.3, 1.9), "joint3": (-2.2, -0.6)}  # joint1 keeps its full turn
GRID = 200_001  # grid points per bounded joint range (step 8e-6 rad)


def _robot() -> RobotModel:
    dh = DHTable(alpha=np.zeros(3), a=LENGTHS, d=np.zeros(3), theta=np.zeros(3))
    return with_limits(RobotModel.from_dh(dh, name="planar3r_tight"), LIMITS)


def _brute_k(q2: np.ndarray, q3: np.ndarray) -> np.ndarray:
    """K of the planar arm at q1 = 0 (closed-form Jacobian, numpy SVD of each 2x2 minor)."""
    L1, L2, L3 = LENGTHS
    a1, a12, a123 = np.zeros_like(q2), q2, q2 + q3
    # column j: d(x, y)/dq_j = sum_{i >= j} L_i (-sin, cos)(phi_i)
    c3 = L3 * np.stack([-np.sin(a123), np.cos(a123)], -1)
    c2 = c3 + L2 * np.stack([-np.sin(a12), np.cos(a12)], -1)
    c1 = c2 + L1 * np.stack([-np.sin(a1), np.cos(a1)], -1)
    J = np.stack([c1, c2, c3], -1)  # (N, 2, 3)
    smin = [np.linalg.svd(np.delete(J, f, axis=2), compute_uv=False)[:, -1] for f in range(3)]
    return np.min(smin, axis=0)


def _in_range(q: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """The representative of ``q`` (mod 2 pi) in ``[lo, lo + 2 pi)`` and whether it is <= hi."""
    r = lo + np.mod(q - lo, 2 * np.pi)
    return r, r <= hi


def brute_force(d: float) -> tuple[bool, float]:
    """(reachable within the limits, max K on the level set |x| = d within the limits)."""
    L1, L2, L3 = LENGTHS
    (lo2, hi2), (lo3, hi3) = LIMITS["joint2"], LIMITS["joint3"]
    Q2, Q3 = [], []
    q3 = np.linspace(lo3, hi3, GRID)  # family 1: q3 on the grid, q2 solved
    w = L2 + L3 * np.exp(1j * q3)  # joint 2 -> tool in link-2 axes
    rho = np.abs(w)
    c = (d**2 - L1**2 - rho**2) / (2 * L1 * rho)  # cos(q2 + arg w)
    ok = np.abs(c) <= 1
    for s in (1.0, -1.0):
        q2, inside = _in_range(s * np.arccos(c[ok]) - np.angle(w[ok]), lo2, hi2)
        Q2.append(q2[inside])
        Q3.append(q3[ok][inside])
    q2 = np.linspace(lo2, hi2, GRID)  # family 2: q2 on the grid, q3 solved
    u = L1 + L2 * np.exp(1j * q2)  # base -> joint 3
    c = (d**2 - np.abs(u) ** 2 - L3**2) / (2 * np.abs(u) * L3)  # cos(q2 + q3 - arg u)
    ok = np.abs(c) <= 1
    for s in (1.0, -1.0):
        q3s, inside = _in_range(s * np.arccos(c[ok]) + np.angle(u[ok]) - q2[ok], lo3, hi3)
        Q2.append(q2[ok][inside])
        Q3.append(q3s[inside])
    a, b = np.concatenate(Q2), np.concatenate(Q3)
    if a.size == 0:
        return False, float("nan")
    return True, float(_brute_k(a, b).max())


def test_brute_force_kernel_matches_the_engine_K():
    """The brute force's K (own formulas) is the engine's K at random configurations."""
    robot = _robot()
    task = as_task(robot, "planar")
    Q = robot.random_angles(50, seed=3)
    Q[:, 0] = 0.0
    from fault_tolerant_design.engine.kinematics import Kinematics

    K = Kinematics(robot, task="planar").fault_tolerance(Q, 1)
    np.testing.assert_allclose(_brute_k(Q[:, 1], Q[:, 2]), K, atol=1e-12)
    assert task_limits(task) is not None


@pytest.mark.slow
def test_fault_tolerant_workspace_with_tight_limits_matches_brute_force():
    robot = _robot()
    task = as_task(robot, "planar")
    distances = np.linspace(0.1, LENGTHS.sum() - 0.02, 14)
    targets = np.stack([distances, np.zeros_like(distances)], 1)
    trace_opt = TraceOptions(step=0.03, min_step=1e-6, tolerance=1e-11)
    res = {
        e: max_k_on_manifolds(
            task, targets, cloud_size=20_000, options=SearchOptions(effort=e, trace=trace_opt)
        )
        for e in (2, 4)
    }
    brute = [brute_force(d) for d in distances]
    reach = np.array([b[0] for b in brute])
    kb = np.array([b[1] for b in brute])
    assert 3 <= reach.sum() < len(distances)  # the limits cut the reach: both cases occur
    for e, r in res.items():
        np.testing.assert_array_equal(r.reachable, reach, err_msg=f"effort {e}")
        # Tolerance 1e-4. Brute force: every level-set point is within sqrt(2) * 8e-6 rad of
        # a sample, and |grad K| <= sum of the column-derivative norms <= 3 * sum(L) ~ 9.2, so
        # it is low by < 1.1e-4 at worst (and exact where the maximum is an interior grid
        # sample). Tracer: an interior maximum is polished to ~1e-9; one at a limit is a
        # trace end within min_step = 1e-6 rad of it (<= 1e-5 in K). Both are <= the true
        # maximum within the limits, never above it.
        np.testing.assert_allclose(r.K_max[reach], kb[reach], atol=1e-4, err_msg=f"effort {e}")
        assert np.all(r.K_max[reach] <= kb[reach] + 1e-9 + 1e-4)
    # the figure rests on a search: doubling the effort does not move it
    np.testing.assert_allclose(res[4].K_max[reach], res[2].K_max[reach], atol=1e-6)
    # the limits matter: without them the best K is higher at some distance
    free = max_k_on_manifolds(
        as_task(without_limits(robot), "planar"), targets, cloud_size=20_000,
        options=SearchOptions(effort=2, trace=trace_opt),
    )  # fmt: skip
    assert np.all(free.K_max[reach] >= res[2].K_max[reach] - 1e-9)
    assert np.max(free.K_max[reach] - res[2].K_max[reach]) > 0.05


def test_trace_ends_at_the_limits_and_records_both_ends():
    robot = _robot()
    task = as_task(robot, "planar")
    lo, hi = task_limits(task)
    q0 = np.array([0.0, 1.1, -1.4])
    opt = TraceOptions(step=0.03, min_step=1e-6, tolerance=1e-11)
    b = trace(task, q0[None], options=opt, record=True)
    assert b.start_ok[0] and not b.closed[0]
    assert list(b.end_codes[0]) == [2, 2]  # joint_limit at both ends
    ends = b.end_configurations[0]
    assert np.all(ends >= lo) and np.all(ends <= hi)
    # each end lies within 3 min_step (1.5 x the last rejected step, < 2 min_step) of a bound of joint 2 or 3
    gap = np.minimum(np.abs(ends - lo), np.abs(ends - hi))[:, 1:].min(axis=1)
    assert np.all(gap <= 3 * opt.min_step)
    Qs = b.samples[0][0]
    assert np.all(Qs >= lo) and np.all(Qs <= hi)
    np.testing.assert_allclose(task.point(ends), task.point(q0[None]).repeat(2, 0), atol=1e-10)
