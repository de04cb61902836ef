"""Section 7.4.2: Table 17's arm, eq 113 sizing, the eq 115 d7 sweep, eq 125, the PA-10."""

import json

import numpy as np
import pytest

from fault_tolerant_design.analysis.anthropomorphic import (
    PA10,
    d7_sweep,
    modified_arm,
    sizing_sweep,
)
from fault_tolerant_design.cli import main
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.design.dh import dh_jacobian
from fault_tolerant_design.errors import InvalidArgumentError


def test_table_17_parameterisation_matches_catalog_tables():
    t18 = catalog_dh("modified_arm")
    m = modified_arm(2.0, 1.1, [0, 23, 132, 316, 307, 273, 114])
    for k in ("alpha", "a", "d", "theta"):
        np.testing.assert_allclose(getattr(m, k), getattr(t18, k), atol=1e-12)
    for k in ("alpha", "a", "d", "theta"):
        np.testing.assert_allclose(getattr(PA10, k), getattr(catalog_dh("pa10"), k), atol=1e-12)
    # Table 18 at the printed eq 125 angles: K = 0.36675 (printed 0.3672; docs/errata.md).
    assert abs(float(fault_tolerance_index(dh_jacobian(m))) - 0.36675) <= 5e-6


def test_sizing_sweep_chooses_a_2_with_standard_errors():
    s = sizing_sweep(configurations=6000, chunk=2000, seed=3)
    assert len(s.a) == 33 and s.configurations == 6000
    assert s.a[s.chosen] == 2.0  # Section 7.4.2 chooses a = 2
    # (98)'s average singular value (eq 113 at the design point).
    assert s.target == pytest.approx(1.5269, abs=5e-5)
    # sigma_ave grows with d7 for every a (common random numbers make the trend exact here).
    for k in range(3):
        assert np.all(np.diff(s.sigma_mean[11 * k : 11 * k + 11]) > 0)
    assert np.all(s.sigma_stderr > 0) and np.all(s.sigma_stderr < 0.01)
    # The result is a sum over chunks: chunking changes nothing but rounding.
    s2 = sizing_sweep(configurations=6000, chunk=3000, seed=3)
    assert s2.chosen == s.chosen


def test_d7_sweep_records_search_effort():
    d = d7_sweep(d7_values=(0.5, 1.1), cloud=2000, starts=8, iterations=50, seed=2)
    assert d.K.shape == (2,) and d.q.shape == (2, 7) and d.starts == 8 and d.seed == 2
    assert np.all((d.K > 0) & (d.K < 0.5774))  # below the eq 6 bound
    kin_K = [
        float(fault_tolerance_index(dh_jacobian(modified_arm(2.0, dv, np.rad2deg(q)))))
        for dv, q in zip(d.d7, d.q, strict=True)
    ]
    np.testing.assert_allclose(kin_K, d.K, atol=1e-9)
    assert len(d.q_deg()) == 7 and all(0 <= x < 360 for x in d.q_deg())


def test_bad_input():
    with pytest.raises(InvalidArgumentError):
        modified_arm(0.0, 1.0)
    with pytest.raises(InvalidArgumentError):
        sizing_sweep(configurations=0)


def test_cli_contract(capsys):
    argv = ["anthropomorphic", "--configurations", "500", "--cloud", "300", "--starts", "2"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("sizing", "d7_sweep", "chosen_a", "chosen_d7", "K", "q_deg"):
        assert k in out
    assert len(out["sizing"]) == 33 and set(out["sizing"][0]) >= {"a", "d7", "sigma_mean"}
    assert len(out["d7_sweep"]) == 21 and set(out["d7_sweep"][0]) >= {"d7", "K"}
    with pytest.raises(SystemExit) as exc:  # argparse: one line, exit 2
        main(["anthropomorphic", "--starts", "0"])
    assert exc.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_design7r_report_sections_are_registered():
    from fault_tolerant_design.report.runner import section_names

    assert {"synthesis", "column_orders", "anthropomorphic"} <= set(section_names())
