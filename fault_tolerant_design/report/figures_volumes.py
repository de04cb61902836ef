"""Figures of Chapter 7's global analysis: Figures 26, 29, 30, 31, 34, 35, 38 and Appendix F.

PNG files through matplotlib's Agg backend, written atomically; matplotlib is imported on first
use only. Every Monte Carlo figure shows its 95 % interval (a band or the sample count).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.report.figures import pyplot, save_png

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.volumes.result import VolumeResult
    from fault_tolerant_design.analysis.volumes.trajectory import ManifoldSwitch, TrajectoryResult

__all__ = [
    "plot_convergence",
    "plot_manifold_sizes",
    "plot_manifold_switch",
    "plot_trajectory",
    "plot_trajectory_axes",
    "plot_volume_cloud",
]

_Z95 = 1.959963984540054


def plot_convergence(result: VolumeResult, path: str | os.PathLike[str], key: str = "V_FT") -> Path:
    """Figure 26: a volume's running estimate [% of max] vs samples, with its 95 % band.

    Args:
        result: A :class:`~fault_tolerant_design.analysis.volumes.result.VolumeResult`.
        path: PNG file.
        key: ``"V_r"``, ``"V_FT3d"``, ``"V_6d"`` or ``"V_FT"``.
    """
    col = {"V_r": 0, "V_FT3d": 1, "V_6d": 2, "V_FT": 3}[key]
    v = result.values[:, col]
    n = np.arange(1, v.size + 1)
    scale = 100.0 * (result.radius / result.R_max) ** 3
    mean = np.cumsum(v) / n
    var = np.maximum(np.cumsum(v**2) / n - mean**2, 0.0) * n / np.maximum(n - 1, 1)
    hw = _Z95 * np.sqrt(var / n)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.fill_between(n, scale * (mean - hw), scale * (mean + hw), alpha=0.3, label="95 % interval")
    ax.plot(n, scale * mean, lw=1.2, label=f"{key} running estimate")
    ax.set_xscale("log")
    ax.set_xlabel("positions sampled")
    ax.set_ylabel(f"{key} [% of max]")
    ax.set_title(f"{result.robot}: {key} vs samples (alg. {result.algorithm}, seed {result.seed})")
    ax.legend(loc="best", fontsize=8)
    return save_png(fig, path)


def plot_manifold_sizes(
    traces: Sequence[NDArray[np.float64]], path: str | os.PathLike[str], title: str = ""
) -> Path:
    """Figure 29: each manifold's distance from its start vs arc length [deg].

    Args:
        traces: Closed or open traces, each ``(L, n)`` joint angles [rad] along one manifold.
        path: PNG file.
        title: Title (the count of manifolds is appended).
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for i, q in enumerate(traces):
        d = np.linalg.norm(wrap_angle(q[1:] - q[:-1]), axis=1)
        arc = np.degrees(np.concatenate([[0.0], np.cumsum(d)]))
        dist = np.degrees(np.linalg.norm(wrap_angle(q - q[0]), axis=1))
        ax.plot(arc, dist, lw=1.0, label=f"manifold {i + 1}")
    ax.set_xlabel("arc length along the manifold [deg]")
    ax.set_ylabel("|q - q_start| [deg]")
    ax.set_title(f"{title} ({len(traces)} manifolds)")
    ax.legend(fontsize=7)
    return save_png(fig, path)


def plot_trajectory(
    traj: TrajectoryResult, path: str | os.PathLike[str], manifold_scale: float = 0.1
) -> Path:
    """Figure 30: max ``K`` and ``||Delta q||`` along the path for each technique.

    The manifold technique's ``||Delta q||`` is scaled by ``manifold_scale`` (the reference
    scales it by 1/10).
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    for t in traj.K:
        a1.plot(traj.s, traj.K[t], lw=1.2, label=t)
        sc = manifold_scale if t == "manifolds" else 1.0
        lab = f"{t} (x{sc:g})" if sc != 1.0 else t
        a2.plot(traj.s, sc * traj.joint_step_rad[t], lw=1.0, label=lab)
    a1.set_ylabel("K")
    a1.legend(fontsize=8)
    a1.set_title(f"{traj.robot}: path along {traj.axis} through the design point")
    a2.set_ylabel("||Delta q|| [rad]")
    a2.set_xlabel(f"{traj.axis} - {traj.axis}_D [m]")
    a2.legend(fontsize=8)
    return save_png(fig, path)


def plot_manifold_switch(
    traj: TrajectoryResult, switch: ManifoldSwitch, path: str | os.PathLike[str]
) -> Path:
    """Figure 31: per-joint displacement of the largest jump of the manifold technique."""
    i = int(np.argmin(np.abs(traj.s - switch.s_from)))
    k = int(np.argmin(np.abs(traj.s - switch.s_to)))
    q = traj.q["manifolds"]
    dq = wrap_angle(q[k] - q[i])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.bar(np.arange(1, dq.size + 1), dq)
    ax.set_xlabel("joint")
    ax.set_ylabel("Delta q [rad]")
    ax.set_title(
        f"{traj.robot}: {switch.s_from:.2f} -> {switch.s_to:.2f} m, |Dq| = "
        f"{switch.joint_displacement_rad:.2f} rad, tool off path {switch.tool_deviation_m:.2f} m"
    )
    return save_png(fig, path)


def plot_trajectory_axes(trajs: Sequence[TrajectoryResult], path: str | os.PathLike[str]) -> Path:
    """Figure 38: max ``K`` (manifold search) along the x, y and z paths."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for tr in trajs:
        ax.plot(tr.s, tr.K["manifolds"], lw=1.2, label=f"{tr.axis} axis")
    ax.set_xlabel("distance from the design point [m]")
    ax.set_ylabel("max K")
    ax.set_title(f"{trajs[0].robot}: max K along the three axes")
    ax.legend(fontsize=8)
    return save_png(fig, path)


def plot_volume_cloud(
    result: VolumeResult, path: str | os.PathLike[str], which: str = "FT", title: str = ""
) -> Path:
    """Figures 34/35 and Appendix F: sampled positions coloured by orientation volume [% pi^2].

    Args:
        result: A :class:`~fault_tolerant_design.analysis.volumes.result.VolumeResult` (Algorithm B
            gives the per-position orientation fractions).
        path: PNG file.
        which: ``"FT"`` (fault-tolerant orientation volume) or ``"reach"`` (reachable).
        title: Title.
    """
    col = 3 if which == "FT" else 2
    v = 100.0 * result.values[:, col]
    keep = v > 0
    X = result.positions[keep]
    plt = pyplot()
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    top = float(v[keep].max()) if keep.any() else 1.0
    sc = ax.scatter(X[:, 0], X[:, 1], X[:, 2], c=v[keep], s=6, cmap="viridis", vmin=0, vmax=top)
    fig.colorbar(sc, ax=ax, shrink=0.7, label="orientation volume [% of pi^2]")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"{title} ({keep.sum()} of {v.size} positions)", fontsize=9)
    return save_png(fig, path)
