"""``analyze``: fault tolerance of an arm over its joint space (the computation behind ``ftd analyze``).

For a robot and a task space: ``K`` at the design configuration (if known), the distribution of
``K`` over uniform random configurations within the joint limits, how often each joint is
critical, the best ``K`` found by (sub)gradient ascent in joint space from the best samples and,
when ``K`` vanishes at every sample, the structural reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.core.measures import failure_sets
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import check_work, integer, positive_count

__all__ = ["QUANTILES", "RobotAnalysis", "analyze", "gradient_ascent"]

#: Quantiles of K reported (keys of ``K_quantiles``).
QUANTILES = (0.5, 0.9, 0.99, 1.0)

_ZERO = 1e-9  # relative to ||J||: K below this is "zero" (rank deficient)
_CHUNK = 10_000


@dataclass(frozen=True)
class RobotAnalysis:
    """Fault tolerance of a robot over its joint space.

    Attributes:
        robot: Robot name.
        tool_frame: Tool frame.
        task: Task space (``"full"``, ``"position"``, ``"planar"``).
        dof: Number of joints ``n``.
        task_dim: Task rows ``m``.
        failures: Number ``k`` of simultaneously locked joints.
        samples: Number of random configurations.
        seed: Seed of the sampling.
        K_design: ``K`` at the design configuration, or ``None``.
        design_q_rad: Design angles ``(n,)`` [rad] or ``None``.
        K_quantiles: Quantiles of ``K`` over the samples (keys ``"0.5"``, ``"0.9"``, ``"0.99"``,
            ``"1.0"``).
        K_mean: Mean of ``K`` over the samples.
        K_mean_stderr: Standard error of :attr:`K_mean`.
        critical_joint_counts: 1-based joint -> number of samples in which it belongs to a
            critical failure set (ties count every joint involved).
        K_best: Best ``K`` found by gradient ascent (at least the best sample).
        q_best_rad: Its joint angles ``(n,)`` [rad].
        zero_everywhere: Whether ``K`` vanishes (``<= 1e-9 ||J||``) at every sample.
        reason: Structural explanation when :attr:`zero_everywhere`, else ``None``.
        rank_deficient_failures: Failure sets (1-based) whose post-failure Jacobian is rank
            deficient at every sample.
        max_sigma_after_failure: Largest ``sigma_m`` over the samples for each failure set.
        ascent_starts: Number of ascent starts.
    """

    robot: str
    tool_frame: str
    task: str
    dof: int
    task_dim: int
    failures: int
    samples: int
    seed: int
    K_design: float | None
    design_q_rad: list[float] | None
    K_quantiles: dict[str, float]
    K_mean: float
    K_mean_stderr: float
    critical_joint_counts: dict[int, int]
    K_best: float
    q_best_rad: list[float]
    zero_everywhere: bool
    reason: str | None
    rank_deficient_failures: list[list[int]] = field(default_factory=list)
    max_sigma_after_failure: list[float] = field(default_factory=list)
    ascent_starts: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (every field, in order; containers copied)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d.update(
            K_quantiles=dict(self.K_quantiles),
            critical_joint_counts={str(k): v for k, v in self.critical_joint_counts.items()},
            q_best_rad=list(self.q_best_rad),
            rank_deficient_failures=[list(s) for s in self.rank_deficient_failures],
            max_sigma_after_failure=list(self.max_sigma_after_failure),
        )
        return d


def gradient_ascent(
    kin: Kinematics,
    Q0: NDArray[np.float64],
    failures: int = 1,
    *,
    iterations: int = 150,
    step: float = 0.1,
    tie_tolerance: float = 1e-3,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Maximise ``K`` in joint space (no task constraint) within the joint limits.

    Steps along the normalised (min-norm sub)gradient, clipped to the limits; a step is kept only
    if ``K`` increases, otherwise that row's step is halved.

    Args:
        kin: A :class:`~fault_tolerant_design.engine.kinematics.Kinematics`.
        Q0: Starting angles ``(N, n)`` [rad].
        failures: ``k``.
        iterations: Iterations.
        step: Initial step [rad].
        tie_tolerance: Active-set tolerance for the subgradient (relative to ``||J||``).

    Returns:
        ``(K (N,), Q (N, n))`` at the best points found.

    Raises:
        InvalidArgumentError: If an argument is invalid.
    """
    iterations = integer(iterations, "iterations", minimum=0)
    lo, hi = kin.robot.lower, kin.robot.upper
    Q = np.clip(np.array(Q0, dtype=np.float64), lo, hi)
    r = kin.fault_tolerance_details(Q, failures, tie_tolerance=tie_tolerance)
    K, G = r.K.copy(), r.gradient.copy()
    alpha = np.full(Q.shape[0], float(step))
    for _ in range(int(iterations)):
        live = np.flatnonzero(alpha > 1e-7)
        if live.size == 0:
            break
        g = G[live]
        nrm = np.linalg.norm(g, axis=1)
        move = nrm > 0
        alpha[live[~move]] = 0.0
        live, g, nrm = live[move], g[move], nrm[move]
        if live.size == 0:
            break
        trial = np.clip(Q[live] + (alpha[live] / nrm)[:, None] * g, lo, hi)
        rt = kin.fault_tolerance_details(trial, failures, tie_tolerance=tie_tolerance)
        ok = rt.K > K[live]
        acc = live[ok]
        Q[acc], K[acc], G[acc] = trial[ok], rt.K[ok], rt.gradient[ok]
        alpha[acc] *= 1.5
        alpha[live[~ok]] *= 0.5
    return K, Q


def analyze(
    robot: RobotModel | str,
    *,
    samples: int = 10_000,
    seed: int | None = None,
    failures: int = 1,
    task: str | None = None,
    tool_frame: str | None = None,
    starts: int = 8,
    iterations: int = 150,
    progress: Callable[[int], None] | None = None,
) -> RobotAnalysis:
    """Fault tolerance of ``robot`` over its joint space.

    Args:
        robot: A :class:`~fault_tolerant_design.engine.model.RobotModel` or a name/path for
            :func:`~fault_tolerant_design.engine.loading.load_robot`.
        samples: Number of uniform random configurations within the joint limits.
        seed: Random seed (``None`` -> :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        failures: Number ``k`` of simultaneously locked joints.
        task: ``"full"``, ``"position"`` or ``"planar"`` (default: the robot's
            :attr:`~fault_tolerant_design.engine.model.RobotModel.task`).
        tool_frame: Tool frame override.
        starts: Gradient-ascent starts (the best samples, plus the design configuration).
        iterations: Gradient-ascent iterations.
        progress: Called with the number of newly evaluated samples.

    Returns:
        The :class:`RobotAnalysis`.

    Raises:
        InvalidArgumentError: If ``samples``, ``failures``, ``starts`` or ``task`` is invalid.
        UnknownNameError: If ``robot`` cannot be resolved.
    """
    samples = positive_count(samples, "samples")
    starts = integer(starts, "starts", minimum=0)
    iterations = positive_count(iterations, "iterations")
    rob = load_robot(robot, tool_frame)
    n_sets = failure_sets(rob.nv, failures).shape[0]  # validates failures
    check_work(
        f"{samples} samples x {n_sets} failure sets of a {rob.nv}-joint arm",
        samples * n_sets,
        samples * (n_sets + 4 * rob.nv + 64) * 8.0,
    )
    task = rob.task if task is None else task
    kin = Kinematics(rob, task)  # type: ignore[arg-type]
    seed_used = resolve_seed(seed)
    smp = _sample(kin, rob.random_angles(int(samples), seed_used), failures, progress)
    zero_everywhere = bool(np.all(smp.K <= smp.tol))
    rank_def = [
        [int(j) + 1 for j in smp.sets[c]]
        for c in range(smp.sets.shape[0])
        if np.all(smp.SIG[:, c] <= smp.tol)
    ]
    reason = _reason(kin, smp, failures, rank_def) if zero_everywhere else None
    K_design = None
    if rob.design_q is not None:
        K_design = float(kin.fault_tolerance(rob.design_q[None, :], failures)[0])
    Kb, Qb, n_starts = _best(kin, smp, rob.design_q, failures, starts, iterations, zero_everywhere)
    ib = int(np.argmax(Kb))
    K = smp.K
    return RobotAnalysis(
        robot=rob.name,
        tool_frame=rob.tool_frame,
        task=task,
        dof=kin.n,
        task_dim=kin.m,
        failures=int(failures),
        samples=int(samples),
        seed=seed_used,
        K_design=K_design,
        design_q_rad=None if rob.design_q is None else [float(x) for x in rob.design_q],
        K_quantiles={str(q): float(np.quantile(K, q)) for q in QUANTILES},
        K_mean=float(K.mean()),
        K_mean_stderr=float(K.std(ddof=1) / math.sqrt(samples)) if samples > 1 else float("nan"),
        critical_joint_counts=_critical_counts(smp, kin.n),
        K_best=float(Kb[ib]),
        q_best_rad=[float(x) for x in Qb[ib]],
        zero_everywhere=zero_everywhere,
        reason=reason,
        rank_deficient_failures=rank_def,
        max_sigma_after_failure=[float(x) for x in smp.SIG.max(axis=0)],
        ascent_starts=n_starts,
    )


@dataclass(frozen=True)
class _Samples:
    """``K`` over the sampled configurations.

    Attributes:
        Q: Joint angles ``(N, n)`` [rad].
        K: ``K_k`` per sample ``(N,)``.
        SIG: ``sigma_m`` after every failure set ``(N, C)`` (order of ``sets``).
        tol: Zero threshold per sample, ``1e-9 ||J||`` ``(N,)``.
        sets: The failure sets (0-based joints) ``(C, k)``.
    """

    Q: NDArray[np.float64]
    K: NDArray[np.float64]
    SIG: NDArray[np.float64]
    tol: NDArray[np.float64]
    sets: NDArray[np.intp]


def _sample(
    kin: Kinematics,
    Q: NDArray[np.float64],
    failures: int,
    progress: Callable[[int], None] | None,
) -> _Samples:
    """``sigma_m`` after every failure set at every sample, in chunks."""
    sets = failure_sets(kin.n, failures)  # validates failures
    N = Q.shape[0]
    SIG = np.empty((N, sets.shape[0]))
    scale = np.empty(N)
    for s0 in range(0, N, _CHUNK):
        sl = slice(s0, min(N, s0 + _CHUNK))
        SIG[sl] = kin.sigma_after_failure(Q[sl], failures)
        scale[sl] = np.linalg.norm(kin.jacobian(Q[sl]), axis=(1, 2))
        if progress is not None:
            progress(sl.stop - sl.start)
    K = SIG.min(axis=1)
    return _Samples(Q, K, SIG, _ZERO * np.maximum(scale, 1e-300), sets)


def _critical_counts(smp: _Samples, n: int) -> dict[int, int]:
    """1-based joint -> samples in which it belongs to a critical failure set (ties: all)."""
    active = smp.SIG <= (smp.K + smp.tol)[:, None]
    member = np.zeros((smp.K.shape[0], n), dtype=bool)
    for c in range(smp.sets.shape[0]):
        for j in smp.sets[c]:
            member[:, j] |= active[:, c]
    counts = member.sum(axis=0)
    return {j + 1: int(counts[j]) for j in range(n)}


def _best(
    kin: Kinematics,
    smp: _Samples,
    design_q: NDArray[np.float64] | None,
    failures: int,
    starts: int,
    iterations: int,
    zero_everywhere: bool,
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Gradient ascent from the best samples (and the design): ``K``, ``Q``, number of starts."""
    starts_Q = smp.Q[np.argsort(-smp.K)[: max(starts, 1)]]
    if design_q is not None and starts > 0:
        starts_Q = np.vstack([starts_Q, design_q[None, :]])
    if starts > 0 and not zero_everywhere:
        Kb, Qb = gradient_ascent(kin, starts_Q, failures, iterations=iterations)
    else:
        Kb, Qb = kin.fault_tolerance(starts_Q, failures), starts_Q
    return Kb, Qb, int(starts_Q.shape[0]) if starts > 0 else 0


def _reason(kin: Kinematics, smp: _Samples, k: int, rank_def: list[list[int]]) -> str:
    """One paragraph explaining why ``K`` is zero at every sample."""
    n, m = kin.n, kin.m
    if n - k < m:
        return (
            f"after locking {k} of the {n} joints only {n - k} remain for the {m}-dimensional "
            f"{kin.task} task, so every post-failure Jacobian has rank < {m} and K = 0 "
            "identically (the arm has no redundancy to spare for this task"
            + ("; try --task position)" if kin.task == "full" else ")")
        )
    J = kin.jacobian(smp.Q[: min(len(smp.Q), 2000)])
    s = np.linalg.svd(J, compute_uv=False)
    rank_full = int(np.max(np.sum(s > _ZERO * s[:, :1], axis=1)))
    if rank_full < m:
        return (
            f"the Jacobian itself has rank at most {rank_full} < {m} at every sampled "
            "configuration, so the arm cannot span the task even before a failure"
        )
    parts = []
    for F in rank_def:
        keep = [j for j in range(n) if j + 1 not in F]
        sF = np.linalg.svd(J[:, :, keep], compute_uv=False)
        rF = int(np.max(np.sum(sF > _ZERO * np.maximum(s[:, :1], 1e-300), axis=1)))
        names = ", ".join(str(j) for j in F)
        parts.append(
            f"locking joint{'s' if len(F) > 1 else ''} {names} leaves the remaining {n - k} "
            f"joints with a post-failure Jacobian of rank at most {rF} < {m} at every sampled "
            "configuration (a structural degeneracy, e.g. intersecting axes that the "
            "remaining joints cannot compensate)"
        )
    if not parts:  # pragma: no cover - K = 0 everywhere needs some always-deficient set or ties
        return "K vanishes at every sample, but with different critical sets from sample to sample"
    return "; ".join(parts)
