"""Options and results of the self-motion tracer (:func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace`).

Angles in [rad]; positions in the task's unit ([m]).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "END_JOINT_LIMIT",
    "END_MAX_STEPS",
    "END_REASONS",
    "END_SINGULARITY",
    "END_THRESHOLD",
    "TraceBatch",
    "TraceOptions",
]


#: Why an open end stopped (``TraceBatch.end_codes``): 0 none (closed / still running).
END_REASONS = ("", "singularity", "joint_limit", "max_steps", "threshold")
#: Indices into :data:`END_REASONS`.
END_SINGULARITY, END_JOINT_LIMIT, END_MAX_STEPS, END_THRESHOLD = 1, 2, 3, 4


@dataclass(frozen=True)
class TraceOptions:
    """Step control of :func:`trace`.

    Attributes:
        step: Largest predictor step [rad].
        min_step: Smallest step before an end is declared open (singular) [rad].
        max_turn: Largest null-vector turn per step [rad].
        max_steps: Step attempts per trace (both directions together).
        tolerance: Task-error norm of every sample ([m]; [m] and [rad] for the full pose).
        corrector_iterations: Newton iterations per corrector.
        damping: DLS ``lambda`` of the corrector (units of ``J J^T``, see
            :mod:`fault_tolerant_design.analysis.selfmotion.ik`).
        lower: Lower joint limits ``(n,)`` [rad] overriding the robot's (``None`` with
            ``upper`` ``None``: the task's limits, :func:`~fault_tolerant_design.analysis.selfmotion.task.task_limits`).
        upper: Upper joint limits ``(n,)`` [rad] (see ``lower``).
    """

    step: float = 0.03
    min_step: float = 1e-5
    max_turn: float = 0.2
    max_steps: int = 5000
    tolerance: float = 1e-11
    corrector_iterations: int = 8
    damping: float = 1e-10
    lower: FloatArray | None = field(default=None, repr=False)
    upper: FloatArray | None = field(default=None, repr=False)

    def check(self) -> None:
        """Raise :class:`InvalidArgumentError` on inconsistent options."""
        if not (0 < self.min_step < self.step):
            raise InvalidArgumentError(
                f"need 0 < min_step < step; got {self.min_step}, {self.step}", self.step
            )
        if self.max_steps < 1 or self.corrector_iterations < 1:
            raise InvalidArgumentError(
                f"max_steps and corrector_iterations must be >= 1; got {self.max_steps}, "
                f"{self.corrector_iterations}",
                self.max_steps,
            )


@dataclass(frozen=True)
class TraceBatch:
    """Result of :func:`trace` for ``M`` starts.

    Attributes:
        start: Start configurations on their task points ``(M, n)`` [rad].
        start_ok: Whether the start could be driven onto its point ``(M,)``.
        K_max: Best sampled ``K`` per trace ``(M,)`` (``-inf`` if the start failed).
        q_max: A configuration attaining it ``(M, n)`` [rad].
        closed: Whether the trace returned to its start ``(M,)``.
        end_codes: Why each end stopped ``(M, 2)`` (forward, backward), indices into
            :data:`END_REASONS` (0 for a closed trace).
        length: Arc length in joint space ``(M,)`` [rad].
        steps: Step attempts ``(M,)``.
        max_error: Largest task error over the samples ``(M,)``.
        probes_hit: Which probes a sample passed within ``probe_radius`` ``(M, S)`` (``S = 0``
            without probes).
        samples: Per trace, the samples in path order ``(S_i, n)`` and their ``K`` ``(S_i,)``
            (empty unless ``record=True``).
        end_configurations: The last sample of each end ``(M, 2, n)`` [rad] (forward,
            backward), ``nan`` where the end is not open (closed traces, failed starts).
    """

    start: FloatArray
    start_ok: NDArray[np.bool_]
    K_max: FloatArray
    q_max: FloatArray
    closed: NDArray[np.bool_]
    end_codes: NDArray[np.int8]
    length: FloatArray
    steps: NDArray[np.int64]
    max_error: FloatArray
    probes_hit: NDArray[np.bool_]
    samples: tuple[tuple[FloatArray, FloatArray], ...] = field(repr=False, default=())
    end_configurations: FloatArray = field(repr=False, default_factory=lambda: np.zeros((0, 2, 0)))

    @property
    def capped(self) -> NDArray[np.bool_]:
        """Traces stopped by the step limit ``(M,)``."""
        return np.asarray(np.any(self.end_codes == END_MAX_STEPS, axis=1))
