"""Orientation samplers of Section 7.3.3 (eqs 102-106): Haar measure on SO(3), V_o_max = pi^2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, stats

from fault_tolerant_design.analysis.volumes.orientations import (
    V_O_MAX,
    AngleBox,
    haar_angle_cdf,
    orientation_volume_parameterized,
    orientation_volume_uniform,
    parameterized_quaternions,
    quaternion_to_matrix,
    refined_box,
    rotation_angle,
    uniform_quaternions,
)
from fault_tolerant_design.errors import InvalidArgumentError

N = 40_000
ALPHA = 1e-3  # KS significance: a correct sampler fails one seeded run in a thousand


def test_uniform_quaternions_are_unit_on_the_half_sphere() -> None:
    q = uniform_quaternions(np.random.default_rng(1), 5000)
    assert q.shape == (5000, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(q[:, 0] >= 0.0)


def test_uniform_quaternions_give_the_haar_angle_distribution() -> None:
    q = uniform_quaternions(np.random.default_rng(2), N)
    res = stats.kstest(rotation_angle(q), haar_angle_cdf)
    assert res.pvalue > ALPHA


def test_uniform_quaternions_are_isotropic() -> None:
    # Haar measure: E[R] = 0 (each entry's mean 0, std 1/sqrt(3) -> 5 sigma bound).
    R = quaternion_to_matrix(uniform_quaternions(np.random.default_rng(3), N))
    assert np.abs(R.mean(axis=0)).max() < 5 / math.sqrt(3 * N)


def test_parameterized_quaternions_weighted_give_the_haar_angle_distribution() -> None:
    rng = np.random.default_rng(4)
    s = parameterized_quaternions(rng, 4 * N)
    np.testing.assert_allclose(np.linalg.norm(s.quaternions, axis=1), 1.0, atol=1e-12)
    # Importance resampling with the eq 103 weights must give the Haar measure.
    idx = rng.choice(s.weights.size, size=N, p=s.weights / s.weights.sum())
    res = stats.kstest(rotation_angle(s.quaternions[idx]), haar_angle_cdf)
    assert res.pvalue > ALPHA
    # Without the weights the polar angles are not uniform on SO(3): the test must see it.
    assert stats.kstest(rotation_angle(s.quaternions[:N]), haar_angle_cdf).pvalue < ALPHA


def test_maximum_orientation_volume_is_pi_squared() -> None:
    # Exact: the integral of eq 103 over the full ranges of eq 102.
    val, _ = integrate.tplquad(
        lambda th, ph, ps: math.sin(ps) ** 2 * math.sin(ph),
        0,
        math.pi / 2,
        0,
        math.pi,
        0,
        2 * math.pi,
    )
    assert val == pytest.approx(math.pi**2, rel=1e-10)
    assert V_O_MAX == pytest.approx(math.pi**2, rel=1e-15)
    assert AngleBox.full().volume == pytest.approx(math.pi**3)
    # Monte Carlo: eq 104 with every orientation achievable -> pi^2 within 4 standard errors.
    s = parameterized_quaternions(np.random.default_rng(5), N)
    v = orientation_volume_parameterized(s, np.ones(N, bool))
    se = math.pi**3 * s.weights.std() / math.sqrt(N)
    assert abs(v - math.pi**2) < 4 * se
    assert orientation_volume_uniform(np.ones(10, bool)) == pytest.approx(math.pi**2)


def test_both_estimators_agree_on_a_cap_and_refinement_keeps_the_volume() -> None:
    # Achievable set: rotations within 60 deg of identity. Haar volume: pi^2 * CDF(pi/3).
    exact = math.pi**2 * float(haar_angle_cdf(math.pi / 3))
    rng = np.random.default_rng(6)
    u = uniform_quaternions(rng, N)
    vu = orientation_volume_uniform(rotation_angle(u) < math.pi / 3)
    p = math.pi**2 * 0 + float(haar_angle_cdf(math.pi / 3))
    assert abs(vu - exact) < 4 * math.pi**2 * math.sqrt(p * (1 - p) / N)
    low = parameterized_quaternions(rng, 2000)
    ok_low = rotation_angle(low.quaternions) < math.pi / 3
    box = refined_box(low, ok_low)
    assert box.volume < AngleBox.full().volume  # the refinement shrinks the box
    high = parameterized_quaternions(rng, N, box)
    ok = rotation_angle(high.quaternions) < math.pi / 3
    vp = orientation_volume_parameterized(high, ok)
    se = box.volume * (high.weights * ok).std() / math.sqrt(N)
    assert abs(vp - exact) < 4 * se


def test_bad_counts_raise() -> None:
    with pytest.raises(InvalidArgumentError, match="positive integer"):
        uniform_quaternions(np.random.default_rng(0), 0)
    with pytest.raises(InvalidArgumentError, match="positive integer"):
        parameterized_quaternions(np.random.default_rng(0), -3)
