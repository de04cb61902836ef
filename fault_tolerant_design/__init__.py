"""fault_tolerant_design: kinematic design of optimally fault-tolerant redundant manipulators.

The spine, one name per step of the toolkit (docs/architecture.md draws the layers):

- a Jacobian and its fault tolerance: :func:`named_jacobian`, :func:`measure` (core);
- from a Jacobian to an arm: :func:`planar_designs`, :func:`dh_from_jacobian`,
  :func:`positioning_design`, :class:`DHTable`, :func:`dh_to_urdf`, :func:`catalog_names` (design);
- a robot on Pinocchio: :func:`load_robot`, :class:`RobotModel`, :class:`Configuration`,
  :class:`Kinematics` (engine);
- analyses: :func:`analyze`, :func:`analyze_planar`, :func:`estimate_workspace` (analysis);
- seeing and reproducing: :func:`show_arms`, :func:`write_arms_html` (viewer), :func:`reproduce`
  (report);
- :mod:`errors` (every exception the toolkit raises) and :data:`DEFAULT_SEED`.

Everything else is imported from its module (``fault_tolerant_design.<layer>.<module>``).
Nothing is imported at import time: each name loads its module on first access.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import TYPE_CHECKING

__version__ = "0.1.0"

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design import errors
    from fault_tolerant_design.analysis.joint_space import analyze
    from fault_tolerant_design.analysis.planar.global_analysis import analyze_planar
    from fault_tolerant_design.analysis.workspace.estimate import estimate_workspace
    from fault_tolerant_design.core.jacobians import named_jacobian
    from fault_tolerant_design.core.measure_report import measure
    from fault_tolerant_design.design.catalog import catalog_names
    from fault_tolerant_design.design.dh import DHTable
    from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
    from fault_tolerant_design.design.planar_designs import planar_designs
    from fault_tolerant_design.design.positioning import positioning_design
    from fault_tolerant_design.design.urdf import dh_to_urdf
    from fault_tolerant_design.engine.configuration import Configuration
    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.loading import load_robot
    from fault_tolerant_design.engine.model import RobotModel
    from fault_tolerant_design.report.runner import reproduce
    from fault_tolerant_design.seeds import DEFAULT_SEED
    from fault_tolerant_design.viewer.scene import show_arms, write_arms_html

#: name -> module that defines it (``errors`` is the module itself).
_EXPORTS: dict[str, str] = {
    "Configuration": "engine.configuration",
    "DEFAULT_SEED": "seeds",
    "DHTable": "design.dh",
    "Kinematics": "engine.kinematics",
    "RobotModel": "engine.model",
    "analyze": "analysis.joint_space",
    "analyze_planar": "analysis.planar.global_analysis",
    "catalog_names": "design.catalog",
    "dh_from_jacobian": "design.dh_from_jacobian",
    "dh_to_urdf": "design.urdf",
    "errors": "errors",
    "estimate_workspace": "analysis.workspace.estimate",
    "load_robot": "engine.loading",
    "measure": "core.measure_report",
    "named_jacobian": "core.jacobians",
    "planar_designs": "design.planar_designs",
    "positioning_design": "design.positioning",
    "reproduce": "report.runner",
    "show_arms": "viewer.scene",
    "write_arms_html": "viewer.scene",
}

__all__ = [
    "DEFAULT_SEED",
    "Configuration",
    "DHTable",
    "Kinematics",
    "RobotModel",
    "analyze",
    "analyze_planar",
    "catalog_names",
    "dh_from_jacobian",
    "dh_to_urdf",
    "errors",
    "estimate_workspace",
    "load_robot",
    "measure",
    "named_jacobian",
    "planar_designs",
    "positioning_design",
    "reproduce",
    "show_arms",
    "write_arms_html",
]


def __getattr__(name: str) -> object:
    try:
        module_name = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'fault_tolerant_design' has no attribute {name!r}") from None
    module: ModuleType = importlib.import_module(f"{__name__}.{module_name}")
    value = module if name == module_name else getattr(module, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
