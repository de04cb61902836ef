"""Each report section module run on its own with the report's smallest settings (``--quick``).

The sections are taken from the registry by their ``--only`` keys (not by function name) and
checked against the published values with the tolerances the report itself uses: the number of
comparisons, which of them hold, that every one that does not hold names its errata entry, and a
few values by name. Seed 5 is the lead's reference run (``ftd reproduce --quick --seed 5``).
"""

from __future__ import annotations

import math
from types import ModuleType

import pytest

from fault_tolerant_design.report import (
    sections_7r_arms,
    sections_design7r,
    sections_limits,
    sections_planar,
    sections_planar_designs,
    sections_positioning,
    sections_volumes,
)
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare
from fault_tolerant_design.report.sections import SECTIONS

SEED = 5


def _run(module: ModuleType, key: str, tmp_path) -> Section:
    fn = SECTIONS[key]
    assert fn.__module__ == module.__name__, (key, fn.__module__)
    section = fn(ReportContext(out_dir=tmp_path, quick=True, seed=SEED))
    assert isinstance(section, Section)
    assert section.key == key and section.title
    for fig in section.figures:
        assert (tmp_path / fig).stat().st_size > 1000, fig
    return section


def _by_item(section: Section) -> dict[str, Comparison]:
    items = {c.item: c for c in section.comparisons}
    assert len(items) == len(section.comparisons), "duplicate comparison items"
    return items


def _check_comparisons(section: Section, n: int, n_holding: int, n_withheld: int = 0) -> None:
    """Counts of comparisons; ``holds`` of numbers recomputed from the tolerance; every
    published value we do not reproduce names its errata entry."""
    comps = section.comparisons
    assert len(comps) == n
    assert sum(c.holds is True for c in comps) == n_holding
    assert sum(c.holds is None for c in comps) == n_withheld
    for c in comps:
        if c.difference is not None:  # numbers: holds iff |ours - published| <= tolerance
            assert compare(c.item, c.ours, c.published, c.tolerance).holds == c.holds, c.item
        if c.holds is False:
            assert c.errata, f"{c.item}: differs from the published value without an errata entry"


def _close(c: Comparison, value: float, tol: float) -> None:
    assert isinstance(c.ours, (int, float)), c
    assert math.isclose(float(c.ours), value, abs_tol=tol), (c.item, c.ours, value)


# -- sections_7r_arms -------------------------------------------------------------------------


def test_7r_arms_tables_11_and_13(tmp_path):
    t11 = _run(sections_7r_arms, "table11", tmp_path)
    _check_comparisons(t11, 28, 28)  # 7 joints x (alpha, a, d, theta), all within print
    items = _by_item(t11)
    assert items["Table 11: a_2 [m]"].published == 1.42
    _close(items["Table 11: a_2 [m]"], 1.419204374, 1e-8)
    assert items["Table 11: alpha_1 [deg]"].tolerance == 0.5

    t13 = _run(sections_7r_arms, "table13", tmp_path)
    _check_comparisons(t13, 28, 24)
    differing = {c.item for c in t13.comparisons if c.holds is False}
    assert differing == {
        "Table 13: alpha_3 [deg]",
        "Table 13: a_4 [m]",
        "Table 13: d_6 [m]",
        "Table 13: d_7 [m]",
    }


def test_7r_arms_modified_arm_and_pa10(tmp_path):
    mod = _run(sections_7r_arms, "modified_arm", tmp_path)
    _check_comparisons(mod, 29, 28)
    k125 = _by_item(mod)["K at eq (125) (integer-degree angles)"]
    assert k125.holds is False and "eq 125" in k125.errata
    _close(k125, 0.366752, 5e-7)

    pa10 = _run(sections_7r_arms, "pa10", tmp_path)
    _check_comparisons(pa10, 3, 3)
    items = _by_item(pa10)
    assert items["joints whose loss is rank-deficient at every sample"].ours == "4"
    assert abs(float(items["K at the Fig 36 pose"].ours)) < 1e-12  # type: ignore[arg-type]


# -- sections_design7r ------------------------------------------------------------------------


def test_design7r_anthropomorphic_sizing(tmp_path):
    s = _run(sections_design7r, "anthropomorphic", tmp_path)
    _check_comparisons(s, 5, 1)
    items = _by_item(s)
    assert items["sizing (eq 113): chosen a"].ours == 2.0
    assert items["sizing (eq 113): chosen d7"].ours == 0.0  # the published 1.0: errata 7.4.2
    _close(items["d7 sweep (eq 115): best K"], 0.38314, 5e-6)
    assert len(s.figures) == 2
    assert {"K", "chosen_a", "chosen_d7"} <= set(s.data)


# -- sections_limits --------------------------------------------------------------------------


def test_limits_joint_limits(tmp_path):
    s = _run(sections_limits, "joint_limits", tmp_path)
    assert s.comparisons == ()  # nothing published to compare with: data only
    d = s.data
    assert d["samples"] == 2000 and d["cloud"] == 2000 and d["poses"] == 4
    for robot in ("panda", "xarm7"):
        for task in ("full", "position"):
            for lim in ("URDF limits", "ignored"):
                row = d[f"{robot}/{task}/{lim}"]
                assert 0.0 <= row["K_mean"] <= row["K_q99"] <= row["K_best"] <= 1.0
                assert 0.0 < row["K_mean_stderr"] < row["K_mean"]
    # Ignoring the limits, no manifold is capped by one.
    assert d["panda/manifolds/ignored/effort2"]["capped"] == 0.0
    assert d["panda/manifolds/URDF limits/effort2"]["reachable"] == 4


# -- sections_planar --------------------------------------------------------------------------


def test_planar_section_4_5_flat_region(tmp_path):
    s = _run(sections_planar, "section4_5", tmp_path)
    _check_comparisons(s, 3, 3)
    items = _by_item(s)
    sigma = items["max sigma_2 (joint 3 locked) over the flat region"]
    _close(sigma, 1 / math.sqrt(3), 1e-8)  # Section 4.5: 0.5774 printed
    assert sigma.tolerance == 5e-05
    start, end = items["flat region start [m]"], items["flat region end [m]"]
    assert float(start.ours) < float(end.ours)  # type: ignore[arg-type]
    assert s.figures == ("figures/sec4_5_flat_region.png",)


# -- sections_planar_designs ------------------------------------------------------------------


def test_planar_designs_tables_2_and_3(tmp_path):
    t2 = _run(sections_planar_designs, "table2", tmp_path)
    _check_comparisons(t2, 21, 21)
    items = _by_item(t2)
    assert items["number of distinct 3R arms"].ours == 4
    assert items["arm 1: column order"].ours == "J123"
    assert items["arm 1 (J123): theta_2 [deg]"].ours == pytest.approx(120.0, abs=1e-9)

    t3 = _run(sections_planar_designs, "table3", tmp_path)
    _check_comparisons(t3, 15, 15)
    assert _by_item(t3)["number of distinct 4R arms"].ours == 14


# -- sections_positioning ---------------------------------------------------------------------


def test_positioning_tables_5_6_and_figures(tmp_path):
    t5 = _run(sections_positioning, "table5", tmp_path)
    _check_comparisons(t5, 6, 6)
    item = _by_item(t5)["i = 2, alpha_2 = 0: (beta_2, beta_3) [deg]"]
    assert item.ours == "(30, 120), (210, 300)"

    t6 = _run(sections_positioning, "table6", tmp_path)
    _check_comparisons(t6, 8, 8)
    sizes = {c.item.split(" (")[0]: c.ours for c in t6.comparisons}
    assert sizes == {f"group {g}": v for g, v in enumerate([0, 0, 0, 8, 8, 8, 8, "infinite"], 1)}

    figs = _run(sections_positioning, "figs16_17", tmp_path)
    assert figs.comparisons == () and len(figs.figures) == 2
    a1 = figs.data["a1"]
    assert len(a1) == len(a1[0]) == 25  # the 15-degree grid of beta_1, beta_2
    assert a1[0][0] == pytest.approx(math.sqrt(3), abs=1e-8)
    assert min(min(row) for row in a1) == 0.0


# -- sections_volumes -------------------------------------------------------------------------


def test_volumes_tables_15_and_12(tmp_path):
    t15 = _run(sections_volumes, "table15", tmp_path)
    _check_comparisons(t15, 3, 3)
    items = _by_item(t15)
    _close(items["7r_eq98_min R_max [m]"], 6.0, 0.05)
    _close(items["7r_eq99 R_max [m]"], 8.7, 0.05)

    t12 = _run(sections_volumes, "table12", tmp_path)
    _check_comparisons(t12, 8, 5)
    items = _by_item(t12)
    assert items["ordering manifolds >= gradient >= pseudoinverse, V_FT3d"].ours == "holds"
    assert items["ordering manifolds >= gradient >= pseudoinverse, V_FT"].ours == "holds"
    assert {c.item for c in t12.comparisons if c.holds is False} == {
        "gradient V_FT3d [m^3]",
        "pseudoinverse V_FT3d [m^3]",
        "pseudoinverse V_FT [m^3 rad^3]",
    }


def test_volumes_appendix_f_figures(tmp_path):
    s = _run(sections_volumes, "appendix_f", tmp_path)
    assert s.comparisons == ()
    assert len(s.figures) == 4
    assert all(f.startswith("figures/appF_7r_eq98_min") for f in s.figures)
