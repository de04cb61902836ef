"""maps: fault-tolerance maps of an arm's workspace on a voxel grid (Sections 6.4 and 7.3.4).

The grid and its budget (:mod:`.grid`), the per-voxel evaluation (:mod:`.evaluate`: the converged
manifold search of the ``W_K`` estimate, the 6-D volumes' positions x orientations), the run on
the execution layer (:mod:`.run`), the map and its volume-weighted totals (:mod:`.result`) and
its files, HDF5 in reuleaux's layout and ``.npz`` (:mod:`.files`).
"""

from __future__ import annotations

from fault_tolerant_design.analysis.maps import evaluate, files, grid, result, run
from fault_tolerant_design.analysis.maps.evaluate import *  # noqa: F403
from fault_tolerant_design.analysis.maps.files import *  # noqa: F403
from fault_tolerant_design.analysis.maps.grid import *  # noqa: F403
from fault_tolerant_design.analysis.maps.result import *  # noqa: F403
from fault_tolerant_design.analysis.maps.run import *  # noqa: F403

__all__ = [
    *evaluate.__all__,
    *files.__all__,
    *grid.__all__,
    *result.__all__,
    *run.__all__,
]
