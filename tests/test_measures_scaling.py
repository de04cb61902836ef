"""Measures at the edges of floating point: one exact power-of-two scaling for every route.

Every batched measure (``fault_tolerance_index``, ``sigma_after_failure``, ``singular_values``,
``isotropy_index``, relative manipulability, ``measure``) scales each Jacobian by
``2**-e`` (``core.jacobians.unit_exponents``) before its kernel and scales values of degree 1
back exactly (``core.jacobians.from_unit``), refusing a value beyond the float64 range. The
reference is numpy's SVD of the reduced Jacobians (remove the failed columns, smallest
singular value, minimum over the failure sets).
"""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design import cli
from fault_tolerant_design.core.jacobians import from_unit, named_jacobian, unit_exponents
from fault_tolerant_design.core.local_measures import (
    relative_manipulability,
    relative_manipulability_after_failure,
)
from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.core.measures import (
    failure_sets,
    fault_tolerance_index,
    isotropy_index,
    sigma_after_failure,
    singular_values,
)
from fault_tolerant_design.errors import InvalidJacobianError

SHAPES = [(6, 7), (3, 4), (2, 3)]
FMAX = float(np.finfo(float).max)


def svd_sigma_after_failure(J: np.ndarray, k: int = 1) -> np.ndarray:
    """The reference: sigma_m of every reduced Jacobian by numpy's SVD, ``(..., C)``."""
    m, n = J.shape[-2:]
    if n - k < m:
        return np.zeros((*J.shape[:-2], len(failure_sets(n, k))))
    out = []
    for F in failure_sets(n, k):
        R = np.delete(J, F, axis=-1)
        out.append(np.linalg.svd(R, compute_uv=False)[..., m - 1])
    return np.stack(out, axis=-1)


def svd_k(J: np.ndarray, k: int = 1) -> np.ndarray:
    return np.min(svd_sigma_after_failure(J, k), axis=-1)


def methods(m: int, k: int = 1) -> list[str]:
    out = ["auto", "gram", "svd"] + (["secular"] if k == 1 else [])
    return out + (["closed-form"] if m == 3 else [])


def stack(shape: tuple[int, int], size: int = 40, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).standard_normal((size, *shape))


def assert_close_to_svd(K: np.ndarray, ref: np.ndarray, J: np.ndarray) -> None:
    """1e-12 relative where K >= 0.03 ||J||; else the kernels' documented absolute accuracy.

    The eigenvalue routes have an absolute error of ~eps ||J||^2 / K (core.measures): with
    K >= 0.03 ||J|| that is < 1e-12 K; smaller values are rechecked by SVD below 1e-3 ||J||,
    so the error stays below 1e-12 ||J|| at every K.
    """
    norm = np.linalg.norm(J, 2, axis=(-2, -1))
    well = ref >= 0.03 * norm
    np.testing.assert_allclose(K[well], ref[well], rtol=1e-12, atol=0)
    assert np.all(np.abs(K - ref) <= 1e-12 * norm)


# ---------------------------------------------------------------------------------------------
# The issue's examples: 6 x 7 scaled by 1e-90 (was 2.04e-91), 1e-200 (was 0), 1e200 (LinAlgError).
@pytest.mark.parametrize("factor", [1e-90, 1e-200, 1e200, 1e300, 1e-300])
@pytest.mark.parametrize("method", ["auto", "secular", "gram", "svd"])
def test_issue_examples_give_the_svd_answer(factor, method):
    J = stack((6, 7), 8, seed=3) * factor
    K = fault_tolerance_index(J, method=method)
    ref = svd_k(J)
    if method in ("auto", "svd"):  # rechecked routes: the SVD answer
        assert_close_to_svd(K, ref, J)
    else:  # raw eigenvalue routes: at any scale what they give at order one (their accuracy)
        J0 = stack((6, 7), 8, seed=3)
        p = int(np.round(np.log2(factor)))
        np.testing.assert_array_equal(
            fault_tolerance_index(np.ldexp(J0, p), method=method),
            np.ldexp(fault_tolerance_index(J0, method=method), p),
        )
        np.testing.assert_allclose(K, ref, rtol=1e-8)


def test_compiled_route_scales_too():
    J = stack((6, 7), 16, seed=4)
    for factor in (1e-300, 1e-90, 1e200, 1e300):
        K = fault_tolerance_index(J * factor, method="numba")
        assert_close_to_svd(K, svd_k(J * factor), J * factor)


# ---------------------------------------------------------------------------------------------
# Powers of two: the kernels see bit-identical matrices, so every value is exactly 2^k times.
@pytest.mark.parametrize("shape", SHAPES)
def test_power_of_two_scaling_is_exact_on_every_route(shape):
    J = stack(shape, 24, seed=5)
    m = shape[0]
    for method in methods(m):
        base = sigma_after_failure(J, method=method)
        baseK = fault_tolerance_index(J, method=method)
        for k2 in (-990, -700, -301, -1, 1, 300, 700, 1020):
            Js = np.ldexp(J, k2)
            np.testing.assert_array_equal(
                sigma_after_failure(Js, method=method), np.ldexp(base, k2)
            )
            np.testing.assert_array_equal(
                fault_tolerance_index(Js, method=method), np.ldexp(baseK, k2)
            )
        np.testing.assert_allclose(baseK, svd_k(J), rtol=1e-8)  # sanity of every route


@pytest.mark.parametrize("shape", SHAPES)
def test_powers_of_ten_over_the_float_range_match_svd(shape):
    J = stack(shape, 40, seed=6)
    for k10 in range(-300, 301, 25):
        Js = J * 10.0**k10
        ref = svd_k(Js)
        assert_close_to_svd(fault_tolerance_index(Js), ref, Js)
        if shape[0] == 3:
            assert_close_to_svd(fault_tolerance_index(Js, method="closed-form"), ref, Js)
        np.testing.assert_allclose(
            singular_values(Js), np.linalg.svd(Js, compute_uv=False), rtol=1e-13
        )
        np.testing.assert_allclose(isotropy_index(Js), isotropy_index(J), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("shape", SHAPES)
def test_two_failures_over_the_float_range(shape):
    m, n = shape
    J = stack((m, n + 1), 20, seed=7)  # n - 1 joints left after 2 failures: still redundant-ish
    for k10 in (-300, -150, -40, 0, 40, 150, 300):
        Js = J * 10.0**k10
        ref = svd_k(Js, 2)
        for method in ("auto", "svd") + (("closed-form",) if m == 3 else ()):
            assert_close_to_svd(fault_tolerance_index(Js, 2, method=method), ref, Js)


def test_near_singular_and_near_tied_inputs():
    rng = np.random.default_rng(8)
    J97 = named_jacobian("eq97")  # all seven failure values tied at sqrt(1/7) (eq 97)
    tied = J97 + 1e-13 * rng.standard_normal((10, 6, 7))
    sing = rng.standard_normal((10, 6, 7))
    sing[:, :, 6] = sing[:, :, 5] + 1e-10 * rng.standard_normal((10, 6))  # two near-equal columns
    sing[:, :, 0] = 0.0
    rank = rng.standard_normal((10, 6, 5)) @ rng.standard_normal((10, 5, 7))  # rank 5: K ~ eps
    for J in (tied, sing, rank):
        for factor in (2.0**-1000, 1e-300, 1e-150, 1.0, 1e150, 1e300, 2.0**1000):
            Js = J * factor
            ref = svd_sigma_after_failure(Js)
            for method in ("auto", "svd"):
                sig = sigma_after_failure(Js, method=method)
                norm = np.linalg.norm(Js, 2, axis=(-2, -1))[:, None]
                assert np.all(np.abs(sig - ref) <= 1e-12 * norm)
                assert_close_to_svd(fault_tolerance_index(Js, method=method), svd_k(Js), Js)


def test_relative_manipulability_is_scale_free():
    J = stack((6, 7), 20, seed=9)
    base = relative_manipulability_after_failure(J)
    base2 = relative_manipulability(J, 2)
    for factor in (1e-305, 1e-300, 1e-100, 1e100, 1e300, 2.0**1023, FMAX / 8):
        Js = J / np.max(np.abs(J)) * factor if factor > 1e300 else J * factor
        np.testing.assert_allclose(relative_manipulability_after_failure(Js), base, atol=1e-12)
        np.testing.assert_allclose(relative_manipulability(Js, 2), base2, atol=1e-12)
    np.testing.assert_array_equal(relative_manipulability_after_failure(np.ldexp(J, 900)), base)


# ---------------------------------------------------------------------------------------------
# Entries in [2^1023, 2^1024): the scale 2^1024 is not a float (was K = nan, "inf").
def test_unit_exponents_stay_finite_at_the_top_of_the_range():
    A = np.array([[[FMAX, 0.0, 1.0]], [[0.0, 0.0, 0.0]], [[5e-324, 0.0, 0.0]], [[0.75, 0, 0]]])
    e = unit_exponents(A)
    assert e.tolist() == [1023, 0, -1073, 0]
    assert np.all(np.isfinite(np.ldexp(1.0, e)))
    assert np.max(np.abs(np.ldexp(A, -e[:, None, None]))) < 2


def test_measure_near_max_float_gives_the_scaled_answer():
    factor = 1.7e308  # eq 32's entries reach 1.39e308 > 2^1023; sigma = 1.7e308 fits
    J = named_jacobian("eq32") * factor
    rep, ref = measure(J), measure(named_jacobian("eq32"))
    assert rep.K == pytest.approx(ref.K * factor, rel=1e-15)
    np.testing.assert_allclose(rep.sigma, svd_factor(J), rtol=1e-15)
    assert np.all(np.isfinite(rep.sigma)) and rep.optimal
    assert rep.bound == pytest.approx(ref.bound * factor, rel=1e-15)
    np.testing.assert_allclose(rep.sigma_after_failure, svd_sigma_after_failure(J), rtol=1e-15)


def svd_factor(J: np.ndarray) -> np.ndarray:
    return np.linalg.svd(J, compute_uv=False)


@pytest.mark.parametrize(
    "J, what",
    [
        (np.full((2, 3), FMAX), "sigma_1"),
        (named_jacobian("eq97") / np.max(np.abs(named_jacobian("eq97"))) * FMAX, "sigma_1"),
    ],
)
def test_values_beyond_float64_are_refused_with_one_line(J, what):
    with pytest.raises(InvalidJacobianError, match=rf"^{what} of this Jacobian is about .*e308"):
        measure(J)
    with pytest.raises(InvalidJacobianError, match=r"^sigma_1 .*beyond the float64 range"):
        singular_values(J)
    # ratios are representable: no refusal
    assert 0.0 <= float(isotropy_index(J)) <= 1.0
    assert np.all(np.isfinite(relative_manipulability_after_failure(J)))


def test_k_beyond_float64_is_refused_but_a_representable_k_is_returned():
    u = np.array([[1.0, 1.0, 0.1], [1.0, -1.0, 0.0]])  # locking joint 3 leaves sigma_2 = sqrt 2
    big = u * FMAX
    Ku = float(svd_k(u))  # ~0.07: K fits, one post-failure value does not
    assert float(fault_tolerance_index(big)) == pytest.approx(Ku * FMAX, rel=1e-12)
    with pytest.raises(InvalidJacobianError, match=r"^sigma_m after 1 locked joint"):
        sigma_after_failure(big)
    h = np.array([[1, 1, 1, 1, 1, 1, 1], [1, -1, 1, -1, 1, -1, 1]], dtype=float)  # rows of H8
    assert float(svd_k(h)) > 1.9  # K = 2 max|entry|: beyond float64 at entries 0.9 FMAX
    with pytest.raises(InvalidJacobianError, match=r"^K for 1 locked joint"):
        fault_tolerance_index(h * (0.9 * FMAX))


def test_from_unit_names_the_size():
    with pytest.raises(InvalidJacobianError, match=r"about 1\.798e308"):
        from_unit(np.array([1.0]), np.array(1024), "sigma_1")
    assert from_unit(np.array([0.5]), np.array(1024), "x")[0] == 2.0**1023


def test_cli_measure_near_max_float(tmp_path, capsys):
    ok = tmp_path / "eq32_big.npy"
    np.save(ok, named_jacobian("eq32") * 1.7e308)
    assert cli.main(["measure", str(ok), "--json"]) == 0
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert err == "" and d["K"] == pytest.approx(np.sqrt(1 / 3) * 1.7e308, rel=1e-15)
    assert all(np.isfinite(d["sigma"])) and d["optimal"] is True
    assert cli.main(["measure", str(ok)]) == 0
    out, _ = capsys.readouterr()
    assert "nan" not in out and "inf" not in out and "K = 9.81495e+307" in out
    bad = tmp_path / "full.npy"
    np.save(bad, np.full((6, 7), 1.797e308))
    assert cli.main(["measure", str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and "beyond the float64 range" in err


# ---------------------------------------------------------------------------------------------
# Generated cases: any shape, any scale from the subnormal range to the top; the answer of the
# SVD (to 1e-12 where well conditioned), or one refusal exactly when the true value overflows.
@settings(max_examples=200, deadline=None)
@given(
    shape=st.sampled_from(SHAPES),
    seed=st.integers(0, 2**32 - 1),
    exponent=st.integers(-1060, 1023),
    decimal=st.booleans(),
    k=st.sampled_from([1, 2]),
)
def test_generated_scalings_match_svd_or_refuse(shape, seed, exponent, decimal, k):
    m, n = shape
    Ju = np.random.default_rng(seed).uniform(-1.0, 1.0, (3, m, n))
    if decimal:
        J = Ju * 10.0 ** int(exponent * 0.30103)  # 1e-319 .. 1e307
    else:
        J = np.ldexp(Ju, exponent)
    assert np.all(np.isfinite(J))
    e = unit_exponents(J)
    ref_u = svd_k(np.ldexp(J, -e[:, None, None]), k)  # the true K, as mantissa x 2^e
    with np.errstate(over="ignore"):
        true = np.ldexp(ref_u, e)
    tiny = np.min(np.abs(J[J != 0]), initial=np.inf) < 1e-300  # stored entries subnormal
    if np.all(np.isfinite(true)) and np.max(true) < FMAX * (1 - 1e-12):
        K = fault_tolerance_index(J, k)
        if not tiny:
            assert_close_to_svd(K, svd_k(J, k), J)
        norm = np.linalg.norm(np.ldexp(J, -e[:, None, None]), 2, axis=(-2, -1))
        err = np.abs(np.ldexp(K, -e) - ref_u)  # in the scaled units: no subnormal rounding
        assert np.all(err <= 1e-12 * norm + np.ldexp(2.0**-1074, -e))
    elif np.any(np.ldexp(ref_u, e - 1) > FMAX / 2 * (1 + 1e-12)):
        with pytest.raises(InvalidJacobianError, match=r"^K for .*beyond the float64 range"):
            fault_tolerance_index(J, k)
    if not tiny:
        with np.errstate(over="ignore"):
            s_ref = np.linalg.svd(J, compute_uv=False)
        if np.all(s_ref < FMAX * (1 - 1e-12)):
            np.testing.assert_allclose(singular_values(J), s_ref, rtol=1e-13)
        elif np.any(~np.isfinite(s_ref)):
            with pytest.raises(InvalidJacobianError, match=r"^sigma_1 .*beyond the float64"):
                singular_values(J)


# ---------------------------------------------------------------------------------------------
# The engine: the URDF gate bounds lengths from above only, so an arm of 1e-90 m reaches the
# batched K; below 2^-128 m it takes the scaled route of core.measures.
@pytest.mark.parametrize("length", ["1e-90", "1e-200", "1e-300"])
def test_engine_k_of_a_tiny_arm_matches_svd(length, tmp_path):
    from fuzz_inputs import planar3r_urdf

    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.loading import load_robot

    text = planar3r_urdf(**{str(i): {"xyz": f"{length} 0 0"} for i in (2, 3)})
    path = tmp_path / "tiny.urdf"
    path.write_text(
        text.replace('<origin xyz="1 0 0"/></joint>', f'<origin xyz="{length} 0 0"/></joint>')
    )
    kin = Kinematics(load_robot(str(path)), task="planar")
    Q = np.random.default_rng(10).uniform(-3, 3, (200, 3))
    J = kin.jacobian(Q)
    assert np.max(np.abs(J)) < 1e-80
    assert_close_to_svd(kin.fault_tolerance(Q), svd_k(J), J)
    K, G = kin.fault_tolerance_and_gradient(Q)
    assert_close_to_svd(K, svd_k(J), J)
    assert np.all(np.isfinite(G))
