"""Task regions of the design search: where an arm must be fault tolerant.

A task file is a small JSON object with one field, ``region``, holding exactly one of::

    {"region": {"box": {"min": [x, y, z], "max": [x, y, z]}}}
    {"region": {"sphere": {"center": [x, y, z], "radius": r}}}
    {"region": {"points": [[x, y, z], ...]}}

(metres, in the arm's base frame). A box or sphere is sampled uniformly (seeded); a list of
points is used as given. The positioning family then reports ``ft`` as the share of the
region's points that are fault tolerant and ``coverage`` as the share it reaches [%].
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import read_input_json
from fault_tolerant_design.seeds import make_rng

__all__ = ["REGION_KINDS", "TaskRegion", "load_task"]

#: The region kinds of a task file.
REGION_KINDS = ("box", "sphere", "points")
_MAX_POINTS = 100_000


@dataclass(frozen=True)
class TaskRegion:
    """A region of the workspace the arm must serve.

    Attributes:
        kind: ``"box"``, ``"sphere"`` or ``"points"``.
        lo: Box corner with the smallest coordinates (or the sphere's centre) ``(3,)`` [m].
        hi: Box corner with the largest coordinates ``(3,)`` [m] (box only).
        radius: Sphere radius [m] (sphere only).
        points: The given points ``(P, 3)`` [m] (points only).
    """

    kind: str
    lo: tuple[float, float, float] | None = None
    hi: tuple[float, float, float] | None = None
    radius: float | None = None
    points: FloatArray | None = field(default=None, repr=False)

    def sample(self, n: int, seed: int) -> FloatArray:
        """``n`` seeded points of the region ``(n, 3)`` [m] (a point list: the list itself)."""
        if self.points is not None:
            return self.points
        rng = make_rng(seed)
        if self.kind == "box":
            return rng.uniform(np.array(self.lo), np.array(self.hi), size=(n, 3))
        d = rng.normal(size=(n, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        r = float(self.radius or 0.0) * rng.uniform(size=(n, 1)) ** (1.0 / 3.0)
        return np.asarray(np.array(self.lo) + r * d, dtype=np.float64)

    def to_dict(self) -> dict[str, Any]:
        """The task file's object."""
        if self.kind == "box":
            return {"region": {"box": {"min": list(self.lo or ()), "max": list(self.hi or ())}}}
        if self.kind == "sphere":
            return {"region": {"sphere": {"center": list(self.lo or ()), "radius": self.radius}}}
        pts = [] if self.points is None else self.points.tolist()
        return {"region": {"points": pts}}


def _vector(value: object, where: str) -> tuple[float, float, float]:
    try:
        v = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InvalidArgumentError(
            f"task field {where!r} must be 3 finite numbers [m]; got {value!r}", value
        )
    return float(v[0]), float(v[1]), float(v[2])


def _fields(obj: object, where: str, allowed: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(obj, Mapping):
        raise InvalidArgumentError(f"task field {where!r} must be an object; got {obj!r}", obj)
    extra = sorted(set(obj) - set(allowed))
    missing = sorted(set(allowed) - set(obj))
    if extra:
        raise InvalidArgumentError(
            f"task field {where!r}: unknown field {extra[0]!r}; it accepts {', '.join(allowed)}",
            extra[0],
        )
    if missing:
        raise InvalidArgumentError(
            f"task field {where!r}: missing field {missing[0]!r}; it needs {', '.join(allowed)}",
            missing[0],
        )
    return obj


def _region(obj: object) -> TaskRegion:
    region = obj if isinstance(obj, Mapping) else None
    if region is None or len(region) != 1 or next(iter(region)) not in REGION_KINDS:
        raise InvalidArgumentError(
            f"task field 'region' must hold exactly one of {', '.join(REGION_KINDS)}; got {obj!r}",
            obj,
        )
    kind, spec = next(iter(region.items()))
    if kind == "box":
        f = _fields(spec, "region.box", ("min", "max"))
        lo, hi = _vector(f["min"], "region.box.min"), _vector(f["max"], "region.box.max")
        if not all(a < b for a, b in zip(lo, hi, strict=True)):
            raise InvalidArgumentError(
                f"task field 'region.box': min must be below max in x, y and z; got {lo} and {hi}",
                (lo, hi),
            )
        return TaskRegion("box", lo=lo, hi=hi)
    if kind == "sphere":
        f = _fields(spec, "region.sphere", ("center", "radius"))
        r = f["radius"]
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not np.isfinite(r) or r <= 0:
            raise InvalidArgumentError(
                f"task field 'region.sphere.radius' must be a positive number [m]; got {r!r}", r
            )
        return TaskRegion(
            "sphere", lo=_vector(f["center"], "region.sphere.center"), radius=float(r)
        )
    if not isinstance(spec, list) or not 1 <= len(spec) <= _MAX_POINTS:
        raise InvalidArgumentError(
            f"task field 'region.points' must be a list of 1 to {_MAX_POINTS} points [x, y, z]",
            None,
        )
    pts = np.array([_vector(p, f"region.points[{i}]") for i, p in enumerate(spec)])
    return TaskRegion("points", points=pts)


def load_task(source: str | os.PathLike[str] | Mapping[str, Any] | TaskRegion) -> TaskRegion:
    """A task region from a JSON file, a parsed object or a region (returned as is).

    Raises:
        InputFileError: If the file cannot be read or is not JSON.
        InvalidArgumentError: If a field is missing, unknown or malformed (the message names
            the field and what it accepts).
    """
    if isinstance(source, TaskRegion):
        return source
    obj = source if isinstance(source, Mapping) else read_input_json(source, "task file")
    f = _fields(obj, "task", ("region",))
    return _region(f["region"])
