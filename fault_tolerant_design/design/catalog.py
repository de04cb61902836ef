"""The design catalog in the top-level ``urdf/`` folder.

Every design the reference defines is stored as ``urdf/NAME.urdf`` (written by
:func:`fault_tolerant_design.design.urdf.dh_to_urdf`) plus a sidecar ``urdf/NAME.json``::

    {"name", "dof", "design_q_rad", "tool_frame": "tool", "task", "joint_names",
     "joint_limit_rad", "dh": {"alpha_deg", "a", "d", "theta_deg"}, "source": {...}}

``design_q_rad`` are the URDF joint values of the design configuration (equal to the DH
``theta``; for a prismatic joint its offset ``d`` [m], and the DH entry carries ``joint_types``); ``task`` is ``"planar"`` (rows x, y of the base-frame Jacobian), ``"position"``
(rows x, y, z) or ``"full"`` (all six rows). :func:`~fault_tolerant_design.design.reference_designs.catalog_designs` computes every entry
from the reference's data; ``scripts/generate_urdfs.py`` (i.e. :func:`write_catalog`)
regenerates the folder.

Sidecars are read by :func:`fault_tolerant_design.design.sidecar.read_sidecar_json`, the one
sidecar reader.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.reference_designs import ReferenceDesign, catalog_designs
from fault_tolerant_design.design.sidecar import read_sidecar_json
from fault_tolerant_design.design.urdf import dh_to_urdf
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError, UnknownNameError
from fault_tolerant_design.io import atomic_write_json, atomic_write_text, check_output_dir

__all__ = [
    "CATALOG_DIR",
    "catalog_dh",
    "catalog_names",
    "catalog_path",
    "catalog_sidecar",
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
