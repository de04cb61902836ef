"""Null-space algebra: projector/pseudoinverse identities, DLS (eqs 126-127), eqs 115/130."""

from __future__ import annotations

import numpy as np
import pytest

from fault_tolerant_design.core.nullspace import (
    damped_least_squares,
    gradient_projection_rate,
    nullspace_basis,
    nullspace_projector,
    project_gradient,
    pseudoinverse,
)
from fault_tolerant_design.errors import InvalidArgumentError


@pytest.fixture(scope="module")
def J():
    return np.random.default_rng(0).normal(size=(50, 6, 7))


def test_pseudoinverse_and_projector_identities(J):
    Jp = pseudoinverse(J)
    assert np.allclose(J @ Jp @ J, J, atol=1e-12)
    P = nullspace_projector(J)
    assert np.allclose(P, np.eye(7) - Jp @ J, atol=1e-12)
    assert np.allclose(P @ P, P, atol=1e-12) and np.allclose(J @ P, 0, atol=1e-12)
    N = nullspace_basis(J)
    assert np.allclose(N @ np.swapaxes(N, 1, 2), P, atol=1e-12)


def test_projector_rank_deficient():
    A = np.array([[1.0, 0, 0], [2.0, 0, 0]])  # rank 1 -> 2-D null space
    P = nullspace_projector(A)
    assert np.isclose(np.trace(P), 2.0)


def test_dls_minimises_eq127(J):
    x = np.random.default_rng(1).normal(size=(50, 6))
    lam = 0.1
    q = damped_least_squares(J, x, lam)
    # normal equations of ||x - J q||^2 + lam ||q||^2: (J^T J + lam I) q = J^T x
    lhs = (np.swapaxes(J, 1, 2) @ J + lam * np.eye(7)) @ q[..., None]
    assert np.allclose(lhs[..., 0], (np.swapaxes(J, 1, 2) @ x[..., None])[..., 0], atol=1e-10)
    assert np.allclose(damped_least_squares(J, x, 0.0), (pseudoinverse(J) @ x[..., None])[..., 0])
    with pytest.raises(InvalidArgumentError):
        damped_least_squares(J, x, -1.0)


def test_gradient_projection(J):
    g = np.random.default_rng(2).normal(size=(50, 7))
    d = project_gradient(J, g)
    assert np.allclose((J @ d[..., None])[..., 0], 0, atol=1e-12)
    x = np.random.default_rng(3).normal(size=(50, 6))
    r = gradient_projection_rate(J, x, g)
    assert np.allclose((J @ r[..., None])[..., 0], x, atol=1e-10)


def test_core_nullspace_imports_no_engine():
    """core/ is pure algebra: importing it loads neither the engine nor Pinocchio."""
    import subprocess
    import sys

    code = (
        "import sys, fault_tolerant_design.core.nullspace;"
        "print(any(m.startswith('fault_tolerant_design.engine') or m == 'pinocchio'"
        " for m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
