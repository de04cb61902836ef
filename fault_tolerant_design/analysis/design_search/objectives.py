"""Objectives of the design search: names, directions and their values with intervals.

An objective is named on the command line as ``NAME`` (maximised) or ``NAME:min`` /
``NAME:max``. The names (:data:`OBJECTIVE_NAMES`) and what they mean for each family are in
docs/optimize.md; every family lists the ones it evaluates.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from fault_tolerant_design.errors import InvalidArgumentError, UnknownNameError

__all__ = [
    "OBJECTIVE_NAMES",
    "ObjectiveSpec",
    "ObjectiveValue",
    "parse_objectives",
]

#: Every objective name, with its meaning (the family decides how it is computed).
OBJECTIVE_NAMES: dict[str, str] = {
    "ft": "the family's fault-tolerant fraction or volume [%]",
    "ft3d": "the three-dimensional fault-tolerant volume V_FT3d [% of its maximum]",
    "reach": "maximum reach R_max [m]",
    "motion": "joint motion along the fault-tolerant path [deg/m]",
    "size": "total link length sum(|a_i| + |d_i|) [m] (a size proxy)",
    "k-design": "K at the design configuration (single locked joint unless the family says)",
    "coverage": "the share of the task region the arm reaches [%] (with a task region)",
}


@dataclass(frozen=True)
class ObjectiveSpec:
    """One objective of a search.

    Attributes:
        name: One of :data:`OBJECTIVE_NAMES`.
        maximize: Whether larger is better.
    """

    name: str
    maximize: bool = True

    @property
    def label(self) -> str:
        """``NAME`` or ``NAME:min`` (the command-line spelling)."""
        return self.name if self.maximize else f"{self.name}:min"

    @property
    def sign(self) -> float:
        """``+1`` for a maximised objective, ``-1`` for a minimised one."""
        return 1.0 if self.maximize else -1.0


@dataclass(frozen=True)
class ObjectiveValue:
    """An objective's value with its standard error.

    Attributes:
        value: The value (units of the objective; NaN where undefined, e.g. no joint motion
            without a fault-tolerant region).
        se: Its standard error: the Monte Carlo error of a sampled figure, 0.0 for a figure
            that is computed, not sampled (e.g. the converged reach), ``None`` for a grid
            figure without a sampling error (the planar fault-tolerant share).
    """

    value: float
    se: float | None

    def to_dict(self) -> dict[str, float | None]:
        """``{"value", "se"}`` (NaN written as ``None``)."""
        v = None if math.isnan(self.value) else float(self.value)
        return {"value": v, "se": self.se}


def parse_objectives(
    specs: Sequence[str | ObjectiveSpec], valid: Sequence[str]
) -> tuple[ObjectiveSpec, ...]:
    """Parse ``NAME``, ``NAME:min`` or ``NAME:max`` objectives against a family's names.

    Args:
        specs: The objectives (strings or specs), at least one, each name at most once.
        valid: The names the family evaluates.

    Returns:
        The specs, in the given order.

    Raises:
        UnknownNameError: If a name is not an objective or not one of ``valid``.
        InvalidArgumentError: If ``specs`` is empty, a direction is not ``min``/``max`` or a
            name is repeated.
    """
    if isinstance(specs, str) or not specs:
        raise InvalidArgumentError(
            f"give at least one objective as a list (valid: {', '.join(valid)}); got {specs!r}",
            specs,
        )
    out: list[ObjectiveSpec] = []
    for s in specs:
        if isinstance(s, ObjectiveSpec):
            spec = s
        else:
            name, _, direction = str(s).strip().partition(":")
            if direction not in ("", "min", "max"):
                raise InvalidArgumentError(
                    f"objective {s!r}: direction must be 'min' or 'max' (NAME:min); "
                    f"got {direction!r}",
                    s,
                )
            spec = ObjectiveSpec(name, direction != "min")
        if spec.name not in valid:
            what = "not available for this family" if spec.name in OBJECTIVE_NAMES else "unknown"
            raise UnknownNameError(
                f"objective {spec.name!r} is {what}; valid: {', '.join(valid)}", spec.name
            )
        if any(o.name == spec.name for o in out):
            raise InvalidArgumentError(f"objective {spec.name!r} given twice", spec.name)
        out.append(spec)
    return tuple(out)
