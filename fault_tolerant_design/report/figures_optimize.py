"""The Pareto plot of a design search (``ftd optimize --out DIR``: ``DIR/front.png``)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.report.figures import pyplot, save_png

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.design_search import Candidate, OptimizationResult

__all__ = ["plot_front"]

_Z95 = 1.959963984540054


def _xy(cands: tuple[Candidate, ...], name: str) -> tuple[np.ndarray, np.ndarray]:
    v = np.array([c.objectives[name].value for c in cands], dtype=float)
    se = np.array([c.objectives[name].se or 0.0 for c in cands], dtype=float)
    return v, se


def plot_front(result: OptimizationResult, path: str | os.PathLike[str]) -> Path:
    """Every candidate of a search in its first two objectives, the front highlighted and
    joined, 95 % intervals (``1.96 se``) where a value is a Monte Carlo estimate.

    Args:
        result: An :class:`~fault_tolerant_design.analysis.design_search.OptimizationResult`
            with at least two objectives.
        path: PNG file.

    Returns:
        The written path.

    Raises:
        InvalidArgumentError: With fewer than two objectives.
        InputFileError: If ``path`` cannot be written.
    """
    if len(result.objectives) < 2:
        raise InvalidArgumentError("a Pareto plot needs two objectives", len(result.objectives))
    ox, oy = result.objectives[0], result.objectives[1]
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    x, _ = _xy(result.candidates, ox.name)
    y, _ = _xy(result.candidates, oy.name)
    low = np.array([c.rung < result.rung for c in result.candidates])
    ax.scatter(x[~low], y[~low], s=12, c="0.55", label=f"evaluated at level {result.rung}")
    if low.any():
        ax.scatter(x[low], y[low], s=10, marker="x", c="0.75", label="screened at a lower level")
    fx, fsx = _xy(result.front, ox.name)
    fy, fsy = _xy(result.front, oy.name)
    order = np.argsort(fx)
    ax.errorbar(fx[order], fy[order], xerr=_Z95 * fsx[order], yerr=_Z95 * fsy[order], fmt="o-",
                c="C3", ms=5, lw=1, capsize=2, label=f"front ({len(result.front)})")  # fmt: skip
    ax.set_xlabel(ox.label)
    ax.set_ylabel(oy.label)
    ax.set_title(
        f"{result.family} ({result.jacobian}): {result.n_evaluated} candidates, seed {result.seed}",
        fontsize=9,
    )
    ax.legend(loc="best", fontsize=8)
    return save_png(fig, path)
