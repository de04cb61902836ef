"""Fault-tolerance measures (Ch. 2.2): every printed K / sigma, routes, batching, invariances."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.core.measures import (
    failure_sets,
    fault_tolerance_index,
    isotropy_index,
    sigma_after_failure,
    singular_values,
)
from fault_tolerant_design.core.signed_permutations import apply_signed_permutation
from fault_tolerant_design.errors import InvalidArgumentError, InvalidJacobianError

r = math.sqrt


def test_eq32_optimal():
    # eq (34): every ^f sigma_2 = sqrt(1/3) = 0.57735 (printed to 5 decimals: +-1e-5).
    rep = measure(named_jacobian("eq32"))
    assert rep.K == pytest.approx(0.57735, abs=1e-5)
    np.testing.assert_allclose(rep.sigma_after_failure, r(1 / 3), atol=1e-12)
    assert len(rep.critical) == 3
    assert rep.optimal and rep.isotropic and rep.reasons == ()
    assert rep.bound == pytest.approx(rep.K, abs=1e-12)  # eq (6) attained


def test_eq46_optimal():
    # eq (48): K_max = 1/2, exact.
    rep = measure(named_jacobian("eq46"))
    assert rep.K == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(rep.sigma_after_failure, 0.5, atol=1e-12)
    assert rep.optimal
    assert rep.bound == pytest.approx(0.5, abs=1e-12)


def test_eq98_printed_values():
    # Section 7.2, printed to 4 decimals (+-5e-5); the matrix itself is printed to 4 decimals.
    rep = measure(named_jacobian("eq98"))
    assert rep.K == pytest.approx(0.5196, abs=5e-5)
    assert rep.sigma[0] == pytest.approx(1.5829, abs=5e-5)
    assert rep.sigma[-1] == pytest.approx(1.4726, abs=5e-5)
    assert not rep.optimal and not rep.isotropic
    assert rep.bound is None
    assert any("not isotropic" in s for s in rep.reasons)
    # "the optimal value of K from (6) is 0.5774": sigma = sqrt(7/3), n = 7, m = 6.
    assert r(7 / 3) * r(1 / 7) == pytest.approx(0.5774, abs=5e-5)
    assert r(7 / 3) == pytest.approx(1.5275, abs=5e-5)


def test_eq99_printed_values():
    # Section 7.2: every ^f sigma_6 = 0.5714 (within 2e-4: the matrix is printed to 4 decimals),
    # sigma_1 = 1.6455 and sigma_6 = 1.4169 (4 decimals).
    rep = measure(named_jacobian("eq99"))
    assert rep.K == pytest.approx(0.5714, abs=5e-5)
    np.testing.assert_allclose(rep.sigma_after_failure, 0.5714, atol=2e-4)
    assert rep.sigma[0] == pytest.approx(1.6455, abs=5e-5)
    assert rep.sigma[-1] == pytest.approx(1.4169, abs=5e-5)


def test_eq97_canonical_isotropic():
    # eq (97) as printed has unit singular values and K = sqrt(1/7) = bound of eq (6);
    # the text's sigma = 1.5275 = sqrt(7/3) is the revolute scaling (docs/errata.md).
    J = named_jacobian("eq97")
    rep = measure(J)
    np.testing.assert_allclose(rep.sigma, 1.0, atol=1e-12)
    assert rep.K == pytest.approx(r(1 / 7), abs=1e-12)
    assert rep.optimal
    scaled = measure(r(7 / 3) * J)
    assert scaled.K == pytest.approx(0.5774, abs=5e-5)


def test_eq41_one_and_two_failures():
    J = named_jacobian("eq41")
    one = measure(J, 1)
    assert one.K == pytest.approx(r(1 / 2), abs=1e-12)  # sigma sqrt((n-m)/n), sigma = 1
    assert one.optimal
    two = measure(J, 2)
    # The mathematics: adjacent columns 45 deg apart, each of norm 1/sqrt2:
    # sigma_2 = sqrt((1 - cos 45)/2) = sin(22.5 deg). The text's (1/2)sqrt(1 - 1/sqrt2) = 0.2706
    # is sqrt(1/2) times this (docs/errata.md).
    assert two.K == pytest.approx(math.sin(math.radians(22.5)), abs=1e-12)
    assert two.K == pytest.approx(0.38268, abs=1e-5)
    assert 0.5 * r(1 - 1 / r(2)) == pytest.approx(two.K / r(2), abs=1e-12)
    assert set(two.critical) == {(1, 2), (2, 3), (3, 4), (1, 4)}
    assert two.bound is None
    np.testing.assert_allclose(sorted(two.sigma_after_failure)[-2:], r(1 / 2), atol=1e-12)


def test_report_dict_keys():
    d = measure(named_jacobian("eq32")).to_dict()
    for key in (
        "K",
        "failures",
        "sigma",
        "sigma_after_failure",
        "critical",
        "isotropy",
        "bound",
        "optimal",
        "reasons",
        "tolerance",
        "rank_deficient",
    ):
        assert key in d
    assert d["sigma_after_failure"][0] == {"locked": [1], "sigma_min": pytest.approx(r(1 / 3))}
    assert d["critical"] == [[1], [2], [3]]


def test_rank_deficient_is_valid_and_reported():
    rng = np.random.default_rng(3)
    J = rng.standard_normal((3, 2)) @ rng.standard_normal((2, 5))  # rank 2 < m = 3
    rep = measure(J)
    assert rep.rank_deficient and not rep.optimal and not rep.isotropic
    assert rep.K <= 1e-14
    assert any("rank deficient" in s and "K = 0" in s for s in rep.reasons)
    assert fault_tolerance_index(J) <= 1e-14
    assert measure(np.zeros((2, 3))).K == 0.0


def test_structural_zero_after_failure():
    # Column 3 alone spans the y direction: locking it leaves K = 0 exactly (SVD recheck).
    J = np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
    saf = sigma_after_failure(J)
    assert saf[2] == pytest.approx(0.0, abs=1e-15)
    assert fault_tolerance_index(J) <= 1e-15


def test_small_values_accurate():
    # Near K = 0 the eigenvalue routes lose relative accuracy; the SVD recheck restores it.
    rng = np.random.default_rng(5)
    J = rng.standard_normal((20, 6, 7))
    J[:, :, 6] = J[:, :, 5] + 1e-9 * rng.standard_normal((20, 6))  # near-parallel pair
    J[:, :, 4] = J[:, :, 3] + 1e-9 * rng.standard_normal((20, 6))
    auto = sigma_after_failure(J)
    svd = sigma_after_failure(J, method="svd")
    np.testing.assert_allclose(auto, svd, rtol=1e-9, atol=1e-22)


@pytest.mark.parametrize("shape", [(50, 6, 7), (40, 2, 3), (40, 3, 4), (30, 1, 3), (20, 6, 9)])
def test_routes_agree(shape):
    rng = np.random.default_rng(sum(shape))
    J = rng.standard_normal(shape)
    ref = sigma_after_failure(J, method="svd")
    for method in ("auto", "secular", "gram"):
        np.testing.assert_allclose(sigma_after_failure(J, method=method), ref, atol=1e-10)
    # Singular inputs: a repeated column, a zero column, an isotropic J.
    Jd = J.copy()
    Jd[..., -1] = Jd[..., 0]
    np.testing.assert_allclose(
        sigma_after_failure(Jd), sigma_after_failure(Jd, method="svd"), atol=1e-12
    )
    Jd[..., 1] = 0.0
    np.testing.assert_allclose(
        sigma_after_failure(Jd), sigma_after_failure(Jd, method="svd"), atol=1e-12
    )


def test_numba_route_agrees():
    # The compiled route (compiled on first use) against SVD, including singular inputs.
    import numba  # a hard dependency: a broken install fails here, it is not skipped

    assert numba.__version__
    rng = np.random.default_rng(21)
    cases = [rng.standard_normal(s) for s in ((200, 6, 7), (50, 2, 3), (20, 1, 3), (30, 3, 5))]
    iso = np.linalg.qr(rng.standard_normal((20, 7, 7)))[0][:, :6, :]
    low = rng.standard_normal((20, 6, 3)) @ rng.standard_normal((20, 3, 7))  # rank 3
    dup = rng.standard_normal((20, 6, 7))
    dup[..., 6] = dup[..., 5]
    for J in [*cases, iso, low, dup, np.zeros((2, 6, 7))]:
        np.testing.assert_allclose(
            sigma_after_failure(J, method="numba"),
            sigma_after_failure(J, method="svd"),
            atol=1e-12,
        )
    assert fault_tolerance_index(named_jacobian("eq32"), method="numba") == pytest.approx(
        r(1 / 3), abs=1e-12
    )


@pytest.mark.parametrize(("n", "k"), [(4, 1), (5, 1), (5, 2), (6, 2)])
def test_closed_form_route_agrees(n, k):
    # The 3-row closed-form route (positioning arms) against SVD, singular inputs included.
    rng = np.random.default_rng(10 * n + k)
    J = rng.standard_normal((300, 3, n))
    dup = J[:40].copy()
    dup[..., -1] = dup[..., 0]
    for A in (J, dup, np.zeros((2, 3, n)), named_jacobian("eq46")):
        np.testing.assert_allclose(
            sigma_after_failure(A, k, method="closed-form"),
            sigma_after_failure(A, k, method="svd"),
            atol=1e-12,
        )


def test_isotropic_stack_secular_exact():
    rng = np.random.default_rng(8)
    Q = np.linalg.qr(rng.standard_normal((30, 7, 7)))[0][:, :6, :]
    np.testing.assert_allclose(
        sigma_after_failure(Q), sigma_after_failure(Q, method="svd"), atol=1e-12
    )


@pytest.mark.parametrize("k", [0, 1, 2, 3, 4])
def test_any_k_batched(k):
    rng = np.random.default_rng(k)
    J = rng.standard_normal((3, 4, 2, 5))
    saf = sigma_after_failure(J, k)
    assert saf.shape == (3, 4, math.comb(5, k))
    K = fault_tolerance_index(J, k)
    assert K.shape == (3, 4)
    sets = failure_sets(5, k)
    for idx in np.ndindex(3, 4):
        for c, fs in enumerate(sets):
            R = np.delete(J[idx], fs, axis=1)
            want = np.linalg.svd(R, compute_uv=False)[1] if R.shape[1] >= 2 else 0.0
            assert saf[idx][c] == pytest.approx(want, abs=1e-12)
    if k == 4:
        assert np.all(saf == 0.0)  # n - k < m: one column cannot span the plane


def test_failure_sets_order():
    np.testing.assert_array_equal(failure_sets(4, 2)[:3], [[0, 1], [0, 2], [0, 3]])
    assert failure_sets(7, 1).shape == (7, 1)


def test_isotropy_and_singular_values():
    J = named_jacobian("eq98")
    s = singular_values(J)
    assert isotropy_index(J) == pytest.approx(s[-1] / s[0])
    assert isotropy_index(np.zeros((2, 3))) == 0.0
    assert isotropy_index(np.zeros((4, 2, 3))).shape == (4,)


@pytest.mark.parametrize(
    ("J", "k", "err"),
    [
        (np.zeros((3, 3)), 1, InvalidJacobianError),  # n <= m
        (np.zeros((3, 2)), 1, InvalidJacobianError),
        (np.zeros(3), 1, InvalidJacobianError),  # wrong array rank
        (np.array([[1.0, np.nan, 0.0]]), 1, InvalidJacobianError),
        (np.ones((2, 3)), 3, InvalidArgumentError),  # k >= n
        (np.ones((2, 3)), -1, InvalidArgumentError),
        (np.ones((2, 3)), 1.5, InvalidArgumentError),
    ],
)
def test_bad_input(J, k, err):
    with pytest.raises(err) as e:
        fault_tolerance_index(J, k)
    assert e.value.value is not None
    with pytest.raises(err):
        measure(J, k)


def test_bad_options():
    J = named_jacobian("eq32")
    with pytest.raises(InvalidArgumentError) as e:
        sigma_after_failure(J, method="fast")  # type: ignore[arg-type]
    assert e.value.value == "fast"
    with pytest.raises(InvalidArgumentError):
        sigma_after_failure(named_jacobian("eq41"), 2, method="secular")
    with pytest.raises(InvalidArgumentError):
        sigma_after_failure(named_jacobian("eq41"), 2, method="numba")
    with pytest.raises(InvalidArgumentError) as e:
        sigma_after_failure(named_jacobian("eq98"), method="closed-form")  # 6 rows
    assert "3-row" in str(e.value)
    for tol in (0, 1, -1e-3, True):
        with pytest.raises(InvalidArgumentError):
            measure(J, tolerance=tol)
    with pytest.raises(InvalidArgumentError):
        measure(J, 0)  # measure needs at least one failure
    with pytest.raises(InvalidArgumentError):
        measure(J, True)


def _orthogonal(rng, m):
    Q, R = np.linalg.qr(rng.standard_normal((m, m)))
    return Q * np.sign(np.diag(R))


def _signed_perm(rng, n):
    return tuple(
        int(s * (p + 1)) for s, p in zip(rng.choice([-1, 1], n), rng.permutation(n), strict=True)
    )


_named = st.sampled_from(["eq32", "eq41", "eq46", "eq97", "eq98", "eq99"])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), name=_named, k=st.integers(1, 2))
def test_invariance_under_rotation_and_similarity(seed, name, k):
    rng = np.random.default_rng(seed)
    J = named_jacobian(name) if seed % 3 else rng.standard_normal((3, 5))
    m, n = J.shape
    a = measure(J, k)
    J2 = _orthogonal(rng, m) @ apply_signed_permutation(J, _signed_perm(rng, n))
    b = measure(J2, k)
    assert b.K == pytest.approx(a.K, abs=1e-12)
    assert (b.optimal, b.isotropic, b.equal_column_norms, b.equal_null_row_norms) == (
        a.optimal,
        a.isotropic,
        a.equal_column_norms,
        a.equal_null_row_norms,
    )
    np.testing.assert_allclose(np.sort(b.sigma_after_failure), np.sort(a.sigma_after_failure))


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(1, 6),
    extra=st.integers(1, 3),
    sigma=st.floats(0.1, 10),
)
def test_isotropic_never_exceeds_bound(seed, m, extra, sigma):
    # eq (6): for isotropic J, K <= sigma sqrt((n-m)/n).
    rng = np.random.default_rng(seed)
    n = m + extra
    J = sigma * np.linalg.qr(rng.standard_normal((n, n)))[0][:m]  # orthonormal rows, scaled
    rep = measure(J)
    assert rep.isotropic and rep.bound is not None
    assert rep.bound == pytest.approx(sigma * math.sqrt((n - m) / n), rel=1e-12)
    assert rep.K <= rep.bound * (1 + 1e-12)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(1, 6),
    extra=st.integers(1, 3),
    batch=st.integers(1, 40),
    k=st.integers(1, 2),
)
def test_stack_equals_members(seed, m, extra, batch, k):
    rng = np.random.default_rng(seed)
    n = m + extra
    k = min(k, n - 1)
    J = rng.standard_normal((batch, m, n))
    if batch > 2:
        J[1] = J[0] @ np.diag(rng.choice([0.0, 1.0], n))  # some rank-deficient members
    K = fault_tolerance_index(J, k)
    for i in range(batch):
        assert K[i] == pytest.approx(fault_tolerance_index(J[i], k), abs=1e-12)
        assert K[i] == pytest.approx(measure(J[i], k).K, abs=1e-12)


def test_too_many_failures_reported():
    # Two locked joints of a planar 3R leave one column: K = 0 structurally, not optimal.
    rep = measure(named_jacobian("eq32"), 2)
    assert rep.K == 0.0 and not rep.optimal
    assert any("only 1 column(s) remain" in s for s in rep.reasons)


@pytest.mark.parametrize(("m", "n", "k"), [(6, 7, 1), (3, 4, 1), (3, 5, 2), (2, 4, 2)])
def test_relative_manipulability_is_null_space_determinant(m, n, k):
    # prod sigma(^F J)^2 / prod sigma(J)^2 = det(P_N[F, F]) (matrix determinant lemma), with
    # P_N = I - J^+ J; for k = 1 that is the squared norm of row f of a null-space basis.
    from fault_tolerant_design.core.local_measures import (
        relative_manipulability,
        relative_manipulability_after_failure,
    )

    rng = np.random.default_rng(m * n + k)
    J = rng.standard_normal((50, m, n))
    P = np.eye(n) - np.linalg.pinv(J) @ J
    sets = failure_sets(n, k)
    ref = np.stack([np.sqrt(np.linalg.det(P[:, F][:, :, F])) for F in sets], axis=-1)
    np.testing.assert_allclose(relative_manipulability_after_failure(J, k), ref, atol=1e-12)
    np.testing.assert_allclose(relative_manipulability(J, k), ref.min(-1), atol=1e-12)
    # ... and the definition itself, the ratio of singular-value products (an SVD per set)
    s = np.prod(np.linalg.svd(J, compute_uv=False), axis=-1)
    keep = [[c for c in range(n) if c not in F] for F in sets.tolist()]
    sF = np.stack([np.prod(np.linalg.svd(J[:, :, c], compute_uv=False), -1) for c in keep], -1)
    np.testing.assert_allclose(
        relative_manipulability_after_failure(J, k), sF / s[:, None], atol=1e-12
    )
    if k >= 2:  # n - k < m: no failure set leaves full rank
        assert np.all(relative_manipulability_after_failure(J[:, :, : m + 1], k) == 0)


def test_relative_manipulability_of_optimal_jacobians():
    # An optimally fault-tolerant J has equal null-space row norms sqrt((n - m) / n) (Sec 2.2),
    # so every single failure leaves the same ratio sqrt((n - m) / n).
    from fault_tolerant_design.core.local_measures import relative_manipulability_after_failure

    # eq32 is optimal (exact); eq98 (printed to 4 digits, not optimal) gives its null-space row
    # norms 0.345 .. 0.449 (what `ftd measure eq98` reports).
    v = relative_manipulability_after_failure(named_jacobian("eq32"), 1)
    np.testing.assert_allclose(v, np.sqrt(1 / 3), atol=1e-12)
    J98 = named_jacobian("eq98")
    rows = np.linalg.norm(np.linalg.svd(J98)[2][6:].T, axis=1)
    np.testing.assert_allclose(relative_manipulability_after_failure(J98, 1), rows, atol=1e-12)
    assert 0.34 < rows.min() < 0.35 and 0.44 < rows.max() < 0.45


def test_local_measure_dispatch_and_errors():
    from fault_tolerant_design.core.local_measures import local_measure

    J = np.random.default_rng(2).standard_normal((4, 3, 4))
    np.testing.assert_allclose(local_measure(J, "k"), fault_tolerance_index(J))
    own = local_measure(J, lambda A: np.linalg.svd(A, compute_uv=False)[:, -1])
    np.testing.assert_allclose(own, singular_values(J)[:, -1])
    with pytest.raises(InvalidArgumentError) as e:
        local_measure(J, "manipulability")  # type: ignore[arg-type]
    assert "k, relative-manipulability" in str(e.value)
    with pytest.raises(InvalidArgumentError):
        local_measure(J, lambda A: np.zeros(3))  # wrong shape


def test_cli_measure_relative_manipulability(capsys):
    import json

    from fault_tolerant_design.cli import main

    assert main(["measure", "eq32", "--measure", "relative-manipulability", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["measure"] == "relative-manipulability"
    assert d["value"] == pytest.approx(math.sqrt(1 / 3), abs=1e-12)  # optimal 2x3: sqrt(1/3)
    assert d["K"] == pytest.approx(math.sqrt(1 / 3), abs=1e-12)  # the K keys stay
    assert main(["measure", "eq32", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["measure"] == "k"
    assert main(["measure", "eq32", "--measure", "manipulability"]) == 2
    err = capsys.readouterr().err
    assert "k, relative-manipulability" in err and len(err.strip().splitlines()) == 1


def test_cli_analyze_measure(capsys):
    # `ftd analyze --measure relative-manipulability`: the K study unchanged, plus the measure on
    # the same samples; the design value equals the engine's at the design configuration.
    import json

    from fault_tolerant_design.cli import main
    from fault_tolerant_design.core.local_measures import relative_manipulability
    from fault_tolerant_design.engine.kinematics import Kinematics

    args = ["analyze", "planar4r_14", "--samples", "300", "--starts", "0", "--json"]
    assert main(args) == 0
    base = json.loads(capsys.readouterr().out)
    assert base["measure"] == "k" and "measure_summary" not in base
    assert main([*args, "--measure", "relative-manipulability"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["measure"] == "relative-manipulability"
    assert d["K_quantiles"] == base["K_quantiles"]  # same samples, same K study
    kin = Kinematics("planar4r_14", "planar")
    ref = float(relative_manipulability(kin.jacobian(kin.robot.design_q[None]))[0])
    assert d["measure_summary"]["design"] == pytest.approx(ref, abs=1e-12)
    q = d["measure_summary"]["quantiles"]
    assert 0.0 <= q["0.5"] <= q["0.9"] <= q["1"] <= 1.0
    assert main(["analyze", "planar4r_14", "--measure", "bogus"]) == 2
    assert "k, relative-manipulability" in capsys.readouterr().err
