"""Figures of the 7R design sections: Figure 32 (R_max of all column orders) and the Section 7.4.2
sizing and d7 sweeps (PNG via matplotlib's Agg backend)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.report.figures import pyplot, save_png

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["plot_d7_sweep", "plot_figure_32", "plot_sizing"]


def _finish(fig: Figure, ax: Axes, path: Path) -> Path:
    """Legend, grid, then the package's one PNG writer (atomic, deterministic bytes)."""
    ax.legend()
    ax.grid(alpha=0.3)
    return save_png(fig, path)


def plot_figure_32(curves: dict[str, np.ndarray], path: Path) -> Path:
    """Figure 32: sorted R_max against the permutation index, one curve per Jacobian."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, R in curves.items():
        ax.plot(np.arange(1, len(R) + 1), np.sort(R), label=label)
    ax.set_xlabel("permutation index (sorted by R_max)")
    ax.set_ylabel("R_max [m]")
    ax.set_title("Figure 32: maximum reach of all 7! column orders")
    return _finish(fig, ax, path)


def plot_sizing(
    a: np.ndarray, d7: np.ndarray, mean: np.ndarray, err: np.ndarray, target: float, path: Path
) -> Path:
    """Eq 113: mean sigma_ave (with 2 standard errors) against d7 / a for a = 1, 2, 3."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for av in np.unique(a):
        k = a == av
        ax.errorbar(
            d7[k] / av * 100, mean[k], yerr=2 * err[k], marker="o", ms=3, label=f"a = {av:g}"
        )
    ax.axhline(target, color="k", ls="--", lw=1, label="sigma_ave of (98)")
    ax.set_xlabel("d7 [% of a]")
    ax.set_ylabel("mean sigma_ave (eq 113)")
    ax.set_title("Section 7.4.2 sizing (error bars: 2 standard errors)")
    return _finish(fig, ax, path)


def plot_d7_sweep(d7: np.ndarray, K: np.ndarray, K_half: np.ndarray, path: Path) -> Path:
    """Eq 115: best K at the K + I ascent end points against d7, at two search efforts."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(d7, K, "o-", label="full effort")
    ax.plot(d7, K_half, "x--", label="half effort, independent cloud")
    ax.set_xlabel("d7 [m] (a = 2)")
    ax.set_ylabel("best K")
    ax.set_title("Section 7.4.2 d7 sweep (eq 115)")
    return _finish(fig, ax, path)
