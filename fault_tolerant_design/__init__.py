"""fault_tolerant_design: kinematic design of optimally fault-tolerant redundant manipulators.

Nothing is computed at import time; submodules are imported lazily on first attribute access.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# name -> submodule that defines it. Keep sorted by name.
_EXPORTS: dict[str, str] = {
    "ArmViewer": "viewer",
    "BrowserError": "errors",
    "Comparison": "report",
    "Configuration": "model",
    "DEFAULT_SEED": "seeds",
    "DHError": "errors",
    "DHSolution": "dh_solver",
    "DHTable": "dh",
    "FaultToleranceGradient": "kernels",
    "FaultToleranceReport": "measures",
    "FaultTolerantDesignError": "errors",
    "Group8Search": "workspace",
    "InputFileError": "errors",
    "InvalidArgumentError": "errors",
    "InvalidJacobianError": "errors",
    "JACOBIAN_NAMES": "jacobians",
    "Kinematics": "kernels",
    "ManifoldSet": "manifolds",
    "ManifoldTrace": "manifolds",
    "MaxKCurve": "planar_analysis",
    "ModelError": "errors",
    "NotPlanarError": "errors",
    "NotRevoluteError": "errors",
    "PlanarAnalysis": "planar_analysis",
    "PlanarArm": "planar",
    "PlanarDesign": "planar",
    "PositioningDesign": "positioning",
    "ReproduceResult": "report",
    "RobotAnalysis": "analysis",
    "RobotGroup": "positioning",
    "RobotModel": "model",
    "Section": "report",
    "URDFError": "errors",
    "UnknownNameError": "errors",
    "ViewerError": "errors",
    "WorkspaceResult": "workspace",
    "analyze": "analysis",
    "analyze_planar": "planar_analysis",
    "apply_signed_permutation": "jacobians",
    "are_equivalent": "jacobians",
    "as_jacobian": "jacobians",
    "ascend_in_nullspace": "nullspace",
    "catalog_names": "catalog",
    "catalog_path": "catalog",
    "catalog_sidecar": "catalog",
    "damped_least_squares": "nullspace",
    "dh_from_jacobian": "dh_solver",
    "dh_from_urdf": "catalog",
    "dh_jacobian": "dh",
    "dh_to_urdf": "urdf",
    "dh_tool_pose": "dh",
    "estimate_workspace": "workspace",
    "evaluate_design": "workspace",
    "failure_sets": "measures",
    "family_jacobian": "positioning",
    "fault_tolerance_index": "measures",
    "find_all_manifolds": "manifolds",
    "find_similarity": "jacobians",
    "gram": "jacobians",
    "isotropy_index": "measures",
    "j_omega": "positioning",
    "j_v": "positioning",
    "load_jacobian": "jacobians",
    "load_robot": "model",
    "make_rng": "seeds",
    "max_k_curve": "planar_analysis",
    "maximize_on_manifold": "manifolds",
    "measure": "measures",
    "named_jacobian": "jacobians",
    "nearest_revolute_jacobian": "dh_solver",
    "nullspace_projector": "nullspace",
    "parse_signed_permutation": "jacobians",
    "planar_arm": "planar",
    "planar_designs": "planar",
    "planar_jacobian": "planar",
    "positioning_design": "positioning",
    "project_gradient": "nullspace",
    "pseudoinverse": "nullspace",
    "reproduce": "report",
    "robot_groups": "positioning",
    "search_group8": "workspace",
    "section_names": "report",
    "show_arms": "viewer",
    "sigma_after_failure": "measures",
    "signed_permutation_matrix": "jacobians",
    "signed_permutations": "jacobians",
    "singular_values": "measures",
    "solve_ik": "nullspace",
    "solve_ik_position": "nullspace",
    "tetrahedral_symmetries": "positioning",
    "trace_manifolds": "manifolds",
    "write_arms_html": "viewer",
    "write_catalog": "catalog",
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
