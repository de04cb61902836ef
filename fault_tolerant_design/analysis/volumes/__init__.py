"""volumes: six-dimensional workspace volumes of 7R arms (Section 7.3.4, eqs 100-112).

The seeded set-up (:mod:`.setup`), one chunk's work at positions x orientations with the
context it reads (:mod:`.chunks`), the estimates from chunk partials (:mod:`.result`) and the run
on the execution layer (:mod:`.estimate`); the 4-D fiber search of ``V_FT3d`` (:mod:`.fiber`),
orientation sampling and volume (:mod:`.orientations`) and ``K`` along tool paths
(:mod:`.trajectory`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.volumes.chunks import (
    TECHNIQUES,
    PointEvaluation,
    Technique,
    VolumeContext,
    evaluate_positions,
    max_k_search,
)
from fault_tolerant_design.analysis.volumes.estimate import (
    iter_volumes,
    volume_chunk,
    volumes_job,
)
from fault_tolerant_design.analysis.volumes.fiber import (
    FiberCloud,
    fiber_search,
    reach_position,
)
from fault_tolerant_design.analysis.volumes.orientations import (
    V_O_MAX,
    AngleBox,
    ParameterizedSample,
    haar_angle_cdf,
    orientation_volume_parameterized,
    orientation_volume_uniform,
    parameterized_quaternions,
    quaternion_to_matrix,
    refined_box,
    rotation_angle,
    uniform_quaternions,
)
from fault_tolerant_design.analysis.volumes.result import (
    VOLUME_KEYS,
    VolumeResult,
    combine_chunks,
    result_from,
)
from fault_tolerant_design.analysis.volumes.setup import (
    prepare_volumes,
    volume_robot,
)
from fault_tolerant_design.analysis.volumes.trajectory import (
    AXES,
    ManifoldSwitch,
    TrajectoryResult,
    manifold_switch,
    manifolds_along_axis,
    trace_trajectory,
)

__all__ = [
    "AXES",
    "TECHNIQUES",
    "VOLUME_KEYS",
    "V_O_MAX",
    "AngleBox",
    "FiberCloud",
    "ManifoldSwitch",
    "ParameterizedSample",
    "PointEvaluation",
    "Technique",
    "TrajectoryResult",
    "VolumeContext",
    "VolumeResult",
    "combine_chunks",
    "evaluate_positions",
    "fiber_search",
    "haar_angle_cdf",
    "iter_volumes",
    "manifold_switch",
    "manifolds_along_axis",
    "max_k_search",
    "orientation_volume_parameterized",
    "orientation_volume_uniform",
    "parameterized_quaternions",
    "prepare_volumes",
    "quaternion_to_matrix",
    "reach_position",
    "refined_box",
    "result_from",
    "rotation_angle",
    "trace_trajectory",
    "uniform_quaternions",
    "volume_chunk",
    "volume_robot",
    "volumes_job",
]
