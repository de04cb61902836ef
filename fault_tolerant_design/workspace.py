"""Global fault tolerance by Monte Carlo: reachable volume ``V_r`` and fault-tolerant fraction ``W_K``.

Section 6.4 of the reference, for positioning arms with a one-dimensional null space
(``n = m + 1``, e.g. the 4R spatial positioning arms of Chapter 6):

1. A *cloud* of uniformly random joint configurations (every joint in ``[-pi, pi)``) and their
   tool positions.
2. The *maximum reach* ``R_max``: the farthest cloud points are driven radially outwards by
   damped least squares until the Jacobian is singular (the workspace boundary).
3. ``N`` points uniform in the ball of radius ``1.1 R_max`` about the base origin. A point is
   *reachable* if iterative position IK (damped least squares with a clipped error, eqs 126-128)
   converges from at least one of its ``n_starts`` nearest cloud configurations
   (nearest-neighbour lookup by :class:`scipy.spatial.cKDTree`). ``V_r = (n_r / N) 4/3 pi
   (1.1 R_max)^3`` (eq 83), with the binomial standard error.
4. For each reachable point the self-motion manifolds through the converged starts are traced
   (Appendix B.1: predictor along the null vector, Newton corrector, closure detection) and the
   largest ``K`` on them kept; a start lying on a manifold already traced for that point is
   skipped, and a point stops as soon as ``K >= gamma K_max`` (footnote 5). ``W_K = n_f / n_r``
   with its binomial standard error.

Everything runs in lockstep over arrays: the IK iterates ``(P, n)`` arrays, the tracer advances
every active manifold of a chunk of points at once. Results are seeded and record their seed
and sample counts. :func:`iter_workspace` yields the running estimate after every chunk so an
interrupted run still reports a (partial) estimate.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidArgumentError, ModelError
from .seeds import DEFAULT_SEED, make_rng

__all__ = [
    "DHPositionTask",
    "PositionTask",
    "WorkspaceResult",
    "as_position_task",
    "estimate_workspace",
    "fault_tolerance_position",
    "iter_workspace",
    "max_fault_tolerance",
    "max_reach",
    "position_ik",
    "random_configurations",
]

FloatArray = NDArray[np.float64]


@runtime_checkable
class PositionTask(Protocol):
    """Batched positional kinematics: what this module needs from an arm.

    Attributes:
        task_dim: Task dimension ``m`` (3 for spatial positioning).
        dof: Number of joints ``n`` (``m + 1`` for :func:`max_fault_tolerance`).
    """

    task_dim: int
    dof: int

    def position(self, Q: FloatArray) -> FloatArray:
        """Tool position ``(N, n)`` [rad] -> ``(N, m)`` [m] in the base frame."""
        ...

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Positional Jacobian ``(N, n)`` -> ``(N, m, n)`` [m/rad], base-aligned, at the tool."""
        ...


class DHPositionTask:
    """:class:`PositionTask` of a DH arm (tool point of DH frame ``n``), via :mod:`.dh`.

    Args:
        dh: A ``fault_tolerant_design.dh.DHTable``; ``q`` are displacements from ``dh.theta``.
    """

    def __init__(self, dh: Any) -> None:
        self.dh = dh
        self.dof = int(dh.n)
        self.task_dim = 3

    def position_and_jacobian(self, Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(N, 3)`` tool positions [m] and ``(N, 3, n)`` positional Jacobians."""
        from .dh import dh_joint_frames

        F = dh_joint_frames(self.dh, Q)
        z = F[..., :-1, :3, 2]
        o = F[..., :-1, :3, 3]
        p = F[..., -1, :3, 3]
        v = np.cross(z, p[..., None, :] - o)
        return p, np.swapaxes(v, -1, -2)

    def position(self, Q: FloatArray) -> FloatArray:
        """Tool positions ``(N, 3)`` [m]."""
        from .dh import dh_tool_pose

        return np.asarray(dh_tool_pose(self.dh, Q)[..., :3, 3])

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Positional Jacobians ``(N, 3, n)``."""
        return self.position_and_jacobian(Q)[1]


class _EngineTask:
    """:class:`PositionTask` view of an engine ``Kinematics(robot, task="position")``."""

    def __init__(self, kin: Any) -> None:
        self.kin = kin
        n = int(getattr(kin, "nv", 0) or getattr(getattr(kin, "robot", None), "nv", 0))
        J = np.asarray(kin.jacobian(np.zeros((1, n))))
        self.dof = int(J.shape[-1])
        self.task_dim = int(J.shape[-2])

    def position(self, Q: FloatArray) -> FloatArray:
        return np.asarray(self.kin.tool_position(Q), dtype=np.float64)[:, : self.task_dim]

    def jacobian(self, Q: FloatArray) -> FloatArray:
        return np.asarray(self.kin.jacobian(Q), dtype=np.float64)


def as_position_task(robot: Any) -> Any:
    """A :class:`PositionTask` for ``robot``.

    Args:
        robot: A :class:`PositionTask`; an engine ``Kinematics`` (``tool_position``/``jacobian``);
            a ``DHTable``; or anything ``fault_tolerant_design.model.load_robot`` accepts
            (catalog name, URDF path, robot model).

    Returns:
        An object with ``task_dim``, ``dof``, ``position(Q)`` and ``jacobian(Q)``.

    Raises:
        ModelError: If the robot cannot be loaded or is not positional (3 task rows).
    """
    if all(hasattr(robot, a) for a in ("task_dim", "dof", "position", "jacobian")):
        return robot
    if all(hasattr(robot, a) for a in ("alpha", "a", "d", "theta")):
        return DHPositionTask(robot)
    if hasattr(robot, "tool_position") and hasattr(robot, "jacobian"):
        return _EngineTask(robot)
    try:
        from .kernels import Kinematics  # type: ignore[import-not-found]
        from .model import load_robot  # type: ignore[import-not-found]
    except ImportError as exc:  # pragma: no cover - engine not installed
        raise ModelError(f"cannot load robot {robot!r}: {exc}", robot) from None
    model = robot if hasattr(robot, "model") else load_robot(robot)
    return _EngineTask(Kinematics(model, task="position"))


def _pos_jac(task: Any, Q: FloatArray) -> tuple[FloatArray, FloatArray]:
    f = getattr(task, "position_and_jacobian", None)
    if f is not None:
        X, J = f(Q)
        return np.asarray(X), np.asarray(J)
    return np.asarray(task.position(Q)), np.asarray(task.jacobian(Q))


# --------------------------------------------------------------------------- K for 3 x 4


def _sym3_min_eig(G: FloatArray) -> FloatArray:
    """Smallest eigenvalue of symmetric 3 x 3 matrices ``(..., 3, 3)`` (closed form)."""
    a, b, c = G[..., 0, 0], G[..., 1, 1], G[..., 2, 2]
    d, e, f = G[..., 0, 1], G[..., 1, 2], G[..., 0, 2]
    q = (a + b + c) / 3.0
    p1 = d * d + e * e + f * f
    p2 = (a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2.0 * p1
    p = np.sqrt(p2 / 6.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(p > 0, 1.0 / p, 0.0)
        B00, B11, B22 = (a - q) * inv, (b - q) * inv, (c - q) * inv
        B01, B12, B02 = d * inv, e * inv, f * inv
        detB = (
            B00 * (B11 * B22 - B12 * B12)
            - B01 * (B01 * B22 - B12 * B02)
            + B02 * (B01 * B12 - B11 * B02)
        )
    r = np.clip(detB / 2.0, -1.0, 1.0)
    phi = np.arccos(r) / 3.0
    return np.asarray(q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0))


def fault_tolerance_position(J: ArrayLike) -> FloatArray:
    """``K`` for one locked joint of ``3 x 4`` Jacobians, by closed-form eigenvalues.

    ``K = min_j sigma_3(J without column j)`` (eq 5); ``sigma_3^2`` is the smallest eigenvalue
    of the ``3 x 3`` Gram matrix, computed in closed form (absolute accuracy about
    ``sqrt(eps) ||J||`` near zero -- ample for comparisons with ``gamma K_max``). Agrees with
    :func:`fault_tolerant_design.measures.fault_tolerance_index` (tested).

    Args:
        J: Shape ``(..., 3, 4)``.

    Returns:
        Shape ``(...)``.

    Raises:
        InvalidArgumentError: If ``J`` is not ``(..., 3, 4)``.
    """
    A = np.asarray(J, dtype=float)
    if A.shape[-2:] != (3, 4):
        raise InvalidArgumentError(f"expected (..., 3, 4) Jacobians; got {A.shape}", A.shape)
    G = np.einsum("...ki,...kj->...ij", A, A)  # (..., 4, 4)
    ks = []
    for j in range(4):
        keep = [c for c in range(4) if c != j]
        ks.append(_sym3_min_eig(G[..., keep, :][..., :, keep]))
    lam = np.min(np.stack(ks, axis=-1), axis=-1)
    return np.sqrt(np.clip(lam, 0.0, None))


def _null_vector(J: FloatArray) -> FloatArray:
    """Null vector of ``(N, 3, 4)`` Jacobians by signed 3 x 3 minors (unnormalised)."""
    cols = []
    for j in range(4):
        keep = [c for c in range(4) if c != j]
        M = J[:, :, keep]
        det = (
            M[:, 0, 0] * (M[:, 1, 1] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 1])
            - M[:, 0, 1] * (M[:, 1, 0] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 0])
            + M[:, 0, 2] * (M[:, 1, 0] * M[:, 2, 1] - M[:, 1, 1] * M[:, 2, 0])
        )
        cols.append(det if j % 2 == 0 else -det)
    return np.stack(cols, axis=-1)


def _wrap(a: FloatArray) -> FloatArray:
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi)


def _solve_rows(J: FloatArray, e: FloatArray, damping: float) -> FloatArray:
    """``J^T (J J^T + damping^2 I)^-1 e`` batched: ``(N, m, n)``, ``(N, m)`` -> ``(N, n)``."""
    m = J.shape[-2]
    A = J @ np.swapaxes(J, -1, -2) + (damping**2) * np.eye(m)
    y = np.linalg.solve(A, e[..., None])[..., 0]
    return np.einsum("nmi,nm->ni", J, y)


# --------------------------------------------------------------------------- building blocks


def random_configurations(n: int, count: int, rng: np.random.Generator) -> FloatArray:
    """``count`` configurations uniform in ``[-pi, pi)^n`` [rad], shape ``(count, n)``."""
    return np.asarray(rng.uniform(-np.pi, np.pi, size=(count, n)))


def position_ik(
    task: Any,
    Q0: ArrayLike,
    targets: ArrayLike,
    *,
    iterations: int = 100,
    tolerance: float = 1e-9,
    max_error_step: float | None = None,
    damping: float = 1e-3,
) -> tuple[FloatArray, FloatArray]:
    """Iterative position IK for many configurations in lockstep (DLS, eqs 126-128).

    Each iteration ``q += J^T (J J^T + lambda^2 I)^-1 e`` with the error ``e = x_D - x(q)``
    clipped to ``max_error_step``; converged rows stop early.

    Args:
        task: :class:`PositionTask`.
        Q0: Start configurations ``(P, n)`` [rad].
        targets: Task points ``(P, m)`` [m].
        iterations: Iteration limit.
        tolerance: Converged when ``|e| <= tolerance`` [m].
        max_error_step: Largest error per step [m] (default: 10 % of the largest ``|target|``
            plus 0.1 m).
        damping: ``lambda`` of eq 126 [m].

    Returns:
        ``(Q, error)``: final configurations ``(P, n)`` [rad] and ``|e|`` ``(P,)`` [m].

    Raises:
        InvalidArgumentError: If the shapes do not match the task.
    """
    Q = np.array(Q0, dtype=np.float64, ndmin=2)
    X = np.array(targets, dtype=np.float64, ndmin=2)
    if Q.shape[1] != task.dof or X.shape != (len(Q), task.task_dim):
        raise InvalidArgumentError(
            f"IK needs Q0 (P, {task.dof}) and targets (P, {task.task_dim}); got {Q.shape}, "
            f"{X.shape}",
            (Q.shape, X.shape),
        )
    if max_error_step is None:
        max_error_step = 0.1 * float(np.max(np.linalg.norm(X, axis=1), initial=0.0)) + 0.1
    err = np.full(len(Q), np.inf)
    active = np.arange(len(Q))
    for _ in range(iterations + 1):
        if active.size == 0:
            break
        x, J = _pos_jac(task, Q[active])
        e = X[active] - x
        ne = np.linalg.norm(e, axis=1)
        err[active] = ne
        keep = ne > tolerance
        active, e, J, ne = active[keep], e[keep], J[keep], ne[keep]
        if active.size == 0:
            break
        scale = np.minimum(1.0, max_error_step / np.maximum(ne, 1e-300))
        Q[active] += _solve_rows(J, e * scale[:, None], damping)
    return Q, err


def max_reach(
    task: Any,
    cloud_q: FloatArray,
    cloud_x: FloatArray,
    *,
    candidates: int = 32,
    iterations: int = 300,
) -> tuple[float, FloatArray]:
    """Maximum reach: the farthest cloud points driven outwards to the workspace boundary.

    Each of the ``candidates`` farthest cloud configurations is pushed radially outwards by
    damped least squares (step 2 % of its distance, shrinking as the Jacobian becomes singular
    at the boundary); the largest distance reached is ``R_max``.

    Args:
        task: :class:`PositionTask`.
        cloud_q: Cloud configurations ``(M, n)`` [rad].
        cloud_x: Their positions ``(M, m)`` [m].
        candidates: How many of the farthest cloud points to drive.
        iterations: Iterations per candidate.

    Returns:
        ``(R_max [m], q_at_R_max (n,) [rad])``.
    """
    r = np.linalg.norm(cloud_x, axis=1)
    k = min(candidates, len(r))
    idx = np.argpartition(-r, k - 1)[:k]
    Q = cloud_q[idx].copy()
    best = np.linalg.norm(cloud_x[idx], axis=1)
    for _ in range(iterations):
        x, J = _pos_jac(task, Q)
        nx = np.linalg.norm(x, axis=1)
        best = np.maximum(best, nx)
        step = 0.02 * np.maximum(nx, 1e-3)
        e = x / np.maximum(nx, 1e-300)[:, None] * step[:, None]
        dq = _solve_rows(J, e, 1e-4 * float(np.max(nx)) + 1e-9)
        Q_new = Q + dq
        x_new = _pos_jac(task, Q_new)[0]
        better = np.linalg.norm(x_new, axis=1) > nx
        Q[better] = Q_new[better]
        if not np.any(better):
            break
    x = _pos_jac(task, Q)[0]
    nx = np.linalg.norm(x, axis=1)
    i = int(np.argmax(nx))
    return float(max(nx[i], best.max())), Q[i]


def max_fault_tolerance(
    task: Any,
    starts: FloatArray,
    targets: FloatArray,
    valid: NDArray[np.bool_],
    *,
    threshold: float | None = None,
    step: float = 0.05,
    min_step: float = 1e-3,
    max_steps: int = 3000,
    tolerance: float = 1e-8,
) -> tuple[FloatArray, NDArray[np.int64]]:
    """Largest ``K`` over the self-motion manifolds through given starts, many points in lockstep.

    Appendix B.1 for ``n = m + 1``: every (point, start) pair whose start is ``valid`` (on its
    point) is traced along the null vector (signed minors, sign kept continuous; the first
    direction is the one in which ``K`` increases), each predictor step ``h`` corrected by
    Newton steps onto the point; a rejected step (no convergence or a turn of more than
    ~30 degrees) halves ``h`` and an accepted one restores it. A trace ends when it closes
    (back within ``h`` of its start, joint angles modulo ``2 pi``), when ``h < min_step``
    (a singularity: the trace restarts once in the other direction), after ``max_steps``, or as
    soon as ``K >= threshold`` for its point (footnote 5). Starts passed within ``h`` by a
    trace of the same point are on that manifold and are not traced again; round ``j``
    traces the ``j``-th remaining start of every unfinished point.

    Args:
        task: :class:`PositionTask` with ``dof == task_dim + 1 == 4``.
        starts: ``(P, S, n)`` start configurations [rad] on their points.
        targets: ``(P, m)`` task points [m].
        valid: ``(P, S)``: which starts are on their point.
        threshold: Early-stop ``K`` (``None``: trace every manifold fully).
        step: Predictor step [rad].
        min_step: Smallest step [rad].
        max_steps: Step limit per trace.
        tolerance: Corrector tolerance [m].

    Returns:
        ``(K_best (P,), traces (P,))``: the largest ``K`` found (``nan`` where no start is
        valid) and the number of manifolds traced per point.

    Raises:
        InvalidArgumentError: If the task is not a 3 x 4 positioning task.
    """
    if task.dof != 4 or task.task_dim != 3:
        raise InvalidArgumentError(
            f"max_fault_tolerance needs a 3 x 4 positioning task; got {task.task_dim} x {task.dof}",
            (task.task_dim, task.dof),
        )
    P, S, n = starts.shape
    best = np.full(P, -np.inf)
    n_traces = np.zeros(P, dtype=np.int64)
    covered = ~valid.copy()
    done = np.zeros(P, dtype=bool)
    # K at the starts themselves
    Jst = _pos_jac(task, starts.reshape(-1, n))[1]
    Kst = fault_tolerance_position(Jst).reshape(P, S)
    Kst = np.where(valid, Kst, -np.inf)
    best = np.max(Kst, axis=1)
    if threshold is not None:
        done |= best >= threshold
    cos_turn = math.cos(0.5)
    for _j in range(S):
        # next uncovered start per unfinished point
        cand = ~covered & ~done[:, None]
        has = cand.any(axis=1)
        if not has.any():
            break
        pts = np.flatnonzero(has)
        sj = np.argmax(cand[pts], axis=1)
        covered[pts, sj] = True
        q0 = starts[pts, sj].copy()
        X = targets[pts]
        others = starts[pts]  # (A, S, n)
        n_traces[pts] += 1
        # initial direction: towards increasing K
        J0 = _pos_jac(task, q0)[1]
        t0 = _null_vector(J0)
        t0 /= np.linalg.norm(t0, axis=1, keepdims=True)
        eps = 1e-4
        kp = fault_tolerance_position(_pos_jac(task, q0 + eps * t0)[1])
        km = fault_tolerance_position(_pos_jac(task, q0 - eps * t0)[1])
        t0[km > kp] *= -1.0
        q = q0.copy()
        t = t0.copy()
        h = np.full(len(pts), step)
        length = np.zeros(len(pts))
        phase = np.zeros(len(pts), dtype=np.int8)  # 0 first direction, 1 second, 2 done
        steps = np.zeros(len(pts), dtype=np.int64)
        local_best = best[pts].copy()
        while True:
            act = np.flatnonzero(phase < 2)
            if act.size == 0:
                break
            qa, ta, ha = q[act], t[act], h[act]
            qp = qa + ha[:, None] * ta
            # Newton corrector (minimum-norm steps); J ends at the corrected points
            x, J = _pos_jac(task, qp)
            e = X[act] - x
            ok = np.linalg.norm(e, axis=1) <= tolerance
            for _it in range(4):
                bad = np.flatnonzero(~ok)
                if bad.size == 0:
                    break
                qp[bad] += _solve_rows(J[bad], e[bad], 1e-9)
                xb, Jb = _pos_jac(task, qp[bad])
                J[bad] = Jb
                e[bad] = X[act[bad]] - xb
                ok[bad] = np.linalg.norm(e[bad], axis=1) <= tolerance
            tn = _null_vector(J)
            tn /= np.maximum(np.linalg.norm(tn, axis=1, keepdims=True), 1e-300)
            dots = np.sum(tn * ta, axis=1)
            tn[dots < 0] *= -1.0
            dq = qp - qa
            ok &= np.abs(dots) >= cos_turn
            ok &= np.linalg.norm(dq, axis=1) <= 1.5 * ha
            rej = act[~ok]
            h[rej] *= 0.5
            small = rej[h[rej] < min_step]
            # a singular end: restart once from the start in the other direction
            first = small[phase[small] == 0]
            phase[small[phase[small] == 1]] = 2
            phase[first] = 1
            q[first] = q0[first]
            t[first] = -t0[first]
            h[first] = step
            length[first] = 0.0
            acc = act[ok]
            if acc.size:
                q[acc] = qp[ok]
                t[acc] = tn[ok]
                length[acc] += np.linalg.norm(dq[ok], axis=1)
                h[acc] = np.minimum(step, h[acc] * 1.5)
                steps[acc] += 1
                K = fault_tolerance_position(J[ok])
                local_best[acc] = np.maximum(local_best[acc], K)
                # other starts on this manifold
                d_oth = np.linalg.norm(_wrap(others[acc] - q[acc][:, None, :]), axis=2)
                near = d_oth <= step
                pa = pts[acc]
                covered[pa] |= near
                # closure, threshold, step limit
                d0 = np.linalg.norm(_wrap(q[acc] - q0[acc]), axis=1)
                closed = (length[acc] > 3 * step) & (d0 <= step)
                stop = closed | (steps[acc] >= max_steps)
                if threshold is not None:
                    stop |= local_best[acc] >= threshold
                phase[acc[stop]] = 2
        best[pts] = np.maximum(best[pts], local_best)
        if threshold is not None:
            done[pts] |= best[pts] >= threshold
    best = np.where(valid.any(axis=1), best, np.nan)
    return best, n_traces


# --------------------------------------------------------------------------- the estimate


@dataclass(frozen=True)
class WorkspaceResult:
    """Monte Carlo estimate of the reachable volume and the fault-tolerant fraction.

    Attributes:
        R_max: Maximum reach [m].
        radius: Radius of the sampling ball, ``1.1 R_max`` [m].
        V_r: Reachable volume (eq 83) [m^3].
        V_r_stderr: Its standard error [m^3].
        W_K: Fault-tolerant fraction ``n_f / n_r`` (``nan`` if nothing is reachable).
        W_K_stderr: Its standard error.
        n_points: Monte Carlo points evaluated.
        n_points_requested: Points asked for (``> n_points`` for an interrupted run).
        n_reachable: ``n_r``.
        n_fault_tolerant: ``n_f``.
        n_cloud: Size of the configuration cloud.
        n_starts: Nearest cloud configurations tried per point.
        gamma: Threshold fraction.
        k_max: ``K_max`` (the threshold is ``gamma k_max``).
        seed: The seed used.
        seconds: Wall time so far [s].
        complete: Whether all requested points were evaluated.
        points: The evaluated points ``(n_points, 3)`` [m].
        reachable: ``(n_points,)`` bool.
        max_K: Largest ``K`` found at each point ``(n_points,)`` (``nan`` if unreachable).
    """

    R_max: float
    radius: float
    V_r: float
    V_r_stderr: float
    W_K: float
    W_K_stderr: float
    n_points: int
    n_points_requested: int
    n_reachable: int
    n_fault_tolerant: int
    n_cloud: int
    n_starts: int
    gamma: float
    k_max: float
    seed: int
    seconds: float
    complete: bool
    points: FloatArray = field(repr=False)
    reachable: NDArray[np.bool_] = field(repr=False)
    max_K: FloatArray = field(repr=False)

    @property
    def W_K_pct(self) -> float:
        """``W_K`` in percent."""
        return 100.0 * self.W_K

    @property
    def W_K_stderr_pct(self) -> float:
        """Standard error of ``W_K`` in percent points."""
        return 100.0 * self.W_K_stderr

    @property
    def W_K_ci95_pct(self) -> tuple[float, float]:
        """Normal-approximation 95 % interval of ``W_K`` in percent."""
        return (
            self.W_K_pct - 1.96 * self.W_K_stderr_pct,
            self.W_K_pct + 1.96 * self.W_K_stderr_pct,
        )

    @property
    def V_r_ci95(self) -> tuple[float, float]:
        """95 % interval of ``V_r`` [m^3]."""
        return (self.V_r - 1.96 * self.V_r_stderr, self.V_r + 1.96 * self.V_r_stderr)

    def to_dict(self) -> dict[str, Any]:
        """The summary of ``ftd workspace --json`` (no per-point arrays)."""
        return {
            "R_max": self.R_max,
            "V_r": self.V_r,
            "V_r_stderr": self.V_r_stderr,
            "V_r_ci95": list(self.V_r_ci95),
            "W_K_pct": self.W_K_pct,
            "W_K_stderr_pct": self.W_K_stderr_pct,
            "W_K_ci95_pct": list(self.W_K_ci95_pct),
            "n_points": self.n_points,
            "n_points_requested": self.n_points_requested,
            "n_reachable": self.n_reachable,
            "n_fault_tolerant": self.n_fault_tolerant,
            "n_cloud": self.n_cloud,
            "n_starts": self.n_starts,
            "gamma": self.gamma,
            "k_max": self.k_max,
            "radius": self.radius,
            "seed": self.seed,
            "seconds": self.seconds,
            "complete": self.complete,
        }


def _check_count(name: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise InvalidArgumentError(f"{name} must be a positive integer; got {v!r}", v)
    return int(v)


def _uniform_ball(rng: np.random.Generator, count: int, radius: float) -> FloatArray:
    d = rng.standard_normal((count, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = radius * rng.random(count) ** (1.0 / 3.0)
    return np.asarray(d * r[:, None])


def iter_workspace(
    robot: Any,
    *,
    n_points: int = 10_000,
    n_cloud: int = 200_000,
    gamma: float = 0.9,
    k_max: float = 0.5,
    n_starts: int = 5,
    seed: int | None = None,
    chunk_size: int = 1000,
    step: float = 0.05,
    progress: Callable[[int], None] | None = None,
) -> Iterator[WorkspaceResult]:
    """Run the Monte Carlo estimate chunk by chunk, yielding the running result after each.

    See the module docstring for the method. The last result yielded has ``complete=True``.

    Args:
        robot: Anything :func:`as_position_task` accepts (a 4-joint positioning arm).
        n_points: Monte Carlo points ``N``.
        n_cloud: Cloud size ``M``.
        gamma: Threshold fraction in ``(0, 1]``.
        k_max: ``K_max`` (``1/2`` for the arms of Chapter 6), > 0.
        n_starts: Nearest cloud configurations per point (the reference used 5).
        seed: Random seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        chunk_size: Points per lockstep chunk.
        step: Manifold tracing step [rad].
        progress: Called with the number of points finished after each chunk.

    Yields:
        :class:`WorkspaceResult` after every chunk.

    Raises:
        InvalidArgumentError: On non-positive counts, ``gamma`` outside ``(0, 1]``,
            ``k_max <= 0`` or a bad seed.
        ModelError: If the robot is not a 3-D positioning arm with 4 joints.
    """
    n_points = _check_count("n_points", n_points)
    n_cloud = _check_count("n_cloud", n_cloud)
    n_starts = _check_count("n_starts", n_starts)
    chunk_size = _check_count("chunk_size", chunk_size)
    if not (isinstance(gamma, (int, float)) and 0.0 < gamma <= 1.0):
        raise InvalidArgumentError(f"gamma must be in (0, 1]; got {gamma!r}", gamma)
    if not (isinstance(k_max, (int, float)) and k_max > 0 and math.isfinite(k_max)):
        raise InvalidArgumentError(f"k_max must be a positive number; got {k_max!r}", k_max)
    seed_used = DEFAULT_SEED if seed is None else seed
    rng = make_rng(seed_used)
    task = as_position_task(robot)
    if task.task_dim != 3 or task.dof != 4:
        raise ModelError(
            f"the workspace estimate needs a 3-D positioning arm with 4 joints (a 1-D null "
            f"space); got task dimension {task.task_dim} with {task.dof} joints",
            (task.task_dim, task.dof),
        )
    from scipy.spatial import cKDTree

    t_start = time.perf_counter()
    n = task.dof
    cq_parts, cx_parts = [], []
    for lo in range(0, n_cloud, 100_000):
        Qc = random_configurations(n, min(100_000, n_cloud - lo), rng)
        cq_parts.append(Qc)
        cx_parts.append(np.asarray(task.position(Qc)))
    cloud_q = np.concatenate(cq_parts)
    cloud_x = np.concatenate(cx_parts)
    R_max, _ = max_reach(task, cloud_q, cloud_x)
    radius = 1.1 * R_max
    tree = cKDTree(cloud_x)
    points = _uniform_ball(rng, n_points, radius)
    ball = 4.0 / 3.0 * math.pi * radius**3
    threshold = gamma * k_max
    k = min(n_starts, n_cloud)
    reach_all = np.zeros(0, dtype=bool)
    maxk_all = np.zeros(0)
    tol = 1e-9 * max(1.0, R_max)
    for lo in range(0, n_points, chunk_size):
        X = points[lo : lo + chunk_size]
        _, nn = tree.query(X, k=k)
        nn = np.asarray(nn).reshape(len(X), k)
        Q0 = cloud_q[nn].reshape(-1, n)
        Qs, err = position_ik(task, Q0, np.repeat(X, k, axis=0), iterations=100, tolerance=tol)
        valid = (err <= tol).reshape(len(X), k)
        reach = valid.any(axis=1)
        kbest = np.full(len(X), np.nan)
        if reach.any():
            kb, _ = max_fault_tolerance(
                task,
                Qs.reshape(len(X), k, n)[reach],
                X[reach],
                valid[reach],
                threshold=threshold,
                step=step,
                tolerance=tol,
            )
            kbest[reach] = kb
        reach_all = np.concatenate([reach_all, reach])
        maxk_all = np.concatenate([maxk_all, kbest])
        if progress is not None:
            progress(len(X))
        yield _result(
            R_max,
            radius,
            ball,
            points[: len(reach_all)],
            reach_all,
            maxk_all,
            threshold,
            n_points,
            n_cloud,
            k,
            gamma,
            k_max,
            int(seed_used),
            time.perf_counter() - t_start,
        )


def _result(
    R_max: float,
    radius: float,
    ball: float,
    points: FloatArray,
    reach: NDArray[np.bool_],
    maxk: FloatArray,
    threshold: float,
    n_req: int,
    n_cloud: int,
    n_starts: int,
    gamma: float,
    k_max: float,
    seed: int,
    seconds: float,
) -> WorkspaceResult:
    N = len(reach)
    nr = int(reach.sum())
    ft = reach & (np.nan_to_num(maxk, nan=-np.inf) >= threshold * (1 - 1e-12))
    nf = int(ft.sum())
    f = nr / N if N else float("nan")
    V = f * ball
    V_se = ball * math.sqrt(f * (1 - f) / N) if N else float("nan")
    W = nf / nr if nr else float("nan")
    W_se = math.sqrt(W * (1 - W) / nr) if nr else float("nan")
    return WorkspaceResult(
        R_max=R_max,
        radius=radius,
        V_r=V,
        V_r_stderr=V_se,
        W_K=W,
        W_K_stderr=W_se,
        n_points=N,
        n_points_requested=n_req,
        n_reachable=nr,
        n_fault_tolerant=nf,
        n_cloud=n_cloud,
        n_starts=n_starts,
        gamma=gamma,
        k_max=k_max,
        seed=seed,
        seconds=seconds,
        complete=N == n_req,
        points=points.copy(),
        reachable=reach.copy(),
        max_K=maxk.copy(),
    )


def estimate_workspace(robot: Any, **kwargs: Any) -> WorkspaceResult:
    """Run :func:`iter_workspace` to completion and return the final estimate.

    Args:
        robot: See :func:`iter_workspace`.
        **kwargs: The keyword arguments of :func:`iter_workspace`.

    Returns:
        The complete :class:`WorkspaceResult`.

    Raises:
        InvalidArgumentError: See :func:`iter_workspace`.
        ModelError: See :func:`iter_workspace`.
    """
    results = list(iter_workspace(robot, **kwargs))
    return results[-1]  # n_points >= 1 guarantees one chunk
