"""What every chunk of the 6-D volume estimate reads: :class:`VolumeContext` (Section 7.3.4).

Built by :func:`~fault_tolerant_design.analysis.volume_setup.prepare_volumes`; the techniques
of Table 12 are :data:`TECHNIQUES`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.fiber_search import FiberCloud
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction

__all__ = [
    "TECHNIQUES",
    "Technique",
    "VolumeContext",
]


FloatArray = NDArray[np.float64]
Technique = Literal["manifolds", "gradient", "pseudoinverse"]
TECHNIQUES: tuple[str, ...] = ("manifolds", "gradient", "pseudoinverse")


@dataclass(frozen=True)
class VolumeContext:
    """Everything a chunk reads: the arm, its configuration cloud, ``R_max`` and the settings.

    Attributes:
        robot_name: Name of the arm.
        kinematics: Engine ``Kinematics`` of the full 6-D task.
        position_kinematics: Engine ``Kinematics`` of the position task.
        task: The manifold stack's full-pose task (``analysis.tasks.as_task(robot, "full")``).
        cloud: The manifold stack's seed cloud of that task (``manifold_seeds.seed_cloud``).
        fiber: The :class:`~fault_tolerant_design.analysis.fiber_search.FiberCloud` of the 4-D
            search (``fiber_cloud x effort`` configurations).
        effort: Effort multiplier of the manifold search (``SearchOptions.effort``).
        R_max: Maximum reach [m].
        radius: Sampling radius ``1.1 R_max`` [m].
        k_threshold: Threshold on ``K``; ``0`` means ``K > 0`` (Appendix F).
        algorithm: ``"A"`` or ``"B"``.
        n_orientations: ``N_o`` per position (1 for Algorithm A).
        chunk_points: Positions per chunk.
        n_starts: Cloud seeds per pose.
        fiber_starts: Seeds per position of the 4-D fiber search (times ``effort``): the
            largest-``K`` members of the ``64 fiber_starts`` nearest fiber-cloud configurations.
        technique: ``"manifolds"``, ``"gradient"`` or ``"pseudoinverse"``.
        design_q: Design configuration ``(7,)`` [rad] (start of the local techniques).
        seed: The run's seed.
        search: ``search(ctx, positions, rotations, threshold) -> (reached, K, q)``.
    """

    robot_name: str
    kinematics: Any = field(repr=False)
    position_kinematics: Any = field(repr=False)
    task: Any = field(repr=False)
    cloud: Any = field(repr=False)
    fiber: FiberCloud = field(repr=False)
    effort: int
    R_max: float
    radius: float
    k_threshold: float
    algorithm: str
    n_orientations: int
    chunk_points: int
    n_starts: int
    fiber_starts: int
    technique: str
    design_q: FloatArray = field(repr=False)
    seed: int
    search: Callable[..., tuple[NDArray[np.bool_], FloatArray, FloatArray]] = field(repr=False)

    @property
    def measure(self) -> LocalMeasure | MeasureFunction:
        """The local measure thresholded (``"k"`` by default; Section 8.2's pluggable measure:
        ``"relative-manipulability"`` or a callable on Jacobian stacks); the fiber cloud's."""
        return self.fiber.measure

    @property
    def fiber_seeds(self) -> int:
        """Seeds per position of the 4-D fiber search: ``fiber_starts x effort``."""
        return self.fiber_starts * self.effort

    def passes(self, K: FloatArray) -> NDArray[np.bool_]:
        """Whether ``K`` meets the threshold (``K >= G``, or ``K > 0`` for ``G = 0``)."""
        K = np.nan_to_num(np.asarray(K, dtype=np.float64), nan=-1.0)
        if self.k_threshold <= 0.0:
            return np.asarray(K > 1e-9)
        return np.asarray(K >= self.k_threshold)
