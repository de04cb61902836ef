"""The K function the manifold stack maximises: ``K = min over kept failure sets of sigma_m``.

A :class:`KObjective` maps configurations and their task Jacobians to the ``sigma_m`` of every
failure set (``(N, C)``, the order of :func:`~fault_tolerant_design.core.measures.failure_sets`)
and names the sets that count (``keep``); ``K`` is their minimum (eq 5, for ``k`` locked joints).
It is the pluggable K of the tracer and the null-space maximiser: :func:`failure_objective`
picks the engine's compiled route for an :class:`~fault_tolerant_design.analysis.tasks.EngineTask`
and :func:`~fault_tolerant_design.core.measures.sigma_after_failure` on the Jacobian otherwise;
any object with the same two members plugs in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.tasks import EngineTask, TaskKinematics
from fault_tolerant_design.core.measures import failure_sets, sigma_after_failure
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "FailureObjective",
    "KObjective",
    "failure_objective",
    "kept_failure_sets",
    "objective_value",
]

FloatArray = NDArray[np.float64]


@runtime_checkable
class KObjective(Protocol):
    """A pluggable K: per-set values and the sets that count."""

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


def failure_objective(
    task: TaskKinematics, failures: int = 1, only: Sequence[Sequence[int]] | None = None
) -> FailureObjective:
    """The :class:`FailureObjective` of ``task`` (engine route for engine tasks).

    Raises:
        InvalidArgumentError: If ``failures`` or ``only`` is out of range.
    """
    keep = kept_failure_sets(task.dof, failures, only)
    kin = task.kinematics if isinstance(task, EngineTask) else None
    return FailureObjective(int(failures), keep, kin)


def objective_value(objective: KObjective, Q: FloatArray, J: FloatArray) -> FloatArray:
    """``K`` ``(N,)`` of any :class:`KObjective`."""
    return np.asarray(objective.sigma(Q, J)[:, objective.keep].min(axis=1), dtype=np.float64)
