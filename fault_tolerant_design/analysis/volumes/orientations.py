"""Orientation sampling and orientation volume (Section 7.3.3 of the reference, eqs 102-106).

Orientations are unit quaternions ``q = [s, v_x, v_y, v_z]`` (scalar first) on the half 3-sphere
``s >= 0``; the half sphere has area ``pi^2`` = :data:`V_O_MAX` [rad^3], the largest orientation
volume. Two samplers:

* :func:`parameterized_quaternions` -- spherical polar angles ``(psi, phi, theta)`` drawn
  uniformly in ``(0, pi/2) x (0, pi) x (0, 2 pi)`` (eq 102); each sample carries the volume
  element weight ``sin^2(psi) sin(phi)`` (eq 103), so an orientation volume is
  ``pi^3 / N_o * sum(weights of achievable samples)`` (eq 104). :func:`refined_box` implements
  the low-then-high resolution refinement: the angle ranges of the achievable low-resolution
  samples, widened by 5 deg on each end (footnote 2), become the box of the high-resolution pass
  (the volume factor ``pi^3`` is replaced by the box's angular volume).
* :func:`uniform_quaternions` -- Marsaglia's method (eqs 105-106): ``(s, v_x)`` uniform in the
  half disc ``s in [0, 1], v_x in [-1, 1], s^2 + v_x^2 < 1`` and ``(v_y', v_z')`` uniform in the
  unit disc, then ``v_yz = sqrt((1 - S_1) / S_2) (v_y', v_z')``. Uniform on the half 3-sphere, so
  ``V_o = pi^2 N_oi / N_o`` (eq 105).

Both samplers give the Haar (uniform) measure on SO(3): the rotation angle
``omega = 2 arccos(s)`` then has density ``(1 - cos omega) / pi`` on ``[0, pi]``
(:func:`haar_angle_cdf`); ``tests/test_orientations.py`` checks this with a KS test.

Every sampler is a pure function of a numpy ``Generator``; rotation matrices come from
:func:`quaternion_to_matrix` (base frame, tool orientation ``R`` with ``R @ x_tool = x_base``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.arrays import BoolArray, FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import positive_count

__all__ = [
    "V_O_MAX",
    "AngleBox",
    "ParameterizedSample",
    "haar_angle_cdf",
    "orientation_volume_parameterized",
    "orientation_volume_uniform",
    "parameterized_quaternions",
    "quaternion_to_matrix",
    "refined_box",
    "rotation_angle",
    "uniform_quaternions",
]


#: Maximum orientation volume: the area of the half 3-sphere [rad^3] (Section 7.3.3).
V_O_MAX = math.pi**2

_REFINE_MARGIN = math.radians(5.0)  # footnote 2 of Section 7.3.3.1


@dataclass(frozen=True)
class AngleBox:
    """A box of spherical polar angles ``[lo, hi]`` for ``(psi, phi, theta)`` [rad].

    Attributes:
        lower: ``(3,)`` lower bounds of ``(psi, phi, theta)`` [rad].
        upper: ``(3,)`` upper bounds [rad].
    """

    lower: FloatArray
    upper: FloatArray

    @classmethod
    def full(cls) -> AngleBox:
        """The full ranges ``(0, pi/2) x (0, pi) x (0, 2 pi)`` of eq 102."""
        return cls(np.zeros(3), np.array([math.pi / 2, math.pi, 2 * math.pi]))

    @property
    def volume(self) -> float:
        """Angular volume of the box ``prod(hi - lo)`` [rad^3] (``pi^3`` for the full box)."""
        return float(np.prod(self.upper - self.lower))


@dataclass(frozen=True)
class ParameterizedSample:
    """Quaternions from uniformly drawn spherical polar angles (eq 102).

    Attributes:
        quaternions: ``(N, 4)`` unit quaternions ``[s, v_x, v_y, v_z]``, ``s >= 0``.
        angles: ``(N, 3)`` the angles ``(psi, phi, theta)`` [rad].
        weights: ``(N,)`` volume-element weights ``sin^2(psi) sin(phi)`` (eq 103).
        box: The angle box the sample was drawn from.
    """

    quaternions: FloatArray
    angles: FloatArray
    weights: FloatArray
    box: AngleBox


def _polar_to_quaternion(angles: FloatArray) -> FloatArray:
    psi, phi, th = angles[:, 0], angles[:, 1], angles[:, 2]
    sp = np.sin(psi)
    return np.stack(
        [
            np.cos(psi),
            sp * np.cos(phi),
            sp * np.sin(phi) * np.cos(th),
            sp * np.sin(phi) * np.sin(th),
        ],
        axis=1,
    )


def parameterized_quaternions(
    rng: np.random.Generator, count: int, box: AngleBox | None = None
) -> ParameterizedSample:
    """``count`` quaternions with spherical polar angles uniform in ``box`` (eqs 102-103).

    Args:
        rng: The random generator.
        count: ``N_o``.
        box: Angle ranges (default :meth:`AngleBox.full`).

    Returns:
        The :class:`ParameterizedSample`.

    Raises:
        InvalidArgumentError: If ``count`` is not a positive integer.
    """
    count = positive_count(count, "the number of orientations")
    box = AngleBox.full() if box is None else box
    ang = box.lower + (box.upper - box.lower) * rng.random((count, 3))
    w = np.sin(ang[:, 0]) ** 2 * np.sin(ang[:, 1])
    return ParameterizedSample(_polar_to_quaternion(ang), ang, w, box)


def _mask(sample: ParameterizedSample, achievable: ArrayLike) -> BoolArray:
    """``achievable`` as a bool mask of the sample's shape (raises on another shape)."""
    a = np.asarray(achievable, dtype=bool)
    if a.shape != sample.weights.shape:
        raise InvalidArgumentError(
            f"achievable must have shape {sample.weights.shape}; got {a.shape}", a.shape
        )
    return a


def orientation_volume_parameterized(sample: ParameterizedSample, achievable: ArrayLike) -> float:
    """Orientation volume by eq 104, ``vol(box) / N_o * sum_{achievable} sin^2 psi sin phi`` [rad^3].

    For the full box ``vol(box) = pi^3`` (eq 104 as printed).

    Raises:
        InvalidArgumentError: If ``achievable`` does not have one entry per sample.
    """
    a = _mask(sample, achievable)
    return float(sample.box.volume * np.sum(sample.weights[a]) / a.size)


def refined_box(sample: ParameterizedSample, achievable: ArrayLike) -> AngleBox:
    """The high-resolution box from a low-resolution pass (Section 7.3.3.1 and footnote 2).

    The range of each angle over the achievable samples, widened by 5 deg on each end and
    clipped to the full ranges of eq 102.

    Raises:
        InvalidArgumentError: If no sample is achievable or the mask has the wrong shape.
    """
    a = _mask(sample, achievable)
    if not a.any():
        raise InvalidArgumentError("no achievable orientation to refine around", 0)
    full = AngleBox.full()
    lo = np.maximum(sample.angles[a].min(axis=0) - _REFINE_MARGIN, full.lower)
    hi = np.minimum(sample.angles[a].max(axis=0) + _REFINE_MARGIN, full.upper)
    return AngleBox(lo, hi)


def _disc(rng: np.random.Generator, count: int, half: bool) -> FloatArray:
    """``count`` points uniform in the unit disc (``half``: first coordinate in [0, 1])."""
    out = np.empty((0, 2))
    while out.shape[0] < count:
        m = 2 * (count - out.shape[0]) + 16
        p = rng.uniform(-1.0, 1.0, size=(m, 2))
        if half:
            p[:, 0] = np.abs(p[:, 0])
        r2 = np.einsum("ij,ij->i", p, p)
        out = np.concatenate([out, p[(r2 < 1.0) & (r2 > 0.0)]])
    return out[:count]


def uniform_quaternions(rng: np.random.Generator, count: int) -> FloatArray:
    """``count`` unit quaternions uniform on the half 3-sphere ``s >= 0`` (eqs 105-106).

    Args:
        rng: The random generator.
        count: ``N_o``.

    Returns:
        ``(count, 4)`` quaternions ``[s, v_x, v_y, v_z]``.

    Raises:
        InvalidArgumentError: If ``count`` is not a positive integer.
    """
    count = positive_count(count, "the number of orientations")
    a = _disc(rng, count, half=True)  # (s, v_x), S_1 = s^2 + v_x^2 < 1
    b = _disc(rng, count, half=False)  # (v_y', v_z'), S_2 < 1
    s1 = np.einsum("ij,ij->i", a, a)
    s2 = np.einsum("ij,ij->i", b, b)
    f = np.sqrt((1.0 - s1) / s2)
    return np.column_stack([a, b * f[:, None]])


def orientation_volume_uniform(achievable: ArrayLike) -> float:
    """Orientation volume by eq 105, ``pi^2 N_oi / N_o`` [rad^3].

    Raises:
        InvalidArgumentError: If ``achievable`` is empty.
    """
    a = np.asarray(achievable, dtype=bool).ravel()
    if a.size == 0:
        raise InvalidArgumentError("achievable must not be empty", 0)
    return float(V_O_MAX * np.count_nonzero(a) / a.size)


def quaternion_to_matrix(q: ArrayLike) -> FloatArray:
    """Rotation matrices ``(N, 3, 3)`` of unit quaternions ``(N, 4)`` ``[s, v_x, v_y, v_z]``.

    Raises:
        InvalidArgumentError: If ``q`` does not have shape ``(N, 4)``.
    """
    Q = np.asarray(q, dtype=np.float64)
    if Q.ndim != 2 or Q.shape[1] != 4:
        raise InvalidArgumentError(f"quaternions must have shape (N, 4); got {Q.shape}", Q.shape)
    Q = Q / np.linalg.norm(Q, axis=1, keepdims=True)
    w, x, y, z = Q.T
    R = np.empty((Q.shape[0], 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def rotation_angle(q: ArrayLike) -> FloatArray:
    """Rotation angles ``2 arccos|s|`` in ``[0, pi]`` [rad] of quaternions ``(N, 4)``."""
    Q = np.asarray(q, dtype=np.float64)
    return np.asarray(2.0 * np.arccos(np.clip(np.abs(Q[..., 0]), 0.0, 1.0)))


def haar_angle_cdf(omega: ArrayLike) -> FloatArray:
    """CDF of the rotation angle of a Haar-random rotation, ``(omega - sin omega) / pi``."""
    w = np.asarray(omega, dtype=np.float64)
    return np.asarray((w - np.sin(w)) / math.pi)
