"""``ftd measure`` and ``ftd planar-designs``: JSON keys, printed values, bad input."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.report import published as P

ROOT = Path(__file__).parents[1]


def run_json(capsys, *argv):
    assert main([*argv, "--json"]) == 0
    out = capsys.readouterr().out
    return json.loads(out)


def test_measure_eq32_json(capsys):
    d = run_json(capsys, "measure", "eq32")
    assert d["K"] == pytest.approx(0.57735, abs=1e-5)  # eq (34), 5 printed decimals
    vals = [x["sigma_min"] for x in d["sigma_after_failure"]]
    assert len(vals) == 3 and max(vals) - min(vals) < 1e-12
    assert [x["locked"] for x in d["sigma_after_failure"]] == [[1], [2], [3]]
    assert d["optimal"] is True and d["reasons"] == []
    assert d["critical"] == [[1], [2], [3]]
    assert d["isotropy"] == pytest.approx(1.0)
    assert d["bound"] == pytest.approx(math.sqrt(1 / 3))
    assert d["failures"] == 1 and len(d["sigma"]) == 2


def test_measure_named_printed_values(capsys):
    d = run_json(capsys, "measure", "eq46")
    assert d["K"] == pytest.approx(0.5, abs=1e-12) and d["optimal"] is True  # eq (48)
    d = run_json(capsys, "measure", "eq98")  # Section 7.2, 4 decimals
    assert d["K"] == pytest.approx(0.5196, abs=5e-5)
    assert d["sigma"][0] == pytest.approx(1.5829, abs=5e-5)
    assert d["sigma"][5] == pytest.approx(1.4726, abs=5e-5)
    assert d["optimal"] is False and d["bound"] is None and d["reasons"]
    d = run_json(capsys, "measure", "eq99")  # 0.5714 for every f, within 2e-4
    assert d["K"] == pytest.approx(0.5714, abs=5e-5)
    assert all(abs(x["sigma_min"] - 0.5714) <= 2e-4 for x in d["sigma_after_failure"])


def test_measure_eq41_two_failures(capsys):
    # The mathematics gives sin(22.5 deg) = 0.38268; Section 5.4 prints (1/2)sqrt(1 - 1/sqrt2)
    # = 0.2706 (docs/errata.md).
    d = run_json(capsys, "measure", "eq41", "--failures", "2")
    assert d["K"] == pytest.approx(math.sin(math.radians(22.5)), abs=1e-12)
    assert d["K"] != pytest.approx(P.NAMED_JACOBIAN_K["eq41 (2 failures)"]["K"], abs=1e-3)
    assert len(d["sigma_after_failure"]) == 6
    assert sorted(d["critical"]) == [[1, 2], [1, 4], [2, 3], [3, 4]]
    assert d["bound"] is None


def test_measure_table_output(capsys):
    assert main(["measure", "eq32"]) == 0
    out = capsys.readouterr().out
    assert "K = 0.57735" in out and "optimally fault tolerant: yes" in out
    assert main(["measure", "eq98"]) == 0
    out = capsys.readouterr().out
    assert "not isotropic" in out and "optimally fault tolerant: no" in out


def test_measure_rank_deficient_file(tmp_path, capsys):
    f = tmp_path / "sing.json"
    f.write_text(json.dumps([[1, 2, 3, 4], [2, 4, 6, 8]]))
    d = run_json(capsys, "measure", str(f))
    assert d["K"] <= 1e-15 and d["rank_deficient"] is True and d["optimal"] is False
    assert any("rank deficient" in s for s in d["reasons"])
    assert main(["measure", str(f)]) == 0
    assert "rank-deficient" in capsys.readouterr().out


def test_planar_designs_eq32_json(capsys):
    d = run_json(capsys, "planar-designs", "eq32")
    designs = d["designs"]
    assert [x["number"] for x in designs] == [1, 2, 3, 4]
    for x, (_label, theta, links) in zip(designs, P.TABLE_2, strict=True):  # Table 2
        np.testing.assert_allclose(x["theta_deg"], theta, atol=1e-9)
        np.testing.assert_allclose(x["link_lengths"], links, atol=1e-12)
        assert x["reach"] == pytest.approx(sum(links))
        assert len(x["permutations"]) == 12
        assert all(sorted(abs(c) for c in p) == [1, 2, 3] for p in x["permutations"])


def test_planar_designs_eq41(capsys):
    d = run_json(capsys, "planar-designs", "eq41")
    designs = d["designs"]
    assert len(designs) == 14
    for x, row in zip(designs, P.TABLE_3_LINKS, strict=True):  # Table 3
        np.testing.assert_allclose(x["link_lengths"], row, atol=1e-12)
    assert main(["planar-designs", "eq41"]) == 0
    out = capsys.readouterr().out
    assert "14 distinct planar arm(s)" in out and "J1234" in out


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["measure", "eq33"], "neither a built-in Jacobian"),
        (["measure", "eq91"], "redundant"),  # 6 x 4: n <= m
        (["measure", "eq32", "--failures", "3"], "1..2"),  # k >= n
        (["planar-designs", "eq46"], "2 rows"),
        (["planar-designs", "nofile.npy"], "nofile.npy"),
    ],
)
def test_bad_input_one_line(capsys, argv, fragment):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and fragment in err and err.startswith(f"ftd {argv[0]}: error:")


@pytest.mark.parametrize(
    ("name", "content"),
    [
        ("empty.json", ""),
        ("empty.csv", "\n"),
        ("bad.json", "{not json"),
        ("nan.json", "[[1, NaN, 0], [0, 1, 1]]"),
        ("cube.json", "[[[1, 2, 3], [1, 2, 3]]]"),
    ],
)
def test_bad_files_one_line(tmp_path, capsys, name, content):
    f = tmp_path / name
    f.write_text(content)
    for cmd in ("measure", "planar-designs"):
        assert main([cmd, str(f)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "Traceback" not in err


def test_subprocess_exit_code_and_no_traceback(tmp_path):
    f = tmp_path / "wide.npy"
    np.save(f, np.zeros((3, 2)))
    p = subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", "measure", str(f)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2
    assert p.stdout == "" and "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    p = subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", "planar-designs", "eq32", "--json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0 and len(json.loads(p.stdout)["designs"]) == 4
