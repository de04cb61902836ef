"""Planar arms from J or G (eqs 12-17) and the enumeration of Tables 2-4 (Ch. 4.3, 5.3)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.jacobians import gram, named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.core.signed_permutations import (
    apply_signed_permutation,
    signed_permutations,
)
from fault_tolerant_design.design.planar import (
    link_lengths_from_gram,
    planar_arm,
    planar_arm_from_gram,
    planar_jacobian,
)
from fault_tolerant_design.design.planar_designs import (
    NUMBERING_TABLE_2,
    planar_designs,
    reference_planar_designs,
)
from fault_tolerant_design.errors import InvalidArgumentError, NotPlanarError
from fault_tolerant_design.report import published as P

r = math.sqrt
L_S, L_L = r(2 / 3), r(2)
L_A, L_B, L_C, L_D = r(1 - 1 / r(2)), 1 / r(2), 1.0, r(1 + 1 / r(2))


def test_table_2_exactly():
    # Table 2: theta_i [deg] are printed as integers and a_i as L_s, L_l: must come out exact.
    designs = planar_designs(named_jacobian("eq32"))
    assert len(designs) == 4
    for d, (label, theta, links) in zip(designs, P.TABLE_2, strict=True):
        assert d.label == label
        np.testing.assert_allclose(d.theta_deg, theta, atol=1e-9)
        np.testing.assert_allclose(d.link_lengths, links, atol=1e-12)
    assert [d.representative for d in designs] == list(NUMBERING_TABLE_2)


def test_table_2_partition_and_mirrors():
    # 48 signed permutations -> 4 arms of 12 each; S and -S always give the same arm (a base
    # rotation by 180 deg), and each arm contains its mirror image.
    designs = planar_designs(named_jacobian("eq32"))
    allp = [p for d in designs for p in d.permutations]
    assert sorted(allp) == sorted(signed_permutations(3))
    for d in designs:
        assert len(d.permutations) == 12 and len(d.configurations) == 1
        for p in d.permutations:
            assert tuple(-x for x in p) in d.permutations
    # Section 4.4: reaches 3 L_s, 2 L_s + L_l, L_s + 2 L_l.
    reaches = sorted(d.reach for d in designs)
    np.testing.assert_allclose(reaches, [3 * L_S, 2 * L_S + L_L, 2 * L_S + L_L, L_S + 2 * L_L])


def test_section_4_5_numbers():
    # Section 4.5, robot (L_s, L_l, L_s): a1/sqrt2 = 0.5774, |a2 - a3| = 0.5977, a2 + a3 = 2.2307.
    d = planar_designs(named_jacobian("eq32"))[2]
    a = d.link_lengths
    np.testing.assert_allclose(a, [L_S, L_L, L_S], atol=1e-12)
    f = P.SECTION_4_5_FLAT
    tol = 0.5 * 10.0 ** -int(f["decimals"])
    assert a[0] / r(2) == pytest.approx(f["value"], abs=tol)
    assert abs(a[1] - a[2]) == pytest.approx(f["d_min"], abs=tol)
    assert a[1] + a[2] == pytest.approx(f["d_max"], abs=tol)


def test_table_3_link_lengths():
    # Table 3: the 14 link-length combinations, in its row order (exact symbolic values).
    designs = planar_designs(named_jacobian("eq41"))
    assert len(designs) == 14
    assert [d.number for d in designs] == list(range(1, 15))
    for d, row in zip(designs, P.TABLE_3_LINKS, strict=True):
        np.testing.assert_allclose(d.link_lengths, row, atol=1e-12)
    assert designs[0].representative == (1, 2, 3, 4)  # Figure 12(a): eq (41) itself
    allp = [p for d in designs for p in d.permutations]
    assert sorted(allp) == sorted(signed_permutations(4))
    # 24 distinct Gram matrices = design configurations up to base rotation / mirror.
    assert sum(len(d.configurations) for d in designs) == 24


def test_table_4_reach():
    # Table 4's reach column, printed to 2 decimals (+-0.005). Robots 7 and 8 are printed 3.56;
    # the mathematics gives L_a + L_c + L_d + L_b = 3.5549 (docs/errata.md).
    designs = planar_designs(named_jacobian("eq41"))
    for d, (reach, _ft, _motion) in zip(designs, P.TABLE_4, strict=True):
        if d.number in (7, 8):
            assert d.reach == pytest.approx(L_A + L_C + L_D + L_B, abs=1e-12)
            assert round(d.reach, 2) == 3.55 and reach == 3.56
        else:
            assert d.reach == pytest.approx(reach, abs=0.005 + 1e-12)
    # Section 5.4: robot 1 reach 3 L_a + L_b, robot 14 reach 3 L_d + L_b.
    assert designs[0].reach == pytest.approx(3 * L_A + L_B, abs=1e-12)
    assert designs[13].reach == pytest.approx(3 * L_D + L_B, abs=1e-12)


def test_section_5_3_link_values_and_superdiagonal_forms():
    # Section 5.3: the only link lengths are L_a, L_b, L_c, L_d; a_4 = L_b always; the
    # superdiagonal of S^T G S is (x, y, z), (x, 0, z) or (0, y, 0): 8 + 4 + 2 = 14 arms.
    J = named_jacobian("eq41")
    designs = planar_designs(J)
    values = np.unique(np.round([a for d in designs for a in d.link_lengths], 12))
    np.testing.assert_allclose(values, sorted([L_A, L_B, L_C, L_D]), atol=1e-12)
    np.testing.assert_allclose(values, [0.5412, 0.7071, 1.0, 1.3066], atol=5e-5)
    forms: dict[str, set] = {"xyz": set(), "x0z": set(), "0y0": set()}
    for d in designs:
        assert d.link_lengths[3] == pytest.approx(L_B, abs=1e-12)
        for c in d.configurations:
            sup = np.diagonal(c.gram, offset=1)
            zero = "".join("0" if abs(v) < 1e-12 else "*" for v in sup)
            form = {"***": "xyz", "*0*": "x0z", "0*0": "0y0"}[zero]
            np.testing.assert_allclose(np.abs(sup[np.abs(sup) > 1e-12]), 1 / (2 * r(2)))
            forms[form].add(tuple(np.round(d.link_lengths, 9)))
    assert {k: len(v) for k, v in forms.items()} == {"xyz": 8, "x0z": 4, "0y0": 2}
    # eq (41) itself: a_i = sqrt(1 - 1/sqrt2) for i = 1, 2, 3 and a_4 = 1/sqrt2.
    np.testing.assert_allclose(planar_arm(J).link_lengths, [L_A, L_A, L_A, L_B], atol=1e-12)


def test_every_design_realises_its_jacobian():
    # Each design's (a, theta) rebuilds J S of its representative exactly (eq 8), and every
    # configuration's theta has that configuration's Gram matrix; K is unchanged (similarity).
    for name, k in (("eq32", 1), ("eq41", 2)):
        J = named_jacobian(name)
        K = fault_tolerance_index(J, k)
        for d in planar_designs(J):
            np.testing.assert_allclose(
                planar_jacobian(d.link_lengths, d.theta),
                apply_signed_permutation(J, d.representative),
                atol=1e-12,
            )
            for c in d.configurations:
                Jc = planar_jacobian(d.link_lengths, c.theta)
                np.testing.assert_allclose(gram(Jc), c.gram, atol=1e-12)
                for p in c.permutations[:: max(1, len(c.permutations) // 4)]:
                    np.testing.assert_allclose(gram(apply_signed_permutation(J, p)), c.gram)
                assert fault_tolerance_index(Jc, k) == pytest.approx(K, abs=1e-12)


def test_base_rotation_and_mirror():
    # eqs (9), (10): R(phi) J changes theta_1 by phi; F J = J(-theta).
    J = named_jacobian("eq32")
    arm = planar_arm(J)
    phi = 0.3
    R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    rot = planar_arm(R @ J)
    np.testing.assert_allclose(rot.theta, arm.theta + np.array([phi, 0, 0]), atol=1e-12)
    mir = planar_arm(np.diag([-1.0, 1.0]) @ J)
    np.testing.assert_allclose(mir.theta, -arm.theta, atol=1e-12)
    np.testing.assert_allclose(mir.link_lengths, arm.link_lengths, atol=1e-15)


def test_gram_route():
    # eqs (16)-(17) and a planar arm from G alone (theta_1 = 0, first bend positive).
    J = named_jacobian("eq41")
    G = gram(J)
    np.testing.assert_allclose(link_lengths_from_gram(G), planar_arm(J).link_lengths, atol=1e-12)
    arm = planar_arm_from_gram(G)
    assert arm.theta[0] == 0.0 and arm.theta[1] > 0
    np.testing.assert_allclose(gram(planar_jacobian(arm.link_lengths, arm.theta)), G, atol=1e-12)
    # eq (43): a_1 = a_2 = sqrt(2/3 + 2/3 + 2/3) = sqrt 2, a_3 = sqrt(2/3).
    np.testing.assert_allclose(
        link_lengths_from_gram(gram(named_jacobian("eq32"))), [L_L, L_L, L_S], atol=1e-12
    )
    with pytest.raises(NotPlanarError):
        planar_arm_from_gram(np.eye(3))  # rank 3
    with pytest.raises(InvalidArgumentError):
        planar_arm_from_gram(np.array([[1.0, 2.0], [0.0, 1.0]]))  # not symmetric
    with pytest.raises(InvalidArgumentError):
        link_lengths_from_gram(np.ones((2, 3)))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 6))
def test_planar_roundtrip(seed, n):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.1, 2.0, n)
    theta = rng.uniform(-math.pi, math.pi, n)
    J = planar_jacobian(a, theta)
    arm = planar_arm(J)
    np.testing.assert_allclose(arm.link_lengths, a, atol=1e-12)
    np.testing.assert_allclose(np.cos(arm.theta - theta), 1.0, atol=1e-12)
    assert np.all(arm.theta <= math.pi) and np.all(arm.theta > -math.pi)
    np.testing.assert_allclose(planar_jacobian(arm.link_lengths, arm.theta), J, atol=1e-12)
    np.testing.assert_allclose(link_lengths_from_gram(gram(J)), a, atol=1e-9)


def test_planar_jacobian_against_pinocchio():
    # Pinocchio checks the home-grown planar kinematics (eq 8).
    import pinocchio as pin

    rng = np.random.default_rng(11)
    a = rng.uniform(0.2, 1.5, 4)
    model = pin.Model()
    parent = 0
    for i in range(4):
        placement = pin.SE3(np.eye(3), np.array([a[i - 1] if i else 0.0, 0.0, 0.0]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i + 1}")
    model.addFrame(
        pin.Frame("tool", parent, 0, pin.SE3(np.eye(3), np.array([a[3], 0, 0])), pin.OP_FRAME)
    )
    data = model.createData()
    fid = model.getFrameId("tool")
    for q in rng.uniform(-math.pi, math.pi, (5, 4)):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        Jp = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:2]
        np.testing.assert_allclose(planar_jacobian(a, q), Jp, atol=1e-12)


def test_generic_numbering_by_reach():
    rng = np.random.default_rng(2)
    J = rng.standard_normal((2, 3))
    designs = planar_designs(J)
    assert len(designs) == 24  # no coincidences: 48 / (S, -S)
    reaches = [d.reach for d in designs]
    assert reaches == sorted(reaches)
    Q = np.array([[0.6, -0.8], [0.8, 0.6]])
    again = planar_designs(Q @ J)
    for d1, d2 in zip(designs, again, strict=True):
        np.testing.assert_allclose(d1.link_lengths, d2.link_lengths, atol=1e-12)
        assert d1.permutations == d2.permutations


def test_bad_planar_input():
    with pytest.raises(NotPlanarError) as e:
        planar_designs(named_jacobian("eq46"))
    assert e.value.value == (3, 4)
    with pytest.raises(NotPlanarError):
        planar_arm(np.ones((2, 1)))
    with pytest.raises(InvalidArgumentError):
        planar_designs(np.ones((2, 8)))
    with pytest.raises(InvalidArgumentError):
        planar_jacobian([1.0, 1.0], [0.0])


def test_module_all_sorted():
    import fault_tolerant_design.core._single_failure_k as nbmod
    import fault_tolerant_design.design.planar as planar
    import fault_tolerant_design.design.planar_designs as planar_designs_mod

    for mod in (planar, planar_designs_mod, nbmod):
        assert list(mod.__all__) == sorted(mod.__all__)
        for name in mod.__all__:
            assert hasattr(mod, name)


def test_reference_planar_designs_catalog_names():
    ref = reference_planar_designs()
    assert list(ref) == [f"planar3r_{i}" for i in range(1, 5)] + [
        f"planar4r_{i}" for i in range(1, 15)
    ]
    np.testing.assert_allclose(ref["planar3r_2"].theta_deg, P.TABLE_2[1][1], atol=1e-9)
    np.testing.assert_allclose(ref["planar4r_14"].link_lengths, P.TABLE_3_LINKS[13], atol=1e-12)


def test_zero_length_link_keeps_direction():
    # j_2 = j_3 means a_2 = 0: theta_2 = 0 and theta_3 is measured from link 1.
    a = np.array([1.0, 0.0, 0.5])
    theta = np.array([0.3, 0.0, 0.7])
    arm = planar_arm(planar_jacobian(a, theta))
    np.testing.assert_allclose(arm.link_lengths, a, atol=1e-15)
    np.testing.assert_allclose(arm.theta, theta, atol=1e-12)


def test_section_5_3_four_families_of_3r():
    # Section 5.3: the four Gram matrices I - n n^T, n = (1, +-1, +-1)/sqrt3, one per arm.
    designs = planar_designs(named_jacobian("eq32"))
    grams = {tuple(np.round(d.configurations[0].gram, 12).ravel()) for d in designs}
    want = set()
    for s2 in (1, -1):
        for s3 in (1, -1):
            nv = np.array([1.0, s2, s3]) / r(3)
            want.add(tuple(np.round(np.eye(3) - np.outer(nv, nv), 12).ravel()))
    assert grams == want
