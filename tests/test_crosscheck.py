"""Issue 14: the manifold search against an independent dense joint-space sampling, and the
search's convergence in effort (the same points at 1x, 2x and 4x effort)."""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.analysis.planar.curve import max_k_curve
from fault_tolerant_design.analysis.planar.global_analysis import load_planar_task
from fault_tolerant_design.analysis.selfmotion.crosscheck import (
    compare_with_search,
    dense_lower_bound,
)
from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.analysis.workspace import setup as WC
from fault_tolerant_design.errors import InvalidArgumentError

# Tolerance of the comparison: the search polishes each manifold's best sample, the dense bound
# is a plain maximum over samples; 2e-3 is the refinement's resolution (test_workspace).
TOL = 2e-3


@pytest.mark.slow
@pytest.mark.parametrize("arm", ["positioning_group7_best", "positioning_table8"])
def test_search_is_never_beaten_by_dense_sampling(arm):
    cloud = WC.workspace_cloud(arm, n_cloud=50_000, seed=3)
    pts = WC.uniform_ball(250, 1.1 * cloud.R_max, seed=5)
    s = WCh.evaluate_points(cloud, pts, threshold=None)
    r = np.flatnonzero(s.reachable)
    assert r.size > 80
    bound = dense_lower_bound(cloud.task.kinematics, pts[r], samples=400, seed=1)
    assert np.mean(bound.reached > 0) > 0.95
    bad = compare_with_search(pts[r], s.K_max[r], bound, tolerance=TOL)
    assert bad == [], [(d.index, d.K_search, d.K_dense, d.configuration.tolist()) for d in bad]
    # the bound is a bound: where both exist, the search is at least as good on average
    ok = np.isfinite(bound.K)
    assert np.mean(s.K_max[r][ok] - bound.K[ok]) >= 0


@pytest.mark.slow
def test_planar_max_k_curve_is_never_beaten_by_dense_sampling():
    task, _, _ = load_planar_task("planar4r_7")
    d = np.linspace(0.1, 3.5, 120)
    c = max_k_curve(task, d, failures=2, seed=1)
    X = np.stack([d, np.zeros_like(d)], axis=1)
    bound = dense_lower_bound(task.kinematics, X, samples=400, failures=2, seed=2)
    bad = compare_with_search(X, c.K_max, bound, tolerance=TOL)
    assert bad == [], [(b.index, b.K_search, b.K_dense) for b in bad]


def test_dense_bound_arguments():
    task, _, _ = load_planar_task("planar4r_7")
    with pytest.raises(InvalidArgumentError):
        dense_lower_bound(task.kinematics, np.zeros((2, 3)))
    with pytest.raises(InvalidArgumentError):
        dense_lower_bound(task.kinematics, np.zeros((2, 2)), samples=0)
    b = dense_lower_bound(task.kinematics, [[1.0, 0.0], [9.0, 0.0]], samples=50, failures=2)
    assert np.isfinite(b.K[0]) and b.K[1] == -np.inf  # 9 m is out of reach
    assert b.reached[1] == 0 and np.all(np.isnan(b.configurations[1]))


@pytest.mark.slow
@pytest.mark.parametrize("arm", ["positioning_group7_best", "positioning_table8"])
def test_wk_does_not_move_with_search_effort(arm):
    """W_K at 1x, 2x and 4x effort on the same points within one standard error."""
    runs = W.effort_check(arm, (1, 2, 4), n_points=400, n_cloud=50_000, seed=3)
    assert [r.effort for r in runs] == [1, 2, 4]
    np.testing.assert_array_equal(runs[0].points, runs[2].points)
    assert runs[0].n_reachable <= runs[1].n_reachable <= runs[2].n_reachable  # seeds grow
    w = np.array([r.W_K_pct for r in runs])
    se = max(r.W_K_stderr_pct for r in runs)
    assert w.max() - w.min() <= se, (w, se)
    # more effort never loses a manifold (the 1x seeds are among the 4x seeds): below the
    # early-stop threshold the per-point max K can only grow
    thr = runs[0].gamma * runs[0].k_max
    both = runs[0].reachable
    k1 = np.minimum(runs[0].max_K[both], thr)
    k4 = np.minimum(runs[2].max_K[both], thr)
    assert np.all(k4 >= k1 - TOL)
    assert runs[2].capped_fraction <= runs[0].capped_fraction + 0.05
