"""Null-space tools, batched over configurations: pseudoinverse, projector, DLS and IK, gradient projection.

Everything takes Jacobians of shape ``(..., m, n)`` (or a
:class:`~fault_tolerant_design.engine.kinematics.Kinematics` plus joint angles ``(N, n)``) and works on the
whole batch at once.

* :func:`pseudoinverse`, :func:`nullspace_basis`, :func:`nullspace_projector` -- from the SVD
  ``J = U D V^T``: ``P = sum_{i > r} v_i v_i^T = I - J^+ J`` (eq 130).
* :func:`damped_least_squares` -- ``J^T (J J^T + lambda I)^{-1} x`` (eq 126), the minimiser of
  ``||x - J q'||^2 + lambda ||q'||^2`` (eq 127 prints ``lambda^2``; see ``docs/errata.md``).
* :func:`solve_ik` -- DLS inverse kinematics with position (and, optionally, orientation)
  feedback ``x_c = x_D' + K_p (x_D - x_A) / dt`` (eq 128) iterated to convergence; the
  position-only variant is :func:`solve_ik_position`.
* :func:`project_gradient` -- ``(I - J^+ J) grad`` (eq 115) of any objective;
  :func:`gradient_projection_rate` -- ``J^+ x' + P grad`` (eq 130);
  :func:`ascend_in_nullspace` -- maximise an objective along the self-motion manifold (task
  point held by DLS corrections), e.g. ``K`` or ``K + I`` as in Section 7.4.2.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import as_jacobian
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_array, finite_float

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.engine.kinematics import Kinematics

__all__ = [
    "AscentResult",
    "IKResult",
    "Objective",
    "ascend_in_nullspace",
    "damped_least_squares",
    "gradient_projection_rate",
    "nullspace_basis",
    "nullspace_projector",
    "project_gradient",
    "pseudoinverse",
    "solve_ik",
    "solve_ik_position",
]

#: An objective over joint angles: ``f(Q (N, n)) -> (values (N,), gradients (N, n))``.
Objective = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.float64]]]


def _rank_tol(s: NDArray[np.float64], rtol: float) -> NDArray[np.float64]:
    return np.asarray(rtol * np.maximum(s[..., :1], 1e-300))


def pseudoinverse(J: ArrayLike, rcond: float = 1e-12) -> NDArray[np.float64]:
    """Moore-Penrose pseudoinverse ``J^+`` (singular values below ``rcond * sigma_1`` dropped).

    Args:
        J: Shape ``(..., m, n)``.
        rcond: Relative cut-off.

    Returns:
        Shape ``(..., n, m)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``rcond`` is not a finite number in ``[0, 1]``.
    """
    A = as_jacobian(J)
    rcond = finite_float(rcond, "rcond", minimum=0.0, maximum=1.0)
    U, s, Vt = np.linalg.svd(A, full_matrices=False)
    keep = s > _rank_tol(s, rcond)
    sinv = np.where(keep, 1.0 / np.where(keep, s, 1.0), 0.0)
    return np.asarray(np.swapaxes(Vt, -1, -2) @ (sinv[..., :, None] * np.swapaxes(U, -1, -2)))


def nullspace_basis(J: ArrayLike, rank_tolerance: float = 1e-10) -> NDArray[np.float64]:
    """Orthonormal null-space basis ``[v_{m+1} .. v_n]`` for full-rank ``J`` (last columns of V).

    Args:
        J: Shape ``(..., m, n)`` with ``n > m``.
        rank_tolerance: Unused singular directions below ``rank_tolerance * sigma_1`` are
            *not* added (the basis always has ``n - m`` columns); see :func:`nullspace_projector`
            for the rank-revealing projector.

    Returns:
        Shape ``(..., n, n - m)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``n <= m``.
    """
    A = as_jacobian(J)
    m, n = A.shape[-2:]
    if n <= m:
        raise InvalidArgumentError(f"J must have more columns than rows; got {m}x{n}", A.shape)
    del rank_tolerance
    _, _, Vt = np.linalg.svd(A, full_matrices=True)
    return np.asarray(np.swapaxes(Vt[..., m:, :], -1, -2))


def nullspace_projector(J: ArrayLike, rank_tolerance: float = 1e-10) -> NDArray[np.float64]:
    """Null-space projector ``sum_{i > r} v_i v_i^T`` (eq 130) = ``I - J^+ J``.

    Args:
        J: Shape ``(..., m, n)``.
        rank_tolerance: ``r`` counts singular values above ``rank_tolerance * sigma_1``.

    Returns:
        Shape ``(..., n, n)``, symmetric and idempotent.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``rank_tolerance`` is not a finite number in ``[0, 1]``.
    """
    A = as_jacobian(J)
    rank_tolerance = finite_float(rank_tolerance, "rank_tolerance", minimum=0.0, maximum=1.0)
    n = A.shape[-1]
    _, s, Vt = np.linalg.svd(A, full_matrices=True)
    sfull = np.zeros((*s.shape[:-1], n))
    sfull[..., : s.shape[-1]] = s
    null = sfull <= _rank_tol(s, rank_tolerance)  # (..., n)
    V = np.swapaxes(Vt, -1, -2)
    return np.asarray((V * null[..., None, :]) @ Vt)


def project_gradient(
    J: ArrayLike, gradient: ArrayLike, rank_tolerance: float = 1e-10
) -> NDArray[np.float64]:
    """Project an objective's gradient onto the null space: ``(I - J^+ J) grad`` (eq 115).

    Args:
        J: Shape ``(..., m, n)``.
        gradient: Shape ``(..., n)``.
        rank_tolerance: See :func:`nullspace_projector`.

    Returns:
        Shape ``(..., n)``: a joint rate that leaves the task coordinates fixed (to first order).

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``gradient`` does not match ``J``.
    """
    P = nullspace_projector(J, rank_tolerance)
    g = finite_array(gradient, "gradient")
    if g.ndim < 1 or g.shape[-1] != P.shape[-1]:
        raise InvalidArgumentError(
            f"gradient must have last dimension {P.shape[-1]}; got {g.shape}", g.shape
        )
    return np.asarray((P @ g[..., :, None])[..., 0])


def gradient_projection_rate(
    J: ArrayLike, task_rate: ArrayLike, gradient: ArrayLike, rank_tolerance: float = 1e-10
) -> NDArray[np.float64]:
    """``q' = J^+ x' + (sum_{i > r} v_i v_i^T) grad`` (eq 130).

    Args:
        J: Shape ``(..., m, n)``.
        task_rate: Desired task velocity ``x'``, shape ``(..., m)``.
        gradient: Objective gradient, shape ``(..., n)``.
        rank_tolerance: See :func:`nullspace_projector`.

    Returns:
        Shape ``(..., n)``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``task_rate`` or ``gradient`` does not match ``J``.
    """
    A = as_jacobian(J)
    x = finite_array(task_rate, "task_rate")
    if x.ndim < 1 or x.shape[-1] != A.shape[-2]:
        raise InvalidArgumentError(
            f"task_rate must have last dimension {A.shape[-2]}; got {x.shape}", x.shape
        )
    Jp = pseudoinverse(A, rank_tolerance)
    return np.asarray(
        (Jp @ x[..., :, None])[..., 0] + project_gradient(A, gradient, rank_tolerance)
    )


def damped_least_squares(J: ArrayLike, task_rate: ArrayLike, damping: float) -> NDArray[np.float64]:
    """Damped least squares ``q' = J^T (J J^T + lambda I)^{-1} x'`` (eq 126).

    Args:
        J: Shape ``(..., m, n)``.
        task_rate: ``x'``, shape ``(..., m)``.
        damping: ``lambda >= 0`` [same units as ``J J^T``]; ``0`` gives ``J^+ x'`` for full-rank
            ``J``.

    Returns:
        Shape ``(..., n)``: the minimiser of ``||x' - J q'||^2 + lambda ||q'||^2``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite ``(..., m, n)`` array.
        InvalidArgumentError: If ``damping`` is negative or ``task_rate`` does not match.
    """
    A = as_jacobian(J)
    damping = finite_float(damping, "damping", minimum=0.0)
    x = finite_array(task_rate, "task_rate")
    m = A.shape[-2]
    if x.ndim < 1 or x.shape[-1] != m:
        raise InvalidArgumentError(
            f"task_rate must have last dimension {m}; got {x.shape}", x.shape
        )
    if damping == 0:
        return np.asarray((pseudoinverse(A) @ x[..., :, None])[..., 0])
    M = A @ np.swapaxes(A, -1, -2) + damping * np.eye(m)
    y = np.linalg.solve(M, x[..., :, None])
    return np.asarray((np.swapaxes(A, -1, -2) @ y)[..., 0])


def _rotation_log(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation vectors ``(N, 3)`` [rad] of rotation matrices ``(N, 3, 3)`` (robust near pi)."""
    from scipy.spatial.transform import Rotation

    return np.asarray(Rotation.from_matrix(R).as_rotvec())


@dataclass(frozen=True)
class IKResult:
    """Result of batched inverse kinematics.

    Attributes:
        q: Joint angles ``(N, n)`` [rad].
        converged: Whether the error fell below the tolerance, ``(N,)``.
        position_error: ``||x_D - x_A||`` ``(N,)`` [m] (planar task: x, y only).
        orientation_error: Angle of ``R_D R_A^T`` ``(N,)`` [rad] (zeros for position-only IK).
        iterations: Iterations used (the maximum over the batch).
    """

    q: NDArray[np.float64]
    converged: NDArray[np.bool_]
    position_error: NDArray[np.float64]
    orientation_error: NDArray[np.float64]
    iterations: int


def _check_kinematics(kin: Any) -> None:
    if not (callable(getattr(kin, "_q", None)) and hasattr(kin, "task")):
        raise InvalidArgumentError(
            f"kin must be a fault_tolerant_design.Kinematics; got {type(kin).__name__}", kin
        )


def _check_iter(gain: float, damping: float, max_iterations: int, tolerance: float) -> None:
    if not (isinstance(gain, (int, float)) and 0 < gain <= 1):
        raise InvalidArgumentError(f"gain K_p must be in (0, 1]; got {gain!r}", gain)
    if not (isinstance(damping, (int, float)) and damping >= 0):
        raise InvalidArgumentError(f"damping must be >= 0; got {damping!r}", damping)
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise InvalidArgumentError(
            f"max_iterations must be a positive integer; got {max_iterations!r}", max_iterations
        )
    if not (isinstance(tolerance, (int, float)) and tolerance > 0):
        raise InvalidArgumentError(f"tolerance must be > 0; got {tolerance!r}", tolerance)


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

    Each iteration applies ``q += J^T (J J^T + lambda I)^{-1} K_p e`` -- eq 128 with a zero
    desired velocity and ``dt = 1`` iteration -- where ``e`` is the position error
    ``x_D - x_A`` (and, with a target rotation, the rotation vector of ``R_D R_A^T`` in the base
    frame, matching the Jacobian's base-aligned angular rows). Converged rows stop moving.

    Args:
        kin: The batched kinematics (its task decides the rows for position-only IK: x, y for
            ``"planar"``, x, y, z otherwise).
        Q0: Initial joint angles ``(N, n)`` or ``(n,)`` [rad].
        target_position: ``(N, 3)`` or ``(3,)`` [m] (``(N, 2)`` for a planar task).
        target_rotation: ``(N, 3, 3)`` or ``(3, 3)`` tool orientations, or ``None``.
        gain: ``K_p`` in (0, 1] (the reference used 0.5).
        damping: ``lambda`` of eq 126.
        max_iterations: Iteration limit.
        tolerance: Convergence threshold on ``||e||`` ([m] and [rad]).

    Returns:
        The :class:`IKResult` (batched, even for one configuration).

    Raises:
        InvalidArgumentError: If shapes or parameters are invalid.
    """
    _check_iter(gain, damping, max_iterations, tolerance)
    _check_kinematics(kin)
    Q, _ = kin._q(Q0)
    Q = Q.copy()
    N = Q.shape[0]
    prow = [0, 1] if kin.task == "planar" else [0, 1, 2]
    X = np.asarray(target_position, dtype=np.float64)
    X = np.broadcast_to(X.reshape(-1, X.shape[-1]) if X.ndim else X, (N, X.shape[-1])).copy()
    if X.shape[-1] != len(prow):
        raise InvalidArgumentError(
            f"target_position must have last dimension {len(prow)}; got {X.shape}", X.shape
        )
    Rd = None
    if target_rotation is not None:
        Rd = np.broadcast_to(np.asarray(target_rotation, dtype=np.float64), (N, 3, 3))
        if X.shape[-1] != 3:
            raise InvalidArgumentError("orientation IK needs a 3-D target position", X.shape)
    rows = [0, 1, 2, 3, 4, 5] if Rd is not None else prow
    active = np.ones(N, dtype=bool)
    perr = np.zeros(N)
    oerr = np.zeros(N)
    it = 0
    for it in range(1, max_iterations + 2):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        pos, rot = kin.forward(Q[idx])
        e = X[idx] - pos[:, prow]
        perr[idx] = np.linalg.norm(e, axis=1)
        err = perr[idx]
        if Rd is not None:
            w = _rotation_log(Rd[idx] @ np.swapaxes(rot, -1, -2))
            oerr[idx] = np.linalg.norm(w, axis=1)
            e = np.concatenate([e, w], axis=1)
            err = np.maximum(err, oerr[idx])
        done = err <= tolerance
        active[idx[done]] = False
        if it > max_iterations:
            break
        go = idx[~done]
        if go.size == 0:
            break
        J = kin.jacobian_world_aligned(Q[go])[:, rows]
        Q[go] += damped_least_squares(J, gain * e[~done], damping)
    it = min(it, max_iterations)
    tol_ok = np.maximum(perr, oerr) <= tolerance
    return IKResult(
        q=Q, converged=tol_ok, position_error=perr, orientation_error=oerr, iterations=it
    )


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


@dataclass(frozen=True)
class AscentResult:
    """Result of :func:`ascend_in_nullspace`.

    Attributes:
        q: Final joint angles ``(N, n)`` [rad] (same task point as the start, to ``tolerance``).
        value: Objective at ``q``, ``(N,)``.
        initial_value: Objective at the start, ``(N,)``.
        best_q: Best joint angles seen ``(N, n)`` [rad].
        best_value: Best objective seen ``(N,)``.
        iterations: Iterations run.
    """

    q: NDArray[np.float64]
    value: NDArray[np.float64]
    initial_value: NDArray[np.float64]
    best_q: NDArray[np.float64]
    best_value: NDArray[np.float64]
    iterations: int


def _named_objective(kin: Kinematics, name: str, failures: int, tie_tolerance: float) -> Objective:
    def fK(Q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        r = kin.fault_tolerance_details(Q, failures, tie_tolerance=tie_tolerance)
        return r.K, r.gradient

    def fI(Q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        I, gI = kin.isotropy_and_gradient(Q)
        return np.atleast_1d(I), np.atleast_2d(gI)

    def fKI(Q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        a, ga = fK(Q)
        b, gb = fI(Q)
        return a + b, ga + gb

    table: dict[str, Objective] = {"K": fK, "I": fI, "K+I": fKI}
    if name not in table:
        raise InvalidArgumentError(
            f"unknown objective {name!r}; valid: {', '.join(table)} or a callable", name
        )
    return table[name]


def ascend_in_nullspace(
    kin: Kinematics,
    Q0: ArrayLike,
    objective: Literal["K", "I", "K+I"] | Objective = "K",
    *,
    failures: int = 1,
    step: float = 0.05,
    max_iterations: int = 200,
    tie_tolerance: float = 1e-3,
    correction_iterations: int = 5,
    tolerance: float = 1e-9,
) -> AscentResult:
    """Maximise an objective along the self-motion manifold (eqs 115/130, Appendix B.2).

    Each iteration moves ``q += alpha P grad / ||P grad||`` (``alpha <= step`` [rad]) with the
    null-space projector ``P`` of the task Jacobian, then pulls the task coordinates back to the
    start by a few DLS corrections (gain 1). A step is kept only if the objective improves;
    otherwise ``alpha`` is halved for that row. For ``"K"`` ties between failure sets within
    ``tie_tolerance * ||J||`` use the min-norm subgradient (the steepest ascent direction of the
    minimum), which replaces Appendix B.2's ``alpha = K' - K`` step rule.

    Args:
        kin: Batched kinematics (its task defines the task point held fixed).
        Q0: Starting joint angles ``(N, n)`` [rad].
        objective: ``"K"``, ``"I"``, ``"K+I"`` (Section 7.4.2) or a callable
            ``Q -> (values (N,), gradients (N, n))``.
        failures: ``k`` for the ``K`` objectives.
        step: Largest step [rad].
        max_iterations: Iterations.
        tie_tolerance: See :meth:`~fault_tolerant_design.engine.kinematics.Kinematics.fault_tolerance_details`.
        correction_iterations: DLS corrections per step.
        tolerance: Task-point tolerance of the corrections.

    Returns:
        The :class:`AscentResult`.

    Raises:
        InvalidArgumentError: If an argument is invalid.
    """
    if not (isinstance(step, (int, float)) and step > 0):
        raise InvalidArgumentError(f"step must be > 0; got {step!r}", step)
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 0):
        raise InvalidArgumentError(
            f"max_iterations must be >= 0; got {max_iterations!r}", max_iterations
        )
    f = (
        objective
        if callable(objective)
        else _named_objective(kin, objective, failures, tie_tolerance)
    )
    _check_kinematics(kin)
    Q, _ = kin._q(Q0)
    Q = Q.copy()
    N = Q.shape[0]
    full = kin.task == "full"
    pos0, rot0 = kin.forward(Q)
    prow = [0, 1] if kin.task == "planar" else [0, 1, 2]
    target = pos0[:, prow]
    val, grad = f(Q)
    val0 = val.copy()
    best_q, best_v = Q.copy(), val.copy()
    alpha = np.full(N, float(step))
    it = 0
    for it in range(1, max_iterations + 1):  # noqa: B007
        live = np.flatnonzero(alpha > 1e-6 * step)
        if live.size == 0:
            break
        J = kin.jacobian(Q[live])
        d = project_gradient(J, grad[live])
        nrm = np.linalg.norm(d, axis=1)
        moving = nrm > 1e-14
        alpha[live[~moving]] = 0.0
        live, d, nrm = live[moving], d[moving], nrm[moving]
        if live.size == 0:
            break
        trial = Q[live] + (alpha[live] / nrm)[:, None] * d
        res = solve_ik(
            kin,
            trial,
            target[live],
            rot0[live] if full else None,
            gain=1.0,
            damping=0.0,
            max_iterations=correction_iterations,
            tolerance=tolerance,
        )
        v_new, g_new = f(res.q)
        ok = (v_new > val[live]) & res.converged
        acc = live[ok]
        Q[acc], val[acc], grad[acc] = res.q[ok], v_new[ok], g_new[ok]
        alpha[live[~ok]] *= 0.5
        better = val > best_v
        best_q[better], best_v[better] = Q[better], val[better]
    return AscentResult(
        q=Q, value=val, initial_value=val0, best_q=best_q, best_value=best_v, iterations=it
    )
