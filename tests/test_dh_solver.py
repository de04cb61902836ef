"""DH from a Jacobian (Chapter 3): the reference's Tables 8, 11 and 13, conventions, round trips."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.jacobians import gram, named_jacobian
from fault_tolerant_design.core.signed_permutations import apply_signed_permutation
from fault_tolerant_design.design.dh import DHTable, dh_jacobian
from fault_tolerant_design.design.dh_from_jacobian import (
    dh_from_jacobian,
    nearest_revolute_jacobian,
)
from fault_tolerant_design.design.reference_designs import planar_dh_from_jacobian
from fault_tolerant_design.errors import (
    InvalidArgumentError,
    InvalidJacobianError,
    NotRevoluteError,
)

# Tables as printed: (alpha_deg, a, d, theta_deg) per row.
TABLE_11 = [
    (-98, 0.17, 0, 0),
    (-114, 1.42, 1.67, 62),
    (-66, 1.42, -0.69, 126),
    (50, 0.56, -1.77, -28),
    (-92, 1.32, 2.42, -172),
    (-93, 1.27, -0.38, 88),
    (0, 1, 0.95, 152),
]
TABLE_13 = [
    (-98, 0.17, 0, 0),
    (-86, 1.57, -0.03, 65),
    (92, 0.50, -1.07, -148),
    (-83, 0.61, -0.39, -49),
    (-66, 1.42, 0.72, 109),
    (-75, 0, 0.91, -10),
    (0, 1, -0.001, 180),
]
# Decimal places printed for (a, d) in Table 13 (row 7's d has three).
TABLE_13_DECIMALS = [(2, 0), (2, 2), (2, 2), (2, 2), (2, 2), (0, 2), (0, 3)]


def _angle_diff_deg(x, y):
    return abs((np.asarray(x) - np.asarray(y) + 180.0) % 360.0 - 180.0)


def _rows(dh):
    d = dh.to_dict()
    return list(zip(d["alpha_deg"], d["a"], d["d"], d["theta_deg"], strict=True))


def test_table_11_from_eq98():
    # Printed precision: integer degrees (modulo 360) and 2 decimals, i.e. half a unit.
    sol = dh_from_jacobian(named_jacobian("eq98"))
    for got, want in zip(_rows(sol.dh), TABLE_11, strict=True):
        assert _angle_diff_deg(got[0], want[0]) <= 0.5
        assert abs(got[1] - want[1]) <= 0.005 + 1e-12
        assert abs(got[2] - want[2]) <= 0.005 + 1e-12
        assert _angle_diff_deg(got[3], want[3]) <= 0.5
    # The printed 4-decimal (98) violates the revolute conditions by ~1e-4.
    assert 1e-5 < sol.residual < 1e-3


def test_table_13_from_eq98_min_order():
    # Within one unit of the last printed digit.
    sol = dh_from_jacobian(named_jacobian("eq98"), columns="1,2,5,7,4,3,6")
    for got, want, (da, dd) in zip(_rows(sol.dh), TABLE_13, TABLE_13_DECIMALS, strict=True):
        assert _angle_diff_deg(got[0], want[0]) <= 1.0
        assert abs(got[1] - want[1]) <= 10.0**-da + 1e-12
        assert abs(got[2] - want[2]) <= 10.0**-dd + 1e-12
        assert _angle_diff_deg(got[3], want[3]) <= 1.0


def test_table_8_from_eq91():
    sol = dh_from_jacobian(named_jacobian("eq91"))
    dh = sol.dh
    r2, r3 = np.sqrt(2), np.sqrt(3)
    np.testing.assert_allclose(np.rad2deg(dh.alpha), [90, -90, 90, 0], atol=1e-9)
    np.testing.assert_allclose(dh.a, [r2, r2, r2, r3 / 2], atol=1e-12)
    np.testing.assert_allclose(dh.d, [0, 1, -1, 0.5], atol=1e-12)
    theta = np.rad2deg(dh.theta)
    assert _angle_diff_deg(theta[:3], [0, 180, 180]).max() < 1e-9
    # Table 8 prints theta_4 = 145 (integer degrees); the exact value is 180 - atan(1/sqrt 2).
    assert _angle_diff_deg(theta[3], 145) <= 0.5
    assert _angle_diff_deg(theta[3], 180 - np.rad2deg(np.arctan(1 / r2))) < 1e-9
    assert sol.residual == 0.0


def test_away_is_default_and_conventions_differ_by_signs():
    J = named_jacobian("eq98")
    away = dh_from_jacobian(J)
    pos = dh_from_jacobian(J, convention="positive")
    assert away.convention == "away"
    assert np.all(away.dh.a >= 0)
    assert np.all(pos.dh.alpha >= -1e-15) and np.all(pos.dh.alpha <= np.pi)
    np.testing.assert_allclose(np.abs(away.dh.a), np.abs(pos.dh.a), atol=1e-12)
    np.testing.assert_allclose(np.abs(away.dh.alpha), np.abs(pos.dh.alpha), atol=1e-12)
    np.testing.assert_allclose(away.dh.d, pos.dh.d, atol=1e-12)  # d does not change (3.2.3)
    for sol in (away, pos):
        np.testing.assert_allclose(gram(dh_jacobian(sol.dh)), gram(sol.jacobian), atol=1e-12)


def test_rotation_relates_arm_and_input_and_frame_does_not_matter():
    rng = np.random.default_rng(4)
    J = named_jacobian("eq91")
    sol = dh_from_jacobian(J)
    R = sol.rotation
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(dh_jacobian(sol.dh), np.vstack([R @ J[:3], R @ J[3:]]), atol=1e-14)
    # A rotated input gives the same arm (the construction is rotation covariant).
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    other = dh_from_jacobian(np.vstack([Q @ J[:3], Q @ J[3:]]), frame="hand")
    for k in ("alpha", "a", "d"):
        np.testing.assert_allclose(getattr(other.dh, k), getattr(sol.dh, k), atol=1e-12)
    assert _angle_diff_deg(np.rad2deg(other.dh.theta), np.rad2deg(sol.dh.theta)).max() < 1e-9
    assert other.frame == "hand"


def test_tool_frame_footnote_3():
    sol = dh_from_jacobian(named_jacobian("eq99"))
    assert sol.dh.alpha[-1] == 0.0
    assert sol.dh.a[-1] == pytest.approx(np.linalg.norm(sol.jacobian[:3, -1]), abs=1e-14)


def test_planar_jacobian_gives_table_2_shape():
    # eq (32) embedded as a spatial Jacobian: parallel axes, so alpha = d = 0; the link lengths and
    # relative angles theta_2, theta_3 agree with the planar formulas (theta_1 = 0: base rotated).
    for cols in ((1, 2, 3), (1, -2, 3), (1, -2, -3), (1, 2, -3)):
        J2 = apply_signed_permutation(named_jacobian("eq32"), cols)
        J6 = np.vstack([J2, np.zeros((4, 3))])
        J6[5] = 1.0
        sol = dh_from_jacobian(J6)
        planar = planar_dh_from_jacobian(J2)
        np.testing.assert_allclose(sol.dh.alpha, 0, atol=1e-15)
        np.testing.assert_allclose(sol.dh.d, 0, atol=1e-15)
        np.testing.assert_allclose(sol.dh.a, planar.a, atol=1e-12)
        assert (
            _angle_diff_deg(np.rad2deg(sol.dh.theta[1:]), np.rad2deg(planar.theta[1:])).max() < 1e-9
        )


def test_intersecting_axes_rule_and_coincident_tool():
    # PA-10 (Table 16): all a_i = 0 (intersecting axes); 'away' takes x_i = +w_i x w_{i+1}, so
    # alpha_i > 0 and the Gram matrix is reproduced.
    pa10 = DHTable.from_degrees(
        [-90, 90, -90, 90, -90, 90, 0],
        [0] * 7,
        [0, 0, 0.45, 0, 0.5, 0, 0.08],
        [0, 0, 0, -90, 0, 0, 0],
    )
    J = dh_jacobian(pa10)
    sol = dh_from_jacobian(J)
    np.testing.assert_allclose(sol.dh.a, 0, atol=1e-12)
    assert np.all(sol.dh.alpha[:-1] > 0)
    np.testing.assert_allclose(gram(dh_jacobian(sol.dh)), gram(J), atol=1e-12)


def test_nearest_revolute_projection():
    J = named_jacobian("eq98")
    P, res = nearest_revolute_jacobian(J)
    np.testing.assert_allclose(np.linalg.norm(P[3:], axis=0), 1, atol=1e-14)
    np.testing.assert_allclose(np.einsum("ij,ij->j", P[:3], P[3:]), 0, atol=1e-14)
    assert res == pytest.approx(np.linalg.norm(J - P))
    # Not farther than the naive projection (normalise w, remove v's component along it).
    w = J[3:] / np.linalg.norm(J[3:], axis=0)
    v = J[:3] - np.einsum("ij,ij->j", J[:3], w) * w
    assert res <= np.linalg.norm(J - np.vstack([v, w])) + 1e-15
    # Exact revolute input is a fixed point.
    P2, res2 = nearest_revolute_jacobian(P)
    np.testing.assert_allclose(P2, P, atol=1e-14)
    assert res2 < 1e-14


def test_bad_inputs():
    J = named_jacobian("eq98")
    with pytest.raises(InvalidJacobianError, match="6 rows"):
        dh_from_jacobian(J[:5])
    with pytest.raises(NotRevoluteError, match="omega = 0"):
        dh_from_jacobian(named_jacobian("eq97"))
    bad = J.copy()
    bad[3:, 2] *= 1.1
    with pytest.raises(NotRevoluteError, match=r"column 3 .*\|\|omega\|\|"):
        dh_from_jacobian(bad)
    bad = J.copy()
    bad[:3, 4] += 0.05 * bad[3:, 4]
    with pytest.raises(NotRevoluteError, match=r"column 5 .*perpendicular"):
        dh_from_jacobian(bad)
    with pytest.raises(NotRevoluteError, match="column"):
        dh_from_jacobian(J, tolerance=1e-6)
    with pytest.raises(InvalidArgumentError, match="signed permutation"):
        dh_from_jacobian(J, columns="1,2,3")
    with pytest.raises(InvalidArgumentError, match="away, positive"):
        dh_from_jacobian(J, convention="negative")  # type: ignore[arg-type]
    with pytest.raises(InvalidArgumentError, match="frame"):
        dh_from_jacobian(J, frame="world")  # type: ignore[arg-type]
    with pytest.raises(InvalidArgumentError, match="tolerance"):
        dh_from_jacobian(J, tolerance=-1)


def test_columns_option_negates_and_reorders():
    J = named_jacobian("eq98")
    sol = dh_from_jacobian(J, columns="1,2,-5,7,4,3,6")
    assert sol.columns == (1, 2, -5, 7, 4, 3, 6)
    target = apply_signed_permutation(J, sol.columns)
    G = gram(dh_jacobian(sol.dh))
    # Gram error bound of a perturbation of size r: 2 ||J|| r + r^2.
    r = sol.residual
    assert np.abs(G - gram(target)).max() <= 2 * np.linalg.norm(target, 2) * r + r * r
    np.testing.assert_allclose(G, gram(sol.jacobian), atol=1e-12)


_special = st.sampled_from([0.0, np.pi / 2, -np.pi / 2, np.pi])
_angle = st.one_of(_special, st.floats(-np.pi, np.pi))
_length = st.one_of(st.just(0.0), st.floats(-2.0, 2.0).filter(lambda x: abs(x) > 1e-3))


@st.composite
def dh_chains(draw):
    n = draw(st.integers(1, 8))
    alpha = [draw(_angle) for _ in range(n)]
    a = [draw(_length) for _ in range(n)]
    d = [draw(_length) for _ in range(n)]
    q = [draw(st.floats(-np.pi, np.pi)) for _ in range(n)]
    return DHTable(alpha, a, d, q)


@settings(max_examples=100, deadline=None)
@given(dh_chains(), st.sampled_from(["away", "positive"]))
def test_round_trip_random_chains(dh, convention):
    # Random revolute DH chain at a random configuration -> J -> DH -> J: equal Gram matrices.
    J = dh_jacobian(dh)
    sol = dh_from_jacobian(J, convention=convention)
    assert sol.residual < 1e-12
    J2 = dh_jacobian(sol.dh)
    scale = max(1.0, float(np.abs(J).max())) ** 2
    np.testing.assert_allclose(gram(J2), gram(J), atol=1e-9 * scale)
    if convention == "away":
        assert np.all(sol.dh.a >= 0)


def test_module_all_sorted():
    import importlib

    for mod in ("design.dh", "design.dh_from_jacobian", "design.urdf", "design.catalog"):
        m = importlib.import_module(f"fault_tolerant_design.{mod}")
        assert list(m.__all__) == sorted(m.__all__), mod
        for name in m.__all__:
            assert hasattr(m, name), (mod, name)
