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

from fault_tolerant_design.analysis.selfmotion.all_manifolds import (
    ManifoldSet,
    find_all_manifolds,
)
from fault_tolerant_design.analysis.selfmotion.ascent import (
    AscentResult,
    Objective,
    ascend_in_nullspace,
)
from fault_tolerant_design.analysis.selfmotion.crosscheck import (
    DenseBound,
    Disagreement,
    compare_with_search,
    dense_lower_bound,
)
from fault_tolerant_design.analysis.selfmotion.ik import (
    IKResult,
    Projection,
    kinematics_angles,
    project,
    solve_ik,
    solve_ik_position,
)
from fault_tolerant_design.analysis.selfmotion.maximize import (
    MaximizeResult,
    maximize_on_manifold,
    null_basis,
)
from fault_tolerant_design.analysis.selfmotion.objective import (
    FailureObjective,
    KObjective,
    MeasureObjective,
    design_value,
    failure_objective,
    kept_failure_sets,
    measure_name,
    objective_value,
    resolve_objective,
)
from fault_tolerant_design.analysis.selfmotion.search import (
    ManifoldSearchResult,
    max_k_on_manifolds,
    search_manifolds,
)
from fault_tolerant_design.analysis.selfmotion.search_options import (
    SEARCH_MODES,
    SearchMode,
    SearchOptions,
    check_search_mode,
    reference_search_options,
)
from fault_tolerant_design.analysis.selfmotion.search_seeds import (
    SeedCloud,
    seed_cloud,
    seed_configurations,
)
from fault_tolerant_design.analysis.selfmotion.task import (
    EngineTask,
    Task,
    TaskKinematics,
    as_task,
    rotation_log,
    task_limits,
    wrap_angle,
)
from fault_tolerant_design.analysis.selfmotion.trace_options import (
    END_JOINT_LIMIT,
    END_MAX_STEPS,
    END_REASONS,
    END_SINGULARITY,
    END_THRESHOLD,
    TraceBatch,
    TraceOptions,
)
from fault_tolerant_design.analysis.selfmotion.tracer import (
    compiled_route,
    null_vector,
    task_points,
    trace,
    trace_compiled,
)
from fault_tolerant_design.analysis.selfmotion.traces import (
    ManifoldTrace,
    refine_maxima,
    trace_manifolds,
)

__all__ = [
    "END_JOINT_LIMIT",
    "END_MAX_STEPS",
    "END_REASONS",
    "END_SINGULARITY",
    "END_THRESHOLD",
    "SEARCH_MODES",
    "AscentResult",
    "DenseBound",
    "Disagreement",
    "EngineTask",
    "FailureObjective",
    "IKResult",
    "KObjective",
    "ManifoldSearchResult",
    "ManifoldSet",
    "ManifoldTrace",
    "MaximizeResult",
    "MeasureObjective",
    "Objective",
    "Projection",
    "SearchMode",
    "SearchOptions",
    "SeedCloud",
    "Task",
    "TaskKinematics",
    "TraceBatch",
    "TraceOptions",
    "as_task",
    "ascend_in_nullspace",
    "check_search_mode",
    "compare_with_search",
    "compiled_route",
    "dense_lower_bound",
    "design_value",
    "failure_objective",
    "find_all_manifolds",
    "kept_failure_sets",
    "kinematics_angles",
    "max_k_on_manifolds",
    "maximize_on_manifold",
    "measure_name",
    "null_basis",
    "null_vector",
    "objective_value",
    "project",
    "reference_search_options",
    "refine_maxima",
    "resolve_objective",
    "rotation_log",
    "search_manifolds",
    "seed_cloud",
    "seed_configurations",
    "solve_ik",
    "solve_ik_position",
    "task_limits",
    "task_points",
    "trace",
    "trace_compiled",
    "trace_manifolds",
    "wrap_angle",
]
