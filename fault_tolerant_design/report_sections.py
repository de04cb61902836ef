"""The sections of ``ftd reproduce``, one function per reproduced item, in report order.

Each function takes a :class:`~fault_tolerant_design.report.ReportContext` and returns a
:class:`~fault_tolerant_design.report.Section`. Monte Carlo sections derive their seeds from
``ctx.seed`` and record them with their sample counts.
"""

from __future__ import annotations

from collections.abc import Callable

from . import published as P
from .report import ReportContext, Section, compare

__all__ = ["SECTIONS"]


def _named_jacobians(ctx: ReportContext) -> Section:
    from .jacobians import JACOBIAN_NAMES, named_jacobian
    from .measures import measure

    comps = []
    data: dict[str, object] = {}
    for name in JACOBIAN_NAMES:
        J = named_jacobian(name)
        m, n = J.shape
        if n <= m:
            continue
        rep = measure(J, 1)
        data[name] = rep.to_dict()
        pub = P.NAMED_JACOBIAN_K.get(name)
        if pub is not None:
            dec = int(pub["decimals"])
            comps.append(
                compare(
                    f"K of {name}",
                    round(rep.K, dec + 2),
                    float(pub["K"]),
                    0.5 * 10.0**-dec,
                    "half a unit of the last printed decimal",
                )
            )
    J41 = named_jacobian("eq41")
    rep2 = measure(J41, 2)
    data["eq41 (2 failures)"] = rep2.to_dict()
    pub2 = P.NAMED_JACOBIAN_K["eq41 (2 failures)"]
    comps.append(
        compare(
            "K of eq41, two failures",
            round(rep2.K, 6),
            round(float(pub2["K"]), 6),
            0.5e-4,
            "half a unit of the 4th decimal",
            errata="eq (41), two failures",
        )
    )
    return Section(
        key="jacobians",
        title="K of every named Jacobian",
        comparisons=tuple(comps),
        text="Single-failure K (eq 5) of each redundant named Jacobian, computed with `ftd measure`.",
        data=data,
    )


def _sections() -> dict[str, Callable[[ReportContext], Section]]:
    from . import report_sections_planar as planar

    return {
        "jacobians": _named_jacobians,
        "table2": planar.section_table_2,
        "table3": planar.section_table_3,
        "planar3r": planar.section_planar3r_global,
        "section4_5": planar.section_section_4_5,
        "table4": planar.section_table_4,
    }


#: Section key -> function, in report order.
SECTIONS: dict[str, Callable[[ReportContext], Section]] = _sections()
