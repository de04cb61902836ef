"""Report sections of the planar designs: Table 2 with Fig 6 (the 3R arms of eq 32) and Table 3
with Fig 12 (the 4R arms of eq 41), from
:func:`~fault_tolerant_design.design.planar_designs.planar_designs`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.catalog import catalog_dh
from fault_tolerant_design.design.planar_designs import PlanarDesign, planar_designs
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report.base import Comparison, ReportContext, Section, compare
from fault_tolerant_design.report.figures import draw_planar_arms

__all__ = [
    "section_table_2",
    "section_table_3",
]


_SYMBOLS_3R = {"Ls": P.L_S, "Ll": P.L_L}
_SYMBOLS_4R = {"La": P.L_A, "Lb": P.L_B, "Lc": P.L_C, "Ld": P.L_D}


def _symbols(lengths: ArrayLike, table: dict[str, float], scale: float = 1.0) -> str:
    return ", ".join(
        next((k for k, v in table.items() if abs(a - v * scale) <= 1e-9), f"{a:.6g}")
        for a in np.asarray(lengths, dtype=np.float64)
    )


# --------------------------------------------------------------------------- Table 2, Fig 6
def _design_data(d: PlanarDesign) -> dict[str, Any]:
    """A design's row of the section data (angles [deg] to 9 decimals)."""
    return {
        "number": d.number,
        "label": d.label,
        "link_lengths": d.link_lengths,
        "theta_deg": np.round(np.degrees(d.theta), 9),
        "reach": d.reach,
    }


def section_table_2(ctx: ReportContext) -> Section:
    """Table 2: the four planar 3R arms of eq (32) and Fig 6."""
    designs = planar_designs(named_jacobian("eq32"))
    comps: list[Comparison] = []
    data: dict[str, Any] = {"designs": []}
    comps.append(compare("number of distinct 3R arms", len(designs), len(P.TABLE_2), 0))
    for d, (label, theta_pub, links_pub) in zip(designs, P.TABLE_2, strict=False):
        theta = np.degrees(d.theta)
        comps.append(compare(f"arm {d.number}: column order", d.label, label, None))
        comps.append(
            compare(
                f"arm {d.number} ({label}): link lengths",
                _symbols(d.link_lengths, _SYMBOLS_3R),
                _symbols(links_pub, _SYMBOLS_3R),
                None,
                "link lengths exact (L_s = sqrt(2/3), L_l = sqrt 2) to 1e-9",
            )
        )
        for i in range(3):
            comps.append(
                compare(
                    f"arm {d.number} ({label}): theta_{i + 1} [deg]",
                    round(float(theta[i]), 6),
                    float(theta_pub[i]),
                    0.5,
                    "angles: half a unit of the printed integer degree",
                )
            )
        data["designs"].append(_design_data(d))
    names = [f"planar3r_{k}" for k in range(1, 5)]
    fig = draw_planar_arms(
        [catalog_dh(n) for n in names],
        [f"({chr(97 + k)}) {n}: {P.TABLE_2[k][0]}" for k, n in enumerate(names)],
        ctx.figure_path("fig06_planar3r_arms.png"),
        title="Fig 6: the four optimally fault-tolerant planar 3R arms at their design pose",
    )
    return Section(
        key="table2",
        title="Table 2: planar 3R arms from eq (32) (and Fig 6)",
        comparisons=tuple(comps),
        text="The distinct arms of the signed column permutations of eq (32) "
        "(`ftd planar-designs eq32`), numbered in Table 2's column order; angles are the "
        "relative joint angles (eq 15 as printed gives the mirror image, docs/errata.md).",
        figures=(str(fig.relative_to(ctx.out_dir)),),
        data=data,
    )


# --------------------------------------------------------------------------- Table 3, Fig 12
def section_table_3(ctx: ReportContext) -> Section:
    """Table 3: the 14 link-length sets of eq (41) and Fig 12."""
    designs = planar_designs(named_jacobian("eq41"))
    comps: list[Comparison] = [
        compare("number of distinct 4R arms", len(designs), len(P.TABLE_3_LINKS), 0)
    ]
    data: dict[str, Any] = {"designs": []}
    for d, links_pub in zip(designs, P.TABLE_3_LINKS, strict=False):
        comps.append(
            compare(
                f"robot {d.number}: (a_1, a_2, a_3, a_4)",
                _symbols(d.link_lengths, _SYMBOLS_4R),
                _symbols(links_pub, _SYMBOLS_4R),
                None,
                "link lengths exact (L_a..L_d of Section 5.3) to 1e-9",
            )
        )
        data["designs"].append(_design_data(d))
    names = [f"planar4r_{k}" for k in range(1, 15)]
    fig = draw_planar_arms(
        [catalog_dh(n) for n in names],
        [f"({chr(97 + k)}) robot {k + 1}" for k in range(14)],
        ctx.figure_path("fig12_planar4r_arms.png"),
        title="Fig 12: the fourteen optimally fault-tolerant planar 4R arms at their design pose",
    )
    return Section(
        key="table3",
        title="Table 3: planar 4R arms from eq (41) (and Fig 12)",
        comparisons=tuple(comps),
        text="Link lengths of the distinct arms of the signed column permutations of eq (41) "
        "(`ftd planar-designs eq41`), as symbols L_a..L_d.",
        figures=(str(fig.relative_to(ctx.out_dir)),),
        data=data,
    )
