"""Maximise an objective on the self-motion manifold by projected gradient ascent (Section 7.4.2).

:func:`ascend_in_nullspace` moves along the null space of the task Jacobian towards a larger
``K``, isotropy ``I`` or ``K + I`` (eqs 115/130, Appendix B.2), each step pulled back onto the
task point by :func:`~fault_tolerant_design.analysis.selfmotion.ik.project`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.analysis.selfmotion.ik import kinematics_angles, project
from fault_tolerant_design.analysis.selfmotion.task import EngineTask, task_limits
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.nullspace import project_gradient
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_float, integer

__all__ = ["AscentResult", "ValueAndGradient", "ascend_in_nullspace"]


#: A function of joint angles to maximise, with its gradient:
#: ``f(Q (N, n)) -> (values (N,), gradients (N, n))``.
ValueAndGradient = Callable[[FloatArray], tuple[FloatArray, FloatArray]]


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

    q: FloatArray
    value: FloatArray
    initial_value: FloatArray
    best_q: FloatArray
    best_value: FloatArray
    iterations: int


def _by_name(kin: Kinematics, name: str, failures: int, tie_tolerance: float) -> ValueAndGradient:
    def fK(Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        r = kin.fault_tolerance_details(Q, failures, tie_tolerance=tie_tolerance)
        return r.K, r.gradient

    def fI(Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        I, gI = kin.isotropy_and_gradient(Q)
        return np.atleast_1d(I), np.atleast_2d(gI)

    def fKI(Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        a, ga = fK(Q)
        b, gb = fI(Q)
        return a + b, ga + gb

    table: dict[str, ValueAndGradient] = {"K": fK, "I": fI, "K+I": fKI}
    if name not in table:
        raise InvalidArgumentError(
            f"unknown objective {name!r}; valid: {', '.join(table)} or a callable", name
        )
    return table[name]


def ascend_in_nullspace(
    kin: Kinematics,
    Q0: ArrayLike,
    objective: Literal["K", "I", "K+I"] | ValueAndGradient = "K",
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
    null-space projector ``P`` of the task Jacobian, then pulls the task point back to the
    start by a few :func:`project` corrections (gain 1, no damping). A step is kept only if the
    objective improves and the corrected point is within the robot's joint limits (the
    corrections clamp, see :func:`project`); otherwise ``alpha`` is halved for that row. For ``"K"`` ties between
    failure sets within ``tie_tolerance * ||J||`` use the min-norm subgradient (the steepest
    ascent direction of the minimum), which replaces Appendix B.2's ``alpha = K' - K`` step rule.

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
    finite_float(step, "step", minimum=0.0, open_minimum=True)
    max_iterations = integer(max_iterations, "max_iterations", minimum=0)
    f = objective if callable(objective) else _by_name(kin, objective, failures, tie_tolerance)
    task = EngineTask(kin)
    Q = kinematics_angles(kin, Q0)
    val, grad = f(Q)
    st = _Ascent(Q, val, grad, val.copy(), Q.copy(), val.copy(), np.full(len(Q), float(step)))
    target, box = task.point(Q), task_limits(task)
    it = 0
    for it in range(1, max_iterations + 1):  # noqa: B007
        if not _ascent_step(task, f, st, target, box, step, correction_iterations, tolerance):
            break
    return AscentResult(
        q=st.Q,
        value=st.val,
        initial_value=st.val0,
        best_q=st.best_q,
        best_value=st.best_v,
        iterations=it,
    )


@dataclass
class _Ascent:
    """Mutable state of :func:`ascend_in_nullspace` (arrays over the ``N`` rows)."""

    Q: FloatArray
    val: FloatArray
    grad: FloatArray
    val0: FloatArray
    best_q: FloatArray
    best_v: FloatArray
    alpha: FloatArray


def _ascent_step(
    task: EngineTask,
    f: ValueAndGradient,
    st: _Ascent,
    target: FloatArray,
    box: tuple[FloatArray, FloatArray] | None,
    step: float,
    correction_iterations: int,
    tolerance: float,
) -> bool:
    """One projected-gradient step of every live row, corrected back onto ``target``; a row
    keeps it if the objective improves, else halves its ``alpha``. ``False`` when no row moves."""
    live = np.flatnonzero(st.alpha > 1e-6 * step)
    if live.size == 0:
        return False
    d = project_gradient(task.jacobian(st.Q[live]), st.grad[live])
    nrm = np.linalg.norm(d, axis=1)
    moving = nrm > 1e-14
    st.alpha[live[~moving]] = 0.0
    live, d, nrm = live[moving], d[moving], nrm[moving]
    if live.size == 0:
        return False
    trial = st.Q[live] + (st.alpha[live] / nrm)[:, None] * d
    res = project(
        task,
        trial,
        target[live],
        damping=0.0,
        max_iterations=correction_iterations,
        tolerance=tolerance,
        max_step=None,
        limits=box,
    )
    v_new, g_new = f(res.configurations)
    ok = (v_new > st.val[live]) & res.converged
    acc = live[ok]
    st.Q[acc], st.val[acc], st.grad[acc] = res.configurations[ok], v_new[ok], g_new[ok]
    st.alpha[live[~ok]] *= 0.5
    better = st.val > st.best_v
    st.best_q[better], st.best_v[better] = st.Q[better], st.val[better]
    return True
