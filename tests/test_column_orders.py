"""Maximum reach batched over designs (design/reach.py) and the all-column-orders sweep
(Section 7.4.1, Figure 32, Tables 13-14); the catalog's 7R min/max arms come from it."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.catalog import catalog_sidecar
from fault_tolerant_design.design.column_orders import (
    column_orders,
    order_designs,
    reference_sweep,
)
from fault_tolerant_design.design.reach import (
    _hessian,
    dh_positions,
    dh_positions_and_jacobians,
    max_reach,
)
from fault_tolerant_design.design.reference_designs import MAX_ORDERS, MIN_ORDERS
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError

ROOT = Path(__file__).resolve().parents[1]


def _params(tables):
    return np.stack([np.stack([t.alpha, t.a, t.d]) for t in tables])


def test_batched_kinematics_match_pinocchio():
    tables = order_designs(named_jacobian("eq98"), [(1, 2, 3, 4, 5, 6, 7), (2, 7, 3, 5, 4, 1, 6)])
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (5, 7))
    P = dh_positions(_params(tables), Q)
    for d, t in enumerate(tables):
        rm = RobotModel.from_dh(t)
        model, data = rm.model, rm.model.createData()
        fid = model.getFrameId("tool")
        for k, q in enumerate(Q):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(P[d, k], data.oMf[fid].translation, atol=1e-12)
            p2, J2 = dh_positions_and_jacobians(_params([t]), q[None])
            np.testing.assert_allclose(p2[0], data.oMf[fid].translation, atol=1e-12)
            np.testing.assert_allclose(J2[0], J, atol=1e-12)


def test_hessian_of_squared_distance_matches_finite_differences():
    t = order_designs(named_jacobian("eq99"), [(5, 1, 4, 6, 2, 7, 3)])[0]
    prm = _params([t])
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, 7)
    p, J6 = dh_positions_and_jacobians(prm, q[None])
    H = _hessian(p, J6)[0]

    def grad(x):
        pp, JJ = dh_positions_and_jacobians(prm, x[None])
        return JJ[0, :3].T @ pp[0]

    h = 1e-6
    H_fd = np.array([(grad(q + h * e) - grad(q - h * e)) / (2 * h) for e in np.eye(7)])
    np.testing.assert_allclose(H, H_fd, atol=1e-6)


def test_section_7_4_1_reach_and_search_convergence():
    # Section 7.4.1 prints R_max = 9.4 for (98) and 8.7 for (99), 6.0 for the min arm of (98)
    # (one decimal: half a unit, 0.05).
    tables = order_designs(named_jacobian("eq98"), [tuple(range(1, 8)), MIN_ORDERS["eq98"]])
    tables += order_designs(named_jacobian("eq99"), [tuple(range(1, 8))])
    r = max_reach(tables)
    np.testing.assert_allclose(r.R_max, [9.4, 6.0, 8.7], atol=0.05)
    # The search does not move when its effort doubles (cloud and candidates) or the seed changes.
    r2 = max_reach(tables, cloud=2 * r.cloud, candidates=2 * r.candidates, seed=7)
    np.testing.assert_allclose(r2.R_max, r.R_max, atol=1e-9)
    # Chunking does not change the result.
    np.testing.assert_array_equal(max_reach(tables, chunk=1).R_max, r.R_max)


@pytest.fixture(scope="module")
def sweep98():
    return reference_sweep("eq98")


@pytest.fixture(scope="module")
def sweep99():
    return reference_sweep("eq99")


def test_eq98_sweep_lists_all_orders_and_table_13_order_is_minimum(sweep98):
    assert len(sweep98.R_max) == math.factorial(7) and sweep98.complete
    i13 = sweep98.index_of(MIN_ORDERS["eq98"])
    # Table 13's order is at the minimum: tied with it within 1e-6 m (its tie partner swaps the
    # last two columns, 3.5e-7 m longer).
    assert i13 in sweep98.ties["min"]
    assert sweep98.R_max[i13] - sweep98.R_max.min() <= 1e-6
    assert abs(sweep98.R_max.min() - 6.0) <= 0.05  # printed 6.0 (Section 7.4.1, Table 15)
    assert tuple(sweep98.orders[sweep98.max_index]) == MAX_ORDERS["eq98"]
    assert abs(sweep98.R_max[sweep98.index_of(tuple(range(1, 8)))] - 9.4) <= 0.05  # mid: 9.4


def test_eq99_sweep_extremes(sweep99):
    assert tuple(sweep99.orders[sweep99.max_index]) == MAX_ORDERS["eq99"]
    assert abs(sweep99.R_max[sweep99.index_of(tuple(range(1, 8)))] - 8.7) <= 0.05  # mid: 8.7
    # The printed min order (5,1,4,6,2,3,7) is 5.5e-6 m longer than the sweep's minimum
    # (5,1,4,6,2,7,3): not a tie at 1e-6 (docs/errata.md); both round to the same R_max.
    ip = sweep99.index_of(MIN_ORDERS["eq99"])
    assert 0 < sweep99.R_max[ip] - sweep99.R_max.min() <= 1e-5
    assert tuple(sweep99.orders[sweep99.min_index]) == (5, 1, 4, 6, 2, 7, 3)


def test_catalog_min_max_arms_are_sweep_outputs(sweep98, sweep99):
    for jac, sw in (("eq98", sweep98), ("eq99", sweep99)):
        for which in ("min", "max"):
            src = catalog_sidecar(f"7r_{jac}_{which}")["source"]
            i = sw.chosen(which)
            assert src["columns"] == [int(c) for c in sw.orders[i]]
            # Last-digit noise only: BLAS/LAPACK kernels round differently per CPU (see
            # _same_up_to_rounding below); 1e-12 relative is thousands of ulp, 1e-11 m here.
            assert src["R_max"] == pytest.approx(float(sw.R_max[i]), rel=1e-12)
            assert src["sweep"]["choice"] == which and src["sweep"]["n_designs"] == 5040


_NUMBER = re.compile(r"-?\d+\.?\d*(?:[eE][-+]?\d+)?")


def _same_up_to_rounding(a: str, b: str) -> bool:
    """Whether two generated files are the same text with numbers equal to ``1e-12 max(1, |x|)``.

    The 7R min/max arms come from an SVD-based nearest-Jacobian fit and an optimiser whose
    BLAS/LAPACK kernels are chosen per CPU (OpenBLAS dispatch), so the last digits depend on the
    machine: regenerated on an AMD EPYC host, the shipped catalog differed by at most 2.8e-14
    absolute (3.9e-12 relative, on a 4e-5 m link offset). Everything else must match exactly.
    """
    if _NUMBER.split(a) != _NUMBER.split(b):
        return False
    x = np.array([float(v) for v in _NUMBER.findall(a)])
    y = np.array([float(v) for v in _NUMBER.findall(b)])
    return bool(np.all(np.abs(x - y) <= 1e-12 * np.maximum(1.0, np.abs(y))))


def test_same_up_to_rounding_rejects_real_differences():
    ref = '<joint type="revolute"><origin xyz="0.16333013381504863 0 -1.5e-05"/>'
    assert _same_up_to_rounding(ref.replace("0.16333013381504863", "0.16333013381504866"), ref)
    assert not _same_up_to_rounding(ref.replace("0.16333013381504863", "0.1633301338"), ref)
    assert not _same_up_to_rounding(ref.replace("-1.5e-05", "-1.6e-05"), ref)
    assert not _same_up_to_rounding(ref.replace("revolute", "prismatic"), ref)


@pytest.mark.slow
def test_catalog_regeneration_reproduces_the_shipped_arms(tmp_path):
    names = [f"7r_{j}_{w}" for j in ("eq98", "eq99") for w in ("min", "max")]
    for out in ("a", "b"):
        (tmp_path / out).mkdir()
        subprocess.run(
            [
                sys.executable,
                str(ROOT / "scripts/generate_urdfs.py"),
                "--out",
                str(tmp_path / out),
                *names,
            ],
            check=True,
            capture_output=True,
        )
    for nm in names:
        for suf in (".urdf", ".json"):
            a = (tmp_path / "a" / f"{nm}{suf}").read_bytes()
            assert a == (tmp_path / "b" / f"{nm}{suf}").read_bytes()  # deterministic: bytes
            shipped = (ROOT / "urdf" / f"{nm}{suf}").read_text()
            assert _same_up_to_rounding(a.decode(), shipped), f"{nm}{suf}"


def test_cli_contract_and_urdf_dir(tmp_path, capsys):
    assert (
        main(["permutations", "eq98", "--limit", "30", "--json", "--urdf-dir", str(tmp_path)]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert len(out["designs"]) == 30
    assert set(out["designs"][0]) >= {"order", "R_max"}
    for k in ("min", "median", "max"):
        assert out[k] in out["designs"]
    Rs = sorted(d["R_max"] for d in out["designs"])
    assert out["min"]["R_max"] == Rs[0] and out["max"]["R_max"] == Rs[-1]
    files = sorted(p.name for p in tmp_path.iterdir())
    assert len(files) == 6 and all(f.endswith((".urdf", ".json")) for f in files)
    side = json.loads(
        (tmp_path / f"eq98_{'-'.join(map(str, out['min']['order']))}.json").read_text()
    )
    assert side["source"]["columns"] == out["min"]["order"]
    RobotModel.from_urdf(tmp_path / f"eq98_{'-'.join(map(str, out['min']['order']))}.urdf")


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path, capsys):
    wide = tmp_path / "wide.json"
    J = np.tile(named_jacobian("eq98"), (1, 2))[:, :10]
    wide.write_text(json.dumps(J.tolist()))
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    for argv in (
        ["permutations", "eq97", "--urdf-dir", str(out_dir)],  # not revolute
        ["permutations", str(wide), "--urdf-dir", str(out_dir)],  # n = 10 without --limit
        ["permutations", "eq98", "--urdf-dir", str(tmp_path / "missing")],
        ["permutations", "eq98", "--urdf-dir", str(out_dir), "--write", "bogus"],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and "error" in err
    assert list(out_dir.iterdir()) == []
    with pytest.raises(InvalidArgumentError, match="explicit limit"):
        list(column_orders(10))


@pytest.mark.slow
def test_cli_lists_all_5040_orders_of_eq98(capsys):
    assert main(["permutations", "eq98", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["designs"]) == 5040 and out["complete"]
    # Table 13's order is at the minimum (tie group within 1e-6 m).
    assert list(MIN_ORDERS["eq98"]) in [e["order"] for e in out["min_ties"]]
    assert out["max"]["order"] == list(MAX_ORDERS["eq98"])
