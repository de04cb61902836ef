"""volumes: six-dimensional workspace volumes of 7R arms (Section 7.3.4, eqs 100-112).

The seeded set-up (:mod:`.setup`), one chunk's work at positions x orientations with the
context it reads (:mod:`.chunks`), the estimates from chunk partials (:mod:`.result`) and the run
on the execution layer (:mod:`.estimate`); the 4-D fiber search of ``V_FT3d`` (:mod:`.fiber`),
orientation sampling and volume (:mod:`.orientations`) and ``K`` along tool paths
(:mod:`.trajectory`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.volumes import (
    chunks,
    estimate,
    fiber,
    orientations,
    result,
    setup,
    trajectory,
)
from fault_tolerant_design.analysis.volumes.chunks import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.estimate import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.fiber import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.orientations import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.result import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.setup import *  # noqa: F403
from fault_tolerant_design.analysis.volumes.trajectory import *  # noqa: F403

__all__ = [
    *chunks.__all__,
    *estimate.__all__,
    *fiber.__all__,
    *orientations.__all__,
    *result.__all__,
    *setup.__all__,
    *trajectory.__all__,
]
