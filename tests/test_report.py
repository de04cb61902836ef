"""`ftd reproduce`: report files, determinism of results.json, comparisons."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.report import compare, reproduce, section_names

ROOT = Path(__file__).resolve().parents[1]


def test_compare_decides_holds():
    assert compare("x", 0.57735, 0.57735, 5e-6).holds is True
    assert compare("x", 0.58, 0.57735, 5e-6).holds is False
    assert compare("x", 0.58, None, 5e-6).holds is None  # withheld
    assert compare("x", "J123", "J123", None).holds is True


def test_unknown_section_is_an_error():
    with pytest.raises(InvalidArgumentError, match="valid:"):
        reproduce("/tmp/unused", only=["nope"])


def test_jacobian_section_and_files(tmp_path):
    res = reproduce(tmp_path, quick=True, only=["jacobians"])
    assert (tmp_path / "report.md").read_text().startswith("# fault_tolerant_design")
    assert "<table>" in (tmp_path / "report.html").read_text()
    data = json.loads((tmp_path / "results.json").read_text())
    items = {c["item"]: c for c in data["sections"]["jacobians"]["comparisons"]}
    # eq (34): K = sqrt(1/3), printed to 5 decimals.
    assert items["K of eq32"]["holds"] is True
    assert res.n_items == len(items)


def test_results_json_identical_across_runs(tmp_path):
    keys = [k for k in section_names()]
    a, b = tmp_path / "a", tmp_path / "b"
    cmd = [sys.executable, "-m", "fault_tolerant_design", "reproduce", "--quick", "--seed", "7"]
    subprocess.run(
        [*cmd, "--out", str(a), "--only", ",".join(keys)], cwd=ROOT, check=True, capture_output=True
    )
    subprocess.run(
        [*cmd, "--out", str(b), "--only", ",".join(keys)], cwd=ROOT, check=True, capture_output=True
    )
    assert (a / "results.json").read_bytes() == (b / "results.json").read_bytes()
