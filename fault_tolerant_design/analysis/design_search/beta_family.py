"""The beta family of 4R positioning arms (Chapter 6) as a design-search family.

:class:`PositioningFamily`: continuous ``beta_1 .. beta_4``, each arm through the DH solver,
``W_K`` of the Monte Carlo workspace (Section 6.4) or the fault-tolerant share of a task region
(:mod:`.task`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any, ClassVar

import numpy as np
import optuna
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.design_search.beta import evaluate_design
from fault_tolerant_design.analysis.design_search.families import Family
from fault_tolerant_design.analysis.design_search.task import TaskRegion
from fault_tolerant_design.analysis.workspace.chunks import evaluate_chunk, workspace_setup
from fault_tolerant_design.analysis.workspace.result import fault_tolerant_fraction
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.positioning import positioning_design
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["PositioningFamily"]


class PositioningFamily(Family):
    """The beta family of 4R positioning arms of eq (46) (Chapter 6): ``beta_1 .. beta_4`` in
    ``[0, 360)`` degrees, each arm through the DH solver
    (:func:`~fault_tolerant_design.design.positioning.positioning_design`).

    Objectives: ``ft`` the Monte Carlo fault-tolerant fraction ``W_K`` [%] with its standard
    error (:func:`~fault_tolerant_design.analysis.design_search.beta.evaluate_design`, Section
    6.4), ``reach`` the arm's maximum reach [m], ``size`` the total link length [m]. With a task
    region (:mod:`.task`) ``ft`` is the share of the region's points that are fault tolerant and
    ``coverage`` the share the arm reaches [%] (same search and threshold as ``W_K``). Fidelity
    levels set the workspace points and the cloud.
    """

    name = "positioning"
    objective_names = ("ft", "reach", "size", "coverage")
    #: ``(n_points, n_cloud)`` of the workspace estimate at each fidelity level.
    RUNG_SETTINGS: ClassVar[tuple[tuple[int, int], ...]] = (
        (40, 4000),
        (150, 15000),
        (600, 40000),
        (2000, 50000),
    )
    rungs = len(RUNG_SETTINGS)
    default_rung = 1
    chunk = 1
    task = "position"
    halving_objectives = ("ft", "coverage")

    def __init__(
        self, jacobian: str | ArrayLike | None = None, task: TaskRegion | None = None
    ) -> None:
        if jacobian is not None and not (isinstance(jacobian, str) and jacobian == "eq46"):
            raise InvalidArgumentError(
                f"the positioning family is the beta family of eq46; got jacobian {jacobian!r}",
                jacobian,
            )
        super().__init__("eq46")
        self.region = task

    def space(self) -> dict[str, optuna.distributions.BaseDistribution]:
        return {f"beta{i}": optuna.distributions.FloatDistribution(0.0, 360.0) for i in range(1, 5)}

    @staticmethod
    def _beta(params: Mapping[str, Any]) -> NDArray[np.float64]:
        return np.radians([float(params[f"beta{i}"]) for i in range(1, 5)])

    def design(self, params: Mapping[str, Any]) -> dict[str, Any]:
        return {"beta_deg": [float(params[f"beta{i}"]) for i in range(1, 5)]}

    def dh(self, params: Mapping[str, Any]) -> DHTable:
        return positioning_design(self._beta(params)).dh

    def evaluate(
        self, params: Sequence[Mapping[str, Any]], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        vals = np.full((len(params), len(names)), np.nan)
        se = np.zeros_like(vals)
        n_points, n_cloud = self.RUNG_SETTINGS[rung]
        for r, p in enumerate(params):
            dh = self.dh(p)
            table = {"size": (float(np.abs(dh.a).sum() + np.abs(dh.d).sum()), 0.0)}
            if self.region is not None:
                table.update(_in_region(self.region, dh, n_points, n_cloud, seed))
            elif "ft" in names or "reach" in names or "coverage" in names:
                w = evaluate_design(self._beta(p), n_points=n_points, n_cloud=n_cloud, seed=seed)
                table["ft"] = (100.0 * w.W_K, 100.0 * w.W_K_stderr)
                table["reach"] = (float(w.R_max), 0.0)
                table["coverage"] = (math.nan, math.nan)  # no region
            vals[r] = [table[nm][0] for nm in names]
            se[r] = [table[nm][1] for nm in names]
        return vals, se


def _in_region(
    region: TaskRegion, dh: DHTable, n_points: int, n_cloud: int, seed: int
) -> dict[str, tuple[float, float]]:
    """``ft`` and ``coverage`` [%] of the task region, and ``reach``: the ``W_K`` search
    on the region's points instead of the ball's."""
    setup = workspace_setup(dh, n_points=n_points, n_cloud=n_cloud, seed=seed)
    setup = replace(setup, points=region.sample(n_points, seed))
    chunks = [evaluate_chunk(setup, i) for i in range(setup.n_chunks)]
    reach = np.concatenate([c.reachable for c in chunks])
    maxk = np.concatenate([c.max_K for c in chunks])
    nr, nf, _w, _se = fault_tolerant_fraction(reach, maxk, setup.threshold)
    N = len(reach)
    sampled = region.points is None  # a given list of points has no sampling error

    def pct(k: int) -> tuple[float, float]:
        p = k / N
        return 100.0 * p, 100.0 * math.sqrt(p * (1 - p) / N) if sampled else 0.0

    return {"ft": pct(nf), "coverage": pct(nr), "reach": (float(setup.cloud.R_max), 0.0)}
