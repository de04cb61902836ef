"""An independent lower bound on max K at task points: dense joint-space sampling.

Shares no code with the manifold stack (no task adapter, IK projection, tracer or K objective of
:mod:`fault_tolerant_design.analysis`): ``samples`` uniform random configurations per point
(every joint in ``[-pi, pi)``) are pulled onto the point by their own Gauss-Newton iteration
(Moore-Penrose steps of ``numpy.linalg.pinv``, joint steps clipped), and ``K`` is evaluated by
:func:`~fault_tolerant_design.core.measures.fault_tolerance_index` (SVD) at every configuration
that reached the point. The largest value is a lower bound on the best ``K`` over all
self-motion manifolds through the point; the manifold search must not fall below it by more
than its own resolution. :func:`compare_with_search` lists every point where it does, with the
configuration that beats it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import make_rng, resolve_seed
from fault_tolerant_design.validation import integer, positive_count

__all__ = ["DenseBound", "Disagreement", "compare_with_search", "dense_lower_bound"]


@dataclass(frozen=True)
class DenseBound:
    """Dense-sampling lower bounds on max ``K``, one per task point.

    Attributes:
        K: Largest ``K`` over the samples that reached the point ``(P,)`` (``-inf`` if none).
        configurations: A configuration attaining it ``(P, n)`` [rad] (NaN if none).
        reached: Samples that reached the point ``(P,)``.
        samples: Samples per point.
        seed: The seed.
    """

    K: FloatArray
    configurations: FloatArray
    reached: NDArray[np.int64]
    samples: int
    seed: int


def dense_lower_bound(
    kinematics: Kinematics,
    targets: ArrayLike,
    *,
    samples: int = 1000,
    failures: int = 1,
    iterations: int = 30,
    tolerance: float = 1e-9,
    seed: int | None = None,
    block: int = 20,
) -> DenseBound:
    """Lower bounds on max ``K`` by sampling joint space densely (positional tasks).

    Args:
        kinematics: Engine kinematics with a positional task (``"planar"`` or ``"position"``).
        targets: Task points ``(P, m)`` [m].
        samples: Random configurations per point.
        failures: Number ``k`` of locked joints.
        iterations: Gauss-Newton iterations.
        tolerance: Position error [m] of a sample that counts.
        seed: Random seed (``None``: the default seed).
        block: Points per vectorised block.

    Returns:
        A :class:`DenseBound`.

    Raises:
        InvalidArgumentError: On a full-pose task, a bad shape or a bad count.
    """
    samples = positive_count(samples, "samples")
    iterations = integer(iterations, "iterations", minimum=0)
    if kinematics.task == "full":
        raise InvalidArgumentError("the dense cross-check handles positional tasks only", "full")
    X = np.array(targets, dtype=np.float64, ndmin=2)
    m, n = kinematics.m, kinematics.n
    if X.ndim != 2 or X.shape[1] != m:
        raise InvalidArgumentError(f"targets must have shape (P, {m}); got {X.shape}", X.shape)
    if samples < 1:
        raise InvalidArgumentError(f"samples must be >= 1; got {samples}", samples)
    seed_used = resolve_seed(seed)
    rng = make_rng(seed_used)
    P = len(X)
    K = np.full(P, -np.inf)
    Qb = np.full((P, n), np.nan)
    hits = np.zeros(P, dtype=np.int64)
    for lo in range(0, P, block):
        Xb = np.repeat(X[lo : lo + block], samples, axis=0)
        Q = rng.uniform(-np.pi, np.pi, (len(Xb), n))
        for _ in range(iterations):
            e = Xb - kinematics.tool_position(Q)[:, :m]
            dq = np.einsum("nij,nj->ni", np.linalg.pinv(kinematics.jacobian(Q)), e)
            s = np.linalg.norm(dq, axis=1, keepdims=True)
            Q += dq * np.minimum(1.0, 0.5 / np.maximum(s, 1e-300))
        err = np.linalg.norm(Xb - kinematics.tool_position(Q)[:, :m], axis=1)
        k = np.where(
            err <= tolerance, fault_tolerance_index(kinematics.jacobian(Q), failures), -np.inf
        )
        k = k.reshape(-1, samples)
        best = np.argmax(k, axis=1)
        rows = np.arange(len(k))
        K[lo : lo + block] = k[rows, best]
        Qb[lo : lo + block] = Q.reshape(-1, samples, n)[rows, best]
        hits[lo : lo + block] = np.sum(np.isfinite(k), axis=1)
    Qb[~np.isfinite(K)] = np.nan
    return DenseBound(K, Qb, hits, int(samples), seed_used)


@dataclass(frozen=True)
class Disagreement:
    """A point where dense sampling beats the manifold search by more than the tolerance.

    Attributes:
        index: Index of the point.
        target: The task point ``(m,)`` [m].
        K_search: The search's max ``K``.
        K_dense: The dense bound.
        configuration: The configuration that attains ``K_dense`` ``(n,)`` [rad].
    """

    index: int
    target: FloatArray
    K_search: float
    K_dense: float
    configuration: FloatArray


def compare_with_search(
    targets: ArrayLike, K_search: ArrayLike, bound: DenseBound, *, tolerance: float = 2e-3
) -> list[Disagreement]:
    """Every point whose search result is below the dense bound minus ``tolerance``.

    Points the dense sampling did not reach are skipped; an unreached (NaN) search result at a
    point the sampling reached is a disagreement.
    """
    X = np.array(targets, dtype=np.float64, ndmin=2)
    Ks = np.nan_to_num(np.asarray(K_search, dtype=np.float64), nan=-np.inf)
    bad = np.isfinite(bound.K) & (Ks < bound.K - tolerance)
    return [
        Disagreement(int(i), X[i].copy(), float(Ks[i]), float(bound.K[i]), bound.configurations[i])
        for i in np.flatnonzero(bad)
    ]
