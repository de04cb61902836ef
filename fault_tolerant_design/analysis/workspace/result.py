"""The result of the Monte Carlo workspace estimate: ``V_r``, ``W_K``, their standard errors.

:class:`WorkspaceResult` is what :func:`~fault_tolerant_design.analysis.workspace.estimate.estimate_workspace`
returns (Section 6.4 of the reference, eq 83).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray

__all__ = [
    "WorkspaceResult",
    "fault_tolerant_fraction",
    "meets_threshold",
]


def meets_threshold(max_K: FloatArray, threshold: float) -> NDArray[np.bool_]:
    """Where the best value found is ``>= threshold`` (``gamma K_max``), with a relative slack
    of ``1e-12`` (a value that equals the threshold up to rounding counts); ``nan`` never does.

    The one fault-tolerance verdict of a point: :func:`fault_tolerant_fraction` and the maps.
    """
    return np.nan_to_num(max_K, nan=-np.inf) >= threshold * (1 - 1e-12)


def fault_tolerant_fraction(
    reachable: NDArray[np.bool_], max_K: FloatArray, threshold: float
) -> tuple[int, int, float, float]:
    """The ``W_K`` rule: counts, ``W_K = n_f / n_r`` and its binomial standard error (Section 6.4).

    A reachable point is fault tolerant when its best value over all manifolds is
    ``>= threshold`` (``gamma K_max``, with a relative slack of ``1e-12``). The one rule of both
    the running progress estimate and the final :class:`WorkspaceResult`.

    Args:
        reachable: Per point, whether it is reachable ``(P,)``.
        max_K: Per point, the best value found ``(P,)`` (``nan`` where unreachable).
        threshold: ``gamma k_max``.

    Returns:
        ``(n_r, n_f, W_K, W_K_stderr)``; ``W_K`` and its error are ``nan`` if ``n_r = 0``.
    """
    nr = int(reachable.sum())
    nf = int((reachable & meets_threshold(max_K, threshold)).sum())
    w = nf / nr if nr else math.nan
    return nr, nf, w, math.sqrt(w * (1 - w) / nr) if nr else math.nan


@dataclass(frozen=True)
class WorkspaceResult:
    """Monte Carlo estimate of the reachable volume and the fault-tolerant fraction.

    Attributes:
        R_max: Maximum reach [m].
        radius: Radius of the sampling ball, ``1.1 R_max`` [m].
        V_r: Reachable volume (eq 83) [m^3].
        V_r_stderr: Its standard error [m^3].
        W_K: Fault-tolerant fraction ``n_f / n_r`` (``nan`` if nothing is reachable).
        W_K_stderr: Its standard error.
        n_points: Monte Carlo points evaluated.
        n_points_requested: Points asked for (``> n_points`` for an interrupted run).
        n_reachable: ``n_r``.
        n_fault_tolerant: ``n_f``.
        n_cloud: Size of the configuration cloud.
        n_starts: Seed cap per point (``effort * seeds_per_effort``).
        effort: Search effort multiplier.
        manifolds_per_point: Mean number of distinct manifolds found per reachable point.
        capped_fraction: Fraction of reachable points whose search stopped on the effort cap.
        gamma: Threshold fraction.
        k_max: ``K_max`` (the threshold is ``gamma k_max``).
        seed: The seed used.
        seconds: Wall time so far [s].
        complete: Whether all requested points were evaluated.
        points: The evaluated points ``(n_points, 3)`` [m].
        reachable: ``(n_points,)`` bool.
        max_K: Largest ``K`` found at each point ``(n_points,)`` (``nan`` if unreachable).
        manifolds: Distinct manifolds found per point ``(n_points,)``.
        capped: Per point, whether its search stopped on the cap ``(n_points,)``.
        timings: How the run went (backend, workers, chunks computed / loaded from a
            checkpoint / found corrupt, set-up, start-up and execution seconds); with
            ``seconds`` the only part of :meth:`to_dict` that varies between runs of a job.
        measure: The local measure (``"k"``, ``"relative-manipulability"`` or
            ``callable:<name>``); ``W_K``, ``k_max`` and ``max_K`` are in its terms.
        search: The manifold search, ``"converged"`` or ``"reference"`` (Section 6.4.2's five
            nearest cloud seeds per point).
    """

    R_max: float
    radius: float
    V_r: float
    V_r_stderr: float
    W_K: float
    W_K_stderr: float
    n_points: int
    n_points_requested: int
    n_reachable: int
    n_fault_tolerant: int
    n_cloud: int
    n_starts: int
    effort: int
    manifolds_per_point: float
    capped_fraction: float
    gamma: float
    k_max: float
    seed: int
    seconds: float
    complete: bool
    points: FloatArray = field(repr=False)
    reachable: NDArray[np.bool_] = field(repr=False)
    max_K: FloatArray = field(repr=False)
    manifolds: NDArray[np.int64] = field(repr=False)
    capped: NDArray[np.bool_] = field(repr=False)
    timings: dict[str, Any] = field(default_factory=dict, repr=False)
    measure: str = "k"
    search: str = "converged"

    @property
    def W_K_pct(self) -> float:
        """``W_K`` in percent."""
        return 100.0 * self.W_K

    @property
    def W_K_stderr_pct(self) -> float:
        """Standard error of ``W_K`` in percent points."""
        return 100.0 * self.W_K_stderr

    @property
    def W_K_ci95_pct(self) -> tuple[float, float]:
        """Normal-approximation 95 % interval of ``W_K`` in percent."""
        return (
            self.W_K_pct - 1.96 * self.W_K_stderr_pct,
            self.W_K_pct + 1.96 * self.W_K_stderr_pct,
        )

    @property
    def V_r_ci95(self) -> tuple[float, float]:
        """95 % interval of ``V_r`` [m^3]."""
        return (self.V_r - 1.96 * self.V_r_stderr, self.V_r + 1.96 * self.V_r_stderr)

    def to_dict(self) -> dict[str, Any]:
        """The summary of ``ftd workspace --json`` (no per-point arrays; wall time under
        ``timings``)."""
        return {
            "R_max": self.R_max,
            "V_r": self.V_r,
            "V_r_stderr": self.V_r_stderr,
            "V_r_ci95": list(self.V_r_ci95),
            "W_K_pct": self.W_K_pct,
            "W_K_stderr_pct": self.W_K_stderr_pct,
            "W_K_ci95_pct": list(self.W_K_ci95_pct),
            "n_points": self.n_points,
            "n_points_requested": self.n_points_requested,
            "n_reachable": self.n_reachable,
            "n_fault_tolerant": self.n_fault_tolerant,
            "n_cloud": self.n_cloud,
            "n_starts": self.n_starts,
            "effort": self.effort,
            "manifolds_per_point": self.manifolds_per_point,
            "capped_fraction": self.capped_fraction,
            "gamma": self.gamma,
            "k_max": self.k_max,
            "measure": self.measure,
            "search": self.search,
            "radius": self.radius,
            "seed": self.seed,
            "complete": self.complete,
            "timings": {**self.timings, "seconds": self.seconds},
        }
