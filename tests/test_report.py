"""`ftd reproduce`: report files, determinism of results.json, comparisons."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.report.base import ReportContext, Section, compare
from fault_tolerant_design.report.render import section_markdown
from fault_tolerant_design.report.runner import reproduce, section_names

ROOT = Path(__file__).resolve().parents[1]

#: Every item issue 8 lists, by section key.
REQUIRED = [
    "jacobians",
    "table2",
    "table3",
    "planar3r",
    "section4_5",
    "table4",
    "table5",
    "table6",
    "figs16_17",
    "table7",
    "table8",
    "table11",
    "table13",
    "modified_arm",
    "pa10",
    "catalog",
]


def test_compare_decides_holds():
    assert compare("x", 0.57735, 0.57735, 5e-6).holds is True
    assert compare("x", 0.58, 0.57735, 5e-6).holds is False
    assert compare("x", 0.58, None, 5e-6).holds is None  # withheld
    assert compare("x", "J123", "J123", None).holds is True


def test_withheld_values_are_shown_as_withheld():
    s = Section("k", "T", comparisons=(compare("FT %", 12.5, None, 1.0, "b"),))
    md = section_markdown(s)
    assert "[withheld]" in md and "| withheld |" in md


def test_derived_seeds_are_deterministic_and_distinct(tmp_path):
    a = ReportContext(tmp_path, True, 7)
    b = ReportContext(tmp_path, True, 7)
    assert a.derive_seed("table7", 4) == b.derive_seed("table7", 4)
    assert a.derive_seed("table7", 4) != a.derive_seed("table7", 5)
    assert a.derive_seed("x") != ReportContext(tmp_path, True, 8).derive_seed("x")


def test_unknown_section_is_an_error():
    with pytest.raises(InvalidArgumentError, match="valid:"):
        reproduce("/tmp/unused", only=["nope"])


def test_every_listed_section_is_registered():
    assert set(REQUIRED) <= set(section_names())


def test_jacobian_section_and_files(tmp_path):
    res = reproduce(tmp_path, quick=True, only=["jacobians"])
    assert (tmp_path / "report.md").read_text().startswith("# fault_tolerant_design")
    assert "<table>" in (tmp_path / "report.html").read_text()
    data = json.loads((tmp_path / "results.json").read_text())
    items = {c["item"]: c for c in data["sections"]["jacobians"]["comparisons"]}
    # eq (34): K = sqrt(1/3), printed to 5 decimals.
    assert items["K of eq32"]["holds"] is True
    assert res.n_items == len(items)


@pytest.mark.slow
def test_quick_report_complete_and_results_json_identical_across_runs(tmp_path):
    """Two --quick runs with the same seed (run concurrently), one serial and one on two worker
    processes: identical results.json; every section of issue 8 present with numbers, figures,
    the URDF catalog and MeshCat pages."""
    a, b = tmp_path / "a", tmp_path / "b"
    cmd = [sys.executable, "-m", "fault_tolerant_design", "reproduce", "--quick", "--seed", "7"]
    procs = [
        subprocess.Popen(
            [*cmd, "--out", str(d), "--workers", str(w)],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for d, w in ((a, 1), (b, 2))
    ]
    outs = [p.communicate(timeout=900) for p in procs]
    for p, (out, err) in zip(procs, outs, strict=True):
        assert p.returncode == 0, err[-2000:]
        assert "published values reproduced" in out
    assert (a / "results.json").read_bytes() == (b / "results.json").read_bytes()
    data = json.loads((a / "results.json").read_text())
    assert data["seed"] == 7 and data["quick"] is True
    sections = data["sections"]
    for key in REQUIRED:
        assert key in sections, key
        s = sections[key]
        numbers = [c for c in s["comparisons"] if c["ours"] is not None]
        assert numbers or s["figures"] or s["data"], key
        for fig in s["figures"]:
            assert (a / fig).stat().st_size > 1000, fig
    for key in REQUIRED:
        if key not in ("figs16_17", "catalog"):
            assert sections[key]["comparisons"], key
    # Published values: eq (34) K, Table 6 sizes and Table 8 exact DH hold in --quick too.
    holds = {c["item"]: c["holds"] for s in sections.values() for c in s["comparisons"]}
    assert holds["K of eq32"] is True
    assert all(v for k, v in holds.items() if k.startswith("group") and k.endswith("size"))
    assert all(v for k, v in holds.items() if k.startswith("Table 8 from J(beta)"))
    # Monte Carlo sections record seeds, sample counts and standard errors.
    row = sections["table7"]["data"]["rows"]["6"]
    assert {"seed", "n_points", "n_reachable", "W_K_stderr_pct"} <= set(row)
    assert row["reference_search"]["n_starts"] == 5  # the reference's own search beside it
    assert (a / "urdf" / "planar3r_1.urdf").exists()
    assert list((a / "viewer").glob("*.html"))
    md = (a / "report.md").read_text()
    assert "[withheld]" in md  # Table 4 withholds most of its values
    timings = json.loads((a / "timings.json").read_text())
    assert set(timings) == set(sections)
