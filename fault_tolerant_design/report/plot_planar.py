"""Plots of the planar global analysis (Figs 7-11, 13, 15 of the reference), PNG via matplotlib.

matplotlib is imported lazily (Agg backend) inside each function; files are written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.report.figures import pyplot, save_png

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.planar.global_analysis import PlanarAnalysis

__all__ = ["plot_planar_analysis", "plot_planar_comparison"]


def plot_planar_analysis(
    analysis: PlanarAnalysis,
    path: str | Path,
    *,
    title: str | None = None,
    show_sigma: bool = True,
    show_local: bool = False,
) -> Path:
    """Max ``K`` versus distance with each failure set's ``sigma`` at the maximiser (Figs 7-11).

    Args:
        analysis: Result of :func:`~fault_tolerant_design.analysis.planar.global_analysis.analyze_planar`.
        path: Destination PNG file.
        title: Plot title.
        show_sigma: Also plot ``sigma_2`` of every failure set at the maximising configuration.
        show_local: Also plot ``K`` along the locally followed configuration (Fig 15).

    Returns:
        The written path.

    Raises:
        InputFileError: If the destination directory does not exist.
    """
    plt = pyplot()
    c = analysis.curve
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for a, b in analysis.ft_intervals:
        ax.axvspan(a, b, color="0.92", zorder=0)
    ax.plot(c.distance, c.K_max, "k-", lw=2, label=r"max $\mathcal{K}$")
    if show_sigma:
        for j, fs in enumerate(c.failure_sets.tolist()):
            lab = r"$^{" + ",".join(map(str, fs)) + r"}\sigma_2$"
            ax.plot(c.distance, c.sigma_after_failure[:, j], "--", lw=1, label=lab)
    if show_local:
        ax.plot(
            c.distance, analysis.K_local, ":", color="tab:red", lw=1.5, label="followed locally"
        )
    ax.axhline(analysis.K_design, color="0.4", lw=0.8)
    ax.axvline(analysis.design_distance, color="0.4", lw=0.8, ls=":")
    for s in analysis.algorithmic_singularities:
        ax.axvline(s, color="tab:red", lw=0.8, ls="-.")
    ax.set_xlabel("distance from the base [m]")
    ax.set_ylabel(r"$\mathcal{K}$, $\sigma_2$ after failure [m/rad]")
    ax.set_xlim(analysis.inner_radius, analysis.reach)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title)
    ax.legend(fontsize=7, ncol=2, loc="upper right")
    return save_png(fig, path, dpi=120)


def plot_planar_comparison(
    analyses: Sequence[PlanarAnalysis],
    labels: Sequence[str],
    path: str | Path,
    *,
    title: str | None = None,
) -> Path:
    """Max ``K`` versus distance of several arms on one axis (Fig 13, Fig 15).

    Raises:
        InputFileError: If the destination directory does not exist.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for a, lab in zip(analyses, labels, strict=True):
        ax.plot(a.curve.distance, a.curve.K_max, lw=1.8, label=lab)
    if analyses:
        ax.axhline(float(np.mean([a.K_design for a in analyses])), color="0.4", lw=0.8)
    ax.set_xlabel("distance from the base [m]")
    ax.set_ylabel(r"max $\mathcal{K}$ [m/rad]")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title)
    ax.legend(fontsize=8)
    return save_png(fig, path, dpi=120)
