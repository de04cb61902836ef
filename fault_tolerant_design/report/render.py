"""Rendering of a report: Markdown, HTML and the JSON of every number.

Pure functions of the sections; :func:`~fault_tolerant_design.report.runner.reproduce` writes
what they return.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fault_tolerant_design.io import to_jsonable
from fault_tolerant_design.report.base import Comparison, Section

__all__ = [
    "ReportCounts",
    "count_comparisons",
    "report_html",
    "report_markdown",
    "results_json",
    "section_markdown",
]

_STYLE = (
    "body{font-family:sans-serif;max-width:70em;margin:auto}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}"
    "img{max-width:100%}"
)


def _fmt(v: object) -> str:
    if v is None:
        return "[withheld]"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if v == 0:
            return "0"
        a = abs(v)
        return f"{v:.4g}" if (a < 1e-3 or a >= 1e5) else f"{v:.6g}"
    return str(v)


def _comparison_row(c: Comparison) -> str:
    holds = "withheld" if c.published is None else ("yes" if c.holds else "**no**")
    if c.errata:
        holds += f" (errata: {c.errata})"
    tol = "" if c.tolerance is None else _fmt(float(c.tolerance))
    diff = "" if c.difference is None else _fmt(c.difference)
    return f"| {c.item} | {_fmt(c.ours)} | {_fmt(c.published)} | {diff} | {tol} | {holds} |"


def section_markdown(s: Section) -> str:
    """One section as Markdown: heading, text, the comparison table, the figures."""
    out = [f"## {s.title}", ""]
    if s.text:
        out += [s.text.strip(), ""]
    if s.comparisons:
        out += [
            "| item | ours | published | difference | tolerance | holds |",
            "| --- | ---: | ---: | ---: | ---: | :---: |",
        ]
        out += [_comparison_row(c) for c in s.comparisons]
        bases = sorted({c.basis for c in s.comparisons if c.basis})
        if bases:
            out += ["", "Tolerances: " + "; ".join(bases) + "."]
        out.append("")
    for fig in s.figures:
        out += [f"![{Path(fig).stem}]({fig})", ""]
    return "\n".join(out)


def _contents(sections: Sequence[Section]) -> list[str]:
    out = ["Contents:", ""]
    for s in sections:
        comps = [c for c in s.comparisons if c.published is not None]
        ok = sum(c.holds is True for c in comps)
        out.append(f"- {s.title}: {ok}/{len(comps)} within tolerance")
    out.append("")
    return out


@dataclass(frozen=True)
class ReportCounts:
    """How the comparisons of a report came out.

    Attributes:
        items: Comparisons with a published value.
        within: Comparisons within tolerance.
        differing: Comparisons outside tolerance.
        withheld: Comparisons whose published value is withheld.
        errata: Errata references of the differing comparisons, sorted.
    """

    items: int
    within: int
    differing: int
    withheld: int
    errata: tuple[str, ...]

    def summary(self) -> str:
        """One sentence for the report's head."""
        text = (
            f"{self.items} published values reproduced: {self.within} within tolerance, "
            f"{self.differing} differing (see docs/errata.md); {self.withheld} values computed "
            "where the reference withholds them."
        )
        if self.errata:
            text += " Differing items are explained in docs/errata.md: " + "; ".join(self.errata)
            text += "."
        return text


def count_comparisons(sections: Sequence[Section]) -> ReportCounts:
    """The counts over every comparison of ``sections``."""
    comps = [c for s in sections for c in s.comparisons]
    return ReportCounts(
        items=sum(c.published is not None for c in comps),
        within=sum(c.holds is True for c in comps),
        differing=sum(c.holds is False for c in comps),
        withheld=sum(c.published is None for c in comps),
        errata=tuple(sorted({c.errata for c in comps if c.errata and c.holds is False})),
    )


def report_markdown(sections: Sequence[Section], *, seed: int, quick: bool) -> str:
    """The whole report as Markdown: head, contents, every section."""
    head = [
        "# fault_tolerant_design: the reference reproduced",
        "",
        f"Seed {seed}, {'quick' if quick else 'default'} sample sizes. "
        + count_comparisons(sections).summary(),
        "",
    ]
    return "\n".join(head + _contents(sections) + [section_markdown(s) for s in sections])


def report_html(markdown_text: str) -> str:
    """The Markdown report as one HTML page (tables rendered)."""
    import markdown

    body = markdown.markdown(markdown_text, extensions=["tables"])
    return (
        "<!doctype html><html><head><meta charset='utf-8'><title>fault_tolerant_design report"
        f"</title><style>{_STYLE}</style></head><body>" + body + "</body></html>\n"
    )


def _comparison_json(c: Comparison) -> dict[str, Any]:
    return {
        "item": c.item,
        "ours": c.ours,
        "published": c.published,
        "difference": c.difference,
        "tolerance": c.tolerance,
        "holds": c.holds,
        "basis": c.basis,
        "errata": c.errata,
    }


def results_json(sections: Sequence[Section], *, seed: int, quick: bool) -> dict[str, Any]:
    """Every number of the report as :func:`~fault_tolerant_design.io.to_jsonable` makes it
    (NaN -> null): ``results.json``."""
    counts = count_comparisons(sections)
    results = {
        "seed": seed,
        "quick": quick,
        "summary": {
            "errata": list(counts.errata),
            "items": counts.items,
            "within_tolerance": counts.within,
            "differing": counts.differing,
            "withheld": counts.withheld,
        },
        "sections": {
            s.key: {
                "title": s.title,
                "comparisons": [_comparison_json(c) for c in s.comparisons],
                "figures": list(s.figures),
                "data": s.data,
            }
            for s in sections
        },
    }
    return dict(to_jsonable(results))
