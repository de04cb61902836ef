"""Fault-tolerance maps: the grid, the map type, its HDF5 (reuleaux's layout) and .npz files.

Tolerances: file round trips are exact (bit-identical arrays); the grid arithmetic to 1e-12 m.
"""

from __future__ import annotations

import json
import math

import h5py
import numpy as np
import pytest

from fault_tolerant_design.analysis.maps import (
    FaultToleranceMap,
    boundary_voxels,
    check_failures,
    check_map_work,
    fault_tolerance_map,
    map_method,
    reach_bound,
    reach_grid,
)
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError, ModelError


@pytest.fixture(scope="module")
def table8_map() -> FaultToleranceMap:
    # coarse on purpose (a 8 x 8 x 8 grid): the files and the fields, not the numbers
    return fault_tolerance_map("positioning_table8", resolution=1.5, n_cloud=5000, seed=3)


def test_grid_is_symmetric_and_covers_the_reach() -> None:
    g = reach_grid(1.0, 0.3)
    c = g.centres()
    assert g.shape == (7, 7, 7)
    np.testing.assert_allclose(c.mean(axis=0), 0.0, atol=1e-12)
    assert np.abs(c).max() + 0.15 >= 1.0  # the outer voxels reach the cube's face
    inside = g.within(1.0)
    assert np.all(np.linalg.norm(c[inside], axis=1) <= 1.0 + 1e-12)
    assert len(inside) < g.n_voxels


def test_reach_bound_is_an_upper_bound_of_the_reach(table8_map: FaultToleranceMap) -> None:
    assert reach_bound(load_robot("positioning_table8")) >= table8_map.R_max


def test_boundary_voxels_of_a_cube() -> None:
    g = reach_grid(2.0, 1.0)  # 4 x 4 x 4
    state = np.ones(g.n_voxels, dtype=np.int8)
    # every voxel of a full 4^3 block touches the off-grid zero state except the 2^3 core
    assert boundary_voxels(g, state, state.astype(bool)) == 64 - 8


def test_too_large_grid_is_refused_naming_its_size() -> None:
    with pytest.raises(InvalidArgumentError, match=r"2000 x 2000 x 2000 grid"):
        check_map_work(1.0, 0.001, task="full")
    with pytest.raises(InvalidArgumentError, match="resolution"):
        check_map_work(1.0, 0.0)


def test_methods_and_failures_refusals() -> None:
    assert map_method("a", 4, "position") == "manifolds"
    assert map_method("a", 7, "full") == "volumes"
    assert map_method("ur5", 6, "full") == "no-redundancy"
    with pytest.raises(ModelError, match="fewer than the 6 rows"):
        map_method("a", 4, "full")
    assert map_method("panda", 7, "position") == "fiber"
    with pytest.raises(ModelError, match="supports 6 or 7 joints"):
        map_method("a", 8, "full")
    with pytest.raises(InvalidArgumentError, match="exceeds the redundancy"):
        check_failures(2, 7, "full")
    assert check_failures(1, 6, "full") == 1


def test_map_fields_are_consistent(table8_map: FaultToleranceMap) -> None:
    m = table8_map
    N = m.n_voxels
    assert m.reachable.shape == (N,) and m.witness.shape == (N, 4)
    assert not np.any(m.reachable & ~m.evaluated)
    assert np.all(np.isfinite(m.K[m.reachable])) and np.all(np.isnan(m.K[~m.reachable]))
    assert np.all(m.K[m.fault_tolerant] >= m.k_threshold * (1 - 1e-12))
    # the witness is at the voxel centre and has the K recorded (printed digits: 1e-6)
    from fault_tolerant_design.engine.kinematics import Kinematics

    kin = Kinematics(load_robot("positioning_table8"), task="position")
    r = np.flatnonzero(m.reachable)
    np.testing.assert_allclose(kin.tool_position(m.witness[r]), m.centres[r], atol=1e-6)
    np.testing.assert_allclose(kin.fault_tolerance(m.witness[r]), m.K[r], atol=1e-6)
    counts = m.worst_joint_counts()
    assert set(counts) <= set(m.joint_names) and sum(counts.values()) <= m.reachable.sum()
    t = m.totals()
    assert t.V_r == pytest.approx(m.reachable.sum() * 1.5**3)
    assert 0 <= t.fault_tolerant_fraction <= 1 and t.se > 0


def test_hdf5_has_reuleaux_layout_and_reads_back(table8_map: FaultToleranceMap, tmp_path) -> None:
    m = table8_map
    path = m.to_hdf5(str(tmp_path / "m.h5"))
    with h5py.File(path, "r") as f:
        s = f["Spheres/sphere_dataset"]
        assert s.dtype == np.float64 and s.shape == (int(m.reachable.sum()), 4)
        res = s.attrs["Resolution"]
        assert res.dtype == np.float32 and res.shape == (1,) and res[0] == pytest.approx(1.5)
        p = f["Poses/poses_dataset"]
        assert p.dtype == np.float32 and p.shape == (int(m.pose_reached.sum()), 10)
        np.testing.assert_allclose(s[:, :3], m.centres[m.reachable])
        np.testing.assert_array_equal(s[:, 3], 100.0)  # the position task: D = 100 where reached
        q = p[:, 6:10]  # unit quaternions, scalar last (float32 precision)
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
        assert f["Spheres/K"].shape == (s.shape[0],)
        meta = json.loads(f["FaultTolerance"].attrs["metadata"])
        assert meta["robot"] == "positioning_table8" and meta["seed"] == 3
        assert set(meta["joint_limits"]) == set(m.joint_names)
    back = FaultToleranceMap.from_hdf5(path)
    _same(back, m)


def test_npz_reads_back(table8_map: FaultToleranceMap, tmp_path) -> None:
    path = table8_map.to_npz(str(tmp_path / "m.npz"))
    _same(FaultToleranceMap.from_npz(path), table8_map)


def test_not_a_map_file_is_one_error(tmp_path) -> None:
    bad = tmp_path / "x.h5"
    bad.write_bytes(b"not a map")
    with pytest.raises(InputFileError, match="not a fault-tolerance map"):
        FaultToleranceMap.from_hdf5(str(bad))
    with pytest.raises(InputFileError, match="cannot read"):
        FaultToleranceMap.from_hdf5(str(tmp_path / "missing.h5"))


def _same(a: FaultToleranceMap, b: FaultToleranceMap) -> None:
    assert a.grid.shape == b.grid.shape and a.resolution == b.resolution
    np.testing.assert_array_equal(a.grid.origin, b.grid.origin)
    for k in ("evaluated", "reachable", "K", "fault_tolerant", "worst_set", "witness",
              "reach_index", "ft_index", "quaternions", "pose_reached", "pose_K"):  # fmt: skip
        x, y = getattr(a, k), getattr(b, k)
        assert x.dtype == y.dtype, k
        np.testing.assert_array_equal(x, y, err_msg=k)
    assert a.metadata() == b.metadata()
    assert math.isclose(a.totals().fault_tolerant_fraction, b.totals().fault_tolerant_fraction)


def test_arm_without_redundancy_gets_a_map_saying_so() -> None:
    # UR5, full pose: 6 joints for 6 rows, K = 0 by structure (a locked joint leaves 6 x 5)
    m = fault_tolerance_map("ur5", task="full", resolution=0.5, n_orientations=2, n_cloud=5000)
    assert m.method == "no-redundancy" and m.reachable.any()
    np.testing.assert_array_equal(m.K[m.reachable], 0.0)
    assert not m.fault_tolerant.any() and np.all(m.worst_set == -1)
    assert m.worst_joint_counts() == {}
    t = m.totals()
    assert t.fault_tolerant_fraction == 0.0 and t.V_6d > 0 and t.V_FT == 0.0


def test_a_pinocchio_model_with_its_frame() -> None:
    rob = load_robot("positioning_table8")
    m = fault_tolerance_map(rob.model, tool_frame=rob.tool_frame, resolution=2.0, n_cloud=2000)
    assert m.joint_names == rob.joint_names and m.reachable.any()


@pytest.mark.slow
def test_full_task_map_is_the_same_on_two_workers() -> None:
    """The Panda's full-task route (orientations drawn per chunk) on a 2-worker LocalCluster:
    every array identical to the in-process map (exact)."""
    from fault_tolerant_design.execution import ExecutionConfig

    opts = {"task": "full", "resolution": 0.5, "n_orientations": 2, "n_cloud": 3000,
            "fiber_cloud": 3000, "fiber_starts": 4, "k_threshold": 0.02, "chunk_size": 8,
            "seed": 2}  # fmt: skip
    a = fault_tolerance_map("panda", **opts)
    b = fault_tolerance_map("panda", execution=ExecutionConfig(workers=2), **opts)
    assert b.timings["n_workers"] == 2 and b.timings["n_chunks"] >= 4
    for k in ("reachable", "K", "fault_tolerant", "worst_set", "witness", "quaternions",
              "pose_reached", "pose_K", "reach_index", "ft_index"):  # fmt: skip
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)


def test_position_map_of_a_seven_joint_arm_searches_the_fiber() -> None:
    # Panda, position task: a 4-D fiber per voxel; K of the 3 x 7 position Jacobian
    m = fault_tolerance_map("panda", resolution=0.5, fiber_cloud=5000, fiber_starts=4,
                            k_threshold=0.1, seed=4)  # fmt: skip
    assert m.method == "fiber" and m.reachable.any()
    from fault_tolerant_design.engine.kinematics import Kinematics

    kin = Kinematics(load_robot("panda"), task="position")
    r = np.flatnonzero(m.reachable & np.isfinite(m.K))
    assert r.size
    # the witness is at the centre (IK tolerance 1e-6 m) and has the recorded K (to 1e-9)
    np.testing.assert_allclose(kin.tool_position(m.witness[r]), m.centres[r], atol=1e-6)
    np.testing.assert_allclose(kin.fault_tolerance(m.witness[r]), m.K[r], atol=1e-9)
    with pytest.raises(InvalidArgumentError, match="one locked joint only"):
        fault_tolerance_map("panda", resolution=0.5, failures=2)
