"""planar: global fault tolerance of planar 3R/4R arms (Sections 4.4, 5.4, Table 4).

Max K versus distance (:mod:`.curve`), least-motion paths through the maxima
(:mod:`.paths`) and the Table 4 analysis (:mod:`.global_analysis`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.planar import curve, global_analysis, paths
from fault_tolerant_design.analysis.planar.curve import *  # noqa: F403
from fault_tolerant_design.analysis.planar.global_analysis import *  # noqa: F403
from fault_tolerant_design.analysis.planar.paths import *  # noqa: F403

__all__ = [*global_analysis.__all__, *curve.__all__, *paths.__all__]
