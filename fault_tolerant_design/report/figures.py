"""Figures of ``ftd reproduce`` (PNG via matplotlib's Agg backend): arm drawings and data plots.

The arm drawings are simple line drawings of DH chains computed by
:func:`fault_tolerant_design.design.dh.dh_joint_frames` (the reference's Figs 6, 12, 14, 21, 22 come
from MATLAB's Robotics Toolbox); the data plots show numbers the report computes. matplotlib is
imported lazily inside each function; files are written atomically.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design.dh import DHTable, dh_joint_frames
from fault_tolerant_design.io import atomic_write_bytes

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "draw_planar_arms",
    "draw_planar_configurations",
    "draw_spatial_arms",
    "plot_contour",
    "plot_curves",
    "pyplot",
    "save_png",
]


def pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the Agg backend, imported on first use (figures are files)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_png(fig: Figure, path: str | os.PathLike[str], *, dpi: int = 110) -> Path:
    """Write ``fig`` as a PNG atomically (no timestamp metadata: same bytes for the same figure)
    and close it.

    Raises:
        InputFileError: If ``path`` cannot be written.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    pyplot().close(fig)
    return atomic_write_bytes(path, buf.getvalue())


def _joint_points(dh: DHTable, q: ArrayLike | None = None) -> NDArray[np.float64]:
    """Origins of DH frames ``0..n`` in the base frame, ``(n + 1, 3)`` [m]."""
    return dh_joint_frames(dh, q)[..., :3, 3]


def _planar_axes(ax: Axes, pts: NDArray[np.float64], color: str = "k", label: str = "") -> None:
    ax.plot(pts[:, 0], pts[:, 1], "-", color=color, lw=2, label=label or None)
    ax.plot(pts[:-1, 0], pts[:-1, 1], "o", color=color, ms=6, mfc="white")
    ax.plot(pts[-1, 0], pts[-1, 1], "s", color=color, ms=5)


def _planar_panel(ax: Axes, r: float, title: str) -> None:
    """The base marker, equal axes of half-width ``r`` [m], the title and a grid."""
    ax.plot(0, 0, "k^", ms=9)
    ax.set_aspect("equal")
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def draw_planar_arms(
    arms: Sequence[DHTable], labels: Sequence[str], path: str | Path, *, title: str = ""
) -> Path:
    """Draw planar arms at their design configurations, one panel each (as in Figs 6, 12).

    Args:
        arms: Planar DH chains (``alpha = d = 0``).
        labels: One panel title per arm.
        path: PNG file.
        title: Figure title.

    Returns:
        ``path``.
    """
    plt = pyplot()
    n = len(arms)
    cols = min(n, 4 if n <= 8 else 5)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 3.0 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.axis("off")
            continue
        pts = _joint_points(arms[k])
        _planar_axes(ax, pts)
        _planar_panel(ax, float(np.max(np.abs(pts[:, :2]))) * 1.15 + 0.1, labels[k])
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title)
    return save_png(fig, path)


def draw_planar_configurations(
    arms: Sequence[DHTable],
    configurations: Sequence[Sequence[ArrayLike]],
    labels: Sequence[str],
    path: str | Path,
    *,
    legend: Sequence[str] = (),
    title: str = "",
) -> Path:
    """Draw each planar arm in several configurations (joint angles, not displacements), Fig 14.

    Args:
        arms: Planar DH chains.
        configurations: Per arm, a list of joint-angle vectors [rad] (absolute DH angles).
        labels: Panel titles.
        path: PNG file.
        legend: Names of the configurations (same for every panel).
        title: Figure title.

    Returns:
        ``path``.
    """
    plt = pyplot()
    colors = ["tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple"]
    n = len(arms)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3.6), squeeze=False)
    for ax, dh, qs, lab in zip(axes.flat, arms, configurations, labels, strict=True):
        r = 0.1
        for j, q in enumerate(qs):
            q = np.asarray(q, dtype=np.float64)
            if not np.all(np.isfinite(q)):
                continue
            pts = _joint_points(dh, q)
            name = legend[j] if j < len(legend) else ""
            _planar_axes(ax, pts, colors[j % len(colors)], name)
            r = max(r, float(np.max(np.abs(pts[:, :2]))) * 1.15)
        _planar_panel(ax, r, lab)
        if legend:
            ax.legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(title)
    return save_png(fig, path)


def draw_spatial_arms(
    arms: Sequence[DHTable], labels: Sequence[str], path: str | Path, *, title: str = ""
) -> Path:
    """Line drawings of spatial DH arms at their design configurations (Figs 21, 22).

    Links are drawn between consecutive DH frame origins, joint axes ``z_{i-1}`` as short red
    segments, the tool as a square.

    Args:
        arms: DH chains.
        labels: Panel titles.
        path: PNG file.
        title: Figure title.

    Returns:
        ``path``.
    """
    plt = pyplot()
    n = len(arms)
    fig = plt.figure(figsize=(4.0 * n, 4.0))
    for k, dh in enumerate(arms):
        ax = fig.add_subplot(1, n, k + 1, projection="3d")
        F = dh_joint_frames(dh)
        pts = F[:, :3, 3]
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "k-", lw=2)
        ax.plot(pts[:-1, 0], pts[:-1, 1], pts[:-1, 2], "ko", ms=4, mfc="white")
        ax.plot([pts[-1, 0]], [pts[-1, 1]], [pts[-1, 2]], "bs", ms=5)
        size = float(np.max(np.ptp(pts, axis=0))) + 0.5
        for i in range(dh.n):
            o, z = F[i, :3, 3], F[i, :3, 2]
            seg = np.stack([o - 0.12 * size * z, o + 0.12 * size * z])
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], "r-", lw=3)
        c = 0.5 * (pts.max(axis=0) + pts.min(axis=0))
        h = 0.6 * size
        ax.set_xlim(c[0] - h, c[0] + h)
        ax.set_ylim(c[1] - h, c[1] + h)
        ax.set_zlim(c[2] - h, c[2] + h)
        ax.set_xlabel("x [m]", fontsize=7)
        ax.set_ylabel("y [m]", fontsize=7)
        ax.set_zlabel("z [m]", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_title(labels[k], fontsize=9)
    if title:
        fig.suptitle(title)
    return save_png(fig, path)


def plot_curves(
    x: Sequence[ArrayLike],
    y: Sequence[ArrayLike],
    labels: Sequence[str],
    path: str | Path,
    *,
    xlabel: str,
    ylabel: str,
    title: str = "",
    styles: Sequence[str] = (),
    hlines: Sequence[tuple[float, str]] = (),
    xlim: tuple[float, float] | None = None,
) -> Path:
    """Line plot of several curves (Figs 13, 15 and the flat region of Section 4.5).

    Args:
        x: Abscissae per curve.
        y: Ordinates per curve.
        labels: Legend entries.
        path: PNG file.
        xlabel: x-axis label with units.
        ylabel: y-axis label.
        title: Title.
        styles: matplotlib format strings per curve.
        hlines: Horizontal reference lines ``(value, label)``.
        xlim: Optional x range.

    Returns:
        ``path``.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for k, (xx, yy, lab) in enumerate(zip(x, y, labels, strict=True)):
        st = styles[k] if k < len(styles) else "-"
        ax.plot(np.asarray(xx), np.asarray(yy), st, label=lab, lw=1.5)
    for v, lab in hlines:
        ax.axhline(v, color="gray", ls=":", lw=1, label=lab)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return save_png(fig, path)


def plot_contour(
    x: ArrayLike,
    y: ArrayLike,
    z: ArrayLike,
    path: str | Path,
    *,
    xlabel: str,
    ylabel: str,
    zlabel: str,
    title: str = "",
) -> Path:
    """Filled contour plot of ``z[j, i]`` over ``x[i]``, ``y[j]`` (Figs 16, 17).

    Returns:
        ``path``.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 4.4))
    Z = np.ma.masked_invalid(np.asarray(z, dtype=np.float64))
    cs = ax.contourf(np.asarray(x), np.asarray(y), Z, levels=24, cmap="viridis")
    fig.colorbar(cs, ax=ax, label=zlabel)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    return save_png(fig, path)
