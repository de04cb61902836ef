"""Joint limits of a robot: the box every global analysis respects, overrides and "ignore".

A :class:`~fault_tolerant_design.engine.model.RobotModel` stores its limits in ``lower`` /
``upper`` ``(nv,)`` [rad], read from the URDF (``[-pi, pi]`` where the source has none; the
catalog arms keep the ``+-2 pi`` of their URDFs). This module is the one place that turns them
into the box an analysis enforces:

* :func:`bounded_limits`: a joint whose range spans a full turn (``upper - lower >= 2 pi``)
  constrains nothing modulo ``2 pi``, so it is unbounded (``-inf, inf``) in the box; the other
  joints keep their range. The catalog arms therefore have no active limit, and every figure of
  the reference is unchanged.
* :func:`with_limits`: the ``--limits FILE`` override (joint name -> ``[lower, upper]`` [rad]).
* :func:`without_limits`: ``--ignore-limits``: every bounded joint turns freely (``[-pi, pi]``
  for the joint-space cloud, no active limit); full-turn joints are left as they are, so the
  arm's random cloud -- and every figure -- is the one the reference computes.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.engine.urdf_input import MAX_URDF_ANGLE
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError, UnknownNameError
from fault_tolerant_design.io import read_input_json

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "FULL_TURN",
    "MAX_LIMIT",
    "MAX_LIMITS_BYTES",
    "bounded_limits",
    "has_active_limits",
    "read_limits",
    "robot_limits",
    "with_limits",
    "within_limits",
    "without_limits",
]


#: Largest ``|lower|``, ``|upper|`` of a limits override [rad] ([m] for a prismatic joint): the
#: URDF gate's bound (``engine.urdf_input.MAX_URDF_ANGLE``, equal to ``MAX_URDF_LENGTH``).
MAX_LIMIT = MAX_URDF_ANGLE
#: Largest limits file read [bytes].
MAX_LIMITS_BYTES = 1 << 20

#: A joint range at least this wide [rad] is no constraint modulo a turn (1e-9 slack for text
#: round trips of ``2 pi``).
FULL_TURN = 2 * math.pi - 1e-9


def bounded_limits(
    lower: FloatArray, upper: FloatArray, prismatic: NDArray[np.bool_] | None = None
) -> tuple[FloatArray, FloatArray]:
    """The enforced box ``(lower (n,), upper (n,))`` [rad] ([m] for prismatic joints):
    ``+-inf`` for revolute joints spanning a full turn; a prismatic joint's stroke always
    holds (``prismatic``: which joints slide, ``(n,)``; ``None``: all revolute)."""
    lo = np.asarray(lower, dtype=np.float64).copy()
    hi = np.asarray(upper, dtype=np.float64).copy()
    free = (hi - lo) >= FULL_TURN
    if prismatic is not None:
        free &= ~np.asarray(prismatic, dtype=bool)
    lo[free], hi[free] = -np.inf, np.inf
    return lo, hi


def robot_limits(robot: RobotModel) -> tuple[FloatArray, FloatArray]:
    """The enforced box of a robot (:func:`bounded_limits` of its limits and joint types)."""
    return bounded_limits(robot.lower, robot.upper, getattr(robot, "prismatic", None))


def has_active_limits(
    lower: FloatArray, upper: FloatArray, prismatic: NDArray[np.bool_] | None = None
) -> bool:
    """Whether any joint of the box is bounded (a revolute range below a full turn, or a
    prismatic joint)."""
    lo, hi = bounded_limits(lower, upper, prismatic)
    return bool(np.any(np.isfinite(lo)) or np.any(np.isfinite(hi)))


def within_limits(
    Q: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    prismatic: NDArray[np.bool_] | None = None,
) -> NDArray[np.bool_]:
    """Whether each configuration ``(N, n)`` lies in the enforced box, ``(N,)``."""
    lo, hi = bounded_limits(lower, upper, prismatic)
    Q = np.atleast_2d(Q)
    return np.asarray(np.all((Q >= lo) & (Q <= hi), axis=1))


def read_limits(path: str | os.PathLike[str]) -> dict[str, tuple[float, float]]:
    """Read a limits file: a JSON object ``{"joint name": [lower, upper], ...}`` [rad] ([m] for
    a prismatic joint), every bound within ``+-MAX_LIMIT``.

    The file is read by :func:`fault_tolerant_design.io.read_input_json`: a regular file of at
    most :data:`MAX_LIMITS_BYTES` bytes of UTF-8 JSON (a FIFO, a device, a huge, non-UTF-8,
    deeply nested file or a 400-digit integer is refused before or while reading).

    Raises:
        InputFileError: If the file cannot be read, is not JSON, or an entry is not a pair of
            finite numbers with ``lower < upper`` within ``+-MAX_LIMIT``.
    """
    where = str(path)
    data = read_input_json(path, "limits file", MAX_LIMITS_BYTES)
    if not isinstance(data, dict) or not data:
        raise InputFileError(
            f"limits file {where!r} must hold an object {{joint name: [lower, upper]}}", where
        )
    try:
        return _checked(data)
    except InvalidArgumentError as exc:
        raise InputFileError(f"limits file {where!r}: {exc}", where) from None


def _checked(limits: Mapping[str, object]) -> dict[str, tuple[float, float]]:
    out: dict[str, tuple[float, float]] = {}
    for name, pair in limits.items():
        ok = isinstance(pair, Sequence) and not isinstance(pair, str) and len(pair) == 2
        vals = list(pair) if ok else []  # type: ignore[call-overload]
        if not ok or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            raise InvalidArgumentError(
                f"joint {name!r}: limits must be [lower, upper] in rad; got {pair!r}", pair
            )
        try:
            a, b = float(vals[0]), float(vals[1])
        except OverflowError:  # an integer beyond the float range
            a = b = math.inf
        if not (math.isfinite(a) and math.isfinite(b)):
            raise InvalidArgumentError(f"joint {name!r}: limits must be finite; got {pair!r}", pair)
        if max(abs(a), abs(b)) > MAX_LIMIT:
            raise InvalidArgumentError(
                f"joint {name!r}: limits [{a:g}, {b:g}] are beyond +-{MAX_LIMIT:g} (rad, or m "
                "for a prismatic joint)",
                pair,
            )
        if not a < b:
            raise InvalidArgumentError(
                f"joint {name!r}: need lower < upper; got [{a:g}, {b:g}]", pair
            )
        out[str(name)] = (a, b)
    return out


def with_limits(robot: RobotModel, limits: Mapping[str, Sequence[float]]) -> RobotModel:
    """The robot with some joints' limits replaced (the ``--limits`` override).

    Args:
        robot: The robot model.
        limits: Joint name -> ``(lower, upper)`` [rad]; joints not named keep their limits.

    Returns:
        A copy of ``robot`` with the new ``lower`` / ``upper``.

    Raises:
        UnknownNameError: If a name is not a joint of the robot (the message lists them).
        InvalidArgumentError: If a pair is not finite with ``lower < upper``.
    """
    pairs = _checked(limits)
    names = list(robot.joint_names)
    unknown = [k for k in pairs if k not in names]
    if unknown:
        raise UnknownNameError(
            f"no joint {unknown[0]!r} in {robot.name}; joints: {', '.join(names)}", unknown[0]
        )
    lo, hi = np.array(robot.lower, dtype=np.float64), np.array(robot.upper, dtype=np.float64)
    for k, (a, b) in pairs.items():
        i = names.index(k)
        lo[i], hi[i] = a, b
    return replace(robot, lower=lo, upper=hi)


def without_limits(robot: RobotModel) -> RobotModel:
    """The robot with every bounded joint turning freely (``--ignore-limits``).

    Revolute joints whose range is below a full turn get ``[-pi, pi]``; full-turn joints keep
    their range (so the joint-space cloud of an arm without active limits is unchanged), and
    prismatic joints keep their stroke (a slide cannot turn).
    """
    lo, hi = np.array(robot.lower, dtype=np.float64), np.array(robot.upper, dtype=np.float64)
    bounded = (hi - lo) < FULL_TURN
    prismatic = getattr(robot, "prismatic", None)
    if prismatic is not None:
        bounded &= ~np.asarray(prismatic, dtype=bool)
    lo[bounded], hi[bounded] = -math.pi, math.pi
    return replace(robot, lower=lo, upper=hi)
