"""Monte Carlo estimates of the four 6-D volumes from chunk partials (eqs 101, 107-112).

:func:`sum_partials` adds the summable parts of the partials of
:func:`~fault_tolerant_design.analysis.volumes.estimate.volume_chunk` (any order); :func:`result_from`
turns them into a :class:`VolumeResult`: volumes, percentages of their maxima and 95 %
half-widths (normal interval of the mean over positions).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from fault_tolerant_design.analysis.selfmotion.objective import measure_name
from fault_tolerant_design.analysis.volumes.orientations import V_O_MAX
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.volumes.chunks import VolumeContext

__all__ = ["VOLUME_KEYS", "VolumeResult", "result_from", "sum_partials"]

#: The four volumes, in Table 15's order.
VOLUME_KEYS: tuple[str, ...] = ("V_r", "V_FT3d", "V_6d", "V_FT")
_Z95 = 1.959963984540054


def sum_partials(partials: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Sum the summable parts of chunk partials (any order) and stack the raw samples."""
    if not partials:
        return {
            "n": 0,
            "sum": np.zeros(4),
            "sumsq": np.zeros(4),
            "positions": np.zeros((0, 3)),
            "values": np.zeros((0, 4)),
        }
    order = np.argsort([int(p["index"][0]) for p in partials])
    ps = [partials[i] for i in order]
    return {
        "n": int(sum(int(p["n"][0]) for p in ps)),
        "sum": np.sum([p["sum"] for p in ps], axis=0),
        "sumsq": np.sum([p["sumsq"] for p in ps], axis=0),
        "positions": np.concatenate([p["positions"] for p in ps]),
        "values": np.concatenate([p["values"] for p in ps]),
    }


# --------------------------------------------------------------------------- the result


@dataclass(frozen=True)
class VolumeResult:
    """The four volumes of one arm with their 95 % intervals.

    Attributes:
        robot: Arm name.
        algorithm: ``"A"`` or ``"B"``.
        technique: How ``K`` was maximised.
        R_max: Maximum reach [m].
        radius: Sampling radius ``1.1 R_max`` [m].
        volumes: Absolute volumes: ``V_r``, ``V_FT3d`` [m^3], ``V_6d``, ``V_FT`` [m^3 rad^3].
        ci95: 95 % half-widths of ``volumes`` (same units).
        pct: Percentages of the maxima ``4/3 pi R_max^3`` (times ``pi^2`` for 6-D).
        ci95_pct: 95 % half-widths of ``pct`` [percentage points].
        points: Positions evaluated ``N_p``.
        orientations: ``N_o`` per position.
        k_threshold: Threshold (0: ``K > 0``).
        n_starts: Seeds per pose.
        seed: The seed.
        seconds: Wall time [s].
        complete: False for an interrupted (partial) run.
        positions: ``(N_p, 3)`` sampled positions [m].
        values: ``(N_p, 4)`` per-position ``r, t, o, f`` (see the module docstring).
        timings: How the run went (backend, workers, chunks computed / loaded / corrupt,
            start-up and execution seconds); with ``seconds`` the only part of
            :meth:`to_dict` that varies between runs of the same job.
        measure: Name of the local measure thresholded (``"k"``: ``K``).
        target_ci: The adaptive run's target half-width [percentage points] (``None``: a
            fixed number of points).
        target_reached: Whether every half-width reached ``target_ci``; False for a run that
            stopped at its sample cap (``max_points``) without reaching it (``None``: fixed).
    """

    robot: str
    algorithm: str
    technique: str
    R_max: float
    radius: float
    volumes: dict[str, float]
    ci95: dict[str, float]
    pct: dict[str, float]
    ci95_pct: dict[str, float]
    points: int
    orientations: int
    k_threshold: float
    n_starts: int
    seed: int
    seconds: float
    complete: bool
    positions: FloatArray = field(repr=False)
    values: FloatArray = field(repr=False)
    timings: dict[str, Any] = field(default_factory=dict, repr=False)
    measure: str = "k"
    target_ci: float | None = None
    target_reached: bool | None = None

    @property
    def max_ci95_pct(self) -> float:
        """Largest 95 % half-width over the four percentages."""
        return max(self.ci95_pct.values()) if self.ci95_pct else math.inf

    def to_dict(self) -> dict[str, Any]:
        """The JSON contract of ``ftd volumes --json``."""
        d: dict[str, Any] = {"robot": self.robot, "R_max": self.R_max}
        for k in VOLUME_KEYS:
            d[f"{k}_pct"] = self.pct[k]
        d.update({k: self.volumes[k] for k in VOLUME_KEYS})
        d["ci95_pct"] = {f"{k}_pct": self.ci95_pct[k] for k in VOLUME_KEYS}
        d["ci95"] = {k: self.ci95[k] for k in VOLUME_KEYS}
        d.update(
            points=self.points,
            orientations=self.orientations,
            algorithm=self.algorithm,
            technique=self.technique,
            k_threshold=self.k_threshold,
            measure=self.measure,
            n_starts=self.n_starts,
            seed=self.seed,
            partial=not self.complete,
            timings={**self.timings, "seconds": self.seconds},
        )
        if self.target_ci is not None:
            d.update(target_ci=self.target_ci, target_reached=self.target_reached)
        return d


def result_from(
    ctx: VolumeContext, combined: dict[str, Any], *, seconds: float = 0.0, complete: bool = True
) -> VolumeResult:
    """Estimates, 95 % intervals and percentages from combined chunk partials.

    Args:
        ctx: The :class:`~fault_tolerant_design.analysis.volumes.chunks.VolumeContext` of the run.
        combined: The output of :func:`sum_partials`.
        seconds: Wall time to record [s].
        complete: False for a partial (interrupted) run.

    Raises:
        InvalidArgumentError: If no position was evaluated.
    """
    n = int(combined["n"])
    if n < 1:
        raise InvalidArgumentError("no positions evaluated", n)
    mean = np.asarray(combined["sum"]) / n
    var = np.maximum(np.asarray(combined["sumsq"]) / n - mean**2, 0.0) * n / max(n - 1, 1)
    hw = _Z95 * np.sqrt(var / n)
    ball = 4.0 / 3.0 * math.pi * ctx.radius**3
    full = 4.0 / 3.0 * math.pi * ctx.R_max**3
    scale = np.array([ball, ball, ball * V_O_MAX, ball * V_O_MAX])
    vmax = np.array([full, full, full * V_O_MAX, full * V_O_MAX])
    vol, ci = mean * scale, hw * scale
    return VolumeResult(
        robot=ctx.robot_name,
        algorithm=ctx.algorithm,
        technique=ctx.technique,
        R_max=ctx.R_max,
        radius=ctx.radius,
        volumes={k: float(v) for k, v in zip(VOLUME_KEYS, vol, strict=True)},
        ci95={k: float(v) for k, v in zip(VOLUME_KEYS, ci, strict=True)},
        pct={k: float(v) for k, v in zip(VOLUME_KEYS, 100 * vol / vmax, strict=True)},
        ci95_pct={k: float(v) for k, v in zip(VOLUME_KEYS, 100 * ci / vmax, strict=True)},
        points=n,
        orientations=ctx.n_orientations,
        k_threshold=ctx.k_threshold,
        n_starts=ctx.n_starts,
        seed=ctx.seed,
        seconds=seconds,
        complete=complete,
        positions=np.asarray(combined["positions"]),
        values=np.asarray(combined["values"]),
        measure=measure_name(ctx.measure),
    )
