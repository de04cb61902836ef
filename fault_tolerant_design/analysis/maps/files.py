"""Map files: HDF5 in reuleaux's layout (h5py) and an ``.npz`` grid; ``FaultToleranceMap.read``
reads both back.

**HDF5** (the layout reuleaux's ``map_creator`` writes and RViz's ``workspace_visualization``
reads, with the fault-tolerance fields added):

* ``/Spheres/sphere_dataset`` ``(S, 4)`` float64: ``x, y, z`` [m] of every reachable voxel
  centre and its reachability index ``D = 100 R / N`` [%]; attribute ``Resolution`` (float32,
  shape ``(1,)``) [m];
* ``/Poses/poses_dataset`` ``(M, 10)`` float32: per reached pose the voxel centre ``x, y, z``,
  the pose position ``x, y, z`` (the centre) and its orientation ``qx, qy, qz, qw`` (scalar
  last, as reuleaux); the position task has one pose per reachable voxel, the witness's tool
  orientation;
* alongside the spheres, one row per sphere: ``/Spheres/K`` (float64), ``/Spheres/fault_tolerant``
  (uint8), ``/Spheres/worst_set`` (int16), ``/Spheres/ft_index`` (float64, [%]);
* ``/FaultTolerance``: every per-voxel field over the whole grid (the ``.npz`` arrays) and the
  metadata as attributes (``metadata``: JSON), which :func:`read_map_data` reads back.

**NPZ**: the same per-voxel arrays plus ``metadata`` (a JSON string).

Both are written atomically (:func:`fault_tolerant_design.io.atomic_write_bytes`).
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InputFileError
from fault_tolerant_design.io import atomic_write_bytes

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.maps.grid import VoxelGrid

__all__ = [
    "MAP_ARRAYS",
    "MapData",
    "read_map_data",
    "reuleaux_poses",
    "reuleaux_spheres",
    "write_hdf5",
    "write_npz",
]


class MapData(Protocol):
    """What the writers read of a map (:class:`~.result.MapData` has it all)."""

    @property
    def grid(self) -> VoxelGrid: ...

    @property
    def seconds(self) -> float: ...

    @property
    def reachable(self) -> NDArray[np.bool_]: ...

    @property
    def fault_tolerant(self) -> NDArray[np.bool_]: ...

    @property
    def pose_reached(self) -> NDArray[np.bool_]: ...

    @property
    def K(self) -> FloatArray: ...

    @property
    def reach_index(self) -> FloatArray: ...

    @property
    def ft_index(self) -> FloatArray: ...

    @property
    def quaternions(self) -> FloatArray: ...

    @property
    def worst_set(self) -> NDArray[np.int16]: ...

    @property
    def resolution(self) -> float: ...

    def metadata(self) -> dict[str, Any]: ...

    def set_names(self) -> tuple[str, ...]: ...


#: The per-voxel arrays of a map file, in the order they are written.
MAP_ARRAYS: tuple[str, ...] = (
    "evaluated",
    "reachable",
    "K",
    "fault_tolerant",
    "worst_set",
    "witness",
    "reach_index",
    "ft_index",
    "quaternions",
    "pose_reached",
    "pose_K",
    "lower",
    "upper",
    "failure_sets",
)


def reuleaux_spheres(m: MapData) -> tuple[np.ndarray, np.ndarray]:
    """``(sphere_dataset (S, 4) float64, flat voxel index (S,))`` of the reachable voxels."""
    idx = np.flatnonzero(m.reachable)
    c = m.grid.centres(idx)
    return np.column_stack([c, m.reach_index[idx]]).astype(np.float64), idx


def reuleaux_poses(m: MapData) -> np.ndarray:
    """``poses_dataset (M, 10)`` float32: centre, pose position, ``qx, qy, qz, qw``."""
    v, o = np.nonzero(m.pose_reached)
    c = m.grid.centres(v)
    q = m.quaternions[v, o]
    return np.column_stack([c, c, q[:, 1:4], q[:, 0]]).astype(np.float32)


def _arrays(m: MapData) -> dict[str, np.ndarray]:
    return {k: np.asarray(getattr(m, k)) for k in MAP_ARRAYS}


def _metadata_json(m: MapData) -> str:
    return json.dumps(m.metadata(), sort_keys=True)


def write_hdf5(m: MapData, path: str) -> str:
    """Write ``m`` as HDF5 (module docstring) atomically; returns ``path``.

    Raises:
        InputFileError: If the file cannot be written.
    """
    import h5py

    buf = io.BytesIO()
    spheres, idx = reuleaux_spheres(m)
    with h5py.File(buf, "w") as f:
        g = f.create_group("Spheres")
        ds = g.create_dataset("sphere_dataset", data=spheres)
        ds.attrs.create("Resolution", np.array([m.resolution], dtype=np.float32))
        g.create_dataset("K", data=m.K[idx])
        g.create_dataset("fault_tolerant", data=m.fault_tolerant[idx].astype(np.uint8))
        g.create_dataset("worst_set", data=m.worst_set[idx].astype(np.int16))
        g.create_dataset("ft_index", data=m.ft_index[idx])
        f.create_group("Poses").create_dataset("poses_dataset", data=reuleaux_poses(m))
        ft = f.create_group("FaultTolerance")
        for k, a in _arrays(m).items():
            ft.create_dataset(
                k, data=a.astype(np.uint8) if a.dtype == bool else a, compression="gzip"
            )
        ft.attrs["metadata"] = _metadata_json(m)
        ft.attrs["set_names"] = json.dumps(list(m.set_names()))
    atomic_write_bytes(path, buf.getvalue())
    return str(path)


def write_npz(m: MapData, path: str) -> str:
    """Write every per-voxel array and the metadata as a compressed ``.npz``; returns ``path``.

    Raises:
        InputFileError: If the file cannot be written.
    """
    buf = io.BytesIO()
    arrays: dict[str, Any] = {"metadata": np.array(_metadata_json(m)), **_arrays(m)}
    np.savez_compressed(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())
    return str(path)


def read_map_data(path: str) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The metadata and per-voxel arrays of a map file written by :func:`write_hdf5` or
    :func:`write_npz` (told apart by content); ``FaultToleranceMap.read`` builds the map.

    Raises:
        InputFileError: If the file cannot be read or is not a map file of this toolkit.
    """
    p = Path(path)
    try:
        with p.open("rb") as fh:
            head = fh.read(8)
    except OSError as exc:
        raise InputFileError(f"cannot read map file {path}: {exc.strerror or exc}", path) from exc
    try:
        if head.startswith(b"\x89HDF"):
            import h5py

            with h5py.File(p, "r") as f:
                g = f["FaultTolerance"]
                meta = json.loads(g.attrs["metadata"])
                arrays = {k: np.asarray(g[k]) for k in MAP_ARRAYS}
        else:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["metadata"]))
                arrays = {k: np.asarray(z[k]) for k in MAP_ARRAYS}
        _check_fields(meta, arrays)
        return meta, arrays
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise InputFileError(
            f"{path} is not a fault-tolerance map file (HDF5 or .npz written by `ftd map`): {exc}",
            path,
        ) from exc


_META_KEYS = ("robot", "tool_frame", "task", "resolution", "grid_shape", "grid_origin", "R_max",
              "k_threshold", "failures", "n_orientations", "seed", "version", "method",
              "joint_names", "complete")  # fmt: skip


def _check_fields(meta: Any, arrays: dict[str, np.ndarray]) -> None:
    """Raise ``KeyError`` naming a missing metadata key (the caller reports the file)."""
    if not isinstance(meta, dict):
        raise TypeError("metadata is not a JSON object")
    missing = [k for k in _META_KEYS if k not in meta]
    if missing:
        raise KeyError(f"metadata lacks {', '.join(missing)}")
