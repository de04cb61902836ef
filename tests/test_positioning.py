"""The beta-parameterised positioning family of Chapter 6 (eqs 45-96, Tables 5-10)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.design import positioning as P
from fault_tolerant_design.design import robot_groups as RG
from fault_tolerant_design.design import tetrahedral as TS
from fault_tolerant_design.design import twist_constraints as TC
from fault_tolerant_design.errors import InvalidArgumentError

s = math.sqrt
angles = st.floats(0.0, 2 * math.pi, allow_nan=False)
beta4 = st.tuples(angles, angles, angles, angles)


def _printed_omegas(b):
    """Eqs 52, 66, 73, 74 exactly as printed."""
    b1, b2, b3, b4 = b
    c, sn = math.cos, math.sin
    w1 = [0.0, c(b1), sn(b1)]
    w2 = [2 * s(2) / 3 * c(b2), c(b2) / 3, sn(b2)]
    w3 = [
        2 * s(2) / 3 * sn(b3),
        -(s(3) / 2 * c(b3) + sn(b3) / 6),
        -0.5 * c(b3) + s(3) / 6 * sn(b3),
    ]
    w4 = [
        2 * s(2) / 3 * sn(b4),
        -(s(3) / 2 * c(b4) + sn(b4) / 6),
        -(-0.5 * c(b4) + s(3) / 6 * sn(b4)),
    ]
    return np.array([w1, w2, w3, w4]).T


@settings(max_examples=60, deadline=None)
@given(beta4)
def test_omega_matches_printed_equations_and_is_revolute(b):
    W = P.j_omega(np.array(b))
    np.testing.assert_allclose(W, _printed_omegas(b), atol=1e-14)
    J = P.family_jacobian(np.array(b))
    np.testing.assert_allclose(np.linalg.norm(J[3:], axis=0), 1.0, atol=1e-14)  # unit axes
    np.testing.assert_allclose(np.sum(J[:3] * J[3:], axis=0), 0.0, atol=1e-14)  # omega _|_ v
    # beta_from_omega inverts the parameterisation
    for i in range(4):
        bi = P.beta_from_omega(W[:, i], i + 1)
        assert abs(((bi - b[i] + math.pi) % (2 * math.pi)) - math.pi) < 1e-12


def test_jv_is_optimally_fault_tolerant():
    Jv = P.j_v()
    np.testing.assert_allclose(Jv @ Jv.T, np.eye(3), atol=1e-15)  # isotropic, sigma = 1
    # eq 47: null space (1,1,1,1)/2; eq 48: K = 1/2 for every single failure
    np.testing.assert_allclose(Jv @ np.full(4, 0.5), 0.0, atol=1e-15)
    assert fault_tolerance_index(Jv) == pytest.approx(P.K_MAX, abs=1e-14)


def test_eq90_table8_j_omega_exact():
    """Eq 90: J_omega at beta = (30, 330, 0, 300) deg (exact entries)."""
    W = P.j_omega(np.deg2rad(P.TABLE8_BETA_DEG))
    eq90 = np.array(
        [
            [0, s(2 / 3), 0, -s(2 / 3)],
            [s(3 / 4), s(1 / 12), -s(3 / 4), -s(1 / 12)],
            [0.5, -0.5, -0.5, 0.5],
        ]
    )
    np.testing.assert_allclose(W, eq90, atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(angles)
def test_perpendicular_relations_solve_dot_zero_and_match_printed(x):
    for i in (1, 2, 3):
        nxt = TC.perpendicular_beta(i, x)
        prev = TC.perpendicular_beta_previous(i, x)
        for k in (0, 1):
            b = np.zeros(4)
            b[i - 1], b[i] = x, nxt[k]
            assert abs(P.twist_cosines(b)[i - 1]) < 1e-12
            b = np.zeros(4)
            b[i - 1], b[i] = prev[k], x
            assert abs(P.twist_cosines(b)[i - 1]) < 1e-12
    # The printed closed forms (eqs 84-88) give the same angles modulo pi.
    pairs = [
        (84, TC.perpendicular_beta(1, x)),
        (85, TC.perpendicular_beta(2, x)),
        (86, TC.perpendicular_beta(3, x)),
        (87, TC.perpendicular_beta_previous(1, x)),
        (88, TC.perpendicular_beta_previous(2, x)),
    ]
    if min(abs(math.sin(x)), abs(math.cos(x))) < 1e-6:
        return  # tan singular
    for eq, exact in pairs:
        printed = TC.perpendicular_beta_printed(eq, x)  # type: ignore[arg-type]
        d = (float(printed) - exact[0]) % math.pi
        assert min(d, math.pi - d) < 1e-9, eq


def test_table5_parallel_pairs():
    """Table 5 (degrees); for i = 1 the reference lists one of the two mirror-image pairs."""
    assert TC.parallel_beta_pairs(1, 0) == [(90.0, 90.0), (270.0, 270.0)]
    assert TC.parallel_beta_pairs(1, 180) == [(90.0, 270.0), (270.0, 90.0)]
    assert TC.parallel_beta_pairs(2, 0) == [(30.0, 120.0), (210.0, 300.0)]
    assert TC.parallel_beta_pairs(2, 180) == [(30.0, 300.0), (210.0, 120.0)]
    assert TC.parallel_beta_pairs(3, 0) == [(60.0, 60.0), (240.0, 240.0)]
    assert TC.parallel_beta_pairs(3, 180) == [(60.0, 240.0), (240.0, 60.0)]
    for i, alpha in itertools.product((1, 2, 3), (0, 180)):
        for pair in TC.parallel_beta_pairs(i, alpha):
            b = np.zeros(4)
            b[i - 1 : i + 1] = np.deg2rad(pair)
            assert P.twist_cosines(b)[i - 1] == pytest.approx(1 if alpha == 0 else -1, abs=1e-12)


def test_table6_group_sizes_and_eq89():
    groups = RG.robot_groups()
    assert [g.size for g in groups] == [0, 0, 0, 8, 8, 8, 8, None]  # None = infinitely many
    expect = {"||": (1.0,), "⊥": (0.0,)}
    for g in groups:
        for arm in g.arms:
            for rel, c in zip(g.axes[:3], arm.twist_cos, strict=True):
                assert abs(abs(c) - expect[rel][0]) < 1e-12
    # eq 89: the four alpha_2 = 0 arms of group 6
    g6 = {a.beta_deg for a in groups[5].arms}
    for b in [(150, 30, 120, 0), (150, 30, 120, 180), (150, 210, 300, 0), (150, 210, 300, 180)]:
        assert tuple(float(x) for x in b) in g6
    # Table 7's rows are members of their groups
    for gnum, b in P.TABLE7_BETA_DEG.items():
        assert b in {a.beta_deg for a in groups[gnum - 1].arms}


def test_groups_mirror_identified_and_distinct():
    for g in RG.robot_groups()[3:7]:
        betas = [np.deg2rad(a.beta_deg) for a in g.arms]
        for i, j in itertools.combinations(range(len(betas)), 2):
            for other in (betas[j], P.mirror_beta(betas[j])):
                assert not np.allclose(np.cos(betas[i] - other), 1.0)


def test_group8_branches_contain_table8_arm():
    arms = RG.group8_arms(math.radians(30.0))
    assert len(arms) == 8
    assert P.TABLE8_BETA_DEG in {a.beta_deg for a in arms}
    for a in arms:
        np.testing.assert_allclose(a.twist_cos, 0.0, atol=1e-12)


def _rot(k, th):
    k = np.asarray(k, float)
    S = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    kk = np.outer(k, k)
    return kk + math.cos(th) * (np.eye(3) - kk) + math.sin(th) * S  # eq 93


def _rotoref(k, th):
    return _rot(k, th) - 2 * np.outer(k, k)  # eq 95: -kk^T + cos(I - kk^T) + sin S


r3, r6, r2 = s(1 / 3), s(1 / 6), s(1 / 2)
v1 = [-1, 0, 0]
v2 = [1 / 3, -2 * s(2) / 3, 0]
v3 = [1 / 3, s(2) / 3, -s(2 / 3)]
v4 = [1 / 3, s(2) / 3, s(2 / 3)]
TABLE9 = {  # permutation -> (axis k, theta [deg]), as printed
    (1, 2, 3, 4): ([-1, 0, 0], 0),
    (1, 4, 2, 3): (v1, 120),
    (1, 3, 4, 2): (v1, 240),
    (3, 2, 4, 1): (v2, 120),
    (4, 2, 1, 3): (v2, 240),
    (4, 1, 3, 2): (v3, 120),
    (2, 4, 3, 1): (v3, 240),
    (2, 3, 1, 4): (v4, 120),
    (3, 1, 2, 4): (v4, 240),
    (2, 1, 4, 3): ([-r3, -s(2 / 3), 0], 180),
    (3, 4, 1, 2): ([-r3, r6, -r2], 180),
    (4, 3, 2, 1): ([-r3, r6, r2], 180),
}
TABLE10 = {  # reflections (theta = 0) and rotoreflections, as printed except rows 4-5 (errata)
    (2, 1, 3, 4): ([-s(2 / 3), r3, 0], 0),
    (3, 2, 1, 4): ([-s(2 / 3), -s(1 / 12), 0.5], 0),
    (4, 2, 3, 1): ([-s(2 / 3), -s(1 / 12), -0.5], 0),
    # printed (0, -sqrt(2/3), sqrt(1/3)) and (0, -sqrt(2/3), -sqrt(1/3)), which are not
    # (v2 - v3)/|v2 - v3| and (v2 - v4)/|v2 - v4|; the normalised differences are:
    (1, 3, 2, 4): ([0, -s(3) / 2, 0.5], 0),
    (1, 4, 3, 2): ([0, -s(3) / 2, -0.5], 0),
    (1, 2, 4, 3): ([0, 0, -1], 0),
    (3, 4, 2, 1): ([-r3, -s(2 / 3), 0], 90),
    (4, 3, 1, 2): ([-r3, -s(2 / 3), 0], -90),
    (4, 1, 2, 3): ([-r3, r6, -r2], 90),
    (2, 3, 4, 1): ([-r3, r6, -r2], -90),
    (2, 4, 1, 3): ([-r3, r6, r2], 90),
    (3, 1, 4, 2): ([-r3, r6, r2], -90),
}
TABLE10_PRINTED_ROWS_4_5 = {(1, 3, 2, 4): [0, -s(2 / 3), r3], (1, 4, 3, 2): [0, -s(2 / 3), -r3]}


def test_tetrahedral_symmetry_tables_9_and_10():
    ops = TS.tetrahedral_symmetries()
    assert len(ops) == 24
    Jv = P.j_v()
    kinds = [o.kind for o in ops]
    assert kinds.count("identity") + kinds.count("rotation") == 12
    assert kinds.count("reflection") == 6 and kinds.count("rotoreflection") == 6
    for o in ops:
        Q = o.matrix
        np.testing.assert_allclose(Q @ Q.T, np.eye(3), atol=1e-14)
        np.testing.assert_allclose(Q @ Jv, Jv[:, [c - 1 for c in o.permutation]], atol=1e-14)
        if o.permutation in TABLE9:
            k, th = TABLE9[o.permutation]
            assert o.is_rotation
            np.testing.assert_allclose(Q, _rot(k, math.radians(th)), atol=1e-12)
            # the module's own axis/angle description reproduces Q (eq 93)
            np.testing.assert_allclose(Q, _rot(o.axis, o.angle), atol=1e-9)
        else:
            k, th = TABLE10[o.permutation]
            assert not o.is_rotation
            np.testing.assert_allclose(Q, _rotoref(k, math.radians(th)), atol=1e-12)
            np.testing.assert_allclose(Q, _rotoref(o.axis, o.angle), atol=1e-9)
    for perm, k in TABLE10_PRINTED_ROWS_4_5.items():  # the printed axes do not permute J_v
        F = np.eye(3) - 2 * np.outer(k, k)
        assert not np.allclose(F @ Jv, Jv[:, [c - 1 for c in perm]], atol=1e-3)


@settings(max_examples=25, deadline=None)
@given(beta4)
def test_eq96_permuted_family_is_transformed_copy(b):
    b = np.array(b)
    J = P.family_jacobian(b)
    for perm in itertools.permutations((1, 2, 3, 4)):
        bp, Q = TS.permuted_family_beta(b, perm)
        Jp = J[:, [c - 1 for c in perm]]
        R6 = np.zeros((6, 6))
        R6[:3, :3] = R6[3:, 3:] = Q
        np.testing.assert_allclose(Jp, R6 @ P.family_jacobian(bp), atol=1e-12)


def test_bad_input():
    with pytest.raises(InvalidArgumentError):
        P.j_omega([1.0, 2.0, 3.0])
    with pytest.raises(InvalidArgumentError):
        P.j_omega(["a", "b", "c", "d"])
    with pytest.raises(InvalidArgumentError):
        TC.perpendicular_beta(4, 0.0)
    with pytest.raises(InvalidArgumentError):
        TC.parallel_beta_pairs(1, 90)
    with pytest.raises(InvalidArgumentError):
        TS.permuted_family_beta(np.zeros(4), (1, 2, 2, 4))
    with pytest.raises(InvalidArgumentError):
        RG.group8_arms(float("nan"))


# --------------------------------------------------------------------------- DH of the family


def _ang(x_deg, y_deg):
    """Angle difference modulo 360 [deg]."""
    return abs((x_deg - y_deg + 180.0) % 360.0 - 180.0)


def test_table8_dh_exact():
    """Table 8 (exact values; theta_4 printed rounded to 145 deg, true 180 - atan(1/sqrt 2))."""
    des = P.positioning_design(np.deg2rad(P.TABLE8_BETA_DEG))
    dh = des.dh
    assert des.solution.residual == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(np.rad2deg(dh.alpha), [90, -90, 90, 0], atol=1e-9)
    np.testing.assert_allclose(dh.a, [s(2), s(2), s(2), s(3) / 2], atol=1e-12)
    np.testing.assert_allclose(dh.d, [0, 1, -1, 0.5], atol=1e-12)
    theta = np.rad2deg(dh.theta)
    for got, want in zip(theta[:3], [0, 180, 180], strict=True):
        assert _ang(got, want) < 1e-9
    assert _ang(theta[3], 180 - math.degrees(math.atan(1 / s(2)))) < 1e-9
    assert _ang(theta[3], 145) < 0.5  # printed precision
    # K = 1/2 at the design configuration of the DH arm
    from fault_tolerant_design.design.dh import dh_jacobian

    assert fault_tolerance_index(dh_jacobian(dh)[:3]) == pytest.approx(0.5, abs=1e-12)


def test_eq91_is_a_rotated_table8_arm():
    """eq 91 (named_jacobian('eq91'), 4th row set to 0) describes the same arm as eq 90."""
    from fault_tolerant_design.core.jacobians import are_equivalent, named_jacobian
    from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian

    J91 = named_jacobian("eq91")
    J90 = P.family_jacobian(np.deg2rad(P.TABLE8_BETA_DEG))
    assert are_equivalent(J91[:3], J90[:3])
    a = dh_from_jacobian(J91).dh
    b = P.positioning_design(np.deg2rad(P.TABLE8_BETA_DEG)).dh
    np.testing.assert_allclose(a.a, b.a, atol=1e-12)
    np.testing.assert_allclose(np.abs(a.d), np.abs(b.d), atol=1e-12)
    np.testing.assert_allclose(np.abs(np.rad2deg(a.alpha)), np.abs(np.rad2deg(b.alpha)), atol=1e-9)


@pytest.mark.parametrize("group", [4, 5, 6, 7])
def test_table7_twists(group):
    """Table 7's twist angles; group 6's alpha_1 sign differs (intersecting axes, errata)."""
    printed = {4: (0, 90, 0, 0), 5: (0, 90, 90, 0), 6: (-90, 0, -90, 0), 7: (90, 90, 0, 0)}
    dh = P.positioning_design(np.deg2rad(P.TABLE7_BETA_DEG[group])).dh
    got = np.rad2deg(dh.alpha)
    want = np.array(printed[group], float)
    if group == 6:
        assert dh.a[0] == pytest.approx(0.0, abs=1e-12)  # axes 1, 2 intersect: sign is a choice
        want[0] = 90.0
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_catalog_tables_and_combinations():
    tables = P.catalog_dh_tables()
    assert sorted(tables) == [f"positioning_group{g}_best" for g in (4, 5, 6, 7)]
    from fault_tolerant_design.design.dh import dh_jacobian

    for dh in tables.values():
        assert fault_tolerance_index(dh_jacobian(dh)[:3]) == pytest.approx(0.5, abs=1e-12)
    combos = RG.twist_combinations(beta1_grid_deg=[10.0, 30.0, 100.0])
    assert len(combos) == 64
    assert sum(c["feasible"] for c in combos) == 64 - 3 * 8  # groups 1-3 infeasible
    for c in combos:
        assert c["feasible"] == (c["group"] >= 4)
    assert any(c["alpha_deg"] == [90, -90, 90, 0] and c["n_arms_signed"] == "inf" for c in combos)


# --------------------------------------------------------------------------- CLI


def _ftd(*args):
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_cli_positioning_design_json_and_urdf(tmp_path):
    import json

    out = tmp_path / "arm.urdf"
    r = _ftd("positioning-design", "30", "330", "0", "300", "--json", "--urdf", str(out))
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    for k in ("J_omega", "alpha_deg", "a", "d", "theta_deg", "convention", "residual"):
        assert k in d
    np.testing.assert_allclose(d["J_omega"], P.j_omega(np.deg2rad(P.TABLE8_BETA_DEG)), atol=1e-12)
    np.testing.assert_allclose(d["alpha_deg"], [90, -90, 90, 0], atol=1e-9)
    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.model import RobotModel

    robot = RobotModel.from_urdf(out)
    kin = Kinematics(robot, task="position")
    J = kin.jacobian(np.deg2rad(d["theta_deg"]))
    assert fault_tolerance_index(J) == pytest.approx(0.5, abs=1e-9)


def test_cli_positioning_groups_json():
    import json

    r = _ftd("positioning-groups", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [g["size"] for g in d["groups"]] == [0, 0, 0, 8, 8, 8, 8, "inf"]
    for g in d["groups"]:
        for robot in g["robots"]:
            assert set(robot) >= {"alpha_deg", "beta_deg"}
            assert "W_K_pct" not in robot


@pytest.mark.parametrize(
    "args",
    [
        ("positioning-design", "30", "abc", "0", "300"),
        ("positioning-design", "30", "nan", "0", "300"),
        ("positioning-groups", "--points", "0"),
        ("positioning-groups", "--seed", "-3"),
    ],
)
def test_cli_bad_input(args):
    r = _ftd(*args)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.strip()


def test_eq72_rotation_and_eq73_matrix():
    """eq 72: R = Rx(2 acos sqrt(2/3)) Rz(120) Ry(90); omega_3 = R^T (cos, sin, 0) (eq 71).
    The first two columns of the printed matrix of eq 73 are those of R^T; its third column
    (multiplied by 0) is printed as (1/3, sqrt2/3, sqrt(2/3)) but is -v3/|v3| (errata)."""

    def rx(t):
        return np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])

    def ry(t):
        return np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])

    def rz(t):
        return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])

    assert math.degrees(2 * math.acos(s(2 / 3))) == pytest.approx(70.53, abs=5e-3)  # footnote 2
    R = rx(2 * math.acos(s(2 / 3))) @ rz(math.radians(120)) @ ry(math.radians(90))
    printed = np.array(
        [[0, 2 * s(2) / 3, 1 / 3], [-s(3) / 2, -1 / 6, s(2) / 3], [-0.5, s(3) / 6, s(2 / 3)]]
    )
    np.testing.assert_allclose(R.T[:, :2], printed[:, :2], atol=1e-12)
    v3 = P.j_v()[:, 2]
    np.testing.assert_allclose(R.T[:, 2], -v3 / np.linalg.norm(v3), atol=1e-12)
    assert abs(printed[:, 0] @ printed[:, 2]) > 0.5  # the printed third column is not orthogonal
    for b3 in np.linspace(0, 2 * math.pi, 7):
        w = R.T @ np.array([math.cos(b3), math.sin(b3), 0.0])
        np.testing.assert_allclose(w, P.j_omega(np.array([0, 0, b3, 0]))[:, 2], atol=1e-12)


def test_figs16_17_ranges():
    """Section 6.3.2: alpha_1 spans 0..180 deg and a_1 spans 0..sqrt(3) over (beta_1, beta_2)."""
    from fault_tolerant_design.report.figures_positioning import link_parameter_grid

    _, _, alpha, a1 = link_parameter_grid(15.0)
    assert alpha.min() == pytest.approx(0.0, abs=1e-9)
    assert alpha.max() == pytest.approx(180.0, abs=1e-9)
    assert a1.min() == pytest.approx(0.0, abs=1e-9)
    assert a1.max() == pytest.approx(s(3), abs=1e-9)


def test_fig16_17_png(tmp_path):
    from fault_tolerant_design.report.figures_positioning import plot_link_parameters

    for p in plot_link_parameters(tmp_path, resolution_deg=30.0):
        assert p.read_bytes()[:4] == b"\x89PNG"
