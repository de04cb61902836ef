"""``ftd dh``: JSON output reproduces Tables 11, 13 and 8; URDF output; one-line errors."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.core.jacobians import gram, named_jacobian

ROOT = Path(__file__).parents[1]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _angle_diff(x, y):
    return np.abs((np.asarray(x) - np.asarray(y) + 180.0) % 360.0 - 180.0)


def test_eq98_json_reproduces_table_11(capsys):
    out = _json(capsys, ["dh", "eq98", "--json"])
    assert set(out) >= {"alpha_deg", "a", "d", "theta_deg", "convention", "residual"}
    assert out["convention"] == "away"
    # Table 11 to its printed precision (integer degrees modulo 360, 2 decimals).
    alpha = [-98, -114, -66, 50, -92, -93, 0]
    a = [0.17, 1.42, 1.42, 0.56, 1.32, 1.27, 1]
    d = [0, 1.67, -0.69, -1.77, 2.42, -0.38, 0.95]
    theta = [0, 62, 126, -28, -172, 88, 152]
    assert _angle_diff(out["alpha_deg"], alpha).max() <= 0.5
    assert np.abs(np.array(out["a"]) - a).max() <= 0.005
    assert np.abs(np.array(out["d"]) - d).max() <= 0.005
    assert _angle_diff(out["theta_deg"], theta).max() <= 0.5
    assert 0 < out["residual"] < 1e-3


def test_min_order_reproduces_table_13(capsys):
    out = _json(capsys, ["dh", "eq98", "--columns", "1,2,5,7,4,3,6", "--json"])
    # Table 13, within one unit of the last printed digit.
    assert _angle_diff(out["alpha_deg"], [-98, -86, 92, -83, -66, -75, 0]).max() <= 1
    assert np.abs(np.array(out["a"]) - [0.17, 1.57, 0.50, 0.61, 1.42, 0, 1]).max() <= 0.01
    assert np.abs(np.array(out["d"])[:6] - [0, -0.03, -1.07, -0.39, 0.72, 0.91]).max() <= 0.01
    assert abs(out["d"][6] - (-0.001)) <= 0.001
    assert _angle_diff(out["theta_deg"], [0, 65, -148, -49, 109, -10, 180]).max() <= 1


def test_eq91_gives_table_8(capsys):
    out = _json(capsys, ["dh", "eq91", "--json"])
    np.testing.assert_allclose(out["alpha_deg"], [90, -90, 90, 0], atol=1e-9)
    np.testing.assert_allclose(out["a"], [2**0.5] * 3 + [3**0.5 / 2], atol=1e-12)
    np.testing.assert_allclose(out["d"], [0, 1, -1, 0.5], atol=1e-12)
    assert _angle_diff(out["theta_deg"], [0, 180, 180, 145]).max() <= 0.5  # integer degrees


def test_positive_convention_and_text_output(capsys):
    out = _json(capsys, ["dh", "eq98", "--convention", "positive", "--json"])
    assert out["convention"] == "positive" and min(out["alpha_deg"]) >= 0
    assert main(["dh", "eq91"]) == 0
    text = capsys.readouterr().out
    assert "away convention" in text and "theta [deg]" in text


def test_urdf_output_loads_with_design_q_theta(tmp_path, capsys):
    path = tmp_path / "arm.urdf"
    out = _json(capsys, ["dh", "eq99", "--urdf", str(path), "--json"])
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    pin.computeJointJacobians(model, data, np.deg2rad(out["theta_deg"]))
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, model.getFrameId("tool"), pin.LOCAL_WORLD_ALIGNED)
    r = out["residual"]
    S = named_jacobian("eq99")
    assert np.abs(gram(J) - gram(S)).max() <= 2 * np.linalg.norm(S, 2) * r + r * r


def test_from_urdf_json(capsys):
    import example_robot_data as erd

    sub = "xarm_description/urdf/xarm7.urdf"
    path = Path(erd.getModelPath(sub)) / sub
    out = _json(
        capsys,
        ["dh", "--from-urdf", str(path), "--q", "10,20,30,40,50,60,70", "--degrees", "--json"],
    )
    assert len(out["a"]) == 7 and out["residual"] < 1e-12


@pytest.mark.parametrize(
    "argv, message",
    [
        (["dh", "eq97"], "omega = 0"),
        (["dh", "eq32"], "6 rows"),
        (["dh", "eq98", "--columns", "1,2,3"], "signed permutation"),
        (["dh", "eq98", "--tolerance", "1e-6"], "column"),
        (["dh"], "give a Jacobian"),
        (["dh", "nosuch"], "neither a built-in"),
        (["dh", "--from-urdf", "/nonexistent.urdf", "--q", "0"], "cannot read URDF"),
        (["dh", "eq98", "--q", "0"], "only valid with --from-urdf"),
    ],
)
def test_errors_are_one_line(argv, message, tmp_path):
    target = tmp_path / "x.urdf"
    proc = subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *argv, "--urdf", str(target)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in proc.stderr
    assert not target.exists()
