"""A fault-tolerance map drawn around its arm in MeshCat (``ftd view ROBOT --map FILE``).

Every reachable voxel is one point of a MeshCat point cloud at its centre, half a voxel wide,
coloured either by fault tolerance (``color="k"``: fault-tolerant voxels from
:data:`FT_LOW` to :data:`FT_HIGH` as their best ``K`` -- full task: the share of fault-tolerant
orientations -- rises, the others :data:`NOT_FT`) or by the worst joint (``color="worst"``: one
colour of :data:`JOINT_PALETTE` per joint, grey where no single lock is the worst). The cloud
sits below the arm's node, so it moves with the arm's layout offset.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import check_output_file

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.maps.result import FaultToleranceMap
    from fault_tolerant_design.engine.loading import RobotLike
    from fault_tolerant_design.viewer.scene import ArmViewer

__all__ = [
    "FT_HIGH",
    "FT_LOW",
    "JOINT_PALETTE",
    "MAP_COLORS",
    "NOT_FT",
    "draw_map",
    "map_colors",
    "show_map",
    "write_map_html",
]

#: How voxels can be coloured.
MAP_COLORS: tuple[str, ...] = ("k", "worst")
FT_LOW = 0xB0E040
"""Colour of a fault-tolerant voxel at the threshold (light green)."""
FT_HIGH = 0x0A7A3A
"""Colour of a fault-tolerant voxel at the map's largest value (dark green)."""
NOT_FT = 0xE04020
"""Colour of a reachable voxel that is not fault tolerant (red-orange)."""
JOINT_PALETTE = (0x1F77B4, 0xFF7F0E, 0x2CA02C, 0xD62728, 0x9467BD, 0x8C564B, 0xE377C2, 0x17BECF)
"""Colours of the worst joints 1, 2, ... (cycled); grey ``0x999999`` where none is the worst."""


def _rgb(c: int) -> np.ndarray:
    return np.array([(c >> 16) & 255, (c >> 8) & 255, c & 255], dtype=np.float64) / 255.0


def map_colors(m: FaultToleranceMap, color: str = "k") -> tuple[np.ndarray, np.ndarray]:
    """Centres ``(V, 3)`` [m] and RGB colours ``(V, 3)`` in ``[0, 1]`` of the reachable voxels.

    Raises:
        InvalidArgumentError: If ``color`` is not one of :data:`MAP_COLORS`.
    """
    if color not in MAP_COLORS:
        raise InvalidArgumentError(
            f"unknown map colouring {color!r}; valid: {', '.join(MAP_COLORS)}", color
        )
    idx = np.flatnonzero(m.reachable)
    centres = m.grid.centres(idx)
    if color == "worst":
        w = m.worst_set[idx]
        pal = np.array([_rgb(c) for c in JOINT_PALETTE])
        rgb = np.where((w >= 0)[:, None], pal[np.maximum(w, 0) % len(pal)], _rgb(0x999999))
        return centres, rgb
    value = (m.ft_index if m.task == "full" else m.K)[idx]
    ft = m.fault_tolerant[idx]
    lo = m.k_threshold if m.task != "full" else 0.0
    hi = float(np.nanmax(value[ft])) if ft.any() else lo + 1.0
    t = np.clip((np.nan_to_num(value) - lo) / max(hi - lo, 1e-12), 0.0, 1.0)[:, None]
    rgb = np.where(ft[:, None], (1 - t) * _rgb(FT_LOW) + t * _rgb(FT_HIGH), _rgb(NOT_FT))
    return centres, rgb


def draw_map(viewer: ArmViewer, m: FaultToleranceMap, *, color: str = "k", arm: int = 0) -> int:
    """Add the voxels of ``m`` below arm ``arm`` of ``viewer``; returns how many were drawn.

    Raises:
        InvalidArgumentError: If ``color`` is unknown or ``arm`` is not an arm of the viewer.
    """
    import meshcat.geometry as mg

    from fault_tolerant_design.viewer.scene import _node_name, _set_camera

    if not 0 <= arm < len(viewer.poses):
        raise InvalidArgumentError(f"arm {arm} is not in 0..{len(viewer.poses) - 1}", arm)
    centres, rgb = map_colors(m, color)
    node = viewer.visualizer[f"arms/{_node_name(arm, viewer.poses[arm].robot.name)}/map"]
    if len(centres):
        node.set_object(
            mg.PointCloud(
                centres.T.astype(np.float32), rgb.T.astype(np.float32), size=0.5 * m.resolution
            )
        )
        # refit the camera to the arms and the map together
        _set_camera(viewer.visualizer, viewer.poses, viewer.offsets, centres + viewer.offsets[arm])
    return len(centres)


def _check_robot(m: FaultToleranceMap, name: str) -> None:
    if m.robot != name:
        raise InvalidArgumentError(
            f"the map is of {m.robot!r}, not of {name!r}; view it with `ftd view {m.robot} --map`",
            m.robot,
        )


def show_map(
    robot: RobotLike, m: FaultToleranceMap, *, color: str = "k", live: bool = True, port: int = 7000
) -> ArmViewer:
    """The arm at its design pose with the map's voxels around it (live or offline).

    Raises:
        InvalidArgumentError: If the map is of another arm or ``color`` is unknown.
        ViewerError: If the MeshCat server cannot be started.
    """
    from fault_tolerant_design.viewer.scene import show_arms

    if color not in MAP_COLORS:
        map_colors(m, color)  # raises, naming the valid colourings
    viewer = show_arms(robot, "design", live=live, port=port)
    try:
        _check_robot(m, viewer.poses[0].robot.name)
        draw_map(viewer, m, color=color)
    except BaseException:
        viewer.close()
        raise
    return viewer


def write_map_html(
    robot: RobotLike, m: FaultToleranceMap, path: str | os.PathLike[str], *, color: str = "k"
) -> ArmViewer:
    """Write :func:`show_map`'s scene as one self-contained HTML file, atomically, no server.

    Raises:
        InputFileError: If ``path`` cannot be written (nothing is written then).
        InvalidArgumentError: If the map is of another arm or ``color`` is unknown.
    """
    dest: Path = check_output_file(path, "HTML file")
    viewer = show_map(robot, m, color=color, live=False)
    viewer.save_html(dest)
    return viewer
