"""Self-motion manifolds and the maximum of K over them (Appendix B, Section 6.4.2 of the reference).

A redundant arm at a fixed task point ``x_D`` can move inside its *self-motion manifold*
``{q : x(q) = x_D}``. The best fault tolerance at that point is the maximum of ``K`` over every
manifold of the point. This module works on any object following :class:`TaskKinematics`
(batched task position and task Jacobian); :func:`as_task_kinematics` wraps the engine's
``fault_tolerant_design.engine.kinematics.Kinematics``.

* :func:`project_to_task` -- damped least squares with position feedback (eqs 126-128), batched.
* :func:`trace_manifolds` -- predictor-corrector tracing of 1-D manifolds (B.1) for many start
  configurations in lockstep: predictor along the null vector (sign continuity), DLS corrector,
  step-size control, closure detection, open ends at singularities or joint limits.
* :func:`maximize_on_manifold` -- local maximisation of ``K`` inside the null space (B.2, eq 130)
  for null spaces of dimension 1 or 2, batched over many configurations.
* :func:`find_all_manifolds` -- every manifold at each of many task points from a random cloud
  of configurations (Section 6.4.2): nearest cloud members driven onto the point, traced in
  lockstep, duplicates merged, early stop at a requested ``K`` (footnote 5).

Angles in [rad]; positions in the task's unit ([m]).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import make_rng

__all__ = [
    "EngineTask",
    "ManifoldSet",
    "ManifoldTrace",
    "MaximizeResult",
    "Projection",
    "TaskKinematics",
    "as_task_kinematics",
    "find_all_manifolds",
    "kept_failure_sets",
    "maximize_on_manifold",
    "project_to_task",
    "random_cloud",
    "sigma_objective",
    "trace_manifolds",
    "wrap_angle",
]

FloatArray = NDArray[np.float64]


@runtime_checkable
class TaskKinematics(Protocol):
    """Batched task kinematics: what this module needs from an arm.

    Attributes:
        task_dim: Task dimension ``m`` (2 for planar positioning, 3 for spatial positioning).
        dof: Number of joints ``n``.
    """

    task_dim: int
    dof: int

    def position(self, Q: FloatArray) -> FloatArray:
        """Task position, ``(N, n)`` [rad] -> ``(N, m)`` [m]."""
        ...

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Task Jacobian, ``(N, n)`` -> ``(N, m, n)`` [m/rad], base-aligned, at the tool point."""
        ...


class EngineTask:
    """:class:`TaskKinematics` view of an engine ``Kinematics`` object (positional tasks only).

    Args:
        kinematics: An object with ``tool_position(Q) -> (N, 3)`` and ``jacobian(Q) -> (N, m, n)``
            (``fault_tolerant_design.engine.kinematics.Kinematics`` with ``task="planar"`` or
            ``"position"``).

    Raises:
        InvalidArgumentError: If the task is not positional (``m`` not 2 or 3).
    """

    def __init__(self, kinematics: Any) -> None:
        self.kinematics = kinematics
        n = getattr(kinematics, "n", None)
        if n is None:
            n = kinematics.robot.nv
        n = int(n)
        J = np.asarray(kinematics.jacobian(np.zeros((1, n))))
        m = int(J.shape[-2])
        if m not in (2, 3):
            raise InvalidArgumentError(
                f"manifold tracing needs a positional task (2 or 3 rows); got {m} rows; "
                "use task='planar' or task='position'",
                m,
            )
        self.task_dim = m
        self.dof = n

    def position(self, Q: FloatArray) -> FloatArray:
        """Task position ``(N, m)`` [m] (the first ``m`` coordinates of the tool point)."""
        Y = np.asarray(self.kinematics.tool_position(Q), dtype=np.float64)
        return Y[:, : self.task_dim]

    def jacobian(self, Q: FloatArray) -> FloatArray:
        """Task Jacobian ``(N, m, n)``."""
        return np.asarray(self.kinematics.jacobian(Q), dtype=np.float64)


def as_task_kinematics(obj: Any) -> TaskKinematics:
    """Return ``obj`` if it follows :class:`TaskKinematics`, else wrap it in :class:`EngineTask`.

    Raises:
        InvalidArgumentError: If ``obj`` has neither ``position`` nor ``tool_position``.
    """
    if all(hasattr(obj, a) for a in ("task_dim", "dof", "position", "jacobian")):
        return obj  # type: ignore[no-any-return]
    if hasattr(obj, "tool_position") and hasattr(obj, "jacobian"):
        return EngineTask(obj)
    raise InvalidArgumentError(
        f"{type(obj).__name__} is not task kinematics: expected position/jacobian "
        "(TaskKinematics) or tool_position/jacobian (kernels.Kinematics)",
        obj,
    )


def wrap_angle(a: ArrayLike) -> FloatArray:
    """Wrap angles [rad] to ``[-pi, pi)``."""
    x = np.asarray(a, dtype=np.float64)
    return np.asarray((x + np.pi) % (2 * np.pi) - np.pi, dtype=np.float64)


def kept_failure_sets(n: int, k: int, only: Sequence[Sequence[int]] | None) -> NDArray[np.intp]:
    """Indices (into :func:`~fault_tolerant_design.core.measures.failure_sets`) of the sets to use.

    Args:
        n: Number of joints.
        k: Number of simultaneously locked joints.
        only: Failure sets to keep, each a sequence of ``k`` 1-based joint numbers; ``None``
            keeps all.

    Returns:
        Integer array of indices, shape ``(C',)``.

    Raises:
        InvalidArgumentError: If a set has the wrong size or names a joint out of range.
    """
    sets = failure_sets(n, k)
    if only is None:
        return np.arange(len(sets))
    table = {tuple(s): i for i, s in enumerate(sets.tolist())}
    idx = []
    for s in only:
        key = tuple(sorted(int(j) - 1 for j in s))
        if key not in table:
            raise InvalidArgumentError(
                f"failure set {list(s)!r} is not a set of {k} distinct joints in 1..{n}", s
            )
        idx.append(table[key])
    return np.array(sorted(set(idx)), dtype=np.intp)


def sigma_objective(J: FloatArray, k: int, keep: NDArray[np.intp] | None = None) -> FloatArray:
    """``K`` restricted to the failure sets ``keep`` (all when ``None``): ``(N, m, n) -> (N,)``."""
    s = sigma_after_failure(J, k)
    if keep is not None:
        s = s[..., keep]
    return np.asarray(np.min(s, axis=-1), dtype=np.float64)


def _null_basis(J: FloatArray) -> FloatArray:
    """Orthonormal null-space rows ``(N, n - m, n)`` of full-row-rank ``J`` ``(N, m, n)``."""
    m = J.shape[-2]
    _, _, vt = np.linalg.svd(J, full_matrices=True)
    return np.asarray(vt[:, m:, :], dtype=np.float64)


def _dls_step(J: FloatArray, e: FloatArray, damping: float) -> FloatArray:
    """``J^T (J J^T + lambda I)^-1 e`` (eq 126), batched."""
    m = J.shape[-2]
    A = J @ np.swapaxes(J, -1, -2) + damping * np.eye(m)
    y = np.linalg.solve(A, e[..., None])
    return np.asarray((np.swapaxes(J, -1, -2) @ y)[..., 0], dtype=np.float64)


@dataclass(frozen=True)
class Projection:
    """Configurations driven onto their task points (eqs 126-128).

    Attributes:
        configurations: ``(N, n)`` [rad].
        error: Task-position error norm after the last iteration, ``(N,)`` [m].
        converged: ``error <= tolerance``, ``(N,)``.
        iterations: Iterations performed (the same for the whole batch).
    """

    configurations: FloatArray
    error: FloatArray
    converged: NDArray[np.bool_]
    iterations: int


def project_to_task(
    task: TaskKinematics,
    Q: ArrayLike,
    targets: ArrayLike,
    *,
    gain: float = 1.0,
    damping: float = 1e-10,
    tolerance: float = 1e-12,
    max_iterations: int = 50,
    max_step: float = 0.5,
) -> Projection:
    """Drive configurations onto task points by damped least squares with feedback (eqs 126-128).

    Each iteration applies ``dq = J^T (J J^T + lambda I)^-1 x_c`` with ``x_c = K_p (x_D - x_A)``
    (eq 128 at a fixed task point, ``Delta t = 1``); steps longer than ``max_step`` are shortened.
    With ``K_p = 1`` and a small ``lambda`` this is a Newton iteration (quadratic convergence);
    the reference used ``K_p = 0.5``.

    Args:
        task: Task kinematics.
        Q: Start configurations ``(N, n)`` [rad].
        targets: Task points ``(N, m)`` or ``(m,)`` [m].
        gain: Feedback gain ``K_p`` in ``(0, 1]``.
        damping: ``lambda`` of eq 126 [m^2].
        tolerance: Position error [m] at which an entry stops moving.
        max_iterations: Iteration limit.
        max_step: Largest joint step norm per iteration [rad].

    Returns:
        A :class:`Projection`.

    Raises:
        InvalidArgumentError: On a bad shape or parameter.
    """
    task = as_task_kinematics(task)
    Q = np.array(Q, dtype=np.float64, ndmin=2)
    if Q.ndim != 2 or Q.shape[1] != task.dof:
        raise InvalidArgumentError(f"Q must have shape (N, {task.dof}); got {Q.shape}", Q.shape)
    X = np.broadcast_to(np.asarray(targets, dtype=np.float64), (len(Q), task.task_dim))
    if not (0 < gain <= 1):
        raise InvalidArgumentError(f"gain must be in (0, 1]; got {gain}", gain)
    err = np.full(len(Q), np.inf)
    it = 0
    active = np.ones(len(Q), dtype=bool)
    for it in range(1, max_iterations + 1):  # noqa: B007
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        e = X[idx] - task.position(Q[idx])
        err[idx] = np.linalg.norm(e, axis=1)
        done = err[idx] <= tolerance
        active[idx[done]] = False
        idx, e = idx[~done], e[~done]
        if idx.size == 0:
            break
        dq = _dls_step(task.jacobian(Q[idx]), gain * e, damping)
        norm = np.linalg.norm(dq, axis=1)
        scale = np.minimum(1.0, max_step / np.maximum(norm, 1e-300))
        Q[idx] += dq * scale[:, None]
    else:
        idx = np.flatnonzero(active)
        if idx.size:
            err[idx] = np.linalg.norm(X[idx] - task.position(Q[idx]), axis=1)
    return Projection(Q, err, err <= tolerance, it)


# --------------------------------------------------------------------------------------------
# Manifold tracing (B.1)


@dataclass(frozen=True)
class ManifoldTrace:
    """One traced self-motion manifold (1-D null space).

    Attributes:
        task_point: The fixed task point ``(m,)`` [m].
        configurations: Samples along the manifold in path order ``(S, n)`` [rad] (unwrapped:
            consecutive samples differ by one step).
        K: ``K`` (restricted to the chosen failure sets) at each sample, ``(S,)``.
        K_max: Largest ``K`` found (samples and the local refinement).
        q_max: A configuration attaining ``K_max`` ``(n,)`` [rad].
        length: Arc length of the trace in joint space [rad].
        closed: Whether the trace returned to its start.
        end_reasons: For open traces, why each end stopped ("singularity", "joint_limit",
            "max_steps", "threshold"); empty when closed.
        max_position_error: Largest task-position error over all samples [m].
    """

    task_point: FloatArray
    configurations: FloatArray
    K: FloatArray
    K_max: float
    q_max: FloatArray
    length: float
    closed: bool
    end_reasons: tuple[str, ...]
    max_position_error: float


def _unit_null(J: FloatArray) -> FloatArray:
    """Unit null vector ``(N, n)`` of ``(N, n - 1, n)`` Jacobians (last right-singular vector)."""
    return _null_basis(J)[:, -1, :]


def trace_manifolds(
    task: TaskKinematics,
    Q0: ArrayLike,
    targets: ArrayLike | None = None,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    step: float = 0.03,
    min_step: float = 1e-5,
    max_turn: float = 0.2,
    max_steps: int = 5000,
    tolerance: float = 1e-11,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    threshold: float | None = None,
    refine: bool = True,
) -> list[ManifoldTrace]:
    """Trace the 1-D self-motion manifold through each start configuration, all in lockstep.

    Algorithm B.1: predictor ``q + h n_J`` along the unit null vector (its sign kept continuous
    with the previous one), corrector by :func:`project_to_task` (Newton-like DLS, ``K_p = 1``).
    A step is rejected (and ``h`` halved) when the corrector fails, the null vector turns by more
    than ``max_turn`` [rad], or the corrected point strays by more than ``h / 2``; accepted steps
    grow ``h`` by 1.5 up to ``step``. The trace is closed once it passes within ``h / 4`` of its
    start after travelling at least ``3 step``; when ``h`` drops below ``min_step`` (a singular
    point, where the manifold is not smooth) or a joint limit is reached, the end is open and the
    trace restarts from its start in the opposite direction.

    Args:
        task: Task kinematics with ``n - m = 1``.
        Q0: Start configurations ``(M, n)`` [rad], on (or near) their task points.
        targets: Task points ``(M, m)`` [m]; default: the positions of ``Q0``.
        failures: Number ``k`` of simultaneously locked joints for ``K``.
        only: Restrict ``K`` to these failure sets (1-based joints), see :func:`kept_failure_sets`.
        step: Largest predictor step [rad].
        min_step: Smallest step before an end is declared open [rad].
        max_turn: Largest null-vector turn per step [rad].
        max_steps: Step limit per trace (both directions together).
        tolerance: Task-position error of every sample [m].
        lower: Lower joint limits ``(n,)`` [rad] (``None``: none).
        upper: Upper joint limits ``(n,)`` [rad].
        threshold: Stop a trace as soon as ``K >= threshold`` (footnote 5).
        refine: Polish the best sample with :func:`maximize_on_manifold`.

    Returns:
        One :class:`ManifoldTrace` per start configuration.

    Raises:
        InvalidArgumentError: If the null space is not 1-D or a parameter is out of range.
    """
    task = as_task_kinematics(task)
    n, m = task.dof, task.task_dim
    if n - m != 1:
        raise InvalidArgumentError(
            f"tracing needs a 1-D null space (n - m = 1); got n={n}, m={m}; "
            "use maximize_on_manifold for 2-D null spaces",
            n - m,
        )
    if not (0 < min_step < step):
        raise InvalidArgumentError(f"need 0 < min_step < step; got {min_step}, {step}", step)
    Q0 = np.array(Q0, dtype=np.float64, ndmin=2)
    M = len(Q0)
    X = (
        task.position(Q0)
        if targets is None
        else np.broadcast_to(np.asarray(targets, dtype=np.float64), (M, m)).copy()
    )
    keep = kept_failure_sets(n, failures, only)
    lo = None if lower is None else np.asarray(lower, dtype=np.float64)
    hi = None if upper is None else np.asarray(upper, dtype=np.float64)

    proj = project_to_task(task, Q0, X, tolerance=tolerance)
    q0 = proj.configurations
    J0 = task.jacobian(q0)
    t0 = _unit_null(J0)
    k0 = sigma_objective(J0, failures, keep)

    q = q0.copy()
    t = t0.copy()
    h = np.full(M, step)
    length = np.zeros(M)
    phase = np.zeros(M, dtype=np.int8)  # 0 forward, 1 backward, 2 done
    closed = np.zeros(M, dtype=bool)
    reasons: list[list[str]] = [[] for _ in range(M)]
    steps = np.zeros(M, dtype=np.int64)
    # samples: per trace, forward list and backward list of (q, K, err)
    fwd_q: list[list[FloatArray]] = [[q0[i]] for i in range(M)]
    fwd_k: list[list[float]] = [[float(k0[i])] for i in range(M)]
    bwd_q: list[list[FloatArray]] = [[] for _ in range(M)]
    bwd_k: list[list[float]] = [[] for _ in range(M)]
    max_err = proj.error.copy()
    if threshold is not None:
        hit = k0 >= threshold
        phase[hit] = 2
        for i in np.flatnonzero(hit).tolist():
            reasons[i].append("threshold")

    def end_branch(i: int, why: str) -> None:
        reasons[i].append(why)
        if phase[i] == 0 and why not in ("threshold", "max_steps"):
            phase[i] = 1
            q[i] = q0[i]
            t[i] = -t0[i]
            h[i] = step
        else:
            phase[i] = 2

    while True:
        A = np.flatnonzero(phase < 2)
        if A.size == 0:
            break
        over = steps[A] >= max_steps
        for i in A[over].tolist():
            end_branch(int(i), "max_steps")
        A = A[~over]
        if A.size == 0:
            break
        qp = q[A] + h[A, None] * t[A]
        pr = project_to_task(task, qp, X[A], tolerance=tolerance, max_iterations=8)
        qn = pr.configurations
        Jn = task.jacobian(qn)
        tn = _unit_null(Jn)
        sgn = np.sign(np.sum(tn * t[A], axis=1))
        sgn[sgn == 0] = 1.0
        tn *= sgn[:, None]
        turn = np.arccos(np.clip(np.sum(tn * t[A], axis=1), -1.0, 1.0))
        stray = np.linalg.norm(qn - qp, axis=1)
        ok = pr.converged & (turn <= max_turn) & (stray <= 0.5 * h[A])
        if lo is not None or hi is not None:
            inside = np.ones(A.size, dtype=bool)
            if lo is not None:
                inside &= np.all(qn >= lo, axis=1)
            if hi is not None:
                inside &= np.all(qn <= hi, axis=1)
        else:
            inside = np.ones(A.size, dtype=bool)
        kn = sigma_objective(Jn, failures, keep)
        steps[A] += 1
        for j, i in enumerate(A.tolist()):
            if not ok[j]:
                h[i] *= 0.5
                if h[i] < min_step:
                    end_branch(i, "singularity")
                continue
            if not inside[j]:
                end_branch(i, "joint_limit")
                continue
            # closure: does the step pass the start?
            if phase[i] == 0 and length[i] >= 3 * step:
                a, b = wrap_angle(q[i] - q0[i]), wrap_angle(qn[j] - q0[i])
                seg = b - a
                s = np.clip(-np.dot(a, seg) / max(float(np.dot(seg, seg)), 1e-300), 0.0, 1.0)
                if np.linalg.norm(a + s * seg) <= 0.25 * h[i] and np.dot(tn[j], t0[i]) > 0:
                    length[i] += float(np.linalg.norm(qn[j] - q[i]) * s)
                    closed[i] = True
                    phase[i] = 2
                    continue
            length[i] += float(np.linalg.norm(qn[j] - q[i]))
            q[i], t[i] = qn[j], tn[j]
            max_err[i] = max(max_err[i], float(pr.error[j]))
            (fwd_q if phase[i] == 0 else bwd_q)[i].append(qn[j].copy())
            (fwd_k if phase[i] == 0 else bwd_k)[i].append(float(kn[j]))
            h[i] = min(step, 1.5 * h[i])
            if threshold is not None and kn[j] >= threshold:
                end_branch(i, "threshold")

    traces = []
    best_q = np.empty((M, n))
    best_k = np.empty(M)
    paths = []
    for i in range(M):
        Qs = np.array(bwd_q[i][::-1] + fwd_q[i]).reshape(-1, n)
        Ks = np.array(bwd_k[i][::-1] + fwd_k[i])
        j = int(np.argmax(Ks))
        best_q[i], best_k[i] = Qs[j], Ks[j]
        paths.append((Qs, Ks))
    if refine:
        res = maximize_on_manifold(
            task, best_q, X, failures=failures, only=only, initial_radius=0.5 * step
        )
        better = res.K > best_k
        best_q[better] = res.configurations[better]
        best_k[better] = res.K[better]
    for i in range(M):
        Qs, Ks = paths[i]
        traces.append(
            ManifoldTrace(
                task_point=X[i].copy(),
                configurations=Qs,
                K=Ks,
                K_max=float(best_k[i]),
                q_max=best_q[i].copy(),
                length=float(length[i]),
                closed=bool(closed[i]),
                end_reasons=() if closed[i] else tuple(reasons[i]),
                max_position_error=float(max_err[i]),
            )
        )
    return traces


# --------------------------------------------------------------------------------------------
# Local maximisation in the null space (B.2)


@dataclass(frozen=True)
class MaximizeResult:
    """Local maxima of ``K`` on self-motion manifolds, one per start configuration.

    Attributes:
        configurations: Final configurations ``(N, n)`` [rad], on their task points.
        K: ``K`` (restricted to the chosen failure sets) there, ``(N,)``.
        sigma_after_failure: ``sigma_m`` of every failure set there, ``(N, C)``.
        position_error: Task-position error ``(N,)`` [m].
        iterations: Iterations performed.
    """

    configurations: FloatArray
    K: FloatArray
    sigma_after_failure: FloatArray
    position_error: FloatArray
    iterations: int


def _lp_candidates(c: FloatArray, G: FloatArray, h: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Best step of the linearised max-min problem, ``max_{|u|_inf <= h} min_f c_f + G_f u``.

    Args:
        c: ``(N, L)`` values; G: ``(N, L, r)`` null-space gradients (``r`` in 1, 2); h: ``(N,)``.

    Returns:
        ``(N, r)`` step in null-space coordinates and ``(N,)`` model value there.
    """
    N, L, r = G.shape
    hh = h[:, None]
    cands = [np.zeros((N, 1, r))]
    pairs = list(itertools.combinations(range(L), 2))
    if r == 1:
        cands.append(np.stack([-hh, hh], axis=1))
        if pairs:
            f, g = np.array(pairs).T
            dg = G[:, f, 0] - G[:, g, 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                u = (c[:, g] - c[:, f]) / dg
            u = np.where(np.isfinite(u) & (np.abs(u) <= hh), u, 0.0)
            cands.append(u[..., None])
    else:
        s = np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=np.float64)
        cands.append(s[None] * h[:, None, None])
        if pairs:
            f, g = np.array(pairs).T
            a = G[:, f, :] - G[:, g, :]  # (N, P, 2): a . u = b
            b = c[:, g] - c[:, f]
            for ax in (0, 1):
                other = 1 - ax
                for sign in (-1.0, 1.0):
                    fixed = sign * hh
                    with np.errstate(divide="ignore", invalid="ignore"):
                        val = (b - a[..., ax] * fixed) / a[..., other]
                    good = np.isfinite(val) & (np.abs(val) <= hh)
                    u = np.empty((N, len(pairs), 2))
                    u[..., ax] = fixed
                    u[..., other] = np.where(good, val, 0.0)
                    u[~good] = 0.0
                    cands.append(u)
        triples = list(itertools.combinations(range(L), 3))
        if triples:
            f, g, e = np.array(triples).T
            A = np.stack([G[:, f, :] - G[:, g, :], G[:, f, :] - G[:, e, :]], axis=-2)
            b = np.stack([c[:, g] - c[:, f], c[:, e] - c[:, f]], axis=-1)
            det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
            safe = np.abs(det) > 1e-300
            dets = np.where(safe, det, 1.0)
            u0 = (b[..., 0] * A[..., 1, 1] - b[..., 1] * A[..., 0, 1]) / dets
            u1 = (A[..., 0, 0] * b[..., 1] - A[..., 1, 0] * b[..., 0]) / dets
            u = np.stack([u0, u1], axis=-1)
            good = safe & np.all(np.abs(u) <= hh[..., None], axis=-1)
            u[~good] = 0.0
            cands.append(u)
    U = np.concatenate(cands, axis=1)  # (N, P, r)
    model = c[:, None, :] + np.einsum("nlr,npr->npl", G, U)
    # Ties (a flat model in some direction) go to the shortest step: without this the box
    # corners win and the iterate drifts sideways along plateaus of K.
    gscale = np.abs(G).max(axis=(1, 2))[:, None] + 1e-300
    score = model.min(axis=-1) - 1e-6 * gscale * (U * U).sum(-1) / hh
    best = np.argmax(score, axis=1)
    rows = np.arange(N)
    return np.asarray(U[rows, best], dtype=np.float64), model.min(axis=-1)[rows, best]


def maximize_on_manifold(
    task: TaskKinematics,
    Q0: ArrayLike,
    targets: ArrayLike | None = None,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    initial_radius: float = 0.2,
    max_radius: float = 0.5,
    min_radius: float = 1e-8,
    max_iterations: int = 200,
    active: int = 6,
    fd_step: float = 1e-6,
    tolerance: float = 1e-11,
    threshold: ArrayLike | None = None,
) -> MaximizeResult:
    """Maximise ``K`` locally on the self-motion manifold of each start (B.2, eq 130), batched.

        Eq 130 moves along the null-space projection of ``grad K``; because ``K`` is the minimum over
        failure sets it is not differentiable where two sets tie (B.2 step 6). Here every step uses
        the null-space projections of the gradients of the ``active`` smallest ``sigma_f`` and
        solves the linearised problem ``max_u min_f sigma_f + (grad sigma_f)^T N u`` exactly over a
        trust region ``|u|_inf <= h`` (``N``: orthonormal null basis, ``u`` of dimension 1 or 2), so
        ties are followed along their ridge instead of stalling (ties between equally good steps go
    to the shortest). The trial point is driven back onto
        the task point (:func:`project_to_task`); it is accepted if ``K`` increases (then ``h`` may
        double), otherwise ``h`` is halved. An entry stops when ``h < min_radius`` or when even the
    linear model promises no increase. Gradients are central
        differences of the batched ``sigma`` along the null directions.

        Args:
            task: Task kinematics with a null space of dimension 1 or 2.
            Q0: Start configurations ``(N, n)`` [rad].
            targets: Task points ``(N, m)`` [m]; default: the positions of ``Q0``.
            failures: Number ``k`` of simultaneously locked joints.
            only: Restrict ``K`` to these failure sets (1-based), see :func:`kept_failure_sets`.
            initial_radius: Initial trust radius ``h`` [rad].
            max_radius: Largest trust radius [rad].
            min_radius: Stop radius [rad].
            max_iterations: Iteration limit.
            active: Number of smallest ``sigma_f`` linearised per step.
            fd_step: Central-difference step [rad].
            tolerance: Task-position error of the results [m].
            threshold: Stop an entry once its ``K`` reaches this value (scalar or ``(N,)``;
                footnote 5 of the reference).

        Returns:
            A :class:`MaximizeResult`.

        Raises:
            InvalidArgumentError: If the null space is not of dimension 1 or 2.
    """
    task = as_task_kinematics(task)
    n, m = task.dof, task.task_dim
    r = n - m
    if r not in (1, 2):
        raise InvalidArgumentError(
            f"null-space maximisation supports null spaces of dimension 1 or 2; got {r}", r
        )
    Q = np.array(Q0, dtype=np.float64, ndmin=2)
    N = len(Q)
    X = (
        task.position(Q)
        if targets is None
        else np.broadcast_to(np.asarray(targets, dtype=np.float64), (N, m)).copy()
    )
    keep = kept_failure_sets(n, failures, only)
    pr = project_to_task(task, Q, X, tolerance=tolerance)
    Q = pr.configurations
    J = task.jacobian(Q)
    S = sigma_after_failure(J, failures)
    K = S[:, keep].min(axis=1)
    h = np.full(N, float(initial_radius))
    thr = None if threshold is None else np.broadcast_to(np.asarray(threshold, float), (N,))
    L = min(active, len(keep))
    it = 0
    for it in range(1, max_iterations + 1):  # noqa: B007
        if thr is not None:
            h[K >= thr] = 0.0
        A = np.flatnonzero(h >= min_radius)
        if A.size == 0:
            break
        Na = _null_basis(J[A])  # (a, r, n)
        Sa = S[A][:, keep]
        order = np.argsort(Sa, axis=1)[:, :L]
        c = np.take_along_axis(Sa, order, axis=1)
        G = np.empty((A.size, L, r))
        for j in range(r):
            d = fd_step * Na[:, j, :]
            sp = sigma_after_failure(task.jacobian(Q[A] + d), failures)[:, keep]
            sm = sigma_after_failure(task.jacobian(Q[A] - d), failures)[:, keep]
            G[:, :, j] = np.take_along_axis((sp - sm) / (2 * fd_step), order, axis=1)
        u, predicted = _lp_candidates(c, G, h[A])
        stalled = predicted <= K[A] + 1e-15 * (1.0 + np.abs(K[A]))
        if np.any(stalled):  # no ascent direction even in the linear model: a (kinked) maximum
            h[A[stalled]] = 0.0
            keep_a = ~stalled
            A, Na, u = A[keep_a], Na[keep_a], u[keep_a]
            if A.size == 0:
                break
        step_q = np.einsum("ar,arn->an", u, Na)
        trial = project_to_task(task, Q[A] + step_q, X[A], tolerance=tolerance, max_iterations=10)
        Jt = task.jacobian(trial.configurations)
        St = sigma_after_failure(Jt, failures)
        Kt = St[:, keep].min(axis=1)
        acc = trial.converged & (Kt > K[A])
        ia = A[acc]
        Q[ia] = trial.configurations[acc]
        J[ia], S[ia], K[ia] = Jt[acc], St[acc], Kt[acc]
        at_edge = np.max(np.abs(u), axis=1) >= 0.99 * h[A]
        grow = acc & at_edge
        h[A[grow]] = np.minimum(2 * h[A[grow]], max_radius)
        h[A[~acc]] *= 0.5
    err = np.linalg.norm(X - task.position(Q), axis=1)
    return MaximizeResult(Q, K, S, err, it)


# --------------------------------------------------------------------------------------------
# All manifolds at many task points (Section 6.4.2)


def random_cloud(
    task: TaskKinematics,
    count: int,
    *,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    seed: int | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Uniform random configurations and their task positions.

    Args:
        task: Task kinematics.
        count: Number of configurations.
        lower: Lower joint bounds ``(n,)`` [rad] (default ``-pi``).
        upper: Upper joint bounds ``(n,)`` [rad] (default ``pi``).
        seed: Random seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).

    Returns:
        ``(Q, X)``: configurations ``(count, n)`` [rad] and positions ``(count, m)`` [m].

    Raises:
        InvalidArgumentError: If ``count < 1``.
    """
    task = as_task_kinematics(task)
    if count < 1:
        raise InvalidArgumentError(f"count must be >= 1; got {count}", count)
    rng = make_rng(seed)
    lo = np.full(task.dof, -np.pi) if lower is None else np.asarray(lower, dtype=np.float64)
    hi = np.full(task.dof, np.pi) if upper is None else np.asarray(upper, dtype=np.float64)
    Q = lo + (hi - lo) * rng.random((count, task.dof))
    return Q, task.position(Q)


@dataclass(frozen=True)
class ManifoldSet:
    """Every manifold found at one task point.

    Attributes:
        task_point: ``(m,)`` [m].
        traces: The distinct manifolds, duplicates merged.
        K_max: Largest ``K`` over all of them (``-inf`` if no start reached the point).
        q_max: A configuration attaining it ``(n,)`` [rad] (NaN if none).
        reached_threshold: Whether the early-stop threshold was reached.
        seed: The seed of the random cloud.
    """

    task_point: FloatArray
    traces: tuple[ManifoldTrace, ...]
    K_max: float
    q_max: FloatArray
    reached_threshold: bool
    seed: int | None


def _on_trace(q: FloatArray, trace: ManifoldTrace, radius: float) -> bool:
    d = np.linalg.norm(wrap_angle(trace.configurations - q), axis=1)
    return bool(d.size and d.min() <= radius)


def find_all_manifolds(
    task: TaskKinematics,
    targets: ArrayLike,
    *,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    starts: int = 5,
    cloud: tuple[ArrayLike, ArrayLike] | None = None,
    cloud_size: int = 20000,
    step: float = 0.03,
    threshold: float | None = None,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[ManifoldSet]:
    """Find and trace every 1-D manifold at each task point, lockstep over the points.

    For each point the ``starts`` cloud configurations whose positions are nearest are driven
    exactly onto it (:func:`project_to_task`). Each round traces, for every point at once, its
    first start that does not lie on a manifold already traced there (within ``2 step``), so
    the number of rounds is about the largest number of manifolds of a point; points whose
    ``K`` reached ``threshold`` stop.

    Args:
        task: Task kinematics with a 1-D null space.
        targets: Task points ``(P, m)`` [m].
        failures: Number ``k`` of simultaneously locked joints.
        only: Restrict ``K`` to these failure sets (1-based).
        starts: Cloud configurations tried per point (the reference used 5).
        cloud: Precomputed ``(Q, X)`` cloud (see :func:`random_cloud`); default: a new one.
        cloud_size: Size of the new cloud.
        step: Tracing step [rad].
        threshold: Early-stop ``K`` (footnote 5).
        lower: Lower joint limits ``(n,)`` [rad] for tracing (``None``: none).
        upper: Upper joint limits ``(n,)`` [rad].
        seed: Seed of the new cloud.
        progress: Called with the number of manifolds traced in each round.

    Returns:
        One :class:`ManifoldSet` per task point.

    Raises:
        InvalidArgumentError: On bad shapes or counts.
    """
    task = as_task_kinematics(task)
    n, m = task.dof, task.task_dim
    P = np.array(targets, dtype=np.float64, ndmin=2)
    if P.shape[1] != m:
        raise InvalidArgumentError(f"targets must have shape (P, {m}); got {P.shape}", P.shape)
    if starts < 1:
        raise InvalidArgumentError(f"starts must be >= 1; got {starts}", starts)
    if cloud is None:
        CQ, CX = random_cloud(task, cloud_size, seed=seed)
    else:
        CQ, CX = (np.asarray(a, dtype=np.float64) for a in cloud)
    starts = min(starts, len(CQ))
    d2 = ((P[:, None, :] - CX[None, :, :]) ** 2).sum(-1)  # (P, C)
    near = np.argpartition(d2, starts - 1, axis=1)[:, :starts]
    order = np.take_along_axis(d2, near, axis=1).argsort(axis=1)
    near = np.take_along_axis(near, order, axis=1)
    start_q = CQ[near]  # (P, s, n)
    pr = project_to_task(
        task,
        start_q.reshape(-1, n),
        np.repeat(P, starts, axis=0),
        tolerance=1e-12,
        max_iterations=100,
    )
    start_q = pr.configurations.reshape(len(P), starts, n)
    reached = pr.converged.reshape(len(P), starts)
    found: list[list[ManifoldTrace]] = [[] for _ in range(len(P))]
    done = np.zeros(len(P), dtype=bool)
    pending = reached.copy()  # starts not yet traced nor lying on a traced manifold
    while True:
        todo, which = [], []
        for p in range(len(P)):
            if done[p]:
                continue
            for j in np.flatnonzero(pending[p]).tolist():
                if any(_on_trace(start_q[p, j], tr, 2 * step) for tr in found[p]):
                    pending[p, j] = False
                    continue
                todo.append(p)
                which.append(j)
                pending[p, j] = False
                break
        if not todo:
            break
        traces = trace_manifolds(
            task,
            start_q[todo, which],
            P[todo],
            failures=failures,
            only=only,
            step=step,
            lower=lower,
            upper=upper,
            threshold=threshold,
        )
        for p, tr in zip(todo, traces, strict=True):
            found[p].append(tr)
            if threshold is not None and tr.K_max >= threshold:
                done[p] = True
        if progress is not None:
            progress(len(todo))
    out = []
    for p in range(len(P)):
        trs = tuple(found[p])
        if trs:
            best = max(trs, key=lambda tr: tr.K_max)
            kmax, qmax = best.K_max, best.q_max.copy()
        else:
            kmax, qmax = -np.inf, np.full(n, np.nan)
        out.append(
            ManifoldSet(
                task_point=P[p].copy(),
                traces=trs,
                K_max=float(kmax),
                q_max=qmax,
                reached_threshold=bool(threshold is not None and kmax >= threshold),
                seed=seed,
            )
        )
    return out
