"""design_search: searches over design families for fault-tolerant arms.

The Chapter 6 beta family's group-8 search (:mod:`.beta`), and the multi-objective search over
a family's pool (:mod:`.optimizer`) with its families (:mod:`.families`, :mod:`.beta_family`, :mod:`.registry`), objectives
(:mod:`.objectives`), fronts and surrogate proposals (:mod:`.pareto`) and optuna study
(:mod:`.study`) and task regions (:mod:`.task`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.design_search import (
    beta,
    beta_family,
    families,
    objectives,
    optimizer,
    pareto,
    registry,
    study,
    task,
)
from fault_tolerant_design.analysis.design_search.beta import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.beta_family import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.families import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.objectives import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.optimizer import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.pareto import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.registry import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.study import *  # noqa: F403
from fault_tolerant_design.analysis.design_search.task import *  # noqa: F403

__all__ = [
    *beta.__all__,
    *beta_family.__all__,
    *families.__all__,
    *objectives.__all__,
    *optimizer.__all__,
    *pareto.__all__,
    *registry.__all__,
    *study.__all__,
    *task.__all__,
]
