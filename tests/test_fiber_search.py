"""The 4-D fiber search behind V_FT3d (eq 110): witnesses, convergence, the reference's mode.

A position counts in ``V_FT3d`` when *some* configuration at it has ``K >= 0.2``; the search
returns that configuration, so every count is checked here against Pinocchio (forward kinematics)
and an independent ``K`` route (singular values of the Pinocchio Jacobian, one column removed).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fault_tolerant_design.analysis.volumes import chunks as VC
from fault_tolerant_design.analysis.volumes import estimate as V
from fault_tolerant_design.analysis.volumes import setup as VS
from fault_tolerant_design.analysis.volumes.fiber import fiber_search
from fault_tolerant_design.errors import InvalidArgumentError


def _positions(ctx: VC.VolumeContext, count: int, seed: int, scale: float = 0.8) -> np.ndarray:
    """``count`` positions uniformly in the ball of radius ``scale R_max``."""
    rng = np.random.default_rng(seed)
    d = rng.standard_normal((count, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return d * (scale * ctx.R_max * rng.random(count) ** (1 / 3))[:, None]


def _search(ctx: VC.VolumeContext, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The search exactly as ``ftd volumes`` runs it for this context."""
    return fiber_search(ctx.fiber, X, starts=ctx.fiber_seeds, passes=ctx.passes)


def _k_pinocchio(ctx: VC.VolumeContext, q: np.ndarray) -> tuple[np.ndarray, float]:
    """Tool position and K from Pinocchio alone: min over locked joints of sigma_min."""
    robot = ctx.kinematics.robot
    model, data = robot.model, robot.model.createData()
    pin.framesForwardKinematics(model, data, q)
    fid = model.getFrameId(robot.tool_frame)
    J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
    K = min(np.linalg.svd(np.delete(J, i, axis=1), compute_uv=False)[-1] for i in range(J.shape[1]))
    return data.oMf[fid].translation.copy(), float(K)


def test_fiber_search_values_are_witnessed_by_pinocchio() -> None:
    # Tolerances: the IK tolerance of the search (1e-6 m) for the position; 1e-9 for K (two
    # routes to the same singular values).
    ctx = VS.prepare_volumes("7r_eq98_min", n_cloud=20_000, fiber_cloud=100_000, fiber_starts=16)
    X = _positions(ctx, 16, seed=3)
    K, Q = _search(ctx, X)
    found = np.flatnonzero(K >= 0)
    assert found.size >= 12, K  # 0.8 R_max: nearly every position is reachable
    for i in found:
        x, k = _k_pinocchio(ctx, Q[i])
        assert np.linalg.norm(x - X[i]) <= 2e-6, (i, x, X[i])
        assert abs(k - K[i]) <= 1e-9, (i, k, K[i])


@pytest.mark.parametrize(("robot", "least"), [("7r_eq98_min", 70), ("modified_arm", 70)])
def test_fiber_search_does_not_move_when_the_effort_doubles(robot: str, least: int) -> None:
    # The converged-search rule: doubling the effort (seeds per position and fiber cloud) must
    # not change which positions pass K >= 0.2. On 96 positions in the ball of radius R_max
    # (measured: 79 / 80 and 78 / 78 pass at effort 1 / 2) at most one verdict may flip, and only
    # for a position whose best K lies within 0.005 of the threshold (a boundary point: no
    # finite search settles it; it moves V_FT3d by 1/96 of the sample).
    c1, c2 = (
        VS.prepare_volumes(
            robot, effort=e, n_cloud=20_000, fiber_cloud=250_000, fiber_starts=64, seed=4
        )
        for e in (1, 2)
    )
    X = _positions(c1, 96, seed=5, scale=1.0)
    K1, _ = _search(c1, X)
    K2, _ = _search(c2, X)
    flips = np.flatnonzero(c1.passes(K1) != c2.passes(K2))
    assert flips.size <= 1, (flips, K1[flips], K2[flips])
    assert np.all(np.abs(np.maximum(K1[flips], K2[flips]) - 0.2) <= 0.005), (K1[flips], K2[flips])
    assert c1.passes(K1).sum() >= least  # most of the ball is fault tolerant (Table 19: ~80 %)


def test_fiber_starts_zero_is_the_reference_mode_and_negative_is_refused() -> None:
    ctx = VS.prepare_volumes("7r_eq98_min", n_cloud=2_000, fiber_cloud=2_000, fiber_starts=0)
    K, _ = _search(ctx, _positions(ctx, 4, seed=1))
    assert np.all(K == -1.0)  # no seeds: only the sampled orientations count (eq 111)
    with pytest.raises(InvalidArgumentError, match="fiber_starts"):
        VS.prepare_volumes("7r_eq98_min", n_cloud=2_000, fiber_starts=-1)


def test_measure_k_is_the_default_and_another_measure_is_thresholded_everywhere() -> None:
    # measure="k" is bit-identical to the default; with relative manipulability every part of
    # the estimate (pose search, fiber search, result) uses it, and the fiber search's values are
    # the engine's relative manipulability at the returned configurations (to 1e-12).
    kw = dict(algorithm="B", n_orientations=2, n_cloud=3_000, fiber_cloud=5_000, fiber_starts=4)
    kw.update(chunk_points=8, seed=2)
    base = VS.prepare_volumes("modified_arm", **kw)  # type: ignore[arg-type]
    same = VS.prepare_volumes("modified_arm", measure="k", **kw)  # type: ignore[arg-type]
    a, b = (list(V.iter_volumes(c, points=8))[-1] for c in (base, same))
    assert a.pct == b.pct and np.array_equal(a.values, b.values) and a.measure == "k"
    rm = VS.prepare_volumes(
        "modified_arm",
        measure="relative-manipulability",
        k_threshold=0.3,
        **kw,  # type: ignore[arg-type]
    )
    r = list(V.iter_volumes(rm, points=8))[-1]
    assert r.measure == "relative-manipulability" and r.to_dict()["measure"] == r.measure
    X = _positions(rm, 6, seed=9)
    K, Q = _search(rm, X)
    ok = K >= 0
    assert ok.any()
    direct = rm.kinematics.local_measure(Q[ok], "relative-manipulability")
    assert np.allclose(direct, K[ok], atol=1e-12, rtol=0)
    with pytest.raises(InvalidArgumentError, match="relative-manipulability"):
        VS.prepare_volumes("modified_arm", measure="bogus", **kw)  # type: ignore[arg-type]
