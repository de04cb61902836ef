"""Synthesis of optimal revolute Jacobians (Section 7.2, eqs 98-99; Section 8.2's 6 x 8) and the
equivalence study (clusters J2 = Q J1 S, alignment with the printed matrices)."""

import numpy as np
import pytest

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.signed_permutations import align_jacobians, apply_signed_permutation
from fault_tolerant_design.design.equivalence import synthesis_study
from fault_tolerant_design.design.synthesis import (
    approach_cost,
    eq6_bound,
    equality_constraints,
    random_revolute_jacobian,
    synthesize,
)
from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError


def _fd(f, x, h=1e-6):
    return np.array([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(len(x))]).T


@pytest.mark.parametrize("m, n", [(6, 7), (6, 8), (3, 4), (2, 3)])
@pytest.mark.parametrize("approach", ["isotropy", "max-k"])
def test_analytic_gradients_match_finite_differences(m, n, approach):
    x = random_revolute_jacobian(m, n, np.random.default_rng(3)).reshape(-1)
    x = x + 0.05 * np.random.default_rng(4).standard_normal(x.size)  # off the constraint set
    g = approach_cost(x, m, n, approach)[1]
    g_fd = _fd(lambda y: np.array([approach_cost(y, m, n, approach)[0]]), x)[0]
    np.testing.assert_allclose(g, g_fd, atol=1e-6)
    D = equality_constraints(x, m, n, approach)[1]
    D_fd = _fd(lambda y: equality_constraints(y, m, n, approach)[0], x)
    np.testing.assert_allclose(D, D_fd, atol=1e-6)


def test_random_start_is_revolute():
    J = random_revolute_jacobian(6, 7, np.random.default_rng(0))
    v, w = J[:3], J[3:]
    np.testing.assert_allclose(np.linalg.norm(v, axis=0), 1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1, atol=1e-12)
    np.testing.assert_allclose(np.sum(v * w, 0), 0, atol=1e-12)


@pytest.fixture(scope="module")
def study98():
    return synthesis_study(approach="isotropy", starts=3, seed=11)


@pytest.fixture(scope="module")
def study99():
    return synthesis_study(approach="max-k", starts=2, seed=12)


def test_approach_1_reaches_eq98(study98):
    b = study98.best
    assert study98.seed == 11 and len(study98.optima) == 3
    assert b.residual < 1e-10
    # Section 7.2 prints sigma_1 = 1.5829 and sigma_6 = 1.4726 (4 decimals: half a unit, 5e-5).
    assert abs(b.sigma[0] - 1.5829) <= 5e-5 and abs(b.sigma[-1] - 1.4726) <= 5e-5
    assert np.all(np.diff(b.sigma) <= 0)
    # Printed K = 0.5196; the converged optimum has K = 0.519856 and the printed matrix itself
    # 0.51961 (docs/errata.md: the print is the same Jacobian to 1.7e-4 per entry, and K moves
    # 2.4e-4 over that distance). Tolerance: 3e-4.
    assert abs(b.K - 0.5196) <= 3e-4
    assert abs(study98.printed.K_printed - 0.5196) <= 5e-5
    # Aligned with (98) up to Q J S: every entry within 3e-4 (4 printed decimals + convergence).
    assert study98.printed.max_entry_error <= 3e-4
    assert study98.printed.distance <= 1e-3


def test_approach_2_reaches_eq99(study99):
    b = study99.best
    assert b.residual < 1e-10
    # Section 7.2: ^f sigma_6 = 0.5714 for all f (printed to 4 decimals; the converged value is
    # 0.571461, docs/errata.md): within 1e-4, and all equal to 1e-9.
    np.testing.assert_allclose(b.sigma_after_failure, 0.5714, atol=1e-4)
    assert np.ptp(b.sigma_after_failure) <= 1e-9
    # sigma_1 = 1.6455, sigma_6 = 1.4169 printed.
    assert abs(b.sigma[0] - 1.6455) <= 1e-4 and abs(b.sigma[-1] - 1.4169) <= 1e-4
    assert study99.printed.max_entry_error <= 1e-3


def test_optima_form_one_family(study98, study99):
    for st in (study98, study99):
        assert len(st.clusters) == 1 and len(st.clusters[0].members) == len(st.optima)
        assert st.clusters[0].max_alignment_distance < 1e-5


def test_alignment_recovers_a_known_similarity():
    J = named_jacobian("eq99")
    Q, _ = np.linalg.qr(np.random.default_rng(5).standard_normal((6, 6)))
    J2 = Q @ apply_signed_permutation(J, (3, -1, 2, 7, -5, 4, 6))
    a = align_jacobians(J, J2, atol=1e-9)
    assert a is not None and a.distance < 1e-12
    assert a.columns == (3, -1, 2, 7, -5, 4, 6)
    assert align_jacobians(J, named_jacobian("eq98"), atol=1e-6) is None


@pytest.mark.parametrize("m, n", [(2, 3), (3, 4), (6, 8)])
def test_isotropic_revolute_optima_reach_the_eq6_bound(m, n):
    # For 2 x 3, 3 x 4 and 6 x 8 isotropic revolute Jacobians exist: K = sigma sqrt((n - m)/n).
    opt, _ = synthesize(rows=m, joints=n, approach="isotropy", starts=1, seed=1)
    assert opt[0].objective < 1e-12
    assert opt[0].K == pytest.approx(eq6_bound(m, n), abs=1e-6)
    assert eq6_bound(6, 8) == pytest.approx(np.sqrt(2 / 3))
    assert eq6_bound(6, 7) == pytest.approx(0.5774, abs=5e-5)  # Section 7.2 prints 0.5774


def test_bad_input():
    with pytest.raises(InvalidArgumentError, match="more joints than task rows"):
        synthesize(rows=6, joints=6)
    with pytest.raises(InvalidArgumentError, match="starts"):
        synthesize(starts=0)
    with pytest.raises(UnknownNameError, match="task rows"):
        synthesize(rows=4, joints=7)
    with pytest.raises(UnknownNameError, match="approach"):
        synthesize(approach="bogus")  # type: ignore[arg-type]


def test_8r_design_through_dh_urdf_and_analyze(tmp_path, capsys):
    import json

    from fault_tolerant_design.cli import main
    from fault_tolerant_design.design.catalog import write_design
    from fault_tolerant_design.design.reference_designs import order_design

    opt, _ = synthesize(rows=6, joints=8, approach="isotropy", starts=1, seed=1)
    J = opt[0].jacobian
    des = order_design("8r_test", "synth", J, tuple(range(1, 9)), 0.0, "test")
    urdf, _side = write_design(des, tmp_path)
    assert main(["analyze", str(urdf), "--samples", "200", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["dof"] == 8
    # At its design pose the arm has the synthesised Jacobian: K = the eq 6 bound sqrt(2/3).
    assert res["K_design"] == pytest.approx(np.sqrt(2 / 3), abs=1e-6)
