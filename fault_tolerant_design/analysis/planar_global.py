"""Global fault tolerance of planar arms: max K versus distance and Table 4 (Sections 4.4, 5.4).

For a planar arm ``K`` does not depend on ``theta_1``: rotating joint 1 rotates the whole arm
about the base, so the best ``K`` over every configuration whose tool is at distance ``d`` from
the base is a function of ``d`` alone. It is computed at the task points ``(d, 0)``:

* 1-D null spaces (3R arm, position task): every self-motion manifold is traced
  (:func:`~fault_tolerant_design.analysis.manifold_search.find_all_manifolds`) and its best sample polished;
* 2-D null spaces (4R arm): ``K`` is maximised by null-space gradient projection
  (:func:`~fault_tolerant_design.analysis.manifold_max.maximize_on_manifold`) from several starts.

Starts come from one random cloud whose configurations are rotated by ``theta_1`` onto the
``x`` axis, so the cloud member nearest to ``(d, 0)`` is the one whose reach is nearest ``d``.
Neighbouring distances then seed each other (App. B.2) until nothing improves.

:func:`analyze_planar` adds the Table 4 figures: reach, fault-tolerant workspace, the piece
containing the design point, joint motion per metre along the max-K configurations and the
algorithmic singularities (distances where staying at max ``K`` forces a jump).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.manifold_max import maximize_on_manifold
from fault_tolerant_design.analysis.manifold_search import find_all_manifolds
from fault_tolerant_design.analysis.objective import kept_failure_sets
from fault_tolerant_design.analysis.tasks import EngineTask, TaskKinematics, as_task, wrap_angle
from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import check_work

__all__ = [
    "MaxKCurve",
    "PlanarAnalysis",
    "analyze_planar",
    "max_k_curve",
    "reach_limits",
]

FloatArray = NDArray[np.float64]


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


def _on_axis(task: TaskKinematics, Q: FloatArray) -> FloatArray:
    """Rotate joint 1 so that each tool point lies on the positive ``x`` axis."""
    X = task.point(Q)
    R = Q.copy()
    R[:, 0] -= np.arctan2(X[:, 1], X[:, 0])
    R[:, 0] = wrap_angle(R[:, 0])
    return R


def _check_planar(task: TaskKinematics) -> None:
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
    _check_planar(task)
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
    task = as_task(task, "planar")
    _check_planar(task)
    n = task.dof
    d = np.asarray(distances, dtype=np.float64).reshape(-1)
    if d.size == 0 or np.any(~np.isfinite(d)) or np.any(d <= 0):
        raise InvalidArgumentError("distances must be finite and positive", distances)
    check_work(f"{d.size} distances", d.size, d.size * 8.0 * 64 * n)
    r_in, r_out = reach_limits(task)
    outside = d[(d > r_out * (1 + 1e-9)) | (d < r_in * (1 - 1e-9))]
    if outside.size:
        raise InvalidArgumentError(
            f"distance {float(outside[0]):g} m is outside the workspace of the arm (distances "
            f"{r_in:.6g} .. {r_out:.6g} m from the base are reachable)",
            float(outside[0]),
        )
    keep = kept_failure_sets(n, failures, only)
    D = d.size
    targets = np.stack([d, np.zeros(D)], axis=1)
    CQ = task.random_angles(cloud_size, seed)
    CQ = _on_axis(task, CQ)
    CX = task.point(CQ)
    cr = CX[:, 0]
    order = np.argsort(cr)
    cr_sorted = cr[order]
    pos = np.searchsorted(cr_sorted, d)
    lo = np.clip(pos - starts // 2, 0, len(cr) - starts)
    idx = order[lo[:, None] + np.arange(starts)[None, :]]  # (D, starts)
    extra = (
        np.empty((0, n))
        if extra_starts is None
        else _on_axis(task, np.array(extra_starts, dtype=np.float64, ndmin=2))
    )
    S0 = np.concatenate([CQ[idx], np.broadcast_to(extra, (D, *extra.shape))], axis=1)
    if task.dof - task.task_dim == 1:
        sets = find_all_manifolds(
            task,
            targets,
            failures=failures,
            only=only,
            starts=S0.shape[1],
            cloud=(S0.reshape(-1, n), np.repeat(targets, S0.shape[1], axis=0)),
            seed=seed,
        )
        ns = max(1, max(len(s.traces) for s in sets))
        cand = np.full((D, ns, n), np.nan)
        candK = np.full((D, ns), -np.inf)
        for i, s in enumerate(sets):
            for j, tr in enumerate(s.traces):
                cand[i, j], candK[i, j] = tr.q_max, tr.K_max
    else:
        res = maximize_on_manifold(
            task,
            S0.reshape(-1, n),
            np.repeat(targets, S0.shape[1], axis=0),
            failures=failures,
            only=only,
        )
        cand = res.configurations.reshape(D, -1, n)
        candK = np.where(res.position_error < 1e-9, res.K, -np.inf).reshape(D, -1)
    if progress is not None:
        progress(1)
    best = np.argmax(candK, axis=1)
    Kb = candK[np.arange(D), best]
    Qb = cand[np.arange(D), best]
    for _ in range(sweeps):
        if D < 2:
            break
        seeds_q = np.concatenate([Qb[:-1], Qb[1:]])
        seeds_i = np.concatenate([np.arange(1, D), np.arange(D - 1)])
        res = maximize_on_manifold(
            task, seeds_q, targets[seeds_i], failures=failures, only=only, initial_radius=0.05
        )
        ok = res.position_error < 1e-9
        improved = False
        newK = np.full((D, 2), -np.inf)
        newQ = np.full((D, 2, n), np.nan)
        half = D - 1
        for col, sl in ((0, slice(0, half)), (1, slice(half, 2 * half))):
            ii = seeds_i[sl]
            newK[ii, col] = np.where(ok[sl], res.K[sl], -np.inf)
            newQ[ii, col] = res.configurations[sl]
        cand = np.concatenate([cand, newQ], axis=1)
        candK = np.concatenate([candK, newK], axis=1)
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


@dataclass(frozen=True)
class PlanarAnalysis:
    """Table 4 figures of one planar arm (Section 5.4), plus the curve they come from.

    Areas: the workspace is the annulus ``inner_radius <= d <= reach``; a set of distances is
    measured by the annulus area it sweeps (``2 pi d dd``), because the fault-tolerant workspace
    is a part of the planar workspace (a distance-weighted share is also given).

    Attributes:
        curve: The max-K curve (global maxima over all configurations per distance).
        reach: Outer radius of the workspace [m].
        inner_radius: Inner radius of the workspace [m].
        design_distance: Distance of the design configuration's tool from the base [m].
        K_design: ``K`` at the design configuration.
        tolerance: Absolute tolerance of ``K_max >= K_design`` (``rtol * K_design``).
        ft_intervals: Fault-tolerant distance intervals ``(lo, hi)`` [m], crossings
            interpolated linearly between grid points.
        ft_workspace_pct: Fault-tolerant share of the workspace area [%].
        ft_workspace_pct_by_distance: Fault-tolerant share of the distance range [%].
        ft_smaller_piece_pct: When the region is split, the area share of the piece containing
            the design point [%]; ``None`` if not split.
        path: The least-motion sequence of max-K configurations inside the fault-tolerant
            region ``(D, n)`` [rad] (NaN outside it).
        K_local: ``K`` when the locally optimal configuration is followed without jumps ``(D,)``.
        joint_motion_deg_per_m: Euclidean norm of ``dq`` [deg] summed along ``path`` inside
            the fault-tolerant region, per metre of distance; ``None`` if the region is empty.
        joint_motion_l1_deg_per_m: The same with the sum over joints of ``|dq|``.
        algorithmic_singularities: Distances [m] where staying at max ``K`` forces a jump.
        ft_workspace_pct_before_singularity: Area share of the fault-tolerant region between
            the nearest algorithmic singularities below and above the design distance [%]
            (``None`` without singularities).
        joint_motion_before_singularity: Joint motion [deg/m] over that region (or ``None``).
    """

    curve: MaxKCurve
    reach: float
    inner_radius: float
    design_distance: float
    K_design: float
    tolerance: float
    ft_intervals: tuple[tuple[float, float], ...]
    ft_workspace_pct: float
    ft_workspace_pct_by_distance: float
    ft_smaller_piece_pct: float | None
    path: FloatArray
    K_local: FloatArray
    joint_motion_deg_per_m: float | None
    joint_motion_l1_deg_per_m: float | None
    algorithmic_singularities: tuple[float, ...]
    ft_workspace_pct_before_singularity: float | None
    joint_motion_before_singularity: float | None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary (the ``ftd planar-analysis --json`` object)."""
        c = self.curve
        return {
            "distance": c.distance.tolist(),
            "K_max": c.K_max.tolist(),
            "failure_sets": c.failure_sets.tolist(),
            "used_failure_sets": (c.failure_sets[c.used_sets]).tolist(),
            "sigma_after_failure": c.sigma_after_failure.T.tolist(),
            "K_local": self.K_local.tolist(),
            "reach": self.reach,
            "inner_radius": self.inner_radius,
            "design_distance": self.design_distance,
            "K_design": self.K_design,
            "tolerance": self.tolerance,
            "ft_intervals": [list(iv) for iv in self.ft_intervals],
            "ft_workspace_pct": self.ft_workspace_pct,
            "ft_workspace_pct_by_distance": self.ft_workspace_pct_by_distance,
            "ft_smaller_piece_pct": self.ft_smaller_piece_pct,
            "joint_motion_deg_per_m": self.joint_motion_deg_per_m,
            "joint_motion_l1_deg_per_m": self.joint_motion_l1_deg_per_m,
            "algorithmic_singularities": list(self.algorithmic_singularities),
            "ft_workspace_pct_before_singularity": self.ft_workspace_pct_before_singularity,
            "joint_motion_before_singularity": self.joint_motion_before_singularity,
            "seed": c.seed,
        }


def _intervals(
    d: FloatArray, f: FloatArray, crossings: dict[int, float] | None = None
) -> list[tuple[float, float]]:
    """Intervals where ``f >= 0``; a sign change between ``d[i]`` and ``d[i+1]`` is placed at
    ``crossings[i]`` when given, else by linear interpolation."""
    out: list[tuple[float, float]] = []
    start: float | None = float(d[0]) if f[0] >= 0 else None
    for i in range(len(d) - 1):
        a, b = f[i], f[i + 1]
        if (a >= 0) == (b >= 0):
            continue
        if crossings is not None and i in crossings:
            x = crossings[i]
        else:
            x = float(d[i] + (d[i + 1] - d[i]) * a / (a - b))
        if a >= 0:
            out.append((start if start is not None else float(d[i]), x))
            start = None
        else:
            start = x
    if start is not None:
        out.append((start, float(d[-1])))
    return out


def _bisect_crossings(
    task: TaskKinematics,
    curve: MaxKCurve,
    level: float,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    rounds: int,
    starts: int,
    seed: int | None,
) -> dict[int, float]:
    """Locate each crossing of ``K_max = level`` between grid points by bisection (lockstep).

    Each midpoint's max ``K`` is computed like the grid's (cloud starts) plus starts from the
    maximisers at both ends of every bracket.
    """
    d, K = curve.distance, curve.K_max
    ins = K >= level
    idx = np.flatnonzero(ins[:-1] != ins[1:])
    if idx.size == 0 or rounds <= 0:
        return {}
    lo, hi = d[idx].copy(), d[idx + 1].copy()
    q_lo, q_hi = curve.configurations[idx].copy(), curve.configurations[idx + 1].copy()
    in_lo = ins[idx]
    for _ in range(rounds):
        mid = 0.5 * (lo + hi)
        c = max_k_curve(
            task,
            mid,
            failures=failures,
            only=only,
            starts=starts,
            cloud_size=5000,
            sweeps=0,
            extra_starts=np.concatenate([q_lo, q_hi]),
            seed=seed,
        )
        good = c.K_max >= level
        same_as_lo = good == in_lo
        lo = np.where(same_as_lo, mid, lo)
        hi = np.where(same_as_lo, hi, mid)
        q_lo = np.where(same_as_lo[:, None], c.configurations, q_lo)
        q_hi = np.where(same_as_lo[:, None], q_hi, c.configurations)
    return {int(i): float(0.5 * (x + y)) for i, x, y in zip(idx, lo, hi, strict=True)}


def _area_pct(ivs: Sequence[tuple[float, float]], r0: float, r1: float) -> float:
    return float(100 * sum(b * b - a * a for a, b in ivs) / (r1 * r1 - r0 * r0))


def _motion(
    path: FloatArray, d: FloatArray, mask_pairs: NDArray[np.bool_]
) -> tuple[float, float] | None:
    if not np.any(mask_pairs):
        return None
    dq = np.degrees(np.abs(wrap_angle(np.diff(path, axis=0))))[mask_pairs]
    length = float(np.diff(d)[mask_pairs].sum())
    if length <= 0:
        return None
    return float(dq.sum() / length), float(np.linalg.norm(dq, axis=1).sum() / length)


def _follow(
    task: TaskKinematics,
    curve: MaxKCurve,
    i0: int,
    q_start: FloatArray,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    jump: bool,
    jump_tol: float,
) -> tuple[FloatArray, FloatArray, list[int]]:
    """Follow the max-K configuration outward from index ``i0`` in both directions, in lockstep."""
    d = curve.distance
    D, n = curve.configurations.shape
    path = np.full((D, n), np.nan)
    K = np.full(D, np.nan)
    path[i0] = q_start
    K[i0] = sigma_after_failure(task.jacobian(q_start[None]), failures)[0, curve.used_sets].min()
    jumps: list[int] = []
    state = {+1: q_start.copy(), -1: q_start.copy()}
    for s in range(1, D):
        chains = [c for c in (+1, -1) if 0 <= i0 + c * s < D]
        if not chains:
            break
        idx = [i0 + c * s for c in chains]
        Q = np.array([state[c] for c in chains])
        T = np.stack([d[idx], np.zeros(len(idx))], axis=1)
        res = maximize_on_manifold(
            task,
            Q,
            T,
            failures=failures,
            only=only,
            initial_radius=0.02,
            min_radius=1e-6,
            max_iterations=120,
            threshold=curve.K_max[idx] - 0.1 * jump_tol,
        )
        for j, (c, i) in enumerate(zip(chains, idx, strict=True)):
            q, k = res.configurations[j], res.K[j]
            if jump and k < curve.K_max[i] - jump_tol:
                ok = curve.candidate_K[i] >= curve.K_max[i] - jump_tol
                cq = curve.candidates[i][ok]
                dist = np.abs(wrap_angle(cq - state[c])).sum(axis=1)
                q = cq[int(np.argmin(dist))]
                k = curve.candidate_K[i][ok][int(np.argmin(dist))]
                jumps.append(i)
            path[i], K[i] = q, k
            state[c] = q.copy()
    return path, K, jumps


def _dedup(Q: FloatArray, radius: float) -> NDArray[np.intp]:
    """Indices of a subset of ``Q`` with pairwise wrapped distances above ``radius``."""
    keep: list[int] = []
    for i in range(len(Q)):
        if all(np.linalg.norm(wrap_angle(Q[i] - Q[j])) > radius for j in keep):
            keep.append(i)
    return np.array(keep, dtype=np.intp)


def _least_motion_path(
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
        res = maximize_on_manifold(
            task,
            prev,
            T,
            failures=failures,
            only=only,
            initial_radius=0.02,
            min_radius=1e-6,
            max_iterations=60,
            threshold=curve.K_max[i + 1] - 0.1 * tol,
        )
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


def analyze_planar(
    task: TaskKinematics,
    design_q: ArrayLike,
    *,
    failures: int | None = None,
    only: Sequence[Sequence[int]] | None = None,
    distances: ArrayLike | int = 400,
    rtol: float = 1e-6,
    starts: int = 12,
    cloud_size: int = 20000,
    jump_deg_per_m: float = 2000.0,
    min_motion_pct: float = 1.0,
    bisection_rounds: int = 10,
    jump_factor: float = 20.0,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> PlanarAnalysis:
    """Max-K curve and Table 4 figures of a planar 3R or 4R arm.

    Rules (see docs/manifolds.md): a distance is fault tolerant when
    ``K_max >= K_design - rtol * K_design`` (``rtol`` absorbs round-off on the plateaus where
    ``K_max`` equals ``K_design``); the followed configuration starts at the design distance
    from the local maximum reached from the design configuration and moves to each next distance
    by local maximisation from the previous configuration (the maximiser reachable with the least
    joint motion); where that local maximum falls short of ``K_max`` by more than the tolerance
    the path jumps to the nearest global maximiser (an algorithmic singularity).

    Args:
        task: Planar task kinematics (engine ``Kinematics(robot, task="planar")`` or any
            :class:`~fault_tolerant_design.analysis.tasks.TaskKinematics`).
        design_q: Design configuration ``(n,)`` [rad].
        failures: Locked joints ``k`` (default ``n - 2``: 1 for 3R, 2 for 4R as in the reference).
        only: Use only these failure sets (1-based joints).
        distances: Distances [m] or a count of evenly spaced interior grid points.
        rtol: Relative tolerance of the fault-tolerance comparison.
        starts: Cloud starts per distance.
        cloud_size: Size of the random cloud.
        jump_deg_per_m: A path step faster than this [deg/m] ...
        jump_factor: ... and faster than this multiple of the median rate is a jump
            (an algorithmic singularity).
        bisection_rounds: Bisection steps locating each boundary of the fault-tolerant
            region between grid points (0: linear interpolation).
        min_motion_pct: Joint motion per metre is reported only when the fault-tolerant
            region covers at least this share [%] of the distance range.
        seed: Seed of the random cloud.
        progress: Progress callback (passes of the curve, then one for the path).

    Returns:
        A :class:`PlanarAnalysis`.

    Raises:
        InvalidArgumentError: If the task is not planar 3R/4R or an argument is out of range.
    """
    task = as_task(task, "planar")
    _check_planar(task)
    n = task.dof
    k = n - 2 if failures is None else int(failures)
    q_d = np.asarray(design_q, dtype=np.float64).reshape(-1)
    if q_d.shape != (n,):
        raise InvalidArgumentError(f"design_q must have {n} angles; got {q_d.shape}", q_d.shape)
    if not (0 <= rtol < 1):
        raise InvalidArgumentError(f"rtol must be in [0, 1); got {rtol}", rtol)
    r0, r1 = reach_limits(task)
    d0 = float(np.linalg.norm(task.point(q_d[None])[0]))
    if isinstance(distances, (int, np.integer)):
        if distances < 3:
            raise InvalidArgumentError(f"need at least 3 distances; got {distances}", distances)
        h = (r1 - r0) / distances
        grid = r0 + h * (0.5 + np.arange(distances))
        grid = grid[grid > 1e-9]
    else:
        grid = np.asarray(distances, dtype=np.float64).reshape(-1)
    grid = np.unique(np.append(grid, d0))
    i0 = int(np.argmin(np.abs(grid - d0)))
    keep = kept_failure_sets(n, k, only)
    K_design = float(sigma_after_failure(task.jacobian(q_d[None]), k)[0, keep].min())
    curve = max_k_curve(
        task,
        grid,
        failures=k,
        only=only,
        starts=starts,
        cloud_size=cloud_size,
        extra_starts=q_d[None],
        seed=seed,
        progress=progress,
    )
    tol = rtol * K_design
    # start of the followed path: local maximum from the design configuration
    q_axis = _on_axis(task, q_d[None])
    start = maximize_on_manifold(task, q_axis, [[grid[i0], 0.0]], failures=k, only=only)
    q_start = start.configurations[0]
    if start.K[0] < curve.K_max[i0] - tol:
        ok = curve.candidate_K[i0] >= curve.K_max[i0] - tol
        cq = curve.candidates[i0][ok]
        q_start = cq[int(np.argmin(np.abs(wrap_angle(cq - q_start)).sum(axis=1)))]
    _, K_loc, _ = _follow(
        task, curve, i0, q_start, failures=k, only=only, jump=False, jump_tol=max(tol, 1e-9)
    )
    f = curve.K_max - (K_design - tol)
    d = curve.distance
    cross = _bisect_crossings(
        task,
        curve,
        K_design - tol,
        failures=k,
        only=only,
        rounds=bisection_rounds,
        starts=starts,
        seed=seed,
    )
    ivs = [iv for iv in _intervals(d, f, cross) if iv[1] > iv[0]]
    pct = _area_pct(ivs, r0, r1)
    pct_d = float(100 * sum(b - a for a, b in ivs) / (r1 - r0))
    piece = next((iv for iv in ivs if iv[0] - 1e-12 <= d0 <= iv[1] + 1e-12), None)
    smaller = _area_pct([piece], r0, r1) if (len(ivs) > 1 and piece is not None) else None
    inside = f >= 0
    path = np.full_like(curve.configurations, np.nan)
    pairs = np.zeros(len(d) - 1, dtype=bool)
    jump_pairs: list[int] = []
    runs = np.flatnonzero(np.diff(np.concatenate([[0], inside.astype(np.int8), [0]])))
    for ia, ib in zip(runs[::2], runs[1::2] - 1, strict=True):
        if ib <= ia:
            continue
        pth, steps = _least_motion_path(task, curve, ia, ib, failures=k, only=only, tol=tol)
        path[ia : ib + 1] = pth
        pairs[ia:ib] = True
        rate = np.array(steps) / np.diff(d[ia : ib + 1])
        limit = max(np.radians(jump_deg_per_m), jump_factor * float(np.median(rate)))
        jump_pairs.extend(int(ia + t) for t in np.flatnonzero(rate > limit))
    if progress is not None:
        progress(1)
    mot = _motion(path, d, pairs)
    sing = tuple(float(0.5 * (d[i] + d[i + 1])) for i in jump_pairs)
    pct_b = mot_b = None
    if sing:
        below = [x for x in sing if x < d0]
        above = [x for x in sing if x > d0]
        lo = max(below) if below else r0
        hi = min(above) if above else r1
        cut_ivs = [(max(a, lo), min(b, hi)) for a, b in ivs if min(b, hi) > max(a, lo)]
        pct_b = _area_pct(cut_ivs, r0, r1)
        mb = _motion(path, d, pairs & (d[:-1] >= lo) & (d[1:] <= hi))
        mot_b = None if mb is None else mb[1]
    if pct_d < min_motion_pct:
        mot = None
    return PlanarAnalysis(
        curve=curve,
        reach=r1,
        inner_radius=r0,
        design_distance=d0,
        K_design=K_design,
        tolerance=tol,
        ft_intervals=tuple(ivs),
        ft_workspace_pct=pct,
        ft_workspace_pct_by_distance=pct_d,
        ft_smaller_piece_pct=smaller,
        path=path,
        K_local=K_loc,
        joint_motion_deg_per_m=None if mot is None else mot[1],
        joint_motion_l1_deg_per_m=None if mot is None else mot[0],
        algorithmic_singularities=sing,
        ft_workspace_pct_before_singularity=pct_b,
        joint_motion_before_singularity=mot_b,
    )


def load_planar_task(spec: str) -> tuple[EngineTask, NDArray[np.float64], str]:
    """``(task kinematics, design configuration [rad], name)`` of a planar arm.

    Args:
        spec: A catalog name, URDF path or example-robot-data name of a planar arm.

    Raises:
        UnknownNameError: If ``spec`` names no robot.
        InvalidArgumentError: If the robot has no design configuration.
    """
    robot = load_robot(spec)
    kin = Kinematics(robot, task="planar")
    if robot.design_q is None:
        raise InvalidArgumentError(
            f"robot {spec!r} has no design configuration (design_q_rad in its JSON sidecar)", spec
        )
    return EngineTask(kin), np.asarray(robot.design_q, dtype=np.float64), str(robot.name)
