"""The sections of ``ftd reproduce``, one function per reproduced item, registered in report order.

Each function takes a :class:`~fault_tolerant_design.report.base.ReportContext` and returns a
:class:`~fault_tolerant_design.report.base.Section`. Monte Carlo sections derive their seeds from
``ctx.seed`` and record them with their sample counts.

To add sections: write them in a module ``sections_<topic>.py`` that imports only
:mod:`~fault_tolerant_design.report.base` and :mod:`~fault_tolerant_design.report.shared` of the
report machinery, import it here and add its keys to :data:`SECTIONS` where they belong in the
report's order. A section that reuses a computation of another (through ``ctx.shared``, under
the same key) names it in :data:`SHARES`, after it in the report's order.
"""

from __future__ import annotations

import shutil

from fault_tolerant_design.core.jacobians import JACOBIAN_NAMES, named_jacobian
from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.design.catalog import CATALOG_DIR, catalog_names
from fault_tolerant_design.report import published as P
from fault_tolerant_design.report import sections_7r_arms as arms7r
from fault_tolerant_design.report import sections_design7r as design7r
from fault_tolerant_design.report import sections_limits as limits
from fault_tolerant_design.report import sections_maps as maps
from fault_tolerant_design.report import sections_measures as measures
from fault_tolerant_design.report import sections_planar as planar
from fault_tolerant_design.report import sections_planar_designs as planar_designs
from fault_tolerant_design.report import sections_positioning as positioning
from fault_tolerant_design.report import sections_volumes as volumes
from fault_tolerant_design.report import sections_workspace as workspace
from fault_tolerant_design.report.base import ReportContext, Section, SectionFunction, compare
from fault_tolerant_design.viewer import scene as viewer

__all__ = ["SECTIONS", "SHARES"]


def _named_jacobians(ctx: ReportContext) -> Section:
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
            errata="eq (41), two failures (docs/errata.md)",
        )
    )
    return Section(
        key="jacobians",
        title="K of every named Jacobian",
        comparisons=tuple(comps),
        text="Single-failure K (eq 5) of each redundant named Jacobian, computed with `ftd measure`.",
        data=data,
    )


def _catalog(ctx: ReportContext) -> Section:
    """The URDF catalog copied into DIR/urdf/ and a static MeshCat page per family."""
    names = catalog_names()
    dest = ctx.out_dir / "urdf"
    dest.mkdir(parents=True, exist_ok=True)
    for name in names:
        for ext in (".urdf", ".json"):
            src = CATALOG_DIR / f"{name}{ext}"
            if src.exists():
                shutil.copyfile(src, dest / src.name)
    families = {
        "planar3r": [n for n in names if n.startswith("planar3r_")],
        "planar4r": [n for n in names if n.startswith("planar4r_")],
        "positioning": [n for n in names if n.startswith("positioning")],
        "7r": [n for n in names if n.startswith("7r_")],
        "anthropomorphic": [n for n in names if n in ("pa10", "modified_arm")],
    }

    pages: list[str] = []
    vdir = ctx.out_dir / "viewer"
    vdir.mkdir(parents=True, exist_ok=True)
    write_html = viewer.write_arms_html
    with ctx.steps(len(families), "MeshCat pages") as advance:
        for fam, members in families.items():
            if members:
                write_html(members, vdir / f"{fam}.html", highlight="critical")
                pages.append(f"viewer/{fam}.html")
            advance(1)
    links = ", ".join(f"[{p}]({p})" for p in pages)
    return Section(
        key="catalog",
        title="The design catalog (URDF) and MeshCat scenes",
        text=(
            f"{len(names)} designs copied into `urdf/` (URDF + JSON sidecar each; regenerate with "
            "`scripts/generate_urdfs.py`). Static MeshCat pages (open offline in a browser; the "
            "critical joints at the design pose highlighted): " + (links or "none") + "."
        ),
        data={"designs": names, "families": families, "viewer_pages": pages},
    )


#: Section key -> function, in report order.
SECTIONS: dict[str, SectionFunction] = {
    "jacobians": _named_jacobians,
    "table2": planar_designs.section_table_2,
    "table3": planar_designs.section_table_3,
    "planar3r": planar.section_planar3r_global,
    "section4_5": planar.section_4_5,
    "table4": planar.section_table_4,
    "table5": positioning.section_table_5,
    "table6": positioning.section_table_6,
    "figs16_17": positioning.section_figs_16_17,
    "table7": workspace.section_table_7,
    "table8": workspace.section_table_8,
    "table11": arms7r.section_table_11,
    "table13": arms7r.section_table_13,
    "synthesis": design7r.section_synthesis,
    "column_orders": design7r.section_column_orders,
    "anthropomorphic": design7r.section_anthropomorphic,
    "modified_arm": arms7r.section_modified_arm,
    "pa10": arms7r.section_pa10,
    "table19": volumes.section_table_19,
    "table15": volumes.section_table_15,
    "table12": volumes.section_table_12,
    "trajectories": volumes.section_trajectories,
    "appendix_f": volumes.section_appendix_f,
    "joint_limits": limits.section_joint_limits,
    "maps": maps.section_maps,
    "measures": measures.section_measures,
    "catalog": _catalog,
}

#: Section key -> the earlier sections whose shared results it reuses (``ctx.shared``): Table 15's
#: row of the min robot of (98) is Table 19's estimate, Appendix F's manifold plots of that arm
#: are Figure 34's, the measures section's K row is the Table 8 estimate (and its cloud). The
#: runner hands what those sections computed forward; a parallel run starts the section after
#: them.
SHARES: dict[str, tuple[str, ...]] = {
    "table15": ("table19",),
    "appendix_f": ("table19",),
    "measures": ("table8",),
}
