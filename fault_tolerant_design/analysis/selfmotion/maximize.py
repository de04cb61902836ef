"""Local maximisation of K on self-motion manifolds (Appendix B.2, eq 130), batched.

:func:`maximize_on_manifold` climbs ``K`` inside the null space of the task Jacobian for null
spaces of dimension 1 or 2, many configurations at once, holding each task point with
:func:`~fault_tolerant_design.analysis.selfmotion.ik.project`. ``K`` is any
:class:`~fault_tolerant_design.analysis.selfmotion.objective.FailureSetMeasure` (default: the failure sets of
``failures`` / ``only``; another local measure with ``measure``, docs/core.md). Null-space
gradients are the objective's closed-form ``null_derivative`` where it offers one (relative
manipulability on engine tasks), central differences of its per-set values otherwise (``K``,
user callables: the step is accepted only if the value increases, so a measure without a
gradient still climbs, or stays at its traced best sample).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.selfmotion.ik import project
from fault_tolerant_design.analysis.selfmotion.objective import FailureSetMeasure, resolve_objective
from fault_tolerant_design.analysis.selfmotion.task import TaskKinematics, task_limits
from fault_tolerant_design.analysis.selfmotion.tracer import task_points
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import integer

__all__ = ["MaximizeResult", "maximize_on_manifold", "null_basis"]


def null_basis(J: FloatArray) -> FloatArray:
    """Orthonormal null-space rows ``(N, n - m, n)`` of full-row-rank ``J`` ``(N, m, n)``."""
    m = J.shape[-2]
    _, _, vt = np.linalg.svd(J, full_matrices=True)
    return np.asarray(vt[:, m:, :], dtype=np.float64)


@dataclass(frozen=True)
class MaximizeResult:
    """Local maxima of ``K`` on self-motion manifolds, one per start configuration.

    Attributes:
        configurations: Final configurations ``(N, n)`` [rad], on their task points.
        K: ``K`` (restricted to the chosen failure sets) there, ``(N,)``.
        sigma_after_failure: ``sigma_m`` of every failure set there, ``(N, C)``.
        position_error: Task error norm ``(N,)`` [m].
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


def _null_gradients(
    task: TaskKinematics,
    obj: FailureSetMeasure,
    Q: FloatArray,
    J: FloatArray,
    Na: FloatArray,
    keep: NDArray[np.intp],
    order: NDArray[np.intp],
    fd_step: float,
) -> FloatArray:
    """Null-space gradients ``(a, L, r)`` of the ``order``-selected kept sets: the objective's
    closed-form ``null_derivative`` where it has one, central differences otherwise."""
    deriv = getattr(obj, "null_derivative", None)
    D = None if deriv is None else deriv(Q, J, Na)
    if D is not None:
        return np.take_along_axis(np.asarray(D)[:, keep, :], order[..., None], axis=1)
    r = Na.shape[1]
    G = np.empty((len(Q), order.shape[1], r))
    for j in range(r):
        d = fd_step * Na[:, j, :]
        Qp, Qm = Q + d, Q - d
        sp = obj.sigma(Qp, task.jacobian(Qp))[:, keep]
        sm = obj.sigma(Qm, task.jacobian(Qm))[:, keep]
        G[:, :, j] = np.take_along_axis((sp - sm) / (2 * fd_step), order, axis=1)
    return G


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
    objective: FailureSetMeasure | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
) -> MaximizeResult:
    """Maximise ``K`` locally on the self-motion manifold of each start (B.2, eq 130), batched.

    Eq 130 moves along the null-space projection of ``grad K``; because ``K`` is the minimum over
    failure sets it is not differentiable where two sets tie (B.2 step 6). Here every step uses
    the null-space projections of the gradients of the ``active`` smallest ``sigma_f`` and
    solves the linearised problem ``max_u min_f sigma_f + (grad sigma_f)^T N u`` exactly over a
    trust region ``|u|_inf <= h`` (``N``: orthonormal null basis, ``u`` of dimension 1 or 2), so
    ties are followed along their ridge instead of stalling (ties between equally good steps go
    to the shortest). The trial point is driven back onto the task point
    (:func:`~fault_tolerant_design.analysis.selfmotion.ik.project`); it is accepted if ``K`` increases (then
    ``h`` may double), otherwise ``h`` is halved. An entry stops when ``h < min_radius`` or when
    even the linear model promises no increase. Gradients are central differences of the batched
    ``sigma`` along the null directions. Joint limits (the task's box,
    :func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`): the start is clamped into the box
    and a trial point outside it is rejected (``h`` halved), so the maximum is the one within the
    limits.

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
        objective: The K function (default: :func:`failure_objective` of ``failures``,
            ``only`` and ``measure``).
        measure: The local measure of the default objective: ``"k"``,
            ``"relative-manipulability"`` or a callable ``(B, m, n) -> (B,)``.

    Returns:
        A :class:`MaximizeResult`.

    Raises:
        InvalidArgumentError: If the null space is not of dimension 1 or 2, ``measure``
            is unknown, or both ``objective`` and a ``measure`` other than ``"k"`` are
            given.
    """
    max_iterations = integer(max_iterations, "max_iterations", minimum=0)
    n, m = task.dof, task.task_dim
    r = n - m
    if r not in (1, 2):
        raise InvalidArgumentError(
            f"null-space maximisation supports null spaces of dimension 1 or 2; got {r}", r
        )
    obj = resolve_objective(task, objective, measure, failures, only)
    c = _Climb.start(
        task, obj, Q0, targets, tolerance=tolerance, initial_radius=initial_radius,
        active=active, fd_step=fd_step, max_radius=max_radius,
    )  # fmt: skip
    it = c.run(max_iterations, min_radius, threshold)
    err = np.linalg.norm(task.residual(c.Q, c.X)[0], axis=1)
    return MaximizeResult(c.Q, c.K, c.S, err, it)


@dataclass
class _Climb:
    """State of the batched trust-region ascent of :func:`maximize_on_manifold` (updated in place).

    Attributes:
        task: The task kinematics.
        obj: The K function.
        keep: Columns of ``obj.sigma`` that make up ``K``.
        box: Joint-limit box ``(lower, upper)`` [rad] or ``None``.
        X: Task points ``(N, point_dim)``.
        Q: Current configurations ``(N, n)`` [rad].
        J: Their task Jacobians ``(N, m, n)``.
        S: Their per-failure-set values ``(N, C)``.
        K: Their ``K`` ``(N,)``.
        h: Trust radii ``(N,)`` [rad] (``0``: stopped).
        active: Number of smallest ``sigma_f`` linearised per step.
        fd_step: Central-difference step [rad].
        tolerance: Task-position error of the trial points [m].
        max_radius: Largest trust radius [rad].
    """

    task: TaskKinematics
    obj: FailureSetMeasure
    keep: NDArray[np.intp]
    box: tuple[FloatArray, FloatArray] | None
    X: FloatArray
    Q: FloatArray
    J: FloatArray
    S: FloatArray
    K: FloatArray
    h: FloatArray
    active: int
    fd_step: float
    tolerance: float
    max_radius: float

    @classmethod
    def start(
        cls,
        task: TaskKinematics,
        obj: FailureSetMeasure,
        Q0: ArrayLike,
        targets: ArrayLike | None,
        *,
        tolerance: float,
        initial_radius: float,
        active: int,
        fd_step: float,
        max_radius: float,
    ) -> _Climb:
        """The starts projected onto their task points (clamped into the joint limits)."""
        Q = np.array(Q0, dtype=np.float64, ndmin=2)
        N = len(Q)
        X = task_points(task, Q, targets)
        keep = obj.keep
        box = task_limits(task)
        pr = project(task, Q, X, tolerance=tolerance, limits=box)
        Q = pr.configurations
        J = pr.jacobian
        S = obj.sigma(Q, J)
        return cls(
            task, obj, keep, box, X, Q, J, S, K=S[:, keep].min(axis=1),
            h=np.full(N, float(initial_radius)), active=min(active, len(keep)), fd_step=fd_step,
            tolerance=tolerance, max_radius=max_radius,
        )  # fmt: skip

    def run(self, max_iterations: int, min_radius: float, threshold: ArrayLike | None) -> int:
        """Step every entry until its radius falls below ``min_radius``, its ``K`` reaches
        ``threshold`` (scalar or ``(N,)``) or ``max_iterations`` pass; returns the iterations."""
        N = len(self.Q)
        thr = None if threshold is None else np.broadcast_to(np.asarray(threshold, float), (N,))
        it = 0
        for it in range(1, max_iterations + 1):  # noqa: B007
            if thr is not None:
                self.h[self.K >= thr] = 0.0
            A = np.flatnonzero(self.h >= min_radius)
            if A.size == 0 or not self.step(A):
                break
        return it

    def step(self, A: NDArray[np.intp]) -> bool:
        """One trust-region step of the entries ``A``; ``False`` if none of them can move."""
        task, obj, keep, h, K = self.task, self.obj, self.keep, self.h, self.K
        Na = null_basis(self.J[A])  # (a, r, n)
        Sa = self.S[A][:, keep]
        order = np.argsort(Sa, axis=1)[:, : self.active]
        c = np.take_along_axis(Sa, order, axis=1)
        G = _null_gradients(task, obj, self.Q[A], self.J[A], Na, keep, order, self.fd_step)
        u, predicted = _lp_candidates(c, G, h[A])
        stalled = predicted <= K[A] + 1e-15 * (1.0 + np.abs(K[A]))
        if np.any(stalled):  # no ascent direction even in the linear model: a (kinked) maximum
            h[A[stalled]] = 0.0
            keep_a = ~stalled
            A, Na, u = A[keep_a], Na[keep_a], u[keep_a]
            if A.size == 0:
                return False
        step_q = np.einsum("ar,arn->an", u, Na)
        trial = project(
            task, self.Q[A] + step_q, self.X[A], tolerance=self.tolerance, max_iterations=10
        )
        Jt = trial.jacobian
        St = obj.sigma(trial.configurations, Jt)
        Kt = St[:, keep].min(axis=1)
        acc = trial.converged & (Kt > K[A])
        if self.box is not None:
            Qt = trial.configurations
            acc &= np.all((Qt >= self.box[0]) & (Qt <= self.box[1]), axis=1)
        ia = A[acc]
        self.Q[ia] = trial.configurations[acc]
        self.J[ia], self.S[ia], K[ia] = Jt[acc], St[acc], Kt[acc]
        at_edge = np.max(np.abs(u), axis=1) >= 0.99 * h[A]
        grow = acc & at_edge
        h[A[grow]] = np.minimum(2 * h[A[grow]], self.max_radius)
        h[A[~acc]] *= 0.5
        return True
