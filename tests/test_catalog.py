"""The catalog in urdf/: every design loads, validates, and has its source's Gram matrix; reading
existing URDF arms (example-robot-data's panda and xarm7) back into DH parameters."""

import json
import math
import re
import shutil
import subprocess
import sys
import zlib
from pathlib import Path

import example_robot_data as erd
import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from fault_tolerant_design.core.jacobians import gram
from fault_tolerant_design.design.catalog import (
    CATALOG_DIR,
    catalog_dh,
    catalog_names,
    catalog_path,
    catalog_sidecar,
    write_catalog,
)
from fault_tolerant_design.design.dh import dh_jacobian, dh_tool_pose
from fault_tolerant_design.design.reference_designs import catalog_designs
from fault_tolerant_design.engine.urdf_dh import dh_from_urdf
from fault_tolerant_design.errors import (
    InvalidArgumentError,
    UnknownNameError,
    URDFError,
)
from fault_tolerant_design.report import published as P

CHECK_URDF = shutil.which("check_urdf") or str(Path(sys.executable).parent / "check_urdf")
NAMES = catalog_names()
DESIGNS = catalog_designs()
# The parametrized tests below run once per name: an empty catalog must fail, not skip them.
assert len(NAMES) >= 32, f"the catalog lists {len(NAMES)} designs, expected 32"
TASK_ROWS = {"planar": [0, 1], "position": [0, 1, 2], "full": list(range(6))}


def _pin_jacobian(model, q):
    data = model.createData()
    fid = model.getFrameId("tool")
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = np.reshape(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED), (6, -1))
    return data.oMf[fid].homogeneous, J


def test_names():
    expected = (
        [f"planar3r_{k}" for k in range(1, 5)]
        + [f"planar4r_{k}" for k in range(1, 15)]
        + ["positioning_table8"]
        + [f"positioning_group{g}_best" for g in (4, 5, 6, 7)]
        + [f"7r_{j}{s}" for j in ("eq98", "eq99") for s in ("", "_min", "_max")]
        + ["pa10", "modified_arm", "mixed_positioning_rprp"]
    )
    assert NAMES == expected
    assert list(DESIGNS) == expected
    with pytest.raises(UnknownNameError, match="planar3r_1"):
        catalog_path("nope")


@pytest.mark.parametrize("name", NAMES)
def test_catalog_entry(name):
    path = catalog_path(name)
    side = catalog_sidecar(name)
    assert side["name"] == name and side["tool_frame"] == "tool"
    assert side["dof"] == len(side["design_q_rad"])
    dh = catalog_dh(name)
    np.testing.assert_allclose(side["design_q_rad"], dh.design_q, atol=0)
    model, collision, visual = pin.buildModelsFromUrdf(str(path))
    assert model.nq == dh.n
    assert len(collision.geometryObjects) >= dh.n and len(visual.geometryObjects) >= dh.n
    assert yourdfpy.URDF.load(str(path)).validate()
    # At design_q_rad the Pinocchio Jacobian has the Gram matrix of the source Jacobian.
    des = DESIGNS[name]
    _, J = _pin_jacobian(model, np.array(side["design_q_rad"]))
    S = des.source_jacobian
    Jt = J[TASK_ROWS[des.task]] if S.shape[0] == len(TASK_ROWS[des.task]) else J
    err = np.abs(gram(Jt) - gram(S)).max()
    if des.residual == 0.0:
        assert err < 1e-9
    else:
        # 4-decimal sources: the Gram error of a perturbation of size r is <= 2 ||J|| r + r^2.
        r = side["source"]["residual"]
        assert r == pytest.approx(des.residual)
        assert err <= 2 * np.linalg.norm(S, 2) * r + r * r
    # The Pinocchio model has the DH kinematics at random q (1e-10).
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    for q in rng.uniform(-np.pi, np.pi, (2, dh.n)):
        T, Jq = _pin_jacobian(model, q)
        np.testing.assert_allclose(T, dh_tool_pose(dh, q), atol=1e-10)
        np.testing.assert_allclose(Jq, dh_jacobian(dh, q), atol=1e-10)


@pytest.mark.parametrize("name", NAMES)
def test_check_urdf_accepts(name):
    out = subprocess.run([CHECK_URDF, str(catalog_path(name))], capture_output=True, text=True)
    assert out.returncode == 0, (name, out.stdout, out.stderr)


_NUM = re.compile(r"-?\d+\.\d*(?:e[-+]?\d+)?|-?\d+e[-+]?\d+")


def _same_up_to_rounding(a: str, b: str) -> bool:
    # Regenerated numbers may differ in the last bit on another libm: compare them to 1e-12.
    na, nb = _NUM.findall(a), _NUM.findall(b)
    if _NUM.sub("#", a) != _NUM.sub("#", b) or len(na) != len(nb):
        return False
    return all(
        math.isclose(float(x), float(y), rel_tol=1e-12, abs_tol=1e-12)
        for x, y in zip(na, nb, strict=True)
    )


def test_committed_catalog_is_up_to_date(tmp_path):
    write_catalog(tmp_path)
    generated = sorted(p.name for p in tmp_path.iterdir())
    committed = sorted(p.name for p in CATALOG_DIR.iterdir() if p.suffix in (".urdf", ".json"))
    assert generated == committed
    stale = [
        f
        for f in generated
        if not _same_up_to_rounding((tmp_path / f).read_text(), (CATALOG_DIR / f).read_text())
    ]
    assert not stale, f"stale catalog files (run scripts/generate_urdfs.py): {stale}"


def test_table_2_planar_3r():
    # Table 2: theta_i [deg] and a_i (L_s = sqrt(2/3), L_l = sqrt 2) in its column order.
    ls, ll = math.sqrt(2 / 3), math.sqrt(2)
    table = [
        ([60, 120, 150], [ll, ll, ls]),
        ([150, -60, -120], [ls, ls, ls]),
        ([150, -150, 150], [ls, ll, ls]),
        ([60, -150, -120], [ll, ls, ls]),
    ]
    for k, (theta, a) in enumerate(table, start=1):
        dh = catalog_dh(f"planar3r_{k}")
        np.testing.assert_allclose(np.rad2deg(dh.theta), theta, atol=1e-9)
        np.testing.assert_allclose(dh.a, a, atol=1e-12)
        np.testing.assert_allclose(dh.alpha, 0) and np.testing.assert_allclose(dh.d, 0)


def test_table_3_planar_4r_and_exact_planar_jacobians():
    L = {
        "a": math.sqrt(1 - 1 / math.sqrt(2)),
        "b": 1 / math.sqrt(2),
        "c": 1.0,
        "d": math.sqrt(1 + 1 / math.sqrt(2)),
    }
    for k, letters in enumerate(P.TABLE_3_ROWS, start=1):  # Table 3 as printed
        dh = catalog_dh(f"planar4r_{k}")
        np.testing.assert_allclose(dh.a, [L[c] for c in letters], atol=1e-12)
    for name in NAMES[:18]:
        des = DESIGNS[name]
        # Planar designs reproduce the source Jacobian itself (rows x, y), not only its Gram.
        np.testing.assert_allclose(dh_jacobian(des.dh)[:2], des.source_jacobian, atol=1e-12)
    assert len({tuple(np.round(catalog_dh(f"planar4r_{k}").a, 9)) for k in range(1, 15)}) == 14


def test_table_16_and_18_arms():
    pa10 = catalog_sidecar("pa10")
    np.testing.assert_allclose(pa10["dh"]["alpha_deg"], [-90, 90, -90, 90, -90, 90, 0])
    np.testing.assert_allclose(pa10["dh"]["d"], [0, 0, 0.45, 0, 0.5, 0, 0.08])
    np.testing.assert_allclose(np.rad2deg(pa10["design_q_rad"]), [0, 0, 0, -90, 0, 0, 0])
    mod = catalog_sidecar("modified_arm")
    np.testing.assert_allclose(mod["dh"]["a"], [0, 2, 0, 2, 0, 0, 0])
    np.testing.assert_allclose(mod["dh"]["d"], [0, 0, 0, 0, 0, 0, 1.1])
    np.testing.assert_allclose(np.rad2deg(mod["design_q_rad"]), [0, 23, 132, 316, 307, 273, 114])


def test_solved_entries_record_their_source():
    src = catalog_sidecar("7r_eq98_min")["source"]
    assert src["jacobian"] == "eq98" and src["columns"] == [1, 2, 5, 7, 4, 3, 6]
    assert src["convention"] == "away"
    assert catalog_sidecar("7r_eq99_max")["source"]["columns"] == [3, 5, 2, 4, 7, 1, 6]
    assert "eq98" in catalog_path("7r_eq98").read_text().split("-->")[0]


# ---------------------------------------------------------------------------------------------
# Existing arms.


def _erd_urdf(sub):
    return Path(erd.getModelPath(sub)) / sub


PANDA = _erd_urdf("panda_description/urdf/panda.urdf")
XARM7 = _erd_urdf("xarm_description/urdf/xarm7.urdf")


def _without_fingers(text):
    for tag in ("joint", "link"):
        text = re.sub(
            rf'<{tag} name="panda_(?:left|right)?finger[^"]*".*?</{tag}>', "", text, flags=re.S
        )
    return text


@pytest.mark.parametrize("which", ["panda", "xarm7"])
def test_dh_from_existing_urdf(which, tmp_path):
    if which == "panda":
        path = tmp_path / "panda.urdf"
        path.write_text(_without_fingers(PANDA.read_text()))
        tool = "panda_hand_tcp"
    else:
        path, tool = XARM7, None
    q = np.random.default_rng(7).uniform(-1.5, 1.5, 7)
    reading = dh_from_urdf(path, q, tool_frame=tool)
    assert len(reading.joint_names) == 7
    sol = reading.solution
    assert sol.residual < 1e-12
    np.testing.assert_allclose(gram(dh_jacobian(sol.dh)), gram(reading.jacobian), atol=1e-9)


def test_bad_urdfs(tmp_path):
    # Prismatic joints are read, but Panda's second finger mimics the first.
    with pytest.raises(URDFError, match=r"panda_finger_joint2.*mimic"):
        dh_from_urdf(PANDA, np.zeros(9))
    text = _without_fingers(PANDA.read_text())
    with pytest.raises(UnknownNameError, match="unknown tool frame 'nope'"):
        dh_from_urdf(text, np.zeros(7), tool_frame="nope")
    with pytest.raises(InvalidArgumentError, match="7 joint"):
        dh_from_urdf(text, np.zeros(3))
    mimic = text.replace(
        '<joint name="panda_joint7" type="revolute">',
        '<joint name="panda_joint7" type="revolute"><mimic joint="panda_joint6"/>',
    )
    with pytest.raises(URDFError, match=r"panda_joint7.*mimic"):
        dh_from_urdf(mimic, np.zeros(7))
    floating = text.replace(
        '<joint name="panda_joint1" type="revolute">', '<joint name="panda_joint1" type="floating">'
    )
    with pytest.raises(URDFError, match=r"panda_joint1.*floating"):
        dh_from_urdf(floating, np.zeros(7))
    branch = text.replace(
        "</robot>",
        '<link name="extra"/><joint name="extra_joint" type="revolute"><parent link="panda_link3"/>'
        '<child link="extra"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>',
    )
    with pytest.raises(URDFError, match=r"extra_joint.*branching"):
        dh_from_urdf(branch, np.zeros(8), tool_frame="panda_hand")
    with pytest.raises(URDFError, match="well-formed"):
        dh_from_urdf("<robot", np.zeros(1))
    json.dumps(catalog_sidecar("pa10"))  # sidecars are plain JSON


def _max_reach(dh, seed=0):
    """Largest distance of the tool from the base origin: batched multi-start, then BFGS with the
    analytic gradient p^T J_v / |p|."""
    from scipy.optimize import minimize

    Q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (400, dh.n))
    r = np.linalg.norm(dh_tool_pose(dh, Q)[:, :3, 3], axis=1)

    def f(q):
        p = dh_tool_pose(dh, q)[:3, 3]
        nr = np.linalg.norm(p)
        return -nr, -(p @ dh_jacobian(dh, q)[:3]) / nr

    return max(-minimize(f, q, jac=True, method="BFGS").fun for q in Q[np.argsort(-r)[:8]])


@pytest.mark.parametrize(
    "name, printed",
    [
        ("7r_eq98", 9.4),
        ("7r_eq99", 8.7),
        ("7r_eq98_min", 6.0),
        ("positioning_table8", 5.5),
        ("modified_arm", 5.1),
    ],
)
def test_section_7_4_1_maximum_reach(name, printed):
    # R_max printed to one decimal (Section 7.4.1 / Table 15, Section 6.5.5, Table 19): half a unit.
    assert abs(_max_reach(catalog_dh(name)) - printed) <= 0.05 + 1e-9


def test_fault_tolerance_of_catalog_arms_at_design():
    from fault_tolerant_design.core.measures import fault_tolerance_index

    def K(name, rows=slice(None)):
        side = catalog_sidecar(name)
        model = pin.buildModelFromUrdf(str(catalog_path(name)))
        return float(
            fault_tolerance_index(_pin_jacobian(model, np.array(side["design_q_rad"]))[1][rows], 1)
        )

    # Section 7.2 prints K = 0.5196 for (98) and ^f sigma_6 = 0.5714 for (99) (4 decimals).
    assert abs(K("7r_eq98") - 0.5196) <= 5e-5
    assert abs(K("7r_eq98_min") - 0.5196) <= 5e-5
    assert abs(K("7r_eq99") - 0.5714) <= 5e-5
    # Table 8's arm is optimal for positioning: K = sigma sqrt((n - m)/n) = 1/2.
    assert K("positioning_table8", slice(0, 3)) == pytest.approx(0.5, abs=1e-12)
    # Its RPRP variant (unit positional columns, sigma = 2/sqrt(3)): K = 1/sqrt(3).
    assert K("mixed_positioning_rprp", slice(0, 3)) == pytest.approx(3**-0.5, abs=1e-12)
    # Fig. 36's PA-10 pose (theta_6 = 0 aligns joints 5 and 7) is singular: K = 0.
    assert K("pa10") < 1e-12


def test_mixed_catalog_arm_has_prismatic_joints():
    from fault_tolerant_design.design.reference_designs import mixed_positioning_jacobian

    dh = catalog_dh("mixed_positioning_rprp")
    assert dh.joint_types == ("revolute", "prismatic", "revolute", "prismatic")
    text = catalog_path("mixed_positioning_rprp").read_text()
    assert text.count('type="prismatic"') == 2 and text.count('type="revolute"') == 2
    J = mixed_positioning_jacobian()
    np.testing.assert_allclose(gram(dh_jacobian(dh)), gram(J), atol=1e-12)
    # dh_from_urdf reads the prismatic joints back as prismatic DH joints.
    side = catalog_sidecar("mixed_positioning_rprp")
    back = dh_from_urdf(catalog_path("mixed_positioning_rprp"), side["design_q_rad"])
    assert back.solution.dh.joint_types == dh.joint_types
    np.testing.assert_allclose(gram(back.jacobian), gram(J), atol=1e-12)


def test_modified_arm_K_at_eq125():
    # Section 7.4.2 prints K = 0.3672 at eq (125), whose angles are printed in integer degrees.
    # At the printed angles K = 0.3668; over the +-0.5 degree rounding box K spans about
    # [0.356, 0.368], which contains 0.3672.
    from fault_tolerant_design.core.measures import fault_tolerance_index

    dh = catalog_dh("modified_arm")
    K0 = float(fault_tolerance_index(dh_jacobian(dh), 1))
    assert abs(K0 - 0.3672) < 1e-3
    Q = np.deg2rad(np.random.default_rng(0).uniform(-0.5, 0.5, (4000, 7)))
    K = fault_tolerance_index(dh_jacobian(dh, dh.theta + Q), 1)
    assert K.min() <= 0.3672 <= K.max()


def test_continuous_joints_are_read_as_revolute():
    # Pinocchio gives a continuous joint two coordinates (cos, sin); dh_from_urdf takes angles.
    text = XARM7.read_text()
    cont = re.sub(
        r'(<joint name="joint1" type=")revolute(">.*?)<limit[^>]*/>',
        r"\1continuous\2",
        text,
        count=1,
        flags=re.S,
    )
    assert pin.buildModelFromXML(cont).nq == 8  # joint1 is now continuous
    q = np.linspace(0.2, 1.4, 7)
    a, b = dh_from_urdf(text, q), dh_from_urdf(cont, q)
    np.testing.assert_allclose(b.jacobian, a.jacobian, atol=1e-12)


@pytest.mark.slow  # over 20 s (computes every catalog design)
def test_generate_script_writes_selected_designs(tmp_path):
    root = Path(__file__).parents[1]
    proc = subprocess.run(
        [sys.executable, "scripts/generate_urdfs.py", "--out", str(tmp_path), "pa10"],
        cwd=root,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pa10.json", "pa10.urdf"]
    assert (tmp_path / "pa10.urdf").read_text() == catalog_path("pa10").read_text()
