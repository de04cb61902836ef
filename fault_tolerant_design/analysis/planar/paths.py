"""Paths through the max-K configurations of a planar arm (Table 4's joint motion, Section 5.4).

:func:`least_motion_path` chains maximisers of a :class:`~fault_tolerant_design.analysis.planar.curve.MaxKCurve`
over a run of distances with the least total joint motion (dynamic programming);
:func:`local_K` follows the locally optimal configuration from a start without jumps.
Angles in [rad].
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.planar.curve import MaxKCurve
from fault_tolerant_design.analysis.selfmotion.maximize import MaximizeResult, maximize_on_manifold
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.measures import sigma_after_failure

__all__ = ["least_motion_path", "local_K"]


def local_K(
    task: TaskKinematics,
    curve: MaxKCurve,
    i0: int,
    q_start: FloatArray,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    tol: float,
) -> FloatArray:
    """``K`` ``(D,)`` along the locally optimal configuration followed without jumps outward
    from grid index ``i0`` (start ``q_start``) in both directions, in lockstep: each distance
    is a local maximisation from the previous one."""
    d = curve.distance
    D = len(d)
    K = np.full(D, np.nan)
    K[i0] = sigma_after_failure(task.jacobian(q_start[None]), failures)[0, curve.used_sets].min()
    state = {+1: q_start.copy(), -1: q_start.copy()}
    for s in range(1, D):
        chains = [c for c in (+1, -1) if 0 <= i0 + c * s < D]
        if not chains:
            break
        idx = [i0 + c * s for c in chains]
        Q = np.array([state[c] for c in chains])
        T = np.stack([d[idx], np.zeros(len(idx))], axis=1)
        res = _continue(task, Q, T, curve.K_max[idx] - 0.1 * tol, failures, only, 120)
        for j, (c, i) in enumerate(zip(chains, idx, strict=True)):
            K[i] = res.K[j]
            state[c] = res.configurations[j].copy()
    return K


def _dedup(Q: FloatArray, radius: float) -> NDArray[np.intp]:
    """Indices of a subset of ``Q`` with pairwise wrapped distances above ``radius``."""
    keep: list[int] = []
    for i in range(len(Q)):
        if all(np.linalg.norm(wrap_angle(Q[i] - Q[j])) > radius for j in keep):
            keep.append(i)
    return np.array(keep, dtype=np.intp)


def least_motion_path(
    task: TaskKinematics,
    curve: MaxKCurve,
    ia: int,
    ib: int,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    tol: float,
    max_nodes: int = 12,
) -> tuple[FloatArray, list[float]]:
    """Least joint motion sequence of maximisers over grid indices ``ia..ib`` (inclusive).

    Nodes at each distance are the maximisers found by :func:`max_k_curve` plus the
    continuations (local maximisation from the previous distance's nodes, all in lockstep);
    dynamic programming picks the chain with the least total Euclidean joint motion.

    Returns:
        ``(path (ib - ia + 1, n), edge motions [rad])``.
    """
    d = curve.distance

    def maximisers(i: int) -> FloatArray:
        ok = curve.candidate_K[i] >= curve.K_max[i] - tol
        Q = curve.candidates[i][ok]
        Q = Q[np.argsort(-curve.candidate_K[i][ok])]
        return Q[_dedup(Q, 1e-3)][:max_nodes]

    nodes = [maximisers(ia)]
    for i in range(ia, ib):
        prev = nodes[-1]
        T = np.tile([d[i + 1], 0.0], (len(prev), 1))
        res = _continue(task, prev, T, curve.K_max[i + 1] - 0.1 * tol, failures, only, 60)
        good = (res.K >= curve.K_max[i + 1] - tol) & (res.position_error < 1e-9)
        Q = np.concatenate([res.configurations[good], maximisers(i + 1)])
        if len(Q) == 0:
            Q = curve.configurations[i + 1][None]
        nodes.append(Q[_dedup(Q, 1e-3)][:max_nodes])
    cost = np.zeros(len(nodes[0]))
    back: list[NDArray[np.intp]] = []
    for a, b in itertools.pairwise(nodes):
        dist = np.linalg.norm(wrap_angle(b[None, :, :] - a[:, None, :]), axis=-1)  # (A, B)
        tot = cost[:, None] + dist
        arg = np.argmin(tot, axis=0)
        back.append(arg)
        cost = tot[arg, np.arange(len(b))]
    j = int(np.argmin(cost))
    idx = [j]
    for arg in reversed(back):
        j = int(arg[j])
        idx.append(j)
    idx.reverse()
    path = np.array([nodes[t][idx[t]] for t in range(len(nodes))])
    steps = np.linalg.norm(wrap_angle(np.diff(path, axis=0)), axis=1).tolist()
    return path, steps


def _continue(
    task: TaskKinematics,
    Q: FloatArray,
    T: FloatArray,
    threshold: FloatArray | float,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    max_iterations: int,
) -> MaximizeResult:
    """Local maximisation at the task points ``T`` from the neighbouring configurations ``Q``,
    stopped at ``threshold`` (a continuation step of a path)."""
    return maximize_on_manifold(
        task,
        Q,
        T,
        failures=failures,
        only=only,
        initial_radius=0.02,
        min_radius=1e-6,
        max_iterations=max_iterations,
        threshold=threshold,
    )
