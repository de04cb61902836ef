"""Angle wrapping: the package's one rule for bringing angles into one period about zero.

A leaf utility (numpy only), so every layer from design/ up uses the same rule. The range is an
explicit choice of the caller:

* ``[-period/2, period/2)`` (the default): joint-space differences and distances (a
  configuration ``q`` and ``q + 2 pi`` are the same point), DH angles compared with printed ones;
* ``(-period/2, period/2]`` (``upper=True``): angles shown as design parameters, where a half
  turn reads ``180`` rather than ``-180``.

:func:`rotation_angle` is the angle of a planar rotation, the ``(-pi, pi]`` convention of the
planar arm angles (eq 15) as they were published.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.arrays import FloatArray

__all__ = ["rotation_angle", "wrap_angle"]


def wrap_angle(a: ArrayLike, *, period: float = 2 * math.pi, upper: bool = False) -> FloatArray:
    """Wrap angles into one period about zero, ``(a + period/2) mod period - period/2``.

    Args:
        a: Angles, any shape [rad, or degrees with ``period=360``].
        period: The period (``2 pi`` for radians, ``360`` for degrees).
        upper: Which end of the range is closed: ``False`` gives ``[-period/2, period/2)``,
            ``True`` gives ``(-period/2, period/2]`` (the lower end is sent to the upper one).

    Returns:
        The wrapped angles, float64 of the shape of ``a`` (a 0-d array for a scalar).
    """
    half = period / 2
    y = np.asarray((np.asarray(a, dtype=np.float64) + half) % period - half, dtype=np.float64)
    return np.where(y == -half, half, y) if upper else y


def rotation_angle(a: ArrayLike) -> FloatArray:
    """The angle in ``(-pi, pi]`` of the planar rotation by ``a``: ``atan2(sin a, cos a)``.

    Rounds differently from :func:`wrap_angle` (to an ulp) and takes angles within ``1e-15`` of
    ``-pi`` as ``pi``; the planar arm angles (eq 15, Tables 2 and 3) are computed this way.

    Args:
        a: Angles [rad], any shape.

    Returns:
        The angles, float64 of the shape of ``a``.
    """
    y = np.arctan2(np.sin(a), np.cos(a))
    return np.where(y <= -math.pi + 1e-15, math.pi, y)
