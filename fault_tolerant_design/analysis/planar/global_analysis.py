"""Global fault tolerance of planar arms: the Table 4 figures (Sections 4.4, 5.4).

:func:`analyze_planar` takes the max-K curve of :func:`~fault_tolerant_design.analysis.planar.curve.max_k_curve`
and adds the Table 4 figures: reach, fault-tolerant workspace, the piece containing the design
point, joint motion per metre along the max-K configurations
(:mod:`~fault_tolerant_design.analysis.planar.paths`) and the algorithmic singularities
(distances where staying at max ``K`` forces a jump).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.planar.curve import (
    MaxKCurve,
    check_planar,
    max_k_curve,
    on_axis,
    reach_limits,
)
from fault_tolerant_design.analysis.planar.paths import least_motion_path, local_K
from fault_tolerant_design.analysis.selfmotion.maximize import maximize_on_manifold
from fault_tolerant_design.analysis.selfmotion.objective import kept_failure_sets
from fault_tolerant_design.analysis.selfmotion.task import (
    EngineTask,
    TaskKinematics,
    as_task,
)
from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.measures import sigma_after_failure
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["PlanarAnalysis", "analyze_planar", "load_planar_task"]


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
        d: dict[str, object] = {
            "distance": c.distance.tolist(),
            "K_max": c.K_max.tolist(),
            "failure_sets": c.failure_sets.tolist(),
            "used_failure_sets": (c.failure_sets[c.used_sets]).tolist(),
            "sigma_after_failure": c.sigma_after_failure.T.tolist(),
            "K_local": self.K_local.tolist(),
        }
        skip = ("curve", "path", "K_local")
        d.update((f.name, getattr(self, f.name)) for f in fields(self) if f.name not in skip)
        d.update(
            ft_intervals=[list(iv) for iv in self.ft_intervals],
            algorithmic_singularities=list(self.algorithmic_singularities),
            seed=c.seed,
        )
        return d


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
            :class:`~fault_tolerant_design.analysis.selfmotion.task.TaskKinematics`).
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
    check_planar(task)
    dp = _design_point(task, design_q, failures, only, rtol, distances)
    k, q_d, (r0, r1), d0, tol = dp.failures, dp.q, dp.radii, dp.distance, rtol * dp.K
    curve = max_k_curve(
        task, dp.grid, failures=k, only=only, starts=starts, cloud_size=cloud_size,
        extra_starts=q_d[None], seed=seed, progress=progress,
    )  # fmt: skip
    q_start = _path_start(task, curve, q_d, dp.index, failures=k, only=only, tol=tol)
    K_loc = local_K(task, curve, dp.index, q_start, failures=k, only=only, tol=max(tol, 1e-9))
    level = dp.K - tol  # the fault-tolerant distances: K_max >= level, boundaries bisected
    cross = _bisect_crossings(
        task, curve, level, failures=k, only=only, rounds=bisection_rounds, starts=starts, seed=seed
    )
    ivs = [iv for iv in _intervals(curve.distance, curve.K_max - level, cross) if iv[1] > iv[0]]
    pct_d = float(100 * sum(b - a for a, b in ivs) / (r1 - r0))
    piece = next((iv for iv in ivs if iv[0] - 1e-12 <= d0 <= iv[1] + 1e-12), None)
    smaller = _area_pct([piece], r0, r1) if (len(ivs) > 1 and piece is not None) else None
    paths = _path_fields(
        task, curve, curve.K_max >= level, k, only, tol, np.radians(jump_deg_per_m),
        jump_factor, motion=pct_d >= min_motion_pct, d0=d0, intervals=ivs, radii=dp.radii,
    )  # fmt: skip
    if progress is not None:
        progress(1)
    return PlanarAnalysis(
        curve=curve, reach=r1, inner_radius=r0, design_distance=d0, K_design=dp.K, tolerance=tol,
        ft_intervals=tuple(ivs), ft_workspace_pct=_area_pct(ivs, r0, r1),
        ft_workspace_pct_by_distance=pct_d, ft_smaller_piece_pct=smaller, K_local=K_loc, **paths,
    )  # fmt: skip


def _path_fields(
    task: TaskKinematics,
    curve: MaxKCurve,
    ft: NDArray[np.bool_],
    k: int,
    only: Sequence[Sequence[int]] | None,
    tol: float,
    jump_rad_per_m: float,
    jump_factor: float,
    *,
    motion: bool,
    d0: float,
    intervals: list[tuple[float, float]],
    radii: tuple[float, float],
) -> dict[str, Any]:
    """The path fields of :class:`PlanarAnalysis`: the least-motion path through the fault-tolerant
    grid points, its joint motion (if ``motion``), the algorithmic singularities and what lies
    before the first of them."""
    d = curve.distance
    path, pairs, jump_pairs = _ft_paths(task, curve, ft, k, only, tol, jump_rad_per_m, jump_factor)
    mot = _motion(path, d, pairs) if motion else None
    sing = tuple(float(0.5 * (d[i] + d[i + 1])) for i in jump_pairs)
    pct_b, mot_b = _before_singularity(sing, d0, intervals, path, d, pairs, radii)
    return {
        "path": path,
        "joint_motion_deg_per_m": None if mot is None else mot[1],
        "joint_motion_l1_deg_per_m": None if mot is None else mot[0],
        "algorithmic_singularities": sing,
        "ft_workspace_pct_before_singularity": pct_b,
        "joint_motion_before_singularity": mot_b,
    }


@dataclass(frozen=True)
class _DesignPoint:
    """Where :func:`analyze_planar` starts: the design configuration and the distance grid."""

    failures: int  # locked joints k
    q: FloatArray  # design configuration (n,) [rad]
    radii: tuple[float, float]  # inner and outer radius of the workspace [m]
    distance: float  # distance of the design tool position from the base [m]
    grid: FloatArray  # distance grid (D,) [m], the design distance included
    index: int  # index of the design distance in the grid
    K: float  # K at the design configuration (the kept failure sets only)


def _design_point(
    task: TaskKinematics,
    design_q: ArrayLike,
    failures: int | None,
    only: Sequence[Sequence[int]] | None,
    rtol: float,
    distances: ArrayLike | int,
) -> _DesignPoint:
    """Validate the design configuration and ``rtol``; locked joints (default ``n - 2``), reach
    limits, the distance grid and ``K`` at the design configuration."""
    n = task.dof
    k = n - 2 if failures is None else int(failures)
    q_d = np.asarray(design_q, dtype=np.float64).reshape(-1)
    if q_d.shape != (n,):
        raise InvalidArgumentError(f"design_q must have {n} angles; got {q_d.shape}", q_d.shape)
    if not (0 <= rtol < 1):
        raise InvalidArgumentError(f"rtol must be in [0, 1); got {rtol}", rtol)
    keep = kept_failure_sets(n, k, only)  # before the reach search: a bad set fails at once
    r0, r1 = reach_limits(task)
    d0 = float(np.linalg.norm(task.point(q_d[None])[0]))
    grid = _grid(distances, r0, r1, d0)
    K_d = float(sigma_after_failure(task.jacobian(q_d[None]), k)[0, keep].min())
    return _DesignPoint(k, q_d, (r0, r1), d0, grid, int(np.argmin(np.abs(grid - d0))), K_d)


def _grid(distances: ArrayLike | int, r0: float, r1: float, d0: float) -> FloatArray:
    """The distance grid: ``distances`` evenly spaced interior points of ``[r0, r1]`` (or the
    given distances), with the design distance ``d0`` added."""
    if isinstance(distances, (int, np.integer)):
        if distances < 3:
            raise InvalidArgumentError(f"need at least 3 distances; got {distances}", distances)
        h = (r1 - r0) / distances
        grid = r0 + h * (0.5 + np.arange(distances))
        grid = grid[grid > 1e-9]
    else:
        grid = np.asarray(distances, dtype=np.float64).reshape(-1)
    return np.unique(np.append(grid, d0))


def _path_start(
    task: TaskKinematics,
    curve: MaxKCurve,
    q_d: FloatArray,
    i0: int,
    *,
    failures: int,
    only: Sequence[Sequence[int]] | None,
    tol: float,
) -> FloatArray:
    """Start of the followed path: the local maximum from the design configuration ``q_d`` at
    the design distance ``curve.distance[i0]``, else the nearest global maximiser there."""
    q_axis = on_axis(task, q_d[None])
    target = [[curve.distance[i0], 0.0]]
    start = maximize_on_manifold(task, q_axis, target, failures=failures, only=only)
    q_start = start.configurations[0]
    if start.K[0] < curve.K_max[i0] - tol:
        ok = curve.candidate_K[i0] >= curve.K_max[i0] - tol
        cq = curve.candidates[i0][ok]
        q_start = cq[int(np.argmin(np.abs(wrap_angle(cq - q_start)).sum(axis=1)))]
    return q_start


def _ft_paths(
    task: TaskKinematics,
    curve: MaxKCurve,
    inside: NDArray[np.bool_],
    failures: int,
    only: Sequence[Sequence[int]] | None,
    tol: float,
    jump_rate: float,
    jump_factor: float,
) -> tuple[FloatArray, NDArray[np.bool_], list[int]]:
    """The least-motion path through each fault-tolerant run of the grid ``(D, n)`` (NaN
    outside), which grid pairs it covers ``(D - 1,)``, and the pairs where it jumps (faster
    than ``jump_rate`` [rad/m] and ``jump_factor`` times the run's median rate)."""
    d = curve.distance
    path = np.full_like(curve.configurations, np.nan)
    pairs = np.zeros(len(d) - 1, dtype=bool)
    jump_pairs: list[int] = []
    runs = np.flatnonzero(np.diff(np.concatenate([[0], inside.astype(np.int8), [0]])))
    for ia, ib in zip(runs[::2], runs[1::2] - 1, strict=True):
        if ib <= ia:
            continue
        pth, steps = least_motion_path(task, curve, ia, ib, failures=failures, only=only, tol=tol)
        path[ia : ib + 1] = pth
        pairs[ia:ib] = True
        rate = np.array(steps) / np.diff(d[ia : ib + 1])
        limit = max(jump_rate, jump_factor * float(np.median(rate)))
        jump_pairs.extend(int(ia + t) for t in np.flatnonzero(rate > limit))
    return path, pairs, jump_pairs


def _before_singularity(
    sing: tuple[float, ...],
    d0: float,
    ivs: Sequence[tuple[float, float]],
    path: FloatArray,
    d: FloatArray,
    pairs: NDArray[np.bool_],
    radii: tuple[float, float],
) -> tuple[float | None, float | None]:
    """Area share [%] and joint motion [deg/m] of the fault-tolerant region between the
    algorithmic singularities nearest below and above the design distance ``d0``."""
    if not sing:
        return None, None
    r0, r1 = radii
    below = [x for x in sing if x < d0]
    above = [x for x in sing if x > d0]
    lo = max(below) if below else r0
    hi = min(above) if above else r1
    cut_ivs = [(max(a, lo), min(b, hi)) for a, b in ivs if min(b, hi) > max(a, lo)]
    mb = _motion(path, d, pairs & (d[:-1] >= lo) & (d[1:] <= hi))
    return _area_pct(cut_ivs, r0, r1), None if mb is None else mb[1]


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
