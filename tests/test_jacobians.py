"""Named Jacobians, file loading, Gram matrices, equivalence and signed permutations (Ch. 2.3)."""

import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_tolerant_design.core.jacobians import (
    JACOBIAN_NAMES,
    are_equivalent,
    as_jacobian,
    gram,
    load_jacobian,
    named_jacobian,
)
from fault_tolerant_design.core.signed_permutations import (
    apply_signed_permutation,
    find_similarity,
    parse_signed_permutation,
    signed_permutation_matrix,
    signed_permutations,
)
from fault_tolerant_design.errors import (
    FaultTolerantDesignError,
    InputFileError,
    InvalidArgumentError,
    InvalidJacobianError,
    UnknownNameError,
)

r = math.sqrt


def test_named_shapes():
    shapes = {
        "eq32": (2, 3),
        "eq41": (2, 4),
        "eq46": (3, 4),
        "eq91": (6, 4),
        "eq97": (6, 7),
        "eq98": (6, 7),
        "eq99": (6, 7),
    }
    assert set(JACOBIAN_NAMES) == set(shapes)
    for name, shape in shapes.items():
        assert named_jacobian(name).shape == shape


def test_named_returns_fresh_copy():
    J = named_jacobian("eq32")
    J[0, 0] = 99.0
    assert named_jacobian("eq32")[0, 0] == pytest.approx(-r(2 / 3))


def test_unknown_name_carries_value():
    with pytest.raises(UnknownNameError) as e:
        named_jacobian("eq33")
    assert e.value.value == "eq33"
    assert "eq32" in str(e.value)


def test_eq43_gram_of_eq32():
    # eq (43) as printed: 2/3 on the diagonal, -1/3 off it.
    G = gram(named_jacobian("eq32"))
    np.testing.assert_allclose(G, np.eye(3) - np.full((3, 3), 1 / 3), atol=1e-15)


def test_eq44_gram_of_eq41():
    q = 1 / (2 * r(2))
    G44 = np.array([[0.5, q, 0, -q], [q, 0.5, q, 0], [0, q, 0.5, q], [-q, 0, q, 0.5]])
    np.testing.assert_allclose(gram(named_jacobian("eq41")), G44, atol=1e-15)


@pytest.mark.parametrize(
    ("name", "null"),
    [("eq32", np.full(3, 1 / r(3))), ("eq46", np.full(4, 0.5)), ("eq97", np.full(7, 1 / r(7)))],
)
def test_printed_null_vectors(name, null):
    # eq (33) for eq32, eq (47) for eq46; the canonical eq (97) has equal null components too.
    J = named_jacobian(name)
    np.testing.assert_allclose(J @ null, 0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(null), 1, atol=1e-15)


def test_eq91_is_revolute():
    # Errata (eq 91 row 4): unit omega columns orthogonal to v require row 4 = 0.
    J = named_jacobian("eq91")
    v, w = J[:3], J[3:]
    np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1, atol=1e-15)
    np.testing.assert_allclose(np.sum(v * w, axis=0), 0, atol=1e-15)


def test_eq98_eq99_columns_are_revolute_to_printed_precision():
    # Section 7.2: ||v_i|| = ||omega_i|| = 1 and v_i . omega_i = 0, to the 4 printed decimals.
    for name in ("eq98", "eq99"):
        J = named_jacobian(name)
        v, w = J[:3], J[3:]
        np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1, atol=3e-4)
        np.testing.assert_allclose(np.linalg.norm(v, axis=0), 1, atol=3e-4)
        np.testing.assert_allclose(np.sum(v * w, axis=0), 0, atol=3e-4)


def test_load_files(tmp_path):
    J = named_jacobian("eq41")
    np.save(tmp_path / "j.npy", J)
    (tmp_path / "j.json").write_text(json.dumps(J.tolist()))
    (tmp_path / "j.csv").write_text(
        "\n".join(",".join(repr(float(x)) for x in row) for row in J) + "\n"
    )
    for f in ("j.npy", "j.json", "j.csv"):
        np.testing.assert_array_equal(load_jacobian(tmp_path / f), J)
    assert load_jacobian("eq41").shape == (2, 4)


@pytest.mark.parametrize(
    ("name", "content", "err"),
    [
        ("empty.json", "[]", InputFileError),
        ("empty.csv", "", InputFileError),
        ("bad.json", "[[1, 2", InputFileError),
        ("bad.csv", "1,a\n", InputFileError),
        ("ragged.json", "[[1, 2], [3]]", InvalidJacobianError),
        ("nan.json", "[[1, NaN, 0], [0, 1, 0]]", InvalidJacobianError),
        ("rank1.json", "[1, 2, 3]", InvalidJacobianError),
        ("rank3.json", "[[[1, 2, 3]]]", InvalidJacobianError),
        ("j.txt", "1 2 3", InputFileError),
    ],
)
def test_load_bad_files(tmp_path, name, content, err):
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(err) as e:
        load_jacobian(path)
    assert isinstance(e.value, FaultTolerantDesignError)
    assert e.value.value is not None


def test_load_missing_and_directory(tmp_path):
    with pytest.raises(UnknownNameError) as e:
        load_jacobian(tmp_path / "missing.npy")
    assert "missing.npy" in str(e.value.value)
    d = tmp_path / "dir.npy"
    d.mkdir()
    with pytest.raises(InputFileError):
        load_jacobian(d)


def test_as_jacobian_rejects():
    with pytest.raises(InvalidJacobianError):
        as_jacobian([[1.0, np.inf]])
    with pytest.raises(InvalidJacobianError):
        as_jacobian(np.zeros((2, 2, 2)), batched=False)
    with pytest.raises(InvalidJacobianError):
        as_jacobian("abc")
    assert as_jacobian(np.zeros((5, 2, 3))).shape == (5, 2, 3)


def test_signed_permutations_count_and_uniqueness():
    for n in (1, 2, 3, 4):
        perms = list(signed_permutations(n))
        assert len(perms) == math.factorial(n) * 2**n
        assert len(set(perms)) == len(perms)
    assert next(iter(signed_permutations(3))) == (1, 2, 3)
    with pytest.raises(InvalidArgumentError):
        list(signed_permutations(0))


def test_parse_and_apply():
    J = named_jacobian("eq32")
    assert parse_signed_permutation("1,-2,3", 3) == (1, -2, 3)
    JS = apply_signed_permutation(J, "3,-1,2")
    np.testing.assert_array_equal(JS, np.column_stack([J[:, 2], -J[:, 0], J[:, 1]]))
    np.testing.assert_allclose(J @ signed_permutation_matrix((3, -1, 2)), JS)
    for bad in ("1,2", "1,1,3", "1,x,3", (1, 2, 4)):
        with pytest.raises(InvalidArgumentError) as e:
            parse_signed_permutation(bad, 3)
        assert e.value.value == bad


def test_gram_of_similar_is_permuted_gram():
    # Section 2.3: G' = S^T G S.
    J = named_jacobian("eq41")
    for perm in itertools.islice(signed_permutations(4), 0, 384, 37):
        S = signed_permutation_matrix(perm)
        np.testing.assert_allclose(gram(J @ S), S.T @ gram(J) @ S, atol=1e-15)


def _orthogonal(rng, m):
    Q, R = np.linalg.qr(rng.standard_normal((m, m)))
    return Q * np.sign(np.diag(R))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(2, 6), extra=st.integers(1, 3))
def test_equivalence_and_similarity_found(seed, m, extra):
    rng = np.random.default_rng(seed)
    n = m + extra
    J = rng.standard_normal((m, n))
    Q = _orthogonal(rng, m)
    assert are_equivalent(J, Q @ J)
    assert not are_equivalent(J, J + 0.1)
    perm = tuple(
        int(s * (p + 1)) for s, p in zip(rng.choice([-1, 1], n), rng.permutation(n), strict=True)
    )
    J2 = Q @ apply_signed_permutation(J, perm)
    found = find_similarity(J, J2)
    assert found is not None
    assert are_equivalent(apply_signed_permutation(J, found), J2)
    assert find_similarity(J, rng.standard_normal((m, n))) is None
