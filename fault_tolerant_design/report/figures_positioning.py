"""Figures of Chapter 6: link parameters over (beta_1, beta_2) (Figs 16-17), workspace sections (Fig 23).

PNG files through matplotlib's Agg backend, written atomically. matplotlib is imported on first
use only.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.design.positioning import positioning_design
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.report.figures import pyplot, save_png
from fault_tolerant_design.validation import finite_float

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.workspace.result import WorkspaceResult

__all__ = [
    "link_parameter_grid",
    "plot_link_parameters",
    "plot_workspace_sections",
]


def link_parameter_grid(
    resolution_deg: float = 5.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``alpha_1`` and ``a_1`` of the family over a ``(beta_1, beta_2)`` grid (Figs 16-17).

    ``alpha_1`` and ``a_1`` depend on the first two axes only (eqs 75-76), so ``beta_3`` and
    ``beta_4`` are fixed (at 0). The DH solver's ``"positive"`` convention gives
    ``alpha_1`` in ``[0, 180]`` degrees; ``|a_1|`` is the distance between the axes.

    Args:
        resolution_deg: Grid step [deg], in ``(0, 90]``.

    Returns:
        ``(beta1_deg (B,), beta2_deg (B,), alpha1_deg (B, B), a1 (B, B) [m])`` with rows
        indexed by ``beta_2`` and columns by ``beta_1``.

    Raises:
        InvalidArgumentError: If ``resolution_deg`` is out of range.
    """
    finite_float(resolution_deg, "resolution_deg", minimum=0.0, maximum=90.0, open_minimum=True)
    b = np.arange(0.0, 360.0 + 1e-9, float(resolution_deg))
    alpha = np.empty((b.size, b.size))
    a1 = np.empty((b.size, b.size))
    for i, b2 in enumerate(b):
        for j, b1 in enumerate(b):
            dh = positioning_design(np.deg2rad([b1, b2, 0.0, 0.0]), convention="positive").dh
            alpha[i, j] = np.rad2deg(dh.alpha[0])
            a1[i, j] = abs(dh.a[0])
    return b, b.copy(), alpha, a1


def plot_link_parameters(
    directory: str | os.PathLike[str], *, resolution_deg: float = 5.0
) -> tuple[Path, Path]:
    """Write Fig 16 (``alpha_1``) and Fig 17 (``a_1``) over ``(beta_1, beta_2)`` as PNG.

    Args:
        directory: Output folder (created if needed); files ``fig16_alpha1.png`` and
            ``fig17_a1.png``.
        resolution_deg: Grid step [deg].

    Returns:
        The two paths.

    Raises:
        InvalidArgumentError: If ``resolution_deg`` is out of range.
    """
    plt = pyplot()

    b1, b2, alpha, a1 = link_parameter_grid(resolution_deg)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for data, label, fname, title in (
        (alpha, r"$\alpha_1$ [deg]", "fig16_alpha1.png", r"Fig. 16: link twist $\alpha_1$"),
        (a1, r"$a_1$ [m]", "fig17_a1.png", r"Fig. 17: link length $a_1$"),
    ):
        fig = plt.figure(figsize=(6.4, 5.0))
        ax = fig.add_subplot(projection="3d")
        B1, B2 = np.meshgrid(b1, b2)
        ax.plot_surface(B1, B2, data, cmap="viridis", linewidth=0, antialiased=True)
        ax.set_xlabel(r"$\beta_1$ [deg]")
        ax.set_ylabel(r"$\beta_2$ [deg]")
        ax.set_zlabel(label)
        ax.set_title(title)
        paths.append(save_png(fig, out / fname))
    return paths[0], paths[1]


def plot_workspace_sections(
    result: WorkspaceResult,
    path: str | os.PathLike[str],
    *,
    slab: float = 0.08,
    title: str = "",
) -> Path:
    """Cross-sections of a Monte Carlo workspace estimate (as Fig 23), PNG.

    The three coordinate planes through the base origin; each panel shows the evaluated points
    within ``slab * radius`` of the plane: reachable (blue) and fault tolerant (yellow).

    Args:
        result: A :class:`~fault_tolerant_design.analysis.workspace.result.WorkspaceResult`.
        path: Output file.
        slab: Half-thickness of each section as a fraction of the sampling radius, in (0, 1).
        title: Figure title prefix.

    Returns:
        The path written.

    Raises:
        InvalidArgumentError: If ``slab`` is out of range.
    """
    if not (0 < slab < 1):
        raise InvalidArgumentError(f"slab must be in (0, 1); got {slab!r}", slab)
    plt = pyplot()

    X = result.points
    reach = result.reachable
    ft = reach & (np.nan_to_num(result.max_K, nan=-np.inf) >= result.gamma * result.k_max)
    h = slab * result.radius
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.6))
    names = "xyz"
    for ax, normal in zip(axes, (2, 1, 0), strict=True):
        u, v = [c for c in range(3) if c != normal]
        sel = np.abs(X[:, normal]) <= h
        r_only = sel & reach & ~ft
        ax.scatter(X[r_only, u], X[r_only, v], s=5, c="tab:blue", label="reachable")
        ax.scatter(X[sel & ft, u], X[sel & ft, v], s=5, c="gold", label="fault tolerant")
        ax.set_aspect("equal")
        ax.set_xlim(-result.radius, result.radius)
        ax.set_ylim(-result.radius, result.radius)
        ax.set_xlabel(f"{names[u]} [m]")
        ax.set_ylabel(f"{names[v]} [m]")
        ax.set_title(f"|{names[normal]}| <= {h:.2f} m")
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle(
        f"{title}  W_K = {result.W_K_pct:.1f} +- {result.W_K_stderr_pct:.1f} %, "
        f"V_r = {result.V_r:.0f} +- {result.V_r_stderr:.0f} m^3 "
        f"(N = {result.n_points}, seed {result.seed})"
    )
    fig.tight_layout()
    return save_png(fig, path)
