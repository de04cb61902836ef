"""The function the manifold stack maximises: ``K = min over kept failure sets of sigma_m``.

A :class:`FailureSetMeasure` maps configurations and their task Jacobians to the ``sigma_m`` of every
failure set (``(N, C)``, the order of :func:`~fault_tolerant_design.core.measures.failure_sets`)
and names the sets that count (``keep``); ``K`` is their minimum (eq 5, for ``k`` locked joints).
It is the pluggable K of the tracer and the null-space maximiser: :func:`failure_objective`
picks the engine's compiled route for an :class:`~fault_tolerant_design.analysis.selfmotion.task.EngineTask`
and :func:`~fault_tolerant_design.core.measures.sigma_after_failure` on the Jacobian otherwise;
any object with the same two members plugs in.

Other local measures (Chapter 2's remark, :mod:`~fault_tolerant_design.core.local_measures`) plug in the
same way through ``failure_objective(..., measure=...)``, which returns a
:class:`MeasureObjective`: relative manipulability has one value per failure set
(``prod sigma(^F J) / prod sigma(J)``, minimum over the sets), a user callable one value per
configuration (``C = 1``). An objective may also offer ``null_derivative(Q, J, N)``: the
derivatives ``(N, C, r)`` of every set's value along the null directions ``N`` ``(N, r, n)``
(``None`` where it has none); the null-space maximiser uses it instead of finite differences.
Relative manipulability with one failure has it in closed form on engine tasks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.selfmotion.task import EngineTask, TaskKinematics
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import (
    LocalMeasure,
    MeasureFunction,
    check_measure,
    local_measure,
    relative_manipulability_after_failure,
)
from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "FailureObjective",
    "FailureSetMeasure",
    "MeasureObjective",
    "design_value",
    "failure_objective",
    "kept_failure_sets",
    "measure_name",
    "objective_value",
    "resolve_objective",
]


@runtime_checkable
class FailureSetMeasure(Protocol):
    """A local measure per failure set: per-set values and the sets that count.

    The value maximised over the manifolds is the minimum over the kept sets (``K`` for
    ``sigma_m``, eq 5; relative manipulability or a user measure likewise).
    """

    @property
    def keep(self) -> NDArray[np.intp]:
        """Indices ``(C',)`` of the sets whose minimum is ``K``."""
        ...

    def sigma(self, Q: FloatArray, J: FloatArray) -> FloatArray:
        """``sigma_m`` of every set ``(N, C)`` at configurations ``(N, n)`` with Jacobians ``J``."""
        ...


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


@dataclass(frozen=True)
class FailureObjective:
    """``K_k`` restricted to some failure sets, from the engine or from the Jacobian.

    Attributes:
        failures: ``k``, the number of simultaneously locked joints.
        keep: Indices of the kept failure sets ``(C',)``.
        kinematics: The engine kinematics used for ``sigma`` (``None``: the measures module on
            the task Jacobian).
    """

    failures: int
    keep: NDArray[np.intp]
    kinematics: Kinematics | None = None

    def sigma(self, Q: FloatArray, J: FloatArray) -> FloatArray:
        """``sigma_m`` after every failure set ``(N, C)``."""
        if self.kinematics is not None:
            return np.asarray(self.kinematics.sigma_after_failure(Q, self.failures))
        return np.asarray(sigma_after_failure(J, self.failures), dtype=np.float64)

    def __call__(self, Q: FloatArray, J: FloatArray) -> FloatArray:
        """``K`` ``(N,)``: the minimum over the kept sets."""
        return np.asarray(self.sigma(Q, J)[:, self.keep].min(axis=1), dtype=np.float64)


@dataclass(frozen=True)
class MeasureObjective:
    """A local measure other than ``K`` as a :class:`FailureSetMeasure` (docs/core.md).

    Attributes:
        measure: ``"relative-manipulability"`` or a callable ``(B, m, n) -> (B,)``.
        failures: ``k``, the number of simultaneously locked joints (named measures).
        keep: Indices of the kept failure sets ``(C',)`` (``[0]`` for a callable).
        kinematics: Engine kinematics for the closed-form null-space derivative of relative
            manipulability (``None``: finite differences in the maximiser).
    """

    measure: LocalMeasure | MeasureFunction
    failures: int
    keep: NDArray[np.intp]
    kinematics: Kinematics | None = None

    def sigma(self, Q: FloatArray, J: FloatArray) -> FloatArray:
        """The measure after every failure set ``(N, C)`` (``(N, 1)`` for a callable)."""
        del Q
        if self.measure == "relative-manipulability":
            return relative_manipulability_after_failure(J, self.failures)
        return local_measure(J, self.measure)[:, None]

    def __call__(self, Q: FloatArray, J: FloatArray) -> FloatArray:
        """The measure ``(N,)``: the minimum over the kept sets."""
        return objective_value(self, Q, J)

    def null_derivative(self, Q: FloatArray, J: FloatArray, N: FloatArray) -> FloatArray | None:
        """Derivatives ``(N, C, r)`` of every set's value along null directions ``N`` ``(N, r, n)``.

        Relative manipulability, one failure: with ``r_f^2 = 1 - j_f^T G^{-1} j_f``
        (``G = J J^T``), ``Y = G^{-1} J`` and ``P = I - J^T Y`` (the null-space projector),
        ``d r_f = -[Y^T dJ P]_{ff} / r_f``, ``dJ`` the directional derivative of ``J`` from the
        engine's closed-form ``dJ/dq`` (zero where ``r_f = 0``; the same formula as
        ``Kinematics.local_measure_and_gradient``, for every set at once).

        Returns:
            The derivatives, or ``None`` where no closed form applies (a callable, ``k != 1``,
            or no engine kinematics).
        """
        if self.measure != "relative-manipulability" or self.failures != 1:
            return None
        if self.kinematics is None:
            return None
        D = np.asarray(self.kinematics.jacobian_derivative(Q))  # (N, m, n, n): d J[a, c] / d q_i
        dJ = np.einsum("baci,bri->brac", D, N)  # (N, r, m, n)
        with np.errstate(all="ignore"):
            Y = np.linalg.solve(J @ np.swapaxes(J, 1, 2), J)  # (N, m, n)
        P = np.eye(J.shape[2])[None] - np.swapaxes(J, 1, 2) @ Y  # (N, n, n)
        r = relative_manipulability_after_failure(J, 1)  # (N, n)
        num = np.einsum("baf,brac,bcf->bfr", Y, dJ, P)
        ok = (r > 0) & np.all(np.isfinite(num), axis=2)
        out = np.where(ok[..., None], -num / np.where(ok, r, 1.0)[..., None], 0.0)
        return np.asarray(out, dtype=np.float64)


def measure_name(measure: LocalMeasure | MeasureFunction) -> str:
    """The name recorded in results: the measure's name, or ``callable:<qualified name>``.

    Raises:
        InvalidArgumentError: If ``measure`` is neither a named measure nor a callable.
    """
    fn = check_measure(measure)
    if isinstance(fn, str):
        return fn
    return "callable:" + str(getattr(fn, "__qualname__", type(fn).__name__))


def failure_objective(
    task: TaskKinematics,
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
    measure: LocalMeasure | MeasureFunction = "k",
) -> FailureObjective | MeasureObjective:
    """The objective of ``task``: :class:`FailureObjective` for ``K`` (engine route for engine
    tasks), :class:`MeasureObjective` for another local measure.

    Args:
        task: Task kinematics.
        failures: Number ``k`` of simultaneously locked joints.
        only: Failure sets to keep (1-based); not for a callable measure.
        measure: ``"k"`` (default), ``"relative-manipulability"`` or a callable
            ``(B, m, n) -> (B,)`` (:mod:`~fault_tolerant_design.core.local_measures`).

    Raises:
        InvalidArgumentError: If ``failures`` or ``only`` is out of range, ``measure`` is
            unknown (the message lists the valid names), or ``only`` is given with a callable.
    """
    fn = check_measure(measure)
    keep = kept_failure_sets(task.dof, failures, only)
    kin = task.kinematics if isinstance(task, EngineTask) else None
    if fn == "k":
        return FailureObjective(int(failures), keep, kin)
    if callable(fn):
        if only is not None:
            raise InvalidArgumentError(
                "failure sets (only) do not apply to a callable measure; it gives one value "
                "per configuration",
                only,
            )
        keep = np.zeros(1, dtype=np.intp)
    return MeasureObjective(fn, int(failures), keep, kin)


def resolve_objective(
    task: TaskKinematics,
    objective: FailureSetMeasure | None,
    measure: LocalMeasure | MeasureFunction = "k",
    failures: int = 1,
    only: Sequence[Sequence[int]] | None = None,
) -> FailureSetMeasure:
    """``objective`` if given, else :func:`failure_objective` of ``measure`` (the one rule the
    tracer, the maximiser and the search share for their ``objective`` / ``measure`` keywords).

    Raises:
        InvalidArgumentError: If ``measure`` is unknown (the message lists the valid names), or
            an ``objective`` is given together with a measure other than ``"k"``.
    """
    fn = check_measure(measure)
    if objective is None:
        return failure_objective(task, failures, only, fn)
    if fn != "k":
        raise InvalidArgumentError(
            f"give an objective or a measure, not both (measure {measure_name(fn)!r})", measure
        )
    return objective


def objective_value(objective: FailureSetMeasure, Q: FloatArray, J: FloatArray) -> FloatArray:
    """``K`` ``(N,)`` of any :class:`FailureSetMeasure`."""
    return np.asarray(objective.sigma(Q, J)[:, objective.keep].min(axis=1), dtype=np.float64)


def design_value(task: TaskKinematics, measure: LocalMeasure | MeasureFunction = "k") -> float:
    """The local measure of ``task`` at its robot's design configuration.

    Raises:
        InvalidArgumentError: If the robot has no design configuration (not an engine task, or
            ``design_q`` unknown), or the value there is not positive (no usable reference).
    """
    dq = None
    if isinstance(task, EngineTask):
        dq = task.kinematics.robot.design_q
    name = measure_name(measure)
    if dq is None:
        raise InvalidArgumentError(
            f"the robot has no design configuration to take the reference value of measure "
            f"{name!r} from; give the reference value k_max",
            measure,
        )
    q = np.asarray(dq, dtype=np.float64)[None]
    v = float(objective_value(failure_objective(task, measure=measure), q, task.jacobian(q))[0])
    if not (v > 0 and math.isfinite(v)):
        raise InvalidArgumentError(
            f"measure {name!r} is {v!r} at the design configuration: no positive reference "
            "value; give the reference value k_max",
            v,
        )
    return v
