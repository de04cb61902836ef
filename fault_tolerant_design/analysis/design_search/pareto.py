"""Pareto fronts and the surrogate proposals of the design search.

* :func:`pareto_mask` -- the non-dominated rows of an objective matrix (all maximised), with a
  tie tolerance: a row is dominated only by a row at least as good in every objective and better
  by more than the tolerance in one (so values within the tolerance of the best are ties).
* :func:`propose` -- the next candidates of a finite pool: a ridge regression of every objective
  on the family's one-hot features, fitted to the evaluated candidates, predicts the rest; a
  single objective takes the best predictions, several take the best of random Chebyshev
  scalarisations (ParEGO-style weights drawn from the batch's seeded generator).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray

__all__ = ["pareto_mask", "propose"]

#: Most unevaluated candidates scored per proposal (a seeded subsample of larger pools).
MAX_SCORED = 50_000
_RIDGE = 0.1


def pareto_mask(Y: FloatArray, tol: float = 0.0) -> NDArray[np.bool_]:
    """Non-dominated rows of ``Y`` (every column maximised; rows with NaN are never on it).

    Args:
        Y: Objective values ``(N, m)``, larger is better.
        tol: Tie tolerance (objective units): ``a`` dominates ``b`` iff ``a >= b`` everywhere and
            ``a > b + tol`` somewhere.

    Returns:
        ``(N,)`` mask of the front.
    """
    Y = np.asarray(Y, dtype=np.float64)
    ok = np.all(np.isfinite(Y), axis=1)
    mask = ok.copy()
    V = Y[ok]
    for r, i in enumerate(np.flatnonzero(ok)):
        ge = np.all(V >= V[r], axis=1)
        gt = np.any(V > V[r] + tol, axis=1)
        mask[i] = not np.any(ge & gt)
    return mask


def _fit_predict(Xs: FloatArray, y: FloatArray, Xp: FloatArray) -> FloatArray:
    mu = float(y.mean())
    A = Xs.T @ Xs + _RIDGE * np.eye(Xs.shape[1])
    w = np.linalg.solve(A, Xs.T @ (y - mu))
    return np.asarray(Xp @ w + mu, dtype=np.float64)


def propose(
    features: FloatArray,
    Y: FloatArray,
    pool: NDArray[np.intp],
    features_of: object,
    k: int,
    rng: np.random.Generator,
) -> NDArray[np.intp]:
    """``k`` unevaluated candidates of ``pool`` predicted best (see the module docstring).

    Args:
        features: Features of the evaluated candidates ``(E, F)``.
        Y: Their objective values ``(E, m)``, maximised (NaN rows are left out of the fit).
        pool: The unevaluated candidates (indices).
        features_of: ``features_of(idx) -> (len(idx), F)`` for unevaluated candidates.
        k: How many to propose.
        rng: The batch's generator (subsample and weights).

    Returns:
        Up to ``k`` distinct indices of ``pool``, best first.
    """
    if pool.size <= k:
        return pool
    if pool.size > MAX_SCORED:
        pool = np.sort(rng.choice(pool, MAX_SCORED, replace=False))
    ok = np.all(np.isfinite(Y), axis=1)
    Xs, Ys = features[ok], Y[ok]
    Xp = features_of(pool)  # type: ignore[operator]
    pred = np.stack([_fit_predict(Xs, Ys[:, j], Xp) for j in range(Ys.shape[1])], axis=1)
    if pred.shape[1] == 1:
        return pool[np.argsort(-pred[:, 0], kind="stable")[:k]]
    lo, hi = Ys.min(axis=0), Ys.max(axis=0)
    z = (pred - lo) / np.where(hi > lo, hi - lo, 1.0)
    chosen: list[int] = []
    taken = np.zeros(pool.size, dtype=bool)
    for _ in range(k):
        w = rng.dirichlet(np.ones(pred.shape[1]))
        score = np.min(w * z, axis=1) + 1e-3 * (w * z).sum(axis=1)
        score[taken] = -np.inf
        j = int(np.argmax(score))
        taken[j] = True
        chosen.append(j)
    return pool[np.asarray(chosen, dtype=np.intp)]
