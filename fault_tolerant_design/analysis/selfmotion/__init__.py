"""selfmotion: the self-motion manifold stack (Appendix B of the reference).

One task adapter (:mod:`.task`), one IK projection (:mod:`.ik`), the objective the stack
maximises (:mod:`.objective`), null-space gradient ascent (:mod:`.ascent`), the one tracer with
its compiled route (:mod:`.tracer`, options and results in :mod:`.trace_options`), local
maximisation on a manifold (:mod:`.maximize`), traced manifolds with samples (:mod:`.traces`),
seeds from a configuration cloud (:mod:`.search_seeds`), the converged search over every manifold
at many points (:mod:`.search`, options in :mod:`.search_options`), every manifold with all
samples (:mod:`.all_manifolds`) and a dense-sampling cross-check (:mod:`.crosscheck`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.selfmotion import (
    all_manifolds,
    ascent,
    crosscheck,
    ik,
    maximize,
    objective,
    search,
    search_options,
    search_seeds,
    task,
    trace_options,
    tracer,
    traces,
)
from fault_tolerant_design.analysis.selfmotion.all_manifolds import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.ascent import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.crosscheck import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.ik import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.maximize import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.objective import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.search import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.search_options import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.search_seeds import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.task import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.trace_options import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.tracer import *  # noqa: F403
from fault_tolerant_design.analysis.selfmotion.traces import *  # noqa: F403

__all__ = [
    *all_manifolds.__all__,
    *ascent.__all__,
    *crosscheck.__all__,
    *ik.__all__,
    *maximize.__all__,
    *objective.__all__,
    *search.__all__,
    *search_options.__all__,
    *search_seeds.__all__,
    *task.__all__,
    *trace_options.__all__,
    *tracer.__all__,
    *traces.__all__,
]
