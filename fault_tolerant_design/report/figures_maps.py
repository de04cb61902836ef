"""Slices of a fault-tolerance map (``ftd map --plot``): PNG through matplotlib's Agg backend.

Three panels, the coordinate planes through the base origin (the voxel layer nearest each),
coloured by the best ``K`` of each reachable voxel (full task: the share of fault-tolerant
orientations ``ft_index``); unreachable voxels stay white, fault-tolerant ones are outlined.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.report.figures import pyplot, save_png

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.maps.result import FaultToleranceMap

__all__ = ["plot_map_slices"]


def plot_map_slices(m: FaultToleranceMap, path: str | os.PathLike[str], *, title: str = "") -> Path:
    """Write the three axis slices of ``m`` through the origin as a PNG; returns the path.

    Raises:
        InputFileError: If the file cannot be written.
    """
    plt = pyplot()
    shape = m.grid.shape
    full = m.task == "full"
    value = np.where(m.reachable, m.ft_index if full else m.K, np.nan).reshape(shape)
    ft = (m.reachable & m.fault_tolerant).reshape(shape)
    lo = m.grid.origin - 0.5 * m.resolution
    hi = lo + m.resolution * np.asarray(shape)
    vmax = (
        100.0 if full else max(float(np.nanmax(value)) if np.isfinite(value).any() else 1.0, 1e-9)
    )
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8), constrained_layout=True)
    names = "xyz"
    image = None
    for ax, normal in zip(axes, (2, 1, 0), strict=True):
        u, v = [c for c in range(3) if c != normal]
        k = int(np.argmin(np.abs(m.grid.origin[normal] + m.resolution * np.arange(shape[normal]))))
        sl = np.take(value, k, axis=normal)
        fl = np.take(ft, k, axis=normal)
        image = ax.imshow(sl.T, origin="lower", extent=(lo[u], hi[u], lo[v], hi[v]),
                          cmap="viridis", vmin=0.0, vmax=vmax, interpolation="nearest")  # fmt: skip
        if fl.any() and not fl.all() and min(fl.shape) > 1:
            cu = m.grid.origin[u] + m.resolution * np.arange(shape[u])
            cv = m.grid.origin[v] + m.resolution * np.arange(shape[v])
            ax.contour(cu, cv, fl.T.astype(float), levels=[0.5], colors="red", linewidths=0.8)
        ax.set_xlabel(f"{names[u]} [m]")
        ax.set_ylabel(f"{names[v]} [m]")
        ax.set_title(f"{names[normal]} = {m.grid.origin[normal] + k * m.resolution:+.2f} m")
    if image is not None:
        fig.colorbar(image, ax=list(axes), shrink=0.8,
                     label="fault-tolerant orientations [%]" if full else "best K")  # fmt: skip
    t = m.totals()
    fig.suptitle(
        f"{title or m.robot} ({m.task} task, {m.resolution:g} m voxels): fault tolerant "
        f"(K >= {m.k_threshold:g}, red outline) {100 * t.fault_tolerant_fraction:.1f} % of "
        f"V_r = {t.V_r:.3g} m^3"
    )
    return save_png(fig, path)
