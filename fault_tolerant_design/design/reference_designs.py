"""The reference's designs, computed from its data: the content of the catalog.

Each :class:`ReferenceDesign` is an arm (a DH table whose ``theta`` is the design
configuration), its task rows and its provenance: the planar arms of Tables 2-3, the positioning
arms of Tables 7-8, the 7R arms of (98)/(99) and their extreme-reach column orders (Section
7.4.1), the PA-10 and the modified anthropomorphic arm (Tables 16, 18) and a mixed
revolute/prismatic example. :mod:`fault_tolerant_design.design.catalog` writes them as files.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.signed_permutations import apply_signed_permutation
from fault_tolerant_design.design.dh import DHTable, dh_jacobian
from fault_tolerant_design.design.dh_from_jacobian import dh_from_jacobian
from fault_tolerant_design.design.planar import planar_arm
from fault_tolerant_design.design.planar_designs import planar_designs
from fault_tolerant_design.design.positioning import catalog_entries
from fault_tolerant_design.design.urdf import DEFAULT_JOINT_LIMIT, TOOL_FRAME, joint_names

__all__ = [
    "MAX_ORDERS",
    "MIN_ORDERS",
    "ReferenceDesign",
    "catalog_designs",
    "mixed_positioning_jacobian",
    "order_design",
    "planar_dh_from_jacobian",
]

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
