"""The voxel grid of a fault-tolerance map: a cube about the base origin covering the reach.

The grid is the cube ``[-R, R]^3`` cut into cubic voxels of edge ``resolution`` [m], an odd or
even count per axis so that it is symmetric about the origin, ``R`` the arm's maximum reach
(:func:`~fault_tolerant_design.analysis.workspace.setup.task_max_reach`). Only voxels whose
centre lies within ``R`` of the origin can be reached; they are the ones evaluated.

Before the reach is known (before any cloud is drawn) :func:`reach_bound` bounds it from the
chain's link offsets, so a grid too large to run is refused up front (:func:`check_map_work`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.validation import check_work, finite_float

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "MAP_TASKS",
    "VoxelGrid",
    "check_map_work",
    "check_resolution",
    "reach_bound",
    "reach_grid",
]

#: The tasks a map is made for: the tool position (3 rows) or the full pose (6 rows).
MAP_TASKS: tuple[str, ...] = ("position", "full")

#: Bytes per voxel of the result (flags, K, worst set, a witness configuration and, for the full
#: task, its orientations), for :func:`check_map_work`.
_VOXEL_BYTES = 160
_POSE_BYTES = 48


def check_resolution(resolution: object) -> float:
    """``resolution`` [m] as a float ``> 0``.

    Raises:
        InvalidArgumentError: If it is not a finite number ``> 0``, naming it.
    """
    return finite_float(resolution, "resolution", minimum=0.0, open_minimum=True)


@dataclass(frozen=True)
class VoxelGrid:
    """A regular grid of cubic voxels.

    Attributes:
        origin: Centre of voxel ``(0, 0, 0)`` ``(3,)`` [m].
        resolution: Voxel edge [m].
        shape: Voxels per axis ``(nx, ny, nz)``; flat indices are C order (``z`` fastest).
    """

    origin: FloatArray
    resolution: float
    shape: tuple[int, int, int]

    @property
    def n_voxels(self) -> int:
        """Number of voxels ``nx ny nz``."""
        return int(np.prod(self.shape))

    @property
    def voxel_volume(self) -> float:
        """Volume of one voxel [m^3]."""
        return float(self.resolution**3)

    def centres(self, index: NDArray[np.intp] | None = None) -> FloatArray:
        """Voxel centres ``(N, 3)`` [m] of the flat ``index`` (default: every voxel, C order)."""
        idx = np.arange(self.n_voxels) if index is None else np.asarray(index, dtype=np.intp)
        ijk = np.stack(np.unravel_index(idx, self.shape), axis=1)
        return np.asarray(self.origin + self.resolution * ijk, dtype=np.float64)

    def within(self, radius: float) -> NDArray[np.intp]:
        """Flat indices of the voxels whose centre is within ``radius`` [m] of the base origin."""
        c = self.centres()
        return np.flatnonzero(np.einsum("ij,ij->i", c, c) <= radius * radius)


def _axis_count(radius: float, resolution: float) -> int:
    return max(1, math.ceil(2.0 * radius / resolution - 1e-9))


def reach_grid(radius: float, resolution: float) -> VoxelGrid:
    """The cube ``[-radius, radius]^3`` in voxels of edge ``resolution``, symmetric about 0.

    Raises:
        InvalidArgumentError: If ``resolution`` or ``radius`` is not a finite number ``> 0``.
    """
    resolution = check_resolution(resolution)
    radius = finite_float(radius, "radius", minimum=0.0, open_minimum=True)
    n = _axis_count(radius, resolution)
    o = -0.5 * (n - 1) * resolution
    return VoxelGrid(np.full(3, o), resolution, (n, n, n))


def reach_bound(robot: RobotModel) -> float:
    """An upper bound [m] of the tool's distance from the base origin, without sampling.

    The sum of the lengths of the joint placements (base to first joint, joint to joint) and of
    the tool frame's offset from its joint: no configuration of a revolute chain puts the tool
    farther. (Prismatic joints add their travel, the larger of ``|lower|`` and ``|upper|``.)
    """
    m = robot.model
    total = sum(
        float(np.linalg.norm(m.jointPlacements[j].translation)) for j in range(1, m.njoints)
    )
    fr = m.frames[robot.tool_frame_id]
    total += float(np.linalg.norm(fr.placement.translation))
    pr = np.asarray(robot.prismatic, dtype=bool)
    if pr.any():
        travel = np.maximum(np.abs(robot.lower), np.abs(robot.upper))
        total += float(np.sum(np.where(pr, np.nan_to_num(travel, posinf=0.0), 0.0)))
    return total


def check_map_work(
    radius: float,
    resolution: float,
    *,
    task: str = "position",
    n_orientations: int = 8,
    seeds_per_pose: int = 12,
    fiber_seeds: int = 0,
    n_joints: int = 7,
) -> int:
    """Refuse, before any work, a map whose grid is too large for memory or time.

    The voxels counted are those of the ball of ``radius`` (an upper bound of the reach, e.g.
    :func:`reach_bound`): ``4/3 pi (radius / resolution)^3`` of them, each with
    ``seeds_per_pose`` manifold-search seeds per orientation (one orientation for the position
    task) plus ``fiber_seeds``; the memory is the result arrays over the whole cube.

    Returns:
        The number of voxels in the cube (the grid size).

    Raises:
        InvalidArgumentError: If ``resolution`` is not ``> 0``, or the work or memory is too
            large (:func:`~fault_tolerant_design.validation.check_work`), naming the grid size.
    """
    resolution = check_resolution(resolution)
    n = _axis_count(radius, resolution)
    cube = n**3
    ball = min(cube, math.ceil(4.0 / 3.0 * math.pi * (radius / resolution) ** 3))
    n_o = 1 if task == "position" else int(n_orientations)
    per_voxel = _VOXEL_BYTES + 8 * n_joints + (n_o * _POSE_BYTES if task == "full" else 0)
    check_work(
        f"a {n} x {n} x {n} grid ({cube} voxels, about {ball} within reach {radius:.3g} m at "
        f"resolution {resolution:g} m) x {n_o} orientation(s) x {seeds_per_pose} seeds"
        + (f" + {fiber_seeds} fiber seeds" if fiber_seeds else ""),
        ball * (n_o * seeds_per_pose + fiber_seeds),
        float(cube) * per_voxel,
    )
    return cube
