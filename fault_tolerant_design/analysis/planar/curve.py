"""Max K versus distance from the base of a planar 3R or 4R arm (Sections 4.4, 5.4).

For a planar arm ``K`` does not depend on ``theta_1``: rotating joint 1 rotates the whole arm
about the base, so the best ``K`` over every configuration whose tool is at distance ``d`` from
the base is a function of ``d`` alone. :func:`max_k_curve` computes it at the task points
``(d, 0)``:

* 1-D null spaces (3R arm, position task): every self-motion manifold is traced
  (:func:`~fault_tolerant_design.analysis.selfmotion.all_manifolds.find_all_manifolds`) and its best sample polished;
* 2-D null spaces (4R arm): ``K`` is maximised by null-space gradient projection
  (:func:`~fault_tolerant_design.analysis.selfmotion.maximize.maximize_on_manifold`) from several starts.

Starts come from one random cloud whose configurations are rotated by ``theta_1`` onto the
``x`` axis, so the cloud member nearest to ``(d, 0)`` is the one whose reach is nearest ``d``.
Neighbouring distances then seed each other (App. B.2) until nothing improves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.all_manifolds import find_all_manifolds
from fault_tolerant_design.analysis.selfmotion.maximize import maximize_on_manifold
from fault_tolerant_design.analysis.selfmotion.objective import kept_failure_sets
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics, as_task
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import check_work, positive_count

__all__ = ["MaxKCurve", "check_planar", "max_k_curve", "on_axis", "reach_limits"]


@dataclass(frozen=True)
class MaxKCurve:
    """Maximum of ``K`` over all configurations at each distance from the base.

    Attributes:
        distance: Distances from the base ``(D,)`` [m] (task points ``(d, 0)``).
        K_max: Best ``K`` (over the chosen failure sets) at each distance ``(D,)``.
        configurations: A maximising configuration per distance ``(D, n)`` [rad].
        sigma_after_failure: ``sigma_2`` of every failure set at that configuration ``(D, C)``.
        failure_sets: Locked joints of each failure set, 1-based ``(C, k)``.
        used_sets: Indices of the failure sets that define ``K`` ``(C',)``.
        candidates: Local maxima found per distance ``(D, S, n)`` [rad] (NaN-padded).
        candidate_K: Their ``K`` ``(D, S)`` (``-inf`` padded).
        failures: Number ``k`` of simultaneously locked joints.
        seed: Seed of the random cloud.
    """

    distance: FloatArray
    K_max: FloatArray
    configurations: FloatArray
    sigma_after_failure: FloatArray
    failure_sets: NDArray[np.intp]
    used_sets: NDArray[np.intp]
    candidates: FloatArray
    candidate_K: FloatArray
    failures: int
    seed: int | None


def on_axis(task: TaskKinematics, Q: FloatArray) -> FloatArray:
    """Rotate joint 1 so that each tool point lies on the positive ``x`` axis."""
    X = task.point(Q)
    R = Q.copy()
    R[:, 0] -= np.arctan2(X[:, 1], X[:, 0])
    R[:, 0] = wrap_angle(R[:, 0])
    return R


def check_planar(task: TaskKinematics) -> None:
    """Refuse a task that is not a planar 3R/4R positional task with joint 1 at the base origin.

    Raises:
        InvalidArgumentError: If it is not.
    """
    if task.task_dim != 2:
        raise InvalidArgumentError(
            f"planar analysis needs a planar positional task (2 rows); got {task.task_dim}",
            task.task_dim,
        )
    if task.dof - task.task_dim not in (1, 2):
        raise InvalidArgumentError(
            f"planar analysis supports 3R and 4R arms (1-D or 2-D null space); got {task.dof} "
            "joints",
            task.dof,
        )
    q = np.zeros((1, task.dof))
    J = task.jacobian(q)[0]
    base = task.point(q)[0] - np.array([J[1, 0], -J[0, 0]])
    if np.linalg.norm(base) > 1e-9:
        raise InvalidArgumentError(
            f"planar analysis measures distance from joint 1, whose axis must pass through the "
            f"base origin; it is at {base.tolist()}",
            base.tolist(),
        )


def reach_limits(task: TaskKinematics) -> tuple[float, float]:
    """Inner and outer radius of the workspace annulus of a planar revolute arm [m].

    Column ``i`` of a planar positional Jacobian is the tool offset from joint ``i`` turned by
    90 degrees, so link ``i`` is ``|j_i - j_(i+1)|`` (the last link ``|j_n|``) at any
    configuration; the reach is their sum and the inner radius ``max(0, 2 max_i a_i - sum a)``.

    Raises:
        InvalidArgumentError: If the task is not planar.
    """
    task = as_task(task, "planar")
    check_planar(task)
    J = task.jacobian(np.zeros((1, task.dof)))[0]
    cols = np.concatenate([J.T, np.zeros((1, 2))])
    a = np.linalg.norm(np.diff(cols, axis=0), axis=1)
    return float(max(0.0, 2 * a.max() - a.sum())), float(a.sum())


def max_k_curve(
    task: TaskKinematics,
    distances: ArrayLike,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    starts: int = 12,
    cloud_size: int = 20000,
    sweeps: int = 3,
    extra_starts: ArrayLike | None = None,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> MaxKCurve:
    """Maximum ``K`` versus distance from the base for a planar 3R or 4R arm.

    Args:
        task: Planar task kinematics (``m = 2``, ``n`` = 3 or 4).
        distances: Distances ``(D,)`` [m], each inside the workspace.
        failures: Number ``k`` of simultaneously locked joints (1 for 3R, 2 for 4R in the
            reference).
        only: Optimise only these failure sets (1-based joints), e.g. ``[[3]]`` (Section 4.5).
        starts: Cloud configurations started per distance.
        cloud_size: Size of the random cloud.
        sweeps: Neighbour-seeding sweeps after the first pass.
        extra_starts: Additional start configurations ``(E, n)`` [rad] (e.g. the design
            configuration), each started at every distance.
        seed: Seed of the random cloud.
        progress: Called with the number of newly finished passes (``1 + sweeps`` in all).

    Returns:
        A :class:`MaxKCurve`.

    Raises:
        InvalidArgumentError: If the task is not planar 3R/4R or distances are not positive.
    """
    starts = positive_count(starts, "starts")
    cloud_size = positive_count(cloud_size, "cloud_size")
    task = as_task(task, "planar")
    check_planar(task)
    n = task.dof
    d = _distances(task, distances)
    keep = kept_failure_sets(n, failures, only)
    D = d.size
    targets = np.stack([d, np.zeros(D)], axis=1)
    S0 = _cloud_starts(task, d, starts, cloud_size, extra_starts, seed)
    cand, candK = _first_pass(task, targets, S0, failures, only, seed)
    if progress is not None:
        progress(1)
    best = np.argmax(candK, axis=1)
    Kb = candK[np.arange(D), best]
    Qb = cand[np.arange(D), best]
    for _ in range(sweeps):
        if D < 2:
            break
        cand, candK = _neighbour_sweep(task, targets, cand, candK, Qb, failures, only)
        nb = np.argmax(candK, axis=1)
        nK = candK[np.arange(D), nb]
        improved = bool(np.any(nK > Kb + 1e-12))
        Kb, Qb = nK, cand[np.arange(D), nb]
        if progress is not None:
            progress(1)
        if not improved:
            break
    sig = sigma_after_failure(task.jacobian(Qb), failures)
    return MaxKCurve(
        distance=d,
        K_max=Kb,
        configurations=Qb,
        sigma_after_failure=sig,
        failure_sets=failure_sets(n, failures) + 1,
        used_sets=keep,
        candidates=cand,
        candidate_K=candK,
        failures=failures,
        seed=seed,
    )


def _distances(task: TaskKinematics, distances: ArrayLike) -> FloatArray:
    """``distances`` as a ``(D,)`` array, each positive and inside the workspace annulus."""
    d = np.asarray(distances, dtype=np.float64).reshape(-1)
    if d.size == 0 or np.any(~np.isfinite(d)) or np.any(d <= 0):
        raise InvalidArgumentError("distances must be finite and positive", distances)
    check_work(f"{d.size} distances", d.size, d.size * 8.0 * 64 * task.dof)
    r_in, r_out = reach_limits(task)
    outside = d[(d > r_out * (1 + 1e-9)) | (d < r_in * (1 - 1e-9))]
    if outside.size:
        raise InvalidArgumentError(
            f"distance {float(outside[0]):g} m is outside the workspace of the arm (distances "
            f"{r_in:.6g} .. {r_out:.6g} m from the base are reachable)",
            float(outside[0]),
        )
    return d


def _cloud_starts(
    task: TaskKinematics,
    d: FloatArray,
    starts: int,
    cloud_size: int,
    extra_starts: ArrayLike | None,
    seed: int | None,
) -> FloatArray:
    """Starts ``(D, starts + E, n)``: per distance the ``starts`` cloud members (turned onto the
    ``x`` axis) whose reach is nearest, then the extra starts."""
    n, D = task.dof, d.size
    CQ = on_axis(task, task.random_angles(cloud_size, seed))
    cr = task.point(CQ)[:, 0]
    order = np.argsort(cr)
    pos = np.searchsorted(cr[order], d)
    lo = np.clip(pos - starts // 2, 0, len(cr) - starts)
    idx = order[lo[:, None] + np.arange(starts)[None, :]]  # (D, starts)
    extra = (
        np.empty((0, n))
        if extra_starts is None
        else on_axis(task, np.array(extra_starts, dtype=np.float64, ndmin=2))
    )
    return np.concatenate([CQ[idx], np.broadcast_to(extra, (D, *extra.shape))], axis=1)


def _first_pass(
    task: TaskKinematics,
    targets: FloatArray,
    S0: FloatArray,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    seed: int | None,
) -> tuple[FloatArray, FloatArray]:
    """Local maxima ``(D, S, n)`` and their ``K`` ``(D, S)`` from the starts ``S0``: every
    manifold traced (1-D null space) or null-space maximisation (2-D)."""
    D, s, n = S0.shape
    if task.dof - task.task_dim == 1:
        sets = find_all_manifolds(
            task,
            targets,
            failures=failures,
            only=only,
            starts=s,
            cloud=(S0.reshape(-1, n), np.repeat(targets, s, axis=0)),
            seed=seed,
        )
        ns = max(1, max(len(m.traces) for m in sets))
        cand = np.full((D, ns, n), np.nan)
        candK = np.full((D, ns), -np.inf)
        for i, m in enumerate(sets):
            for j, tr in enumerate(m.traces):
                cand[i, j], candK[i, j] = tr.q_max, tr.K_max
        return cand, candK
    res = maximize_on_manifold(
        task, S0.reshape(-1, n), np.repeat(targets, s, axis=0), failures=failures, only=only
    )
    cand = res.configurations.reshape(D, -1, n)
    return cand, np.where(res.position_error < 1e-9, res.K, -np.inf).reshape(D, -1)


def _neighbour_sweep(
    task: TaskKinematics,
    targets: FloatArray,
    cand: FloatArray,
    candK: FloatArray,
    Qb: FloatArray,
    failures: int,
    only: Sequence[Sequence[int]] | None,
) -> tuple[FloatArray, FloatArray]:
    """The candidates with two more per distance: the maxima reached from both neighbours'
    best configurations ``Qb`` (App. B.2)."""
    D, n = Qb.shape
    seeds_q = np.concatenate([Qb[:-1], Qb[1:]])
    seeds_i = np.concatenate([np.arange(1, D), np.arange(D - 1)])
    res = maximize_on_manifold(
        task, seeds_q, targets[seeds_i], failures=failures, only=only, initial_radius=0.05
    )
    ok = res.position_error < 1e-9
    newK = np.full((D, 2), -np.inf)
    newQ = np.full((D, 2, n), np.nan)
    half = D - 1
    for col, sl in ((0, slice(0, half)), (1, slice(half, 2 * half))):
        ii = seeds_i[sl]
        newK[ii, col] = np.where(ok[sl], res.K[sl], -np.inf)
        newQ[ii, col] = res.configurations[sl]
    return np.concatenate([cand, newQ], axis=1), np.concatenate([candK, newK], axis=1)
