"""Inverse kinematics: the one IK projection of the analysis layer (eqs 126-128), batched.

:func:`project` drives configurations onto task targets by damped least squares with task
feedback: each iteration applies ``dq = J^T (J J^T + lambda I)^-1 K_p e`` (eq 126 with the
feedback of eq 128 at a fixed target, ``Delta t = 1``), with ``e`` the task error of
:meth:`~fault_tolerant_design.analysis.selfmotion.task.TaskKinematics.residual` (position error, and the
SO(3) logarithm of ``R_D R_A^T`` for the full pose).

**Damping units (stated once for the whole package).** ``lambda`` (``damping=``) is added to
``J J^T`` exactly as printed in eq 126, so it carries the units of ``J J^T``: [m^2] for
positional rows (and [rad^2] for the angular rows of a full-pose task, which share the same
scalar). Eq 127 prints ``lambda^2`` -- see ``docs/errata.md``.

:func:`solve_ik` / :func:`solve_ik_position` (targets as positions and rotation matrices) and
:func:`~fault_tolerant_design.analysis.selfmotion.ascent.ascend_in_nullspace` (maximise an
objective on the self-motion manifold, Section 7.4.2) are built on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.task import EngineTask, TaskKinematics, task_limits
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.nullspace import damped_least_squares
from fault_tolerant_design.engine.forward import Task
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_float, positive_count

__all__ = [
    "IKResult",
    "Projection",
    "kinematics_angles",
    "project",
    "solve_ik",
    "solve_ik_position",
]


@dataclass(frozen=True)
class Projection:
    """Configurations driven onto their task targets.

    Attributes:
        configurations: ``(N, n)`` [rad].
        error: Norm of the task error after the last iteration ``(N,)`` ([m]; [m] and [rad]
            together for the full pose).
        converged: ``error <= tolerance``, ``(N,)``.
        jacobian: Task Jacobian at ``configurations``, ``(N, m, n)``.
        iterations: Iterations performed (the same for the whole batch).
    """

    configurations: FloatArray
    error: FloatArray
    converged: NDArray[np.bool_]
    jacobian: FloatArray
    iterations: int


def _check(gain: float, damping: float, max_iterations: int, tolerance: float) -> None:
    finite_float(gain, "gain K_p", minimum=0.0, maximum=1.0, open_minimum=True)
    finite_float(damping, "damping", minimum=0.0)
    positive_count(max_iterations, "max_iterations")
    finite_float(tolerance, "tolerance", minimum=0.0, open_minimum=True)


def project(
    task: TaskKinematics,
    Q: ArrayLike,
    targets: ArrayLike,
    *,
    gain: float = 1.0,
    damping: float = 1e-10,
    tolerance: float = 1e-12,
    max_iterations: int = 50,
    max_step: float | None = 0.5,
    max_error: float | None = None,
    limits: tuple[ArrayLike, ArrayLike] | None = None,
) -> Projection:
    """Drive configurations onto task targets by damped least squares (eqs 126-128), batched.

    With ``K_p = 1`` and a small ``lambda`` this is a Newton iteration (quadratic convergence);
    the reference used ``K_p = 0.5``. Rows whose error is within ``tolerance`` stop moving.

    Joint limits (``limits``) are enforced by *clamping*: the start and every iterate are
    clipped into the box (a projected Newton iteration with an active set: a joint on a bound
    whose step points outwards is held, and the step is solved again with the other joints), so
    every returned configuration is within the limits. A row whose solution lies outside the
    box stalls on its boundary and is reported not converged (rejected), never moved outside.

    Args:
        task: Task kinematics.
        Q: Start configurations ``(N, n)`` [rad].
        targets: Task points ``(N, point_dim)`` or ``(point_dim,)``.
        gain: Feedback gain ``K_p`` in ``(0, 1]``.
        damping: ``lambda`` of eq 126 (units of ``J J^T``, see the module docstring).
        tolerance: Task-error norm at which a row stops.
        max_iterations: Iteration limit.
        max_step: Largest joint step norm per iteration [rad] (``None``: unlimited).
        max_error: Largest task-error norm fed back per iteration (``None``: unlimited); a
            longer error is shortened, as a clipped feedback.
        limits: Joint-limit box ``(lower (n,), upper (n,))`` [rad] (``+-inf`` entries: free;
            ``None``: no limits), see above; e.g. :func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`.

    Returns:
        A :class:`Projection`.

    Raises:
        InvalidArgumentError: On a bad shape or parameter.
    """
    max_iterations = positive_count(max_iterations, "max_iterations")
    _check(gain, damping, max_iterations, tolerance)
    Q, X = _start(task, Q, targets)
    box = None if limits is None else (np.asarray(limits[0], float), np.asarray(limits[1], float))
    if box is not None:
        np.clip(Q, box[0], box[1], out=Q)
    N, m = len(Q), task.task_dim
    err = np.full(N, np.inf)
    J = np.zeros((N, m, task.dof))
    active = np.ones(N, dtype=bool)
    it = 0
    for it in range(1, max_iterations + 1):  # noqa: B007
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        e, Ja = task.residual(Q[idx], X[idx])
        err[idx] = np.linalg.norm(e, axis=1)
        J[idx] = Ja
        done = err[idx] <= tolerance
        active[idx[done]] = False
        go = ~done
        idx, e, Ja = idx[go], e[go], Ja[go]
        if idx.size == 0:
            break
        if max_error is not None:
            e = e * np.minimum(1.0, max_error / np.maximum(err[idx], 1e-300))[:, None]
        Q[idx] += _step(Q[idx], Ja, gain * e, damping, max_step, box)
        if box is not None:
            Q[idx] = np.clip(Q[idx], box[0], box[1])
    else:
        idx = np.flatnonzero(active)
        if idx.size:
            e, J[idx] = task.residual(Q[idx], X[idx])
            err[idx] = np.linalg.norm(e, axis=1)
    return Projection(Q, err, err <= tolerance, J, it)


def _start(task: TaskKinematics, Q: ArrayLike, targets: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Start configurations ``(N, n)`` (a copy) and targets broadcast to ``(N, point_dim)``."""
    Q = np.array(Q, dtype=np.float64, ndmin=2)
    if Q.ndim != 2 or Q.shape[1] != task.dof:
        raise InvalidArgumentError(f"Q must have shape (N, {task.dof}); got {Q.shape}", Q.shape)
    try:
        X = np.broadcast_to(np.asarray(targets, dtype=np.float64), (len(Q), task.point_dim))
    except ValueError:
        raise InvalidArgumentError(
            f"targets must have shape (N, {task.point_dim}) or ({task.point_dim},); got "
            f"{np.shape(targets)}",
            np.shape(targets),
        ) from None
    return Q, X


def _step(
    Q: FloatArray,
    J: FloatArray,
    e: FloatArray,
    damping: float,
    max_step: float | None,
    box: tuple[FloatArray, FloatArray] | None,
) -> FloatArray:
    """The DLS step of eq 126 for the fed-back error ``e``, joints held on their bounds
    (:func:`_free_joint_step`), shortened to ``max_step``."""
    dq = damped_least_squares(J, e, damping)
    if box is not None:
        dq = _free_joint_step(Q, J, e, dq, box, damping)
    if max_step is not None:
        norm = np.linalg.norm(dq, axis=1)
        dq *= np.minimum(1.0, max_step / np.maximum(norm, 1e-300))[:, None]
    return dq


def _free_joint_step(
    Q: FloatArray,
    J: FloatArray,
    e: FloatArray,
    dq: FloatArray,
    box: tuple[FloatArray, FloatArray],
    damping: float,
) -> FloatArray:
    """The DLS step with the joints that sit on a bound and would leave it held (their
    Jacobian columns zeroed), for the rows that have such joints."""
    held = ((Q <= box[0]) & (dq < 0)) | ((Q >= box[1]) & (dq > 0))
    rows = np.flatnonzero(held.any(axis=1))
    if rows.size:
        Jf = J[rows] * ~held[rows][:, None, :]
        dq = dq.copy()
        dq[rows] = damped_least_squares(Jf, e[rows], damping) * ~held[rows]
    return dq


# --------------------------------------------------------------------------- engine-facing IK


@dataclass(frozen=True)
class IKResult:
    """Result of :func:`solve_ik`.

    Attributes:
        q: Joint angles ``(N, n)`` [rad].
        converged: Whether both errors fell below the tolerance, ``(N,)``.
        position_error: ``||x_D - x_A||`` ``(N,)`` [m] (planar task: x, y only).
        orientation_error: Angle of ``R_D R_A^T`` ``(N,)`` [rad] (zeros for position-only IK).
        iterations: Iterations used (the maximum over the batch).
    """

    q: FloatArray
    converged: NDArray[np.bool_]
    position_error: FloatArray
    orientation_error: FloatArray
    iterations: int


def kinematics_angles(kin: Kinematics, Q0: ArrayLike) -> FloatArray:
    """``(N, n)`` joint angles of ``kin`` (a new array) from ``(N, n)``, ``(n,)`` or Pinocchio
    ``(N, nq)`` input (:meth:`~fault_tolerant_design.engine.forward.ForwardKinematics.joint_angles`).

    Raises:
        InvalidArgumentError: If ``kin`` is not a :class:`Kinematics` or the angles are not
            finite with one per joint.
    """
    if not isinstance(kin, Kinematics):
        raise InvalidArgumentError(
            f"kin must be a fault_tolerant_design.Kinematics; got {type(kin).__name__}", kin
        )
    return kin.joint_angles(Q0)


def solve_ik(
    kin: Kinematics,
    Q0: ArrayLike,
    target_position: ArrayLike,
    target_rotation: ArrayLike | None = None,
    *,
    gain: float = 0.5,
    damping: float = 1e-8,
    max_iterations: int = 200,
    tolerance: float = 1e-10,
) -> IKResult:
    """DLS inverse kinematics with position (and orientation) feedback (eqs 126-128).

    :func:`project` on the task of ``kin`` (x, y for ``"planar"``, x, y, z otherwise) or, with
    a target rotation, on the full pose (rotation error ``log(R_D R_A^T)`` in the base frame),
    clamped to the robot's joint limits (:func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`).

    Args:
        kin: The batched kinematics.
        Q0: Initial joint angles ``(N, n)`` or ``(n,)`` [rad].
        target_position: ``(N, 3)`` or ``(3,)`` [m] (``(N, 2)`` for a planar task).
        target_rotation: ``(N, 3, 3)`` or ``(3, 3)`` tool orientations, or ``None``.
        gain: ``K_p`` in (0, 1] (the reference used 0.5).
        damping: ``lambda`` of eq 126 (units of ``J J^T``, see the module docstring).
        max_iterations: Iteration limit.
        tolerance: Convergence threshold on ``||e||`` ([m] and [rad]).

    Returns:
        The :class:`IKResult` (batched, even for one configuration).

    Raises:
        InvalidArgumentError: If shapes or parameters are invalid.
    """
    _check(gain, damping, max_iterations, tolerance)
    Q = kinematics_angles(kin, Q0)
    N = len(Q)
    planar = kin.task == "planar"
    X = np.asarray(target_position, dtype=np.float64)
    p = 2 if planar and target_rotation is None else 3
    if X.shape[-1:] != (p,):
        raise InvalidArgumentError(
            f"target_position must have last dimension {p}; got {X.shape}", X.shape
        )
    X = np.broadcast_to(X.reshape(-1, p), (N, p))
    kind: Task
    if target_rotation is None:
        kind = "planar" if planar else "position"
        T = X
    else:
        kind = "full"
        Rd = np.broadcast_to(np.asarray(target_rotation, dtype=np.float64), (N, 3, 3))
        T = np.concatenate([X, Rd.reshape(N, 9)], axis=1)
    task = EngineTask(kin if kin.task == kind else Kinematics(kin.robot, task=kind))
    pr = project(
        task,
        Q,
        T,
        gain=gain,
        damping=damping,
        tolerance=tolerance,
        max_iterations=max_iterations,
        max_step=None,
        limits=task_limits(task),
    )
    e, _ = task.residual(pr.configurations, T)
    perr = np.linalg.norm(e[:, :p], axis=1)
    oerr = np.linalg.norm(e[:, 3:], axis=1) if kind == "full" else np.zeros(N)
    ok = np.maximum(perr, oerr) <= tolerance
    return IKResult(pr.configurations, ok, perr, oerr, pr.iterations)


def solve_ik_position(
    kin: Kinematics,
    Q0: ArrayLike,
    target_position: ArrayLike,
    *,
    gain: float = 0.5,
    damping: float = 1e-8,
    max_iterations: int = 200,
    tolerance: float = 1e-10,
) -> IKResult:
    """Position-only DLS inverse kinematics; see :func:`solve_ik`.

    Raises:
        InvalidArgumentError: If shapes or parameters are invalid.
    """
    return solve_ik(
        kin,
        Q0,
        target_position,
        None,
        gain=gain,
        damping=damping,
        max_iterations=max_iterations,
        tolerance=tolerance,
    )
