"""fault_tolerant_design: kinematic design of optimally fault-tolerant redundant manipulators.

Nothing is computed at import time; submodules are imported lazily on first attribute access.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# name -> submodule that defines it. Keep sorted by name.
_EXPORTS: dict[str, str] = {
    "ArmViewer": "viewer.scene",
    "BrowserError": "errors",
    "Comparison": "report.base",
    "Configuration": "engine.model",
    "DEFAULT_SEED": "seeds",
    "DHError": "errors",
    "DHSolution": "design.dh_from_jacobian",
    "DHTable": "design.dh",
    "FaultToleranceGradient": "engine.kinematics",
    "FaultToleranceReport": "core.measures",
    "FaultTolerantDesignError": "errors",
    "Group8Search": "analysis.design_search",
    "InputFileError": "errors",
    "InvalidArgumentError": "errors",
    "InvalidJacobianError": "errors",
    "JACOBIAN_NAMES": "core.jacobians",
    "Kinematics": "engine.kinematics",
    "ManifoldSet": "analysis.manifolds",
    "ManifoldTrace": "analysis.manifolds",
    "MaxKCurve": "analysis.planar_global",
    "ModelError": "errors",
    "NotPlanarError": "errors",
    "NotRevoluteError": "errors",
    "PlanarAnalysis": "analysis.planar_global",
    "PlanarArm": "design.planar",
    "PlanarDesign": "design.planar",
    "PositioningDesign": "design.positioning",
    "ReproduceResult": "report.runner",
    "RobotAnalysis": "analysis.joint_space",
    "RobotGroup": "design.positioning",
    "RobotModel": "engine.model",
    "Section": "report.runner",
    "URDFError": "errors",
    "UnknownNameError": "errors",
    "ViewerError": "errors",
    "WorkspaceResult": "analysis.workspace",
    "analyze": "analysis.joint_space",
    "analyze_planar": "analysis.planar_global",
    "apply_signed_permutation": "core.jacobians",
    "are_equivalent": "core.jacobians",
    "as_jacobian": "core.jacobians",
    "ascend_in_nullspace": "analysis.ik",
    "catalog_names": "design.catalog",
    "catalog_path": "design.catalog",
    "catalog_sidecar": "design.catalog",
    "damped_least_squares": "core.nullspace",
    "dh_from_jacobian": "design.dh_from_jacobian",
    "dh_from_urdf": "design.catalog",
    "dh_jacobian": "design.dh",
    "dh_to_urdf": "design.urdf",
    "dh_tool_pose": "design.dh",
    "estimate_workspace": "analysis.workspace",
    "evaluate_design": "analysis.design_search",
    "failure_sets": "core.measures",
    "family_jacobian": "design.positioning",
    "fault_tolerance_index": "core.measures",
    "find_all_manifolds": "analysis.manifolds",
    "find_similarity": "core.jacobians",
    "gram": "core.jacobians",
    "isotropy_index": "core.measures",
    "j_omega": "design.positioning",
    "j_v": "design.positioning",
    "load_jacobian": "core.jacobians",
    "load_robot": "engine.model",
    "make_rng": "seeds",
    "max_k_curve": "analysis.planar_global",
    "maximize_on_manifold": "analysis.manifolds",
    "measure": "core.measures",
    "named_jacobian": "core.jacobians",
    "nearest_revolute_jacobian": "design.dh_from_jacobian",
    "nullspace_projector": "core.nullspace",
    "parse_signed_permutation": "core.jacobians",
    "planar_arm": "design.planar",
    "planar_designs": "design.planar",
    "planar_jacobian": "design.planar",
    "positioning_design": "design.positioning",
    "project_gradient": "core.nullspace",
    "pseudoinverse": "core.nullspace",
    "reproduce": "report.runner",
    "robot_groups": "design.positioning",
    "search_group8": "analysis.design_search",
    "section_names": "report.runner",
    "show_arms": "viewer.scene",
    "sigma_after_failure": "core.measures",
    "signed_permutation_matrix": "core.jacobians",
    "signed_permutations": "core.jacobians",
    "singular_values": "core.measures",
    "solve_ik": "analysis.ik",
    "solve_ik_position": "analysis.ik",
    "tetrahedral_symmetries": "design.positioning",
    "trace_manifolds": "analysis.manifolds",
    "write_arms_html": "viewer.scene",
    "write_catalog": "design.catalog",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'fault_tolerant_design' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
