"""Pareto fronts and the surrogate proposals of the design search.

* :func:`pareto_mask` -- the non-dominated rows of an objective matrix (all maximised), with a
  tie tolerance: a row is dominated only by a row at least as good in every objective and better
  by more than the tolerance in one (so values within the tolerance of the best are ties).
* :func:`propose` -- the next candidates of a finite pool: a ridge regression of every objective
  on the family's one-hot features, fitted to the evaluated candidates, predicts the rest; a
  single objective takes the best predictions, several take the best of random Chebyshev
  scalarisations (ParEGO-style weights drawn from the batch's seeded generator).
* :func:`propose_sampled` -- the next candidates of continuous parameters: optuna's TPE sampler
  (multi-objective for several), seeded per batch, on a fresh in-memory study holding the
  evaluated candidates, so a proposal depends only on the seed, the batch and the history.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import optuna
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray

__all__ = ["PROMOTION_SLACK", "pareto_mask", "promotion_mask", "propose", "propose_sampled"]

#: Successive halving promotes a candidate that would be on the front if it were better by this
#: share of each objective's observed range (or by 1.96 of its standard error, if larger).
PROMOTION_SLACK = 0.05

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


def promotion_mask(
    prior: FloatArray, batch: FloatArray, batch_se: FloatArray, tol: float = 0.0
) -> NDArray[np.bool_]:
    """Batch rows that might be on the front at a higher fidelity level (all maximised).

    A row is promoted when, improved by its slack (:data:`PROMOTION_SLACK` of each objective's
    range over ``prior`` and ``batch``, or 1.96 of its standard error if larger), no row of
    ``prior`` or of the rest of ``batch`` dominates it.

    Args:
        prior: Values of the candidates already at the higher level ``(P, m)``.
        batch: Values of the batch at the lower level ``(B, m)``.
        batch_se: Their standard errors ``(B, m)`` (NaN where none).
        tol: The front's tie tolerance.

    Returns:
        ``(B,)`` mask.
    """
    V = np.concatenate([prior, batch]).astype(np.float64)
    ok = np.all(np.isfinite(V), axis=1)
    span = np.ptp(V[ok], axis=0) if ok.any() else np.zeros(V.shape[1])
    se = np.where(np.isfinite(batch_se), np.abs(batch_se), 0.0)
    slack = np.maximum(PROMOTION_SLACK * span, 1.959963984540054 * se)
    out = np.zeros(len(batch), dtype=bool)
    others = V[ok]
    for r in range(len(batch)):
        if not np.all(np.isfinite(batch[r])):
            continue
        b = batch[r] + slack[r]
        ge = np.all(others >= b, axis=1)
        gt = np.any(others > b + tol, axis=1)
        out[r] = not np.any(ge & gt)
    return out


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


def propose_sampled(
    space: dict[str, optuna.distributions.BaseDistribution],
    history: Sequence[tuple[dict[str, Any], Sequence[float]]],
    maximize: Sequence[bool],
    k: int,
    seed: Sequence[int],
) -> list[dict[str, Any]]:
    """``k`` parameter sets from optuna's TPE sampler given the evaluated ``history``.

    Args:
        space: The parameters' distributions.
        history: ``(params, values)`` of the evaluated candidates, in evaluation order
            (candidates with a non-finite value are left out).
        maximize: Direction of each objective.
        k: How many to propose.
        seed: Entropy of the sampler's seed (the run's seed and the batch number).

    Returns:
        ``k`` parameter dicts.
    """
    optuna.logging.set_verbosity(optuna.logging.WARNING)  # the library never prints
    state = int(np.random.SeedSequence(list(seed)).generate_state(1)[0])
    sampler = optuna.samplers.TPESampler(seed=state, multivariate=True)
    directions = [
        optuna.study.StudyDirection.MAXIMIZE if m else optuna.study.StudyDirection.MINIMIZE
        for m in maximize
    ]
    study = optuna.create_study(directions=directions, sampler=sampler)
    study.add_trials(
        [
            optuna.trial.create_trial(params=p, distributions=space, values=list(v))
            for p, v in history
            if all(math.isfinite(x) for x in v)
        ]
    )
    out = []
    for _ in range(k):
        trial = study.ask(space)
        out.append(dict(trial.params))
        study.tell(trial, state=optuna.trial.TrialState.FAIL)  # a proposal, not a result
    return out
