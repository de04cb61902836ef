"""``K`` along a straight tool path at constant orientation (Section 7.3.4.4, Figures 30, 31, 38).

The path runs through the design point ``x_D = x(q_D)`` along a base axis, ``x(s) = x_D + s e``
with the design orientation ``R_D`` held fixed, sampled every ``ds`` [m] over ``[s_lo, s_hi]``.
Three ways of choosing the configuration at each point, all starting at the design
configuration ``q_D`` (``s = 0``) and walking outwards in both directions:

* ``"manifolds"`` -- the best ``K`` over all self-motion manifolds of each pose
  (:func:`fault_tolerant_design.analysis.volumes.chunks.max_k_search`, the manifold stack's converged
  search from its seed cloud); adjacent optima may lie on different
  manifolds, so the joint displacement can jump (Figure 31);
* ``"gradient"`` -- gradient projection (eq 115): the DLS (pseudoinverse) step to the next pose
  followed by a bounded ascent of ``K`` in the null space (at most ``ascent_steps`` steps of
  ``ascent_step`` [rad] each), a real-time-like local optimiser;
* ``"pseudoinverse"`` -- the minimum-norm DLS step only.

The joint displacement between adjacent points is ``||wrap(q_k - q_{k-1})||`` [rad] (Figure 30's
``||Delta theta||``). :func:`manifold_switch` reports the largest jump of the manifold technique
and how far the tool leaves the line if the joints move linearly across it (Figure 31).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import check_work, finite_float, integer, positive_count

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.engine.loading import RobotLike
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "AXES",
    "MAX_PATH_POINTS",
    "ManifoldSwitch",
    "TrajectoryResult",
    "manifold_switch",
    "manifolds_along_axis",
    "trace_trajectory",
]

AXES: dict[str, tuple[float, float, float]] = {
    "x": (1.0, 0.0, 0.0),
    "y": (0.0, 1.0, 0.0),
    "z": (0.0, 0.0, 1.0),
}
TECHNIQUES: tuple[str, ...] = ("manifolds", "gradient", "pseudoinverse")
#: Most path points one trajectory evaluates: the local techniques walk the path one point after
#: the other (an IK solve and an ascent each), so the count bounds the run time, not memory only.
MAX_PATH_POINTS = 100_000


@dataclass(frozen=True)
class TrajectoryResult:
    """``K`` and joint motion along a straight path for each technique.

    Attributes:
        robot: Arm name.
        axis: ``"x"``, ``"y"`` or ``"z"`` (base frame).
        s: Path coordinates ``(T,)`` [m] (0 = the design point).
        design_position: ``x_D`` ``(3,)`` [m].
        K: Per technique, ``(T,)`` the ``K`` of the chosen configuration (``nan``: not reached).
        joint_step_rad: Per technique, ``(T,)`` ``||Delta q||`` from the neighbour nearer the
            design point [rad] (0 at ``s = 0``; ``nan`` where not reached).
        q: Per technique, ``(T, 7)`` configurations [rad].
        seed: Seed of the cloud (manifold technique).
    """

    robot: str
    axis: str
    s: FloatArray
    design_position: FloatArray
    K: dict[str, FloatArray]
    joint_step_rad: dict[str, FloatArray]
    q: dict[str, FloatArray] = field(repr=False)
    seed: int

    def to_dict(self) -> dict[str, Any]:
        """The JSON contract of ``ftd trajectory --json``."""
        d: dict[str, Any] = {"robot": self.robot, "axis": self.axis, "s": self.s.tolist()}
        for t in self.K:
            d[t] = {"K": self.K[t].tolist(), "joint_step_rad": self.joint_step_rad[t].tolist()}
        d["seed"] = self.seed
        return d


def _grid(span: tuple[float, float], ds: float) -> tuple[FloatArray, int]:
    lo, hi = float(span[0]), float(span[1])
    if not (np.isfinite(lo) and np.isfinite(hi) and lo <= 0.0 <= hi and lo < hi):
        raise InvalidArgumentError(
            f"the span must contain the design point 0 with lo < hi; got {lo}:{hi}", span
        )
    ds = finite_float(ds, "step", minimum=0.0, open_minimum=True)
    count = (hi - lo) / ds + 2  # an upper bound of the grid below, before it is built
    if count > MAX_PATH_POINTS:
        raise InvalidArgumentError(
            f"span {lo:g}:{hi:g} at step {ds:g} gives about {count:.4g} path points; at most "
            f"{MAX_PATH_POINTS} are walked (each is an IK solve per technique, in sequence); "
            f"use a step >= {(hi - lo) / (MAX_PATH_POINTS - 2):.3g}",
            ds,
        )
    neg = np.arange(0.0, lo - 1e-12, -ds)[::-1]
    pos = np.arange(ds, hi + 1e-12, ds)
    s = np.concatenate([neg, pos])
    return s, int(neg.size - 1)


def _walk(
    kin: Any,
    q_start: FloatArray,
    X: FloatArray,
    R: FloatArray,
    step_fn: Any,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Walk along targets ``X`` (first = the start) with ``step_fn(q_prev, x, R) -> (q, ok)``."""
    T = X.shape[0]
    Q = np.full((T, q_start.size), np.nan)
    K = np.full(T, np.nan)
    dq = np.full(T, np.nan)
    Q[0] = q_start
    K[0] = float(kin.fault_tolerance(q_start[None])[0])
    dq[0] = 0.0
    prev = q_start
    for k in range(1, T):
        q, ok = step_fn(prev, X[k], R)
        if not ok:
            continue  # lost: the next point starts from the last reached configuration
        Q[k] = q
        K[k] = float(kin.fault_tolerance(q[None])[0])
        dq[k] = float(np.linalg.norm(wrap_angle(q - prev)))
        prev = q
    return Q, K, dq


def _manifold_path(
    ctx: Any, X: FloatArray, R: FloatArray, i0: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Best configuration at every path point by the manifold search, and the joint steps."""
    from fault_tolerant_design.analysis.volumes.chunks import max_k_search

    T = X.shape[0]
    ok, K, Q = max_k_search(ctx, X, np.broadcast_to(R, (T, 3, 3)), None)
    Q = np.where(ok[:, None], Q, np.nan)
    K = np.where(ok, K, np.nan)
    K[i0] = max(
        float(np.nan_to_num(K[i0], nan=-1.0)),
        float(ctx.kinematics.fault_tolerance(ctx.design_q[None])[0]),
    )
    steps = np.full(T, np.nan)
    steps[i0] = 0.0
    for rng_ in (range(i0 + 1, T), range(i0 - 1, -1, -1)):
        prev = Q[i0]
        for k in rng_:
            if ok[k]:
                if np.all(np.isfinite(prev)):
                    steps[k] = float(np.linalg.norm(wrap_angle(Q[k] - prev)))
                prev = Q[k]
    return Q, K, steps


def trace_trajectory(
    robot: RobotLike,
    *,
    axis: str = "y",
    span: tuple[float, float] = (-6.0, 8.0),
    ds: float = 0.05,
    techniques: tuple[str, ...] = TECHNIQUES,
    n_cloud: int = 100_000,
    n_starts: int = 8,
    ascent_steps: int = 10,
    ascent_step: float = 0.05,
    seed: int | None = None,
) -> TrajectoryResult:
    """``K`` along the straight path through the design point for each technique.

    Args:
        robot: A 7-joint arm with a design configuration (catalog name, URDF, ``RobotModel``).
        axis: ``"x"``, ``"y"`` or ``"z"``.
        span: ``(s_lo, s_hi)`` [m], containing 0.
        ds: Spacing [m].
        techniques: Subset of ``("manifolds", "gradient", "pseudoinverse")``.
        n_cloud: Cloud size for the manifold technique's seeds.
        n_starts: Unused by the manifold search (kept for the local techniques' context).
        ascent_steps: Null-space ascent steps per point (gradient technique).
        ascent_step: Largest ascent step [rad] (gradient technique).
        seed: Seed of the cloud (``None``: the package seed).

    Returns:
        The :class:`TrajectoryResult`.

    Raises:
        InvalidArgumentError: If the axis, span, spacing, a count or a technique is invalid, or
            the path has more than :data:`MAX_PATH_POINTS` points.
        ModelError: If the arm does not have 7 joints.
    """
    from fault_tolerant_design.analysis.selfmotion.ascent import ascend_in_nullspace
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik
    from fault_tolerant_design.analysis.volumes.setup import prepare_volumes

    if axis not in AXES:
        raise InvalidArgumentError(f"unknown axis {axis!r}; valid: x, y, z", axis)
    bad = [t for t in techniques if t not in TECHNIQUES]
    if bad or not techniques:
        raise InvalidArgumentError(
            f"unknown technique {bad or techniques!r}; valid: {', '.join(TECHNIQUES)}", bad
        )
    s, i0 = _grid(span, ds)
    n_starts = positive_count(n_starts, "n_starts")
    ascent_steps = positive_count(ascent_steps, "ascent_steps")
    check_work(
        f"{s.size} path points x {len(techniques)} techniques x {n_starts} seeds",
        s.size * len(techniques) * n_starts,
        s.size * (n_starts + 1) * 1024.0 + positive_count(n_cloud, "n_cloud") * 256.0,
    )
    # no fiber search along a path: the smallest fiber cloud (it only carries the measure)
    ctx = prepare_volumes(robot, n_cloud=n_cloud, n_starts=n_starts, fiber_cloud=2, seed=seed)
    kin = ctx.kinematics
    qD = ctx.design_q
    xD, RD = kin.forward(qD)
    X = xD + s[:, None] * np.asarray(AXES[axis])

    def pinv(q: FloatArray, x: FloatArray, R: FloatArray) -> tuple[FloatArray, bool]:
        r = solve_ik(kin, q[None], x[None], R[None], max_iterations=100, tolerance=1e-8)
        return r.q[0], bool(r.converged[0])

    def grad(q: FloatArray, x: FloatArray, R: FloatArray) -> tuple[FloatArray, bool]:
        q1, ok = pinv(q, x, R)
        if not ok:
            return q1, False
        a = ascend_in_nullspace(kin, q1[None], "K", step=ascent_step, max_iterations=ascent_steps)
        return a.best_q[0], True

    fns = {"gradient": grad, "pseudoinverse": pinv}
    Ks, steps, Qs = {}, {}, {}
    for t in techniques:
        if t == "manifolds":  # independent per point: one lockstep search over the whole path
            Qs[t], Ks[t], steps[t] = _manifold_path(ctx, X, RD, i0)
            continue
        up = _walk(kin, qD, X[i0:], RD, fns[t])
        dn = _walk(kin, qD, X[i0::-1], RD, fns[t])
        both = (np.concatenate([d[::-1], u[1:]]) for d, u in zip(dn, up, strict=True))
        Qs[t], Ks[t], steps[t] = both
    return TrajectoryResult(ctx.robot_name, axis, s, np.asarray(xD), Ks, steps, Qs, ctx.seed)


@dataclass(frozen=True)
class ManifoldSwitch:
    """The largest joint jump of a technique along the path (Figure 31).

    Attributes:
        s_from: Path coordinate before the jump [m].
        s_to: Path coordinate after it [m].
        joint_displacement_rad: ``||wrap(q_to - q_from)||`` [rad].
        tool_deviation_m: Largest distance of the tool from the path line while the joints
            move linearly from ``q_from`` to ``q_to`` [m].
    """

    s_from: float
    s_to: float
    joint_displacement_rad: float
    tool_deviation_m: float


def manifold_switch(
    robot: RobotModel | str,
    result: TrajectoryResult,
    technique: str = "manifolds",
    samples: int = 101,
) -> ManifoldSwitch:
    """The largest jump of ``technique`` along ``result`` and the tool's excursion across it.

    Raises:
        InvalidArgumentError: If the technique is not in the result or nothing moved.
    """
    samples = integer(samples, "samples", minimum=2)
    from fault_tolerant_design.engine.kinematics import Kinematics

    if technique not in result.joint_step_rad:
        raise InvalidArgumentError(
            f"technique {technique!r} not in the result; has {', '.join(result.K)}", technique
        )
    steps = np.nan_to_num(result.joint_step_rad[technique], nan=-1.0)
    k = int(np.argmax(steps))
    if steps[k] <= 0:
        raise InvalidArgumentError("no joint motion along the path", technique)
    i0 = int(np.argmin(np.abs(result.s)))
    j = k - 1 if k > i0 else k + 1  # the neighbour nearer the design point
    q0, q1 = result.q[technique][j], result.q[technique][k]
    t = np.linspace(0.0, 1.0, samples)[:, None]
    path = q0 + t * wrap_angle(q1 - q0)
    kin = Kinematics(robot, task="full")
    x = kin.tool_position(path)
    e = np.asarray(AXES[result.axis])
    rel = x - result.design_position
    off = rel - (rel @ e)[:, None] * e
    return ManifoldSwitch(
        float(result.s[j]),
        float(result.s[k]),
        float(steps[k]),
        float(np.linalg.norm(off, axis=1).max()),
    )


def manifolds_along_axis(
    robot: RobotLike,
    *,
    axis: str = "y",
    distance: float = 4.0,
    starts: int = 64,
    cloud_size: int = 100_000,
    seed: int | None = None,
) -> list[FloatArray]:
    """Every self-motion manifold found at the design pose moved ``distance`` along ``axis`` (Fig 29).

    The manifold stack's :func:`~fault_tolerant_design.analysis.selfmotion.all_manifolds.find_all_manifolds`
    on the full-pose task from the ``starts`` nearest cloud configurations.

    Returns:
        One ``(L, 7)`` array of joint angles [rad] per distinct manifold.

    Raises:
        InvalidArgumentError: If the axis is unknown.
        ModelError: If the arm does not have 7 joints.
    """
    from fault_tolerant_design.analysis.selfmotion.all_manifolds import find_all_manifolds
    from fault_tolerant_design.analysis.selfmotion.task import as_task
    from fault_tolerant_design.analysis.volumes.setup import volume_robot
    from fault_tolerant_design.engine.kinematics import Kinematics

    if axis not in AXES:
        raise InvalidArgumentError(f"unknown axis {axis!r}; valid: x, y, z", axis)
    model = volume_robot(robot)
    kin = Kinematics(model, task="full")
    task = as_task(kin)
    qD = model.design_q if model.design_q is not None else np.zeros(model.nv)
    target = np.asarray(task.point(np.asarray(qD, dtype=np.float64)[None]))[0].copy()
    target[:3] += distance * np.asarray(AXES[axis])
    sets = find_all_manifolds(task, target[None], starts=starts, cloud_size=cloud_size, seed=seed)
    return [np.asarray(t.configurations) for t in sets[0].traces]
