"""Lockstep kernels of the workspace estimate: positional tasks, IK, reach, max K on manifolds.

The building blocks of :mod:`fault_tolerant_design.analysis.workspace` (Section 6.4 of the reference) for
positioning arms with a one-dimensional null space (``n = m + 1``):

* :class:`PositionTask` -- batched tool position and positional Jacobian (the engine's
  ``kernels.Kinematics``, also for DH tables and catalog arms);
* :func:`fault_tolerance_position` -- ``K`` of ``3 x 4`` Jacobians by closed-form eigenvalues;
* :func:`position_ik` -- damped least squares position IK (eqs 126-128) over ``(P, n)`` arrays;
* :func:`max_reach` -- the farthest configurations driven to the workspace boundary;
* :func:`max_fault_tolerance` -- the largest ``K`` over the self-motion manifolds through given
  start configurations (Appendix B.1), many task points in lockstep.
"""

from __future__ import annotations

import math
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.nullspace import damped_least_squares
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "PositionTask",
    "as_position_task",
    "fault_tolerance_position",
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

    def position_and_jacobian(self, Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        f = getattr(self.kin, "position_and_jacobian", None)
        if f is None:
            return self.position(Q), self.jacobian(Q)
        X, J = f(Q)
        return np.asarray(X, dtype=np.float64)[:, : self.task_dim], np.asarray(J, dtype=np.float64)


def as_position_task(robot: Any) -> Any:
    """A :class:`PositionTask` for ``robot``: the engine's ``kernels.Kinematics``, task "position".

    Every arm -- DH tables and catalog names included -- goes through the engine (one
    implementation of the kinematics). For a ``DHTable`` the joint values are the full DH joint
    variables ``theta + q`` (see ``RobotModel.from_dh``), immaterial for the workspace estimate,
    which samples every joint uniformly over a full turn.

    Args:
        robot: A :class:`PositionTask`; an engine ``Kinematics`` (``tool_position``/``jacobian``);
            a ``DHTable``; or anything ``fault_tolerant_design.engine.model.load_robot`` accepts
            (catalog name, URDF path, example-robot-data name, ``RobotModel``).

    Returns:
        An object with ``task_dim``, ``dof``, ``position(Q)`` and ``jacobian(Q)``.

    Raises:
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the robot is not a serial revolute chain.
    """
    if all(hasattr(robot, a) for a in ("task_dim", "dof", "position", "jacobian")):
        return robot
    if hasattr(robot, "tool_position") and hasattr(robot, "jacobian"):
        return _EngineTask(robot)
    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.model import RobotModel, load_robot

    if all(hasattr(robot, a) for a in ("alpha", "a", "d", "theta")):
        return _EngineTask(Kinematics(RobotModel.from_dh(robot), task="position"))
    return _EngineTask(Kinematics(load_robot(robot), task="position"))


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
    of the ``3 x 3`` Gram matrix, computed in closed form; values below ``1e-3 ||J||`` (where
    the closed form loses relative accuracy) are recomputed by SVD. Agrees with
    :func:`fault_tolerant_design.core.measures.fault_tolerance_index` (tested).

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
    K = np.sqrt(np.clip(lam, 0.0, None))
    # The trigonometric eigenvalue formula loses accuracy for small (and nearly repeated)
    # eigenvalues; as in .measures, values below 1e-3 ||J|| are recomputed by SVD.
    scale = np.sqrt(np.max(np.sum(A * A, axis=-2), axis=-1) * 4.0)  # >= ||J||
    low = K < 1e-3 * scale
    if np.any(low):
        from fault_tolerant_design.core.measures import fault_tolerance_index

        K = np.array(K, dtype=np.float64, copy=True)
        K[low] = fault_tolerance_index(A[low], method="svd")
    return np.asarray(K)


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
    """``J^T (J J^T + damping^2 I)^-1 e`` (eq 126) batched, via :mod:`.nullspace`."""
    return damped_least_squares(J, e, damping**2)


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
    iterations: int = 400,
) -> tuple[float, FloatArray]:
    """Maximum reach: the farthest cloud points driven outwards to the workspace boundary.

    Each of the ``candidates`` farthest cloud configurations is pushed radially outwards by
    damped least squares steps of ``f |x|``; a step that increases ``|x|`` is accepted and
    ``f`` grows (up to 5 %), otherwise ``f`` is halved. Near the boundary the Jacobian becomes
    singular and the steps shrink; the iteration stops when every ``f`` is below ``1e-9``.

    Args:
        task: :class:`PositionTask`.
        cloud_q: Cloud configurations ``(M, n)`` [rad].
        cloud_x: Their positions ``(M, m)`` [m].
        candidates: How many of the farthest cloud points to drive.
        iterations: Iteration limit.

    Returns:
        ``(R_max [m], q_at_R_max (n,) [rad])``.
    """
    r = np.linalg.norm(cloud_x, axis=1)
    k = min(candidates, len(r))
    idx = np.argpartition(-r, k - 1)[:k]
    Q = cloud_q[idx].copy()
    f = np.full(k, 0.02)
    x, J = _pos_jac(task, Q)
    nx = np.linalg.norm(x, axis=1)
    for _ in range(iterations):
        act = np.flatnonzero(f > 1e-9)
        if act.size == 0:
            break
        u = x[act] / np.maximum(nx[act], 1e-300)[:, None]
        e = u * (f[act] * np.maximum(nx[act], 1e-3))[:, None]
        dq = _solve_rows(J[act], e, 1e-6 * float(np.max(nx)) + 1e-12)
        Qn = Q[act] + dq
        xn, Jn = _pos_jac(task, Qn)
        nn = np.linalg.norm(xn, axis=1)
        up = nn > nx[act]
        a_up, a_dn = act[up], act[~up]
        Q[a_up], x[a_up], J[a_up], nx[a_up] = Qn[up], xn[up], Jn[up], nn[up]
        f[a_up] = np.minimum(0.05, f[a_up] * 1.5)
        f[a_dn] *= 0.5
    i = int(np.argmax(nx))
    return float(nx[i]), Q[i].copy()


def _unit_null(J: FloatArray) -> FloatArray:
    t = _null_vector(J)
    return t / np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-300)


def _trace(
    task: Any,
    q0: FloatArray,
    t0: FloatArray,
    X: FloatArray,
    others: FloatArray | None,
    *,
    step: float,
    min_step: float,
    max_steps: int,
    tolerance: float,
    threshold: float | None,
    restart: bool,
    close: bool,
) -> tuple[FloatArray, FloatArray, FloatArray, NDArray[np.bool_] | None]:
    """Lockstep predictor-corrector tracing from ``q0`` in direction ``t0``.

    Returns ``(K_best (A,), q_best (A, n), t_best (A, n), near (A, S) | None)``.
    """
    A = len(q0)
    q, t = q0.copy(), t0.copy()
    h = np.full(A, step)
    length = np.zeros(A)
    phase = np.zeros(A, dtype=np.int8) if restart else np.ones(A, dtype=np.int8)
    steps = np.zeros(A, dtype=np.int64)
    kbest = fault_tolerance_position(_pos_jac(task, q0)[1])
    qbest, tbest = q0.copy(), t0.copy()
    near_all = None if others is None else np.zeros(others.shape[:2], dtype=bool)
    cos_turn = math.cos(0.5)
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
        tn = _unit_null(J)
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
        q[first], t[first], h[first], length[first] = q0[first], -t0[first], step, 0.0
        acc = act[ok]
        if acc.size == 0:
            continue
        q[acc], t[acc] = qp[ok], tn[ok]
        length[acc] += np.linalg.norm(dq[ok], axis=1)
        h[acc] = np.minimum(step, h[acc] * 1.5)
        steps[acc] += 1
        K = fault_tolerance_position(J[ok])
        up = K > kbest[acc]
        au = acc[up]
        kbest[au], qbest[au], tbest[au] = K[up], q[au], t[au]
        stop = steps[acc] >= max_steps
        if near_all is not None and others is not None:
            d_oth = np.linalg.norm(_wrap(others[acc] - q[acc][:, None, :]), axis=2)
            near_all[acc] |= d_oth <= step
        if close:
            d0 = np.linalg.norm(_wrap(q[acc] - q0[acc]), axis=1)
            stop |= (length[acc] > 3 * step) & (d0 <= step)
        if threshold is not None:
            stop |= kbest[acc] >= threshold
        phase[acc[stop]] = 2
    return kbest, qbest, tbest, near_all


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
    refine: int = 10,
) -> tuple[FloatArray, NDArray[np.int64]]:
    """Largest ``K`` over the self-motion manifolds through given starts, many points in lockstep.

    Appendix B.1 for ``n = m + 1``: every (point, start) pair whose start is ``valid`` (on its
    point) is traced along the null vector (signed minors, sign kept continuous; the first
    direction is the one in which ``K`` increases), each predictor step ``h`` corrected by
    Newton steps onto the point; a rejected step (no convergence, a turn of more than 0.5 rad or
    a jump) halves ``h`` and an accepted one restores it. A trace ends when it closes (back
    within ``h`` of its start, joint angles modulo ``2 pi``), when ``h < min_step`` (a
    singularity: the trace restarts once in the other direction), after ``max_steps``, or as
    soon as ``K >= threshold`` for its point (footnote 5). Starts passed within ``h`` by a
    trace of the same point lie on that manifold and are not traced again; round ``j`` traces
    the ``j``-th remaining start of every unfinished point. Because ``K`` (a minimum of four
    singular values) has kinks, sampling every ``h`` can miss its peak by about ``h |dK/ds|``;
    the best sample of each trace is therefore refined by tracing ``+-h`` around it with steps
    ``h / refine``.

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
        refine: Refinement factor (``0``: no refinement).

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
    n_traces = np.zeros(P, dtype=np.int64)
    covered = ~valid.copy()
    Kst = fault_tolerance_position(_pos_jac(task, starts.reshape(-1, n))[1]).reshape(P, S)
    best = np.max(np.where(valid, Kst, -np.inf), axis=1)
    done = np.zeros(P, dtype=bool) if threshold is None else best >= threshold
    kw = {"min_step": min_step, "tolerance": tolerance, "threshold": threshold}
    for _j in range(S):
        cand = ~covered & ~done[:, None]
        pts = np.flatnonzero(cand.any(axis=1))
        if pts.size == 0:
            break
        sj = np.argmax(cand[pts], axis=1)
        covered[pts, sj] = True
        q0 = starts[pts, sj].copy()
        X = targets[pts]
        n_traces[pts] += 1
        # first direction: the one in which K increases
        t0 = _unit_null(_pos_jac(task, q0)[1])
        eps = 1e-4
        kp = fault_tolerance_position(_pos_jac(task, q0 + eps * t0)[1])
        km = fault_tolerance_position(_pos_jac(task, q0 - eps * t0)[1])
        t0[km > kp] *= -1.0
        kb, qb, tb, near = _trace(
            task,
            q0,
            t0,
            X,
            starts[pts],
            step=step,
            max_steps=max_steps,
            restart=True,
            close=True,
            **kw,  # type: ignore[arg-type]
        )
        assert near is not None
        covered[pts] |= near
        if refine > 0:
            for sign in (1.0, -1.0):
                sel = np.flatnonzero(kb < np.inf if threshold is None else kb < threshold)
                if sel.size == 0:
                    break
                kr, _, _, _ = _trace(
                    task,
                    qb[sel],
                    sign * tb[sel],
                    X[sel],
                    None,
                    step=step / refine,
                    max_steps=refine,
                    restart=False,
                    close=False,
                    **kw,  # type: ignore[arg-type]
                )
                kb[sel] = np.maximum(kb[sel], kr)
        best[pts] = np.maximum(best[pts], kb)
        if threshold is not None:
            done[pts] |= best[pts] >= threshold
    best = np.where(valid.any(axis=1), best, np.nan)
    return best, n_traces
