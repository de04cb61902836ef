"""planar: global fault tolerance of planar 3R/4R arms (Sections 4.4, 5.4, Table 4).

Max K versus distance (:mod:`.max_k_curve`), least-motion paths through the maxima
(:mod:`.paths`) and the Table 4 analysis (:mod:`.global_analysis`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.planar.global_analysis import (
    PlanarAnalysis,
    analyze_planar,
    load_planar_task,
)
from fault_tolerant_design.analysis.planar.max_k_curve import (
    MaxKCurve,
    check_planar,
    max_k_curve,
    on_axis,
    reach_limits,
)
from fault_tolerant_design.analysis.planar.paths import (
    least_motion_path,
    local_K,
)

__all__ = [
    "MaxKCurve",
    "PlanarAnalysis",
    "analyze_planar",
    "check_planar",
    "least_motion_path",
    "load_planar_task",
    "local_K",
    "max_k_curve",
    "on_axis",
    "reach_limits",
]
