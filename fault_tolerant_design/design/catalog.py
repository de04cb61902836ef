"""The design catalog in the top-level ``urdf/`` folder.

Every design the reference defines is stored as ``urdf/NAME.urdf`` (written by
:func:`fault_tolerant_design.design.urdf.dh_to_urdf`) plus a sidecar ``urdf/NAME.json``::

    {"name", "dof", "design_q_rad", "tool_frame": "tool", "task", "joint_names",
     "joint_limit_rad", "dh": {"alpha_deg", "a", "d", "theta_deg"}, "source": {...}}

``design_q_rad`` are the URDF joint values of the design configuration (equal to the DH
``theta``; for a prismatic joint its offset ``d`` [m], and the DH entry carries ``joint_types``); ``task`` is ``"planar"`` (rows x, y of the base-frame Jacobian), ``"position"``
(rows x, y, z) or ``"full"`` (all six rows). :func:`catalog_designs` computes every entry from the
reference's data; ``scripts/generate_urdfs.py`` (i.e. :func:`write_catalog`) regenerates the folder.

Sidecars are read by :func:`fault_tolerant_design.design.sidecar.read_sidecar_json`, the one
sidecar reader.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.signed_permutations import apply_signed_permutation
from fault_tolerant_design.design.dh import DHTable, dh_jacobian
from fault_tolerant_design.design.dh_from_jacobian import (
    dh_from_jacobian,
)
from fault_tolerant_design.design.planar import (
    planar_arm,
    planar_designs,
)
from fault_tolerant_design.design.positioning import catalog_entries
from fault_tolerant_design.design.sidecar import read_sidecar_json
from fault_tolerant_design.design.urdf import (
    DEFAULT_JOINT_LIMIT,
    TOOL_FRAME,
    dh_to_urdf,
    joint_names,
)
from fault_tolerant_design.errors import (
    InputFileError,
    InvalidArgumentError,
    UnknownNameError,
)
from fault_tolerant_design.io import atomic_write_json, atomic_write_text, check_output_dir

__all__ = [
    "CATALOG_DIR",
    "MAX_ORDERS",
    "MIN_ORDERS",
    "ReferenceDesign",
    "catalog_designs",
    "catalog_dh",
    "catalog_names",
    "catalog_path",
    "catalog_sidecar",
    "mixed_positioning_jacobian",
    "order_design",
    "planar_dh_from_jacobian",
    "write_catalog",
    "write_design",
]


def _catalog_dir() -> Path:
    """The folder of the catalog files: the wheel's ``fault_tolerant_design/catalog_files/`` (the
    top-level ``urdf/`` packaged, see ``pyproject.toml``) when installed, else the top-level
    ``urdf/`` of the source tree (checkouts and editable installs)."""
    package = Path(__file__).resolve().parents[1]
    installed = package / "catalog_files"
    return installed if installed.is_dir() else package.parent / "urdf"


#: The catalog folder: the top-level ``urdf/`` of the repository, shipped in the wheel as
#: ``fault_tolerant_design/catalog_files/``.
CATALOG_DIR: Path = _catalog_dir()

#: Section 7.4.1's printed column orders of the minimum and maximum reach robots from (98) and
#: (99). The catalog's ``7r_*_min``/``_max`` arms are chosen by the column-order sweep
#: (:func:`fault_tolerant_design.design.column_orders.sweep_column_orders`); their sidecars record
#: the sweep's order, its ``R_max`` and these printed orders beside them.
MIN_ORDERS: dict[str, tuple[int, ...]] = {
    "eq98": (1, 2, 5, 7, 4, 3, 6),
    "eq99": (5, 1, 4, 6, 2, 3, 7),
}
MAX_ORDERS: dict[str, tuple[int, ...]] = {
    "eq98": (2, 7, 3, 5, 4, 1, 6),
    "eq99": (3, 5, 2, 4, 7, 1, 6),
}

_PA10 = DHTable.from_degrees(
    [-90, 90, -90, 90, -90, 90, 0],
    [0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0.450, 0, 0.5, 0, 0.08],
    # Fig. 36: "the joint values for the PA-10 are set to [0, 0, 0, -90, 0, 0, 0] degrees".
    [0, 0, 0, -90, 0, 0, 0],
)
_MODIFIED_ARM = DHTable.from_degrees(
    [-90, 90, -90, 90, -90, 90, 0],
    [0, 2, 0, 2, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 1.1],
    # eq (125), the optimised design configuration (Table 18's theta column).
    [0, 23, 132, 316, 307, 273, 114],
)


@dataclass(frozen=True)
class ReferenceDesign:
    """One catalog entry, computed from the reference's data.

    Attributes:
        name: Catalog name (file stem).
        dh: The arm; ``dh.theta`` is the design configuration [rad].
        task: ``"planar"``, ``"position"`` or ``"full"``: the rows of the base-frame Jacobian the
            design prescribes.
        source: JSON-ready provenance (reference table/equation, Jacobian name, column order,
            convention, residual).
        source_jacobian: The Jacobian the design reproduces at its design configuration up to a
            rotation, shape ``(m, n)`` with ``m`` = 2, 6 or 6 (task rows; ``None`` for arms given
            by a DH table); compare Gram matrices.
        residual: Distance of ``source_jacobian`` to the exact Jacobian that was realised
            (0 for exact sources; about 1e-4 for the 4-decimal (98) and (99)).
    """

    name: str
    dh: DHTable
    task: str
    source: dict[str, Any]
    source_jacobian: NDArray[np.float64] | None = field(default=None, repr=False)
    residual: float = 0.0

    def sidecar(self, joint_limit: float = DEFAULT_JOINT_LIMIT) -> dict[str, Any]:
        """The ``NAME.json`` content."""
        return {
            "name": self.name,
            "dof": self.dh.n,
            "design_q_rad": self.dh.design_q.tolist(),
            "tool_frame": TOOL_FRAME,
            "task": self.task,
            "joint_names": joint_names(self.dh.n),
            "joint_limit_rad": joint_limit,
            "dh": self.dh.to_dict(),
            "source": self.source,
        }


def planar_dh_from_jacobian(J: ArrayLike) -> DHTable:
    """DH table (``alpha = d = 0``) of the planar arm with positional Jacobian ``J`` (eqs 12-15).

    Uses :func:`fault_tolerant_design.design.planar.planar_arm`: ``a_i = ||j*_i||`` (eq 13) and the
    relative joint angles ``theta_i`` in ``(-pi, pi]``. The arm's base-frame Jacobian rows x, y
    at ``q = 0`` equal ``J`` exactly (no base rotation).

    Args:
        J: Planar positional Jacobian, shape ``(2, n)`` with ``n >= 2``.

    Returns:
        The planar arm.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array.
        NotPlanarError: If ``J`` does not have 2 rows and at least 2 columns.
    """
    arm = planar_arm(J)
    n = arm.link_lengths.shape[0]
    return DHTable(alpha=np.zeros(n), a=arm.link_lengths, d=np.zeros(n), theta=arm.theta)


def _planar_designs() -> list[ReferenceDesign]:
    designs = []
    for jac, stem, table in (("eq32", "planar3r", "Table 2"), ("eq41", "planar4r", "Table 3")):
        J = named_jacobian(jac)
        for des in planar_designs(J):
            cols = des.representative
            Js = apply_signed_permutation(J, cols)
            source: dict[str, Any] = {
                "reference": table if jac == "eq32" else f"{table}, robot {des.number}",
                "jacobian": jac,
                "columns": list(cols),
                "label": des.label,
                "method": "planar.planar_designs (eqs 12-17)",
            }
            designs.append(
                ReferenceDesign(
                    name=f"{stem}_{des.number}",
                    dh=planar_dh_from_jacobian(Js),
                    task="planar",
                    source=source,
                    source_jacobian=Js,
                )
            )
    return designs


def _solved(
    name: str, jac: str, cols: tuple[int, ...] | None, task: str, reference: str
) -> ReferenceDesign:
    return _from_jacobian(name, named_jacobian(jac), jac, cols, task, reference)


def _from_jacobian(
    name: str,
    J: ArrayLike,
    jacobian: str,
    cols: Sequence[int] | None,
    task: str,
    reference: str,
    method: str = "dh_from_jacobian (Chapter 3)",
    extra: dict[str, Any] | None = None,
) -> ReferenceDesign:
    """The design of ``J`` in column order ``cols`` by the DH-from-Jacobian solver, with its
    provenance (``extra`` numbers recorded before ``method``)."""
    sol = dh_from_jacobian(J, columns=cols)
    return ReferenceDesign(
        name=name,
        dh=sol.dh,
        task=task,
        source={
            "reference": reference,
            "jacobian": jacobian,
            "columns": list(sol.columns),
            "convention": sol.convention,
            "residual": sol.residual,
            **{k: float(v) for k, v in (extra or {}).items()},
            "method": method,
        },
        source_jacobian=apply_signed_permutation(J, sol.columns),
        residual=sol.residual,
    )


def _swept(jac: str) -> list[ReferenceDesign]:
    """``7r_JAC_min`` and ``7r_JAC_max``: the extreme-reach orders of the column-order sweep."""
    from fault_tolerant_design.design.column_orders import reference_sweep

    sweep = reference_sweep(jac)
    out = []
    for which, printed, table in (("min", MIN_ORDERS, "13"), ("max", MAX_ORDERS, "14")):
        i = sweep.chosen(which)
        order = tuple(int(c) for c in sweep.orders[i])
        ref = f"eq {jac[2:]}, Section 7.4.1 {which} reach" + (
            f", Table {table}" if jac == "eq98" else ""
        )
        des = _solved(f"7r_{jac}_{which}", jac, order, "full", ref)
        des.source["method"] = "column-order sweep (all 7! orders, max reach) + dh_from_jacobian"
        des.source["R_max"] = float(sweep.R_max[i])
        des.source["sweep"] = {
            "choice": which,
            "n_designs": len(sweep.R_max),
            "ties": [sweep.entry(t) for t in sweep.ties[which]],
            "printed_columns": list(printed[jac]),
            "printed_columns_R_max": float(sweep.R_max[sweep.index_of(printed[jac])]),
            "seed": sweep.seed,
            "cloud": sweep.cloud,
            "candidates": sweep.candidates,
            "tie_tolerance": sweep.tie_tolerance,
        }
        out.append(des)
    return out


def mixed_positioning_jacobian() -> NDArray[np.float64]:
    """A 6 x 4 RPRP Jacobian: eq (91) with unit positional columns, joints 2 and 4 prismatic.

    The positional rows are (91)'s scaled by ``2 / sqrt(3)`` (every column of (91) has
    ``||v|| = sqrt(3) / 2``), so ``J_v`` is still optimally fault tolerant for positioning
    (``K`` scales with ``J_v``); columns 2 and 4 become prismatic (``w = 0``, unit ``v``),
    columns 1 and 3 keep (91)'s unit ``w`` (``v . w = 0`` is unaffected by the scaling).
    """
    J = named_jacobian("eq91").copy()
    J[:3] *= 2.0 / math.sqrt(3.0)
    J[3:, [1, 3]] = 0.0
    return J


def _mixed() -> ReferenceDesign:
    return _from_jacobian(
        "mixed_positioning_rprp",
        mixed_positioning_jacobian(),
        "mixed_positioning_jacobian",
        None,
        "position",
        "beyond the reference (Section 8.2): eq 91 with unit positional columns, joints 2 and 4 "
        "prismatic",
        "dh_from_jacobian (Chapter 3, prismatic columns)",
    )


def _table(name: str, dh: DHTable, reference: str) -> ReferenceDesign:
    return ReferenceDesign(
        name=name,
        dh=dh,
        task="full",
        source={"reference": reference, "method": "DH table"},
        source_jacobian=dh_jacobian(dh),
    )


def _all_designs() -> list[ReferenceDesign]:
    designs = _planar_designs()
    designs.append(_solved("positioning_table8", "eq91", None, "position", "eq 91, Table 8"))

    for name, dh, source, J in catalog_entries():
        designs.append(ReferenceDesign(name, dh, "position", source, source_jacobian=J))
    for jac, ref in (("eq98", "Table 11"), ("eq99", "Section 7.4.1")):
        designs.append(_solved(f"7r_{jac}", jac, None, "full", f"eq {jac[2:]}, {ref}"))
        designs.extend(_swept(jac))
    designs.append(_table("pa10", _PA10, "Table 16; design pose from Fig. 36's joint values"))
    designs.append(_table("modified_arm", _MODIFIED_ARM, "Table 18; design configuration eq 125"))
    designs.append(_mixed())
    return designs


def catalog_designs() -> dict[str, ReferenceDesign]:
    """Compute every catalog design from the reference's data (no files read).

    Returns:
        Name -> design, in catalog order.
    """
    return {d.name: d for d in _all_designs()}


_NAMES: tuple[str, ...] = (
    *(f"planar3r_{k}" for k in range(1, 5)),
    *(f"planar4r_{k}" for k in range(1, 15)),
    "positioning_table8",
    *(f"positioning_group{g}_best" for g in (4, 5, 6, 7)),
    "7r_eq98",
    "7r_eq98_min",
    "7r_eq98_max",
    "7r_eq99",
    "7r_eq99_min",
    "7r_eq99_max",
    "pa10",
    "modified_arm",
    "mixed_positioning_rprp",
)


def catalog_names() -> list[str]:
    """The catalog's design names, in catalog order (planar 3R, planar 4R, positioning, 7R, ...,
    and the mixed revolute/prismatic example ``mixed_positioning_rprp``)."""
    return list(_NAMES)


def _check_name(name: str) -> None:
    if not isinstance(name, str) or name not in _NAMES:
        raise UnknownNameError(
            f"unknown catalog design {name!r}; known designs: {', '.join(_NAMES)}", name
        )


def catalog_path(name: str, directory: str | Path | None = None) -> Path:
    """Path of a catalog URDF, ``urdf/NAME.urdf``.

    Args:
        name: One of :func:`catalog_names`.
        directory: Catalog folder (default :data:`CATALOG_DIR`).

    Returns:
        The path (not checked for existence).

    Raises:
        UnknownNameError: If ``name`` is not a catalog design.
    """
    _check_name(name)
    return Path(directory or CATALOG_DIR) / f"{name}.urdf"


def catalog_sidecar(name: str, directory: str | Path | None = None) -> dict[str, Any]:
    """The sidecar ``urdf/NAME.json`` of a catalog design.

    Args:
        name: One of :func:`catalog_names`.
        directory: Catalog folder (default :data:`CATALOG_DIR`).

    Returns:
        The parsed JSON object.

    Raises:
        UnknownNameError: If ``name`` is not a catalog design.
        InputFileError: If the sidecar is missing or not valid JSON.
    """
    path = catalog_path(name, directory).with_suffix(".json")
    return read_sidecar_json(path, hint="; run scripts/generate_urdfs.py")


def catalog_dh(name: str, directory: str | Path | None = None) -> DHTable:
    """The DH table of a catalog design, read from its sidecar.

    Args:
        name: One of :func:`catalog_names`.
        directory: Catalog folder (default :data:`CATALOG_DIR`).

    Returns:
        The arm, with ``theta`` = the design configuration.

    Raises:
        UnknownNameError: If ``name`` is not a catalog design.
        InputFileError: If the sidecar is missing or unreadable.
        DHError: If the sidecar's ``dh`` entry is malformed.
    """
    return DHTable.from_dict(catalog_sidecar(name, directory)["dh"])


def write_catalog(
    directory: str | Path,
    *,
    names: Sequence[str] | None = None,
    progress: Callable[[int], None] | None = None,
    overwrite_package_catalog: bool = False,
) -> list[Path]:
    """Write ``NAME.urdf`` and ``NAME.json`` for catalog designs (atomically).

    Args:
        directory: Destination folder; must exist. The package's own catalog
            (:data:`CATALOG_DIR`) is refused unless ``overwrite_package_catalog`` is set.
        names: Designs to write (default all).
        progress: Called with 1 after each design.
        overwrite_package_catalog: Allow ``directory`` to be :data:`CATALOG_DIR` (only
            ``scripts/generate_urdfs.py`` regenerates the shipped catalog).

    Returns:
        The written paths (URDF and JSON per design).

    Raises:
        UnknownNameError: If a name is not a catalog design.
        InputFileError: If ``directory`` is missing or empty, does not exist, is not writable,
            or is the package's catalog without ``overwrite_package_catalog``.
    """
    if not isinstance(directory, (str, Path)) or not str(directory).strip():
        raise InputFileError(
            f"write_catalog needs a destination directory; got {directory!r}", directory
        )
    out_dir = Path(directory)
    if not out_dir.is_dir():
        raise InputFileError(f"catalog directory {str(out_dir)!r} does not exist", str(out_dir))
    if out_dir.resolve() == CATALOG_DIR.resolve() and not overwrite_package_catalog:
        raise InputFileError(
            f"{str(out_dir)!r} is the package's own catalog; write into another directory "
            "(scripts/generate_urdfs.py regenerates the shipped one)",
            str(out_dir),
        )
    wanted = list(names) if names is not None else catalog_names()
    for nm in wanted:
        _check_name(nm)
    designs = catalog_designs()
    written = []
    for nm in wanted:
        written.extend(write_design(designs[nm], out_dir))
        if progress is not None:
            progress(1)
    return written


def write_design(design: ReferenceDesign, directory: str | Path) -> list[Path]:
    """Write ``NAME.urdf`` and its sidecar ``NAME.json`` for one design (atomically).

    Args:
        design: The design (its ``name`` is the file stem).
        directory: Destination folder; must exist.

    Returns:
        The two written paths.

    Raises:
        InputFileError: If the folder does not exist or is not writable.
    """
    if not isinstance(design, ReferenceDesign):
        raise InvalidArgumentError(
            f"expected a ReferenceDesign; got {type(design).__name__}", design
        )
    out_dir = check_output_dir(directory, "catalog directory")
    text = dh_to_urdf(design.dh, design.name, source=design.source)
    return [
        atomic_write_text(out_dir / f"{design.name}.urdf", text),
        atomic_write_json(out_dir / f"{design.name}.json", design.sidecar()),
    ]


def order_design(
    name: str, jacobian: str, J: ArrayLike, order: Sequence[int], R_max: float, note: str
) -> ReferenceDesign:
    """A design of one column order of ``J`` (e.g. from ``ftd permutations --urdf-dir``).

    Args:
        name: File stem.
        jacobian: Name of the Jacobian (recorded in the sidecar).
        J: The 6 x n Jacobian.
        order: 1-based column order.
        R_max: Its maximum reach [m] (recorded).
        note: Provenance text (recorded as ``reference``).

    Returns:
        The design (``task = "full"``).

    Raises:
        NotRevoluteError: If ``J`` is not revolute within the default tolerance.
        InvalidArgumentError: If ``order`` is not a permutation of its columns.
    """
    return _from_jacobian(  # dh_from_jacobian validates the order
        name,
        J,
        jacobian,
        order,
        "full",
        note,
        "column-order sweep + dh_from_jacobian (Chapter 3)",
        {"R_max": R_max},
    )
