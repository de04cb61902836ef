"""The map's totals agree with the Monte Carlo estimates of the same quantities.

Position task, ``positioning_table8``: the map's volume-weighted fault-tolerant fraction against
``W_K`` of the workspace estimate (Section 6.4), same seed and cloud size, the same threshold
``0.45``. Tolerance: 2.5 combined standard errors of the difference, the workspace's binomial
standard error and the map's discretisation standard error ``sqrt(n_b) / (2 n_r)`` (its
``n_b`` boundary voxels each wrong by at most half a voxel, independently; docs/maps.md). The
map's ``V_r`` against the workspace's likewise.

Full task, ``7r_eq98_min``: the map's ``V_FT3d`` and ``V_FT`` against ``ftd volumes``' (eqs
110-111), same threshold and orientations per position; tolerance 2.5 combined standard errors,
the volume estimate's and the map's (discretisation, plus the orientation sampling for ``V_FT``).
"""

from __future__ import annotations

import math

import pytest

from fault_tolerant_design.analysis.maps import fault_tolerance_map


@pytest.mark.slow
def test_position_map_agrees_with_workspace_W_K() -> None:
    from fault_tolerant_design.analysis.workspace.estimate import estimate_workspace

    m = fault_tolerance_map("positioning_table8", resolution=0.7, n_cloud=20_000, seed=3)
    w = estimate_workspace("positioning_table8", n_points=1500, n_cloud=20_000, seed=3)
    t = m.totals()
    se = math.hypot(t.se, w.W_K_stderr)
    assert abs(t.fault_tolerant_fraction - w.W_K) <= 2.5 * se, (t, w.W_K, w.W_K_stderr)
    # V_r: the map's discretisation error on V_r is that of its reach boundary, n_b voxels at
    # most (each half a voxel, independently: sqrt(n_b) / 2 voxels)
    se_vr = math.hypot(0.5 * math.sqrt(t.n_boundary) * t.voxel_volume, w.V_r_stderr)
    assert abs(t.V_r - w.V_r) <= 2.5 * se_vr, (t.V_r, w.V_r, se_vr)


@pytest.mark.slow
def test_full_map_agrees_with_volumes() -> None:
    from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
    from fault_tolerant_design.analysis.volumes.setup import prepare_volumes

    opts = {"n_orientations": 4, "n_cloud": 20_000, "fiber_cloud": 50_000, "fiber_starts": 16}
    m = fault_tolerance_map("7r_eq98_min", task="full", resolution=1.6, seed=3, **opts)
    ctx = prepare_volumes("7r_eq98_min", k_threshold=0.2, chunk_points=64, seed=3, **opts)
    *_, v = iter_volumes(ctx, points=192)
    t = m.totals()
    disc = 0.5 * math.sqrt(t.n_boundary) * t.voxel_volume
    se3 = math.hypot(disc, v.ci95["V_FT3d"] / 1.96)
    assert abs(t.V_ft - v.volumes["V_FT3d"]) <= 2.5 * se3, (t.V_ft, v.volumes["V_FT3d"], se3)
    se6 = math.hypot(disc * math.pi**2, t.V_FT_se, v.ci95["V_FT"] / 1.96)
    assert abs(t.V_FT - v.volumes["V_FT"]) <= 2.5 * se6, (t.V_FT, v.volumes["V_FT"], se6)
