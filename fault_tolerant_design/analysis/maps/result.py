"""The fault-tolerance map: per-voxel fields over a :class:`~.grid.VoxelGrid` and their totals.

Every per-voxel array is flat over the whole grid (C order, ``N = nx ny nz``); voxels whose
centre lies beyond the maximum reach are not evaluated (``evaluated`` False, unreachable).

Totals (:meth:`FaultToleranceMap.totals`) weight every voxel by its volume ``resolution^3``:

* ``V_r`` [m^3]: reachable voxels (centre reachable);
* ``V_ft`` [m^3]: voxels where some configuration at the centre has ``K >= G`` (the position
  task's ``W_K`` numerator; the full task's ``V_FT3d``, eq 110);
* ``fault_tolerant_fraction = V_ft / V_r`` with ``se``, the discretisation standard error: the
  ``n_b`` reachable voxels with a face neighbour of another state (reachable or not, fault
  tolerant or not) straddle a boundary, each counted whole although a part of it is on the other
  side; taking each one's error as at most half a voxel and independent gives
  ``se = sqrt(n_b) / (2 n_r)``; the worst case (every boundary voxel wrong by one voxel, all
  the same way) is ``discretisation_bound = n_b / n_r``;
* full task: ``V_6d = res^3 pi^2 sum_i o_i`` and ``V_FT = res^3 pi^2 sum_i f_i`` [m^3 rad^3]
  (eqs 108, 111) with ``o_i`` and ``f_i`` the shares of the ``N_o`` sampled orientations reached
  and fault tolerant at voxel ``i``; their standard errors are those of the orientation sampling,
  ``res^3 pi^2 sqrt(sum_i f_i (1 - f_i) / (N_o - 1))``.

The reachability index of reuleaux, ``D = 100 R / N`` (``R`` of ``N`` orientations reached),
is ``reach_index``; ``ft_index`` is the same share counting only fault-tolerant orientations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.maps.grid import VoxelGrid
from fault_tolerant_design.arrays import FloatArray

__all__ = ["FaultToleranceMap", "MapTotals", "boundary_voxels"]


@dataclass(frozen=True)
class MapTotals:
    """Volume-weighted totals of a map (see the module docstring for the rules).

    Attributes:
        voxel_volume: One voxel [m^3].
        n_reachable: Reachable voxels.
        n_fault_tolerant: Fault-tolerant voxels.
        n_boundary: Reachable voxels on a boundary of the reachable or fault-tolerant set.
        V_r: Reachable volume [m^3].
        V_ft: Fault-tolerant volume [m^3] (``V_FT3d`` for the full task).
        fault_tolerant_fraction: ``V_ft / V_r`` (``nan`` if nothing is reachable).
        se: Its discretisation standard error ``sqrt(n_b) / (2 n_r)``.
        discretisation_bound: Its worst-case discretisation error ``n_b / n_r``.
        V_6d: Reachable pose volume [m^3 rad^3] (full task; ``nan`` for the position task).
        V_6d_se: Its standard error from the orientation sampling [m^3 rad^3].
        V_FT: Fault-tolerant pose volume [m^3 rad^3] (full task; ``nan`` otherwise).
        V_FT_se: Its standard error from the orientation sampling [m^3 rad^3].
    """

    voxel_volume: float
    n_reachable: int
    n_fault_tolerant: int
    n_boundary: int
    V_r: float
    V_ft: float
    fault_tolerant_fraction: float
    se: float
    discretisation_bound: float
    V_6d: float = math.nan
    V_6d_se: float = math.nan
    V_FT: float = math.nan
    V_FT_se: float = math.nan

    def to_dict(self) -> dict[str, float | int]:
        """The totals as a flat dict."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def boundary_voxels(grid: VoxelGrid, state: NDArray[np.int8], inside: NDArray[np.bool_]) -> int:
    """Voxels of ``inside`` with a face neighbour in another ``state`` (off-grid counts as 0).

    Args:
        grid: The grid.
        state: Per voxel a small integer state ``(N,)`` (e.g. 0 unreachable, 1 reachable,
            2 fault tolerant).
        inside: Which voxels to count ``(N,)``.
    """
    s = np.pad(state.reshape(grid.shape), 1, constant_values=0)
    core = s[1:-1, 1:-1, 1:-1]
    differs = np.zeros(grid.shape, dtype=bool)
    for axis in range(3):
        for shift in (-1, 1):
            nb = np.roll(s, shift, axis=axis)[1:-1, 1:-1, 1:-1]
            differs |= nb != core
    return int((differs.reshape(-1) & inside).sum())


@dataclass(frozen=True)
class FaultToleranceMap:
    """Fault tolerance per voxel of an arm's workspace.

    Attributes:
        robot: Name of the arm.
        tool_frame: The tool frame whose position (and orientation) is the task.
        task: ``"position"`` (3 rows) or ``"full"`` (6 rows).
        joint_names: Joint names, base to tool ``(n,)``.
        lower: Joint lower limits enforced ``(n,)`` [rad].
        upper: Joint upper limits enforced ``(n,)`` [rad].
        grid: The voxel grid.
        R_max: Maximum reach [m] (grid half-width).
        k_threshold: ``G``: a voxel is fault tolerant when its best ``K >= G``.
        failures: ``k``, simultaneously locked joints.
        failure_sets: The failure sets, 0-based joint indices ``(C, k)``; ``worst_set`` indexes it.
        n_orientations: Orientations sampled per voxel (``0`` for the position task).
        seed: The seed of every random draw.
        version: Toolkit version that made the map.
        method: How ``K`` was maximised at a voxel (e.g. ``"manifolds"``).
        evaluated: Centre within ``R_max``, so evaluated ``(N,)``.
        reachable: Centre reachable ``(N,)``.
        K: Best ``K`` over the configurations at the centre ``(N,)`` (``nan`` unreachable).
        fault_tolerant: ``K >= G`` (full task: or a sampled orientation with ``K >= G``) ``(N,)``.
        worst_set: Index into ``failure_sets`` of the lock that sets ``K`` at the witness
            ``(N,)`` int16 (``-1``: unreachable, or every lock gives the same ``K``, e.g. an arm
            with no redundancy).
        witness: The configuration attaining ``K`` ``(N, n)`` [rad] (``nan`` where none).
        reach_index: ``D = 100 R / N_o`` [%], the share of sampled orientations reached ``(N,)``
            (position task: 100 where reachable).
        ft_index: The share [%] of sampled orientations reached with ``K >= G`` ``(N,)``
            (position task: 100 where fault tolerant).
        quaternions: Sampled orientations ``(N, N_o, 4)``, scalar first (empty for position).
        pose_reached: ``(N, N_o)`` the orientation was reached at the centre.
        pose_K: ``(N, N_o)`` best ``K`` over its self-motion manifolds (``-1`` unreached).
        complete: Every chunk evaluated (an interrupted run's map is partial).
        seconds: Wall time of the run [s].
        timings: Execution-layer timings.
    """

    robot: str
    tool_frame: str
    task: str
    joint_names: tuple[str, ...]
    lower: FloatArray = field(repr=False)
    upper: FloatArray = field(repr=False)
    grid: VoxelGrid = field(repr=False)
    R_max: float
    k_threshold: float
    failures: int
    failure_sets: NDArray[np.intp] = field(repr=False)
    n_orientations: int
    seed: int
    version: str
    method: str
    evaluated: NDArray[np.bool_] = field(repr=False)
    reachable: NDArray[np.bool_] = field(repr=False)
    K: FloatArray = field(repr=False)
    fault_tolerant: NDArray[np.bool_] = field(repr=False)
    worst_set: NDArray[np.int16] = field(repr=False)
    witness: FloatArray = field(repr=False)
    reach_index: FloatArray = field(repr=False)
    ft_index: FloatArray = field(repr=False)
    quaternions: FloatArray = field(repr=False)
    pose_reached: NDArray[np.bool_] = field(repr=False)
    pose_K: FloatArray = field(repr=False)
    complete: bool = True
    seconds: float = 0.0
    timings: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def resolution(self) -> float:
        """Voxel edge [m]."""
        return self.grid.resolution

    @property
    def n_voxels(self) -> int:
        """Voxels in the grid."""
        return self.grid.n_voxels

    @property
    def centres(self) -> FloatArray:
        """Voxel centres ``(N, 3)`` [m]."""
        return self.grid.centres()

    def set_names(self) -> tuple[str, ...]:
        """A name per failure set: the joint name, or names joined by ``+`` for ``k > 1``."""
        return tuple("+".join(self.joint_names[j] for j in s) for s in self.failure_sets)

    def worst_joint_counts(self) -> dict[str, int]:
        """Reachable voxels per worst joint (set) name (only sets that occur)."""
        names = self.set_names()
        w = self.worst_set[self.reachable & (self.worst_set >= 0)]
        counts = np.bincount(w.astype(np.intp), minlength=len(names))
        return {names[i]: int(c) for i, c in enumerate(counts) if c}

    def totals(self) -> MapTotals:
        """Volume-weighted totals (module docstring)."""
        v = self.grid.voxel_volume
        nr = int(self.reachable.sum())
        nf = int((self.reachable & self.fault_tolerant).sum())
        state = (self.reachable.astype(np.int8) + (self.reachable & self.fault_tolerant)).astype(
            np.int8
        )
        nb = boundary_voxels(self.grid, state, self.reachable)
        f = nf / nr if nr else math.nan
        extra: dict[str, float] = {}
        if self.task == "full" and self.n_orientations > 0:
            o = self.reach_index[self.evaluated] / 100.0
            g = self.ft_index[self.evaluated] / 100.0
            w = v * math.pi**2
            d = max(self.n_orientations - 1, 1)
            extra = {
                "V_6d": w * float(o.sum()),
                "V_6d_se": w * math.sqrt(float((o * (1 - o)).sum()) / d),
                "V_FT": w * float(g.sum()),
                "V_FT_se": w * math.sqrt(float((g * (1 - g)).sum()) / d),
            }
        return MapTotals(
            voxel_volume=v,
            n_reachable=nr,
            n_fault_tolerant=nf,
            n_boundary=nb,
            V_r=nr * v,
            V_ft=nf * v,
            fault_tolerant_fraction=f,
            se=math.sqrt(nb) / (2 * nr) if nr else math.nan,
            discretisation_bound=nb / nr if nr else math.nan,
            **extra,
        )

    def metadata(self) -> dict[str, Any]:
        """What makes the map reproducible: arm, frame, task, grid, thresholds, seed, version."""
        return {
            "robot": self.robot,
            "tool_frame": self.tool_frame,
            "task": self.task,
            "resolution": self.resolution,
            "grid_shape": list(self.grid.shape),
            "grid_origin": [float(x) for x in self.grid.origin],
            "R_max": self.R_max,
            "k_threshold": self.k_threshold,
            "failures": self.failures,
            "n_orientations": self.n_orientations,
            "seed": self.seed,
            "version": self.version,
            "method": self.method,
            "joint_names": list(self.joint_names),
            "joint_limits": {
                n: [float(lo), float(hi)]
                for n, lo, hi in zip(self.joint_names, self.lower, self.upper, strict=True)
            },
            "complete": self.complete,
        }

    def to_dict(self, files: list[str] | None = None) -> dict[str, Any]:
        """The JSON summary of ``ftd map --json`` (the contract keys first, then the totals).

        Only ``timings`` depends on where and how fast the chunks ran."""
        t = self.totals()
        return {
            "robot": self.robot,
            "task": self.task,
            "resolution": self.resolution,
            "n_voxels": self.n_voxels,
            "n_reachable": t.n_reachable,
            "fault_tolerant_fraction": {
                "value": t.fault_tolerant_fraction,
                "se": t.se,
                "discretisation_bound": t.discretisation_bound,
            },
            "worst_joint_counts": self.worst_joint_counts(),
            "seed": self.seed,
            "files": list(files or []),
            "totals": t.to_dict(),
            **{k: v for k, v in self.metadata().items() if k not in ("robot", "task", "seed")},
            "timings": self.timings,
        }

    def to_hdf5(self, path: str) -> str:
        """Write the map as HDF5 in reuleaux's layout plus the fault-tolerance fields
        (:func:`~fault_tolerant_design.analysis.maps.files.write_hdf5`); returns the path."""
        from fault_tolerant_design.analysis.maps.files import write_hdf5

        return write_hdf5(self, path)

    def to_npz(self, path: str) -> str:
        """Write every field and the metadata as ``.npz``
        (:func:`~fault_tolerant_design.analysis.maps.files.write_npz`); returns the path."""
        from fault_tolerant_design.analysis.maps.files import write_npz

        return write_npz(self, path)

    @classmethod
    def read(cls, path: str) -> FaultToleranceMap:
        """Read a map file (HDF5 or ``.npz``, told apart by content).

        Raises:
            InputFileError: If the file cannot be read or is not a map file of this toolkit.
        """
        from fault_tolerant_design.analysis.maps.files import read_map_data

        meta, arrays = read_map_data(path)
        grid = VoxelGrid(
            np.asarray(meta["grid_origin"], dtype=np.float64),
            float(meta["resolution"]),
            tuple(int(x) for x in meta["grid_shape"]),  # type: ignore[arg-type]
        )
        bools = ("evaluated", "reachable", "fault_tolerant", "pose_reached")
        a: dict[str, Any] = {k: (v.astype(bool) if k in bools else v) for k, v in arrays.items()}
        return cls(
            robot=meta["robot"], tool_frame=meta["tool_frame"], task=meta["task"],
            joint_names=tuple(meta["joint_names"]), grid=grid, R_max=float(meta["R_max"]),
            k_threshold=float(meta["k_threshold"]), failures=int(meta["failures"]),
            n_orientations=int(meta["n_orientations"]), seed=int(meta["seed"]),
            version=str(meta["version"]), method=str(meta["method"]),
            complete=bool(meta["complete"]), seconds=float(meta.get("seconds", 0.0)),
            worst_set=a.pop("worst_set").astype(np.int16), **a,
        )  # fmt: skip

    @classmethod
    def from_hdf5(cls, path: str) -> FaultToleranceMap:
        """Read a map written by :meth:`to_hdf5` (:meth:`read`).

        Raises:
            InputFileError: If the file cannot be read or is not a map file of this toolkit.
        """
        return cls.read(path)

    @classmethod
    def from_npz(cls, path: str) -> FaultToleranceMap:
        """Read a map written by :meth:`to_npz` (:meth:`read`).

        Raises:
            InputFileError: If the file cannot be read or is not a map file of this toolkit.
        """
        return cls.read(path)
