"""Beyond the reference: fault-tolerance maps (docs/maps.md) of the min robot of (98) and the Panda.

Each arm gets a full-task map (``ftd map ARM --task full``) and, with the same threshold,
orientations per position, clouds and seed, the Monte Carlo volumes of ``ftd volumes``
(Algorithm B): the map's volume-weighted totals ``V_r``, ``V_FT3d``, ``V_6d``, ``V_FT`` sit
beside the estimates with their standard errors (the map's: discretisation, half a voxel per
boundary voxel, plus the orientation sampling for the 6-D volumes). The slices through the base
are the section's figures.
"""

from __future__ import annotations

import math
from typing import Any

from fault_tolerant_design.analysis.maps import fault_tolerance_map
from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
from fault_tolerant_design.analysis.volumes.setup import prepare_volumes
from fault_tolerant_design.report.base import ReportContext, Section
from fault_tolerant_design.report.figures_maps import plot_map_slices

__all__ = ["section_maps"]

#: Arm -> threshold ``G``: the reference's 0.2 for the min robot; for the Panda, whose full-task
#: ``K`` is rarely above 0.05 (metres and radians mixed), 0.02.
ARMS = {"7r_eq98_min": 0.2, "panda": 0.02}
_KEYS = ("V_r", "V_FT3d", "V_6d", "V_FT")


def _sizes(ctx: ReportContext, robot: str) -> dict[str, Any]:
    if ctx.quick:
        res = 2.0 if robot == "7r_eq98_min" else 0.4
        return {"resolution": res, "n_orientations": 2, "n_cloud": 5000, "fiber_cloud": 10_000,
                "fiber_starts": 8, "points": 64}  # fmt: skip
    res = 1.0 if robot == "7r_eq98_min" else 0.15
    return {"resolution": res, "n_orientations": 8, "n_cloud": 50_000, "fiber_cloud": 200_000,
            "fiber_starts": 32, "points": 512}  # fmt: skip


def _row(robot: str, key: str, ours: float, se: float, v: Any) -> str:
    est, h = v.volumes[key], v.ci95[key] / 1.96
    z = abs(ours - est) / math.hypot(se, h) if math.hypot(se, h) > 0 else 0.0
    return f"| {robot} | {key} | {ours:.4g} +- {se:.2g} | {est:.4g} +- {h:.2g} | {z:.1f} |"


def section_maps(ctx: ReportContext) -> Section:
    """Full-task maps of the min robot of (98) and the Panda beside ``ftd volumes``."""
    rows: list[str] = []
    data: dict[str, Any] = {}
    figures: list[str] = []
    with ctx.steps(2 * len(ARMS), "maps") as advance:
        for robot, G in ARMS.items():
            s = _sizes(ctx, robot)
            seed = ctx.derive_seed("maps", robot)
            opts = {k: s[k] for k in ("n_orientations", "n_cloud", "fiber_cloud", "fiber_starts")}
            m = fault_tolerance_map(robot, task="full", resolution=s["resolution"],
                                    k_threshold=G, seed=seed, **opts)  # fmt: skip
            advance(1)
            vctx = prepare_volumes(robot, k_threshold=G, chunk_points=64, seed=seed, **opts)
            *_, v = iter_volumes(vctx, points=s["points"])
            advance(1)
            t = m.totals()
            disc = 0.5 * math.sqrt(t.n_boundary) * t.voxel_volume
            ours = {
                "V_r": (t.V_r, disc),
                "V_FT3d": (t.V_ft, disc),
                "V_6d": (t.V_6d, math.hypot(disc * math.pi**2, t.V_6d_se)),
                "V_FT": (t.V_FT, math.hypot(disc * math.pi**2, t.V_FT_se)),
            }
            rows += [_row(robot, k, *ours[k], v) for k in _KEYS]
            fig = plot_map_slices(m, ctx.figure_path(f"map_{robot}.png"), title=robot)
            figures.append(ctx.relative(fig))
            data[robot] = {
                "seed": seed, "k_threshold": G, **s, "grid_shape": list(m.grid.shape),
                "n_reachable": t.n_reachable, "n_boundary": t.n_boundary,
                "fault_tolerant_fraction": t.fault_tolerant_fraction, "se": t.se,
                "map": {k: {"value": ours[k][0], "se": ours[k][1]} for k in _KEYS},
                "volumes": {k: {"value": v.volumes[k], "se": v.ci95[k] / 1.96} for k in _KEYS},
                "worst_joint_counts": m.worst_joint_counts(),
            }  # fmt: skip
    table = "\n".join(
        [
            "| arm | volume | map | `ftd volumes` | difference / combined s.e. |",
            "| --- | --- | --- | --- | --- |",
            *rows,
        ]
    )
    sizes = "; ".join(
        f"{r}: {d['resolution']} m voxels, G = {d['k_threshold']}, {d['points']} positions"
        for r, d in data.items()
    )
    return Section(
        key="maps",
        title="Beyond the reference: fault-tolerance maps (min robot of (98), Panda)",
        text=(
            "`ftd map ARM --task full` (docs/maps.md) beside `ftd volumes ARM --algorithm B` with "
            f"the same threshold, orientations per position, clouds and seed ({sizes}). Volumes "
            "in m^3 (V_r, V_FT3d) and m^3 rad^3 (V_6d, V_FT); the map's standard errors are its "
            "discretisation (half a voxel per boundary voxel, independent) and, for the 6-D "
            "volumes, its orientation sampling; the estimate's are Monte Carlo. The figures are "
            "the maps' slices through the base (share of fault-tolerant orientations).\n\n" + table
        ),
        figures=tuple(figures),
        data=data,
    )
