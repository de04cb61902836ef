"""The registry of design-search families: :func:`make_family` by name."""

from __future__ import annotations

from numpy.typing import ArrayLike

from fault_tolerant_design.analysis.design_search.beta_family import PositioningFamily
from fault_tolerant_design.analysis.design_search.families import (
    FAMILY_NAMES,
    ColumnOrderFamily,
    Family,
    PlanarFamily,
)
from fault_tolerant_design.analysis.design_search.task import TaskRegion
from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError

__all__ = ["make_family"]


_FAMILIES: dict[str, type[Family]] = {
    "planar": PlanarFamily,
    "column-orders": ColumnOrderFamily,
    "positioning": PositioningFamily,
}


def make_family(
    name: str, jacobian: str | ArrayLike | None = None, task: TaskRegion | None = None
) -> Family:
    """The family ``name`` of a Jacobian (built-in name, file or array).

    Args:
        name: One of :data:`FAMILY_NAMES`.
        jacobian: The Jacobian (default: the family's reference one, :data:`FAMILY_NAMES`).
        task: A task region (the ``positioning`` family only).

    Returns:
        The family.

    Raises:
        UnknownNameError: If ``name`` is not a family or the Jacobian name is unknown.
        InvalidJacobianError: If the Jacobian does not fit the family.
        InputFileError: If a Jacobian file cannot be read.
        InvalidArgumentError: If the family is too large to search, or a task region is given
            to a family other than ``positioning``.
    """
    if name not in _FAMILIES:
        raise UnknownNameError(
            f"unknown design family {name!r}; valid: {', '.join(FAMILY_NAMES)}", name
        )
    if task is not None:
        if name != "positioning":
            raise InvalidArgumentError(
                f"task regions are available for the positioning family only; got {name!r}", name
            )
        return PositioningFamily(jacobian, task)
    family = _FAMILIES[name](jacobian)
    return family
