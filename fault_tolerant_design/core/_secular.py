"""Compiled single-failure route of :mod:`fault_tolerant_design.core.measures` (``method="numba"``).

Imported only when that route is asked for. The kernel is the engine's
(:func:`fault_tolerant_design.engine._lanes.secular_batch`: per Jacobian one eigendecomposition of
``J J^T`` -- Householder tridiagonalisation + implicit QL -- then for every column the secular
equation of the rank-one downdate ``J J^T - j_f j_f^T``), so there is one implementation of the
secular kernel; it compiles on its first call (``cache=True``). Small values are rechecked by
the caller.
"""

from __future__ import annotations

import numpy as np

__all__ = ["sigma_min_secular_numba"]


def sigma_min_secular_numba(A: np.ndarray) -> np.ndarray:
    """Single-failure ``sigma_m`` of every column removal, ``(B, m, n) -> (B, n)``."""
    from fault_tolerant_design.engine._lanes import secular_batch

    A = np.ascontiguousarray(A, dtype=np.float64)
    out = np.empty((A.shape[0], A.shape[2]))
    if out.size:
        secular_batch(A, out)
    return out
