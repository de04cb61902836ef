"""``ftd reproduce``: the reference's results regenerated beside the published values.

A report is a sequence of :class:`Section` objects, each produced by one function in
:mod:`fault_tolerant_design.report.sections`. A section holds comparisons (our value, the published
value, the difference, the tolerance and whether it holds), free text, figures and the raw data.
:func:`reproduce` runs the requested sections and writes into a directory:

- ``report.md`` and ``report.html`` (one section per reproduced item);
- ``results.json``: every number, the seeds and sample counts -- identical across runs with the same
  seed and options (timings are kept out of it and go to ``timings.json``);
- ``figures/*.png``, ``urdf/`` (the catalog), ``viewer/*.html`` (static MeshCat scenes).
"""

from __future__ import annotations

import contextlib
import json
import math
import time
import zlib
from collections.abc import Callable, Iterator, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import atomic_write_json, atomic_write_text, check_output_dir
from fault_tolerant_design.seeds import DEFAULT_SEED

__all__ = [
    "Comparison",
    "ProgressFactory",
    "ReportContext",
    "ReproduceResult",
    "Section",
    "compare",
    "reproduce",
    "section_names",
]


@dataclass(frozen=True)
class Comparison:
    """One reproduced number beside the published one.

    Attributes:
        item: What is compared (e.g. ``"K of eq (32)"``).
        ours: Our value (number or text).
        published: The published value; ``None`` when the reference withholds it.
        tolerance: Absolute tolerance for agreement (``None``: not a numeric comparison).
        holds: Whether ``|ours - published| <= tolerance``; ``None`` if withheld or not numeric.
        basis: Why this tolerance (printed precision, Monte Carlo error, ...).
        errata: Reference into docs/errata.md when the published value is wrong, else ``""``.
    """

    item: str
    ours: float | str | None
    published: float | str | None
    tolerance: float | None
    holds: bool | None
    basis: str = ""
    errata: str = ""

    @property
    def difference(self) -> float | None:
        """``ours - published`` when both are numbers."""
        if isinstance(self.ours, (int, float)) and isinstance(self.published, (int, float)):
            return float(self.ours) - float(self.published)
        return None


def compare(
    item: str,
    ours: float | str | None,
    published: float | str | None,
    tolerance: float | None,
    basis: str = "",
    errata: str = "",
) -> Comparison:
    """Build a :class:`Comparison`, deciding ``holds`` from the tolerance.

    Args:
        item: What is compared.
        ours: Our value.
        published: Published value (``None`` if withheld).
        tolerance: Absolute tolerance, or ``None`` for an exact (text) comparison.
        basis: Why this tolerance.
        errata: Errata reference, if the published value is known to be wrong.

    Returns:
        The comparison.
    """
    holds: bool | None
    if published is None or ours is None:
        holds = None
    elif isinstance(ours, (int, float)) and isinstance(published, (int, float)):
        tol = 0.0 if tolerance is None else tolerance
        holds = bool(math.isfinite(float(ours)) and abs(float(ours) - float(published)) <= tol)
    else:
        holds = str(ours) == str(published)
    return Comparison(item, ours, published, tolerance, holds, basis, errata)


@dataclass(frozen=True)
class Section:
    """One reproduced item of the reference.

    Attributes:
        key: Short name used by ``--only``.
        title: Heading.
        comparisons: The number-by-number comparisons.
        text: Markdown paragraphs (method, rules chosen, notes).
        figures: Paths of figures relative to the output directory.
        data: JSON-ready raw results (with seeds and sample counts).
    """

    key: str
    title: str
    comparisons: tuple[Comparison, ...] = ()
    text: str = ""
    figures: tuple[str, ...] = ()
    data: dict[str, Any] = field(default_factory=dict)


#: ``factory(total, description)`` -> a context manager yielding ``advance(n)``; how a caller (the
#: CLI) shows the progress of a long step inside a section. The library never prints.
ProgressFactory = Callable[[int, str], AbstractContextManager[Callable[[int], None]]]


@contextlib.contextmanager
def _no_progress(total: int, desc: str) -> Iterator[Callable[[int], None]]:
    del total, desc
    yield lambda n: None


@dataclass(frozen=True)
class ReportContext:
    """What every section function receives.

    Attributes:
        out_dir: Output directory (exists).
        quick: Small samples (CI).
        seed: Base seed; sections derive their own seeds from it deterministically.
        progress_factory: Shows the progress of long steps (``None``: silent).
    """

    out_dir: Path
    quick: bool
    seed: int
    progress_factory: ProgressFactory | None = None

    def steps(self, total: int, desc: str) -> AbstractContextManager[Callable[[int], None]]:
        """A context manager yielding ``advance(n)`` for a long step of ``total`` units."""
        factory = self.progress_factory or _no_progress
        return factory(total, desc)

    def derive_seed(self, *labels: object) -> int:
        """A seed for one Monte Carlo step, a deterministic function of ``seed`` and ``labels``."""
        text = "/".join(str(x) for x in labels)
        return (self.seed * 1_000_003 + zlib.crc32(text.encode())) % (2**31 - 1)

    def figure_path(self, name: str) -> Path:
        """``out_dir/figures/name`` (directory created)."""
        d = self.out_dir / "figures"
        d.mkdir(parents=True, exist_ok=True)
        return d / name


@dataclass(frozen=True)
class ReproduceResult:
    """Outcome of :func:`reproduce`.

    Attributes:
        out_dir: Where the report was written.
        sections: The sections, in report order.
        n_items: Number of comparisons with a published value.
        n_within: Comparisons within tolerance.
        n_differing: Comparisons outside tolerance.
        n_withheld: Comparisons whose published value is withheld.
        seconds: Wall time per section [s].
        errata: Errata references of the differing comparisons.
    """

    out_dir: Path
    sections: tuple[Section, ...]
    n_items: int
    n_within: int
    n_differing: int
    n_withheld: int
    seconds: dict[str, float]
    errata: tuple[str, ...] = ()


def section_names() -> tuple[str, ...]:
    """Keys of every available section, in report order."""
    from fault_tolerant_design.report.sections import SECTIONS

    return tuple(SECTIONS)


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


def _section_markdown(s: Section) -> str:
    out = [f"## {s.title}", ""]
    if s.text:
        out += [s.text.strip(), ""]
    if s.comparisons:
        out += [
            "| item | ours | published | difference | tolerance | holds |",
            "| --- | ---: | ---: | ---: | ---: | :---: |",
        ]
        for c in s.comparisons:
            holds = "withheld" if c.published is None else ("yes" if c.holds else "**no**")
            if c.errata:
                holds += f" (errata: {c.errata})"
            tol = "" if c.tolerance is None else _fmt(float(c.tolerance))
            diff = "" if c.difference is None else _fmt(c.difference)
            out.append(
                f"| {c.item} | {_fmt(c.ours)} | {_fmt(c.published)} | {diff} | {tol} | {holds} |"
            )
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


def _json_default(o: object) -> object:
    import numpy as np

    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _clean(obj: Any) -> Any:
    """Round-trip through JSON so results.json is plain and NaN-free (NaN -> null)."""
    text = json.dumps(obj, default=_json_default, sort_keys=True)
    data = json.loads(text)

    def fix(x: Any) -> Any:
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: fix(v) for k, v in x.items()}
        if isinstance(x, list):
            return [fix(v) for v in x]
        return x

    return fix(data)


def reproduce(
    out_dir: str | Path = "report",
    *,
    quick: bool = False,
    seed: int | None = None,
    only: Sequence[str] | None = None,
    progress: Callable[[str], None] | None = None,
    progress_factory: ProgressFactory | None = None,
) -> ReproduceResult:
    """Regenerate the reference's results and write the report.

    Args:
        out_dir: Output directory (created).
        quick: Small samples (about 3 minutes in all); what CI runs.
        seed: Base seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        only: Section keys to run (default: all); see :func:`section_names`.
        progress: Called with a section key when that section starts.
        progress_factory: Progress of long steps inside sections (see :data:`ProgressFactory`).

    Returns:
        The result, with counts of items reproduced, within tolerance and differing.

    Raises:
        InvalidArgumentError: If ``only`` is empty, names an unknown section, or ``seed`` is
            invalid.
        InputFileError: If ``out_dir`` is not a path that can be created and written.
        KeyboardInterrupt: Re-raised after an interruption, once report.md, report.html and
            results.json of the finished sections are written, marked partial.
    """
    from fault_tolerant_design.report.sections import SECTIONS

    seed = DEFAULT_SEED if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidArgumentError(f"seed must be a non-negative integer; got {seed!r}", seed)
    if only is not None and (isinstance(only, str) or not list(only)):
        raise InvalidArgumentError(
            f"only must be a non-empty list of section keys; got {only!r}; valid: "
            f"{', '.join(SECTIONS)}",
            only,
        )
    keys = list(SECTIONS) if only is None else list(only)
    unknown = [k for k in keys if k not in SECTIONS]
    if unknown:
        raise InvalidArgumentError(
            f"unknown report section(s) {', '.join(unknown)}; valid: {', '.join(SECTIONS)}", unknown
        )
    out = check_output_dir(out_dir, "report directory")
    out.mkdir(parents=True, exist_ok=True)
    ctx = ReportContext(out_dir=out, quick=quick, seed=seed, progress_factory=progress_factory)
    sections: list[Section] = []
    seconds: dict[str, float] = {}
    not_run: list[str] = []  # sections left out by an interruption (Ctrl-C)
    try:
        for key in keys:
            if progress is not None:
                progress(key)
            t0 = time.perf_counter()
            sections.append(SECTIONS[key](ctx))
            seconds[key] = round(time.perf_counter() - t0, 3)
    except KeyboardInterrupt:
        not_run = keys[len(sections) :]
    comps = [c for s in sections for c in s.comparisons]
    n_items = sum(c.published is not None for c in comps)
    n_within = sum(c.holds is True for c in comps)
    n_diff = sum(c.holds is False for c in comps)
    n_withheld = sum(c.published is None for c in comps)
    errata = sorted({c.errata for c in comps if c.errata and c.holds is False})
    summary = (
        f"{n_items} published values reproduced: {n_within} within tolerance, {n_diff} differing "
        f"(see docs/errata.md); {n_withheld} values computed where the reference withholds them."
    )
    if errata:
        summary += " Differing items are explained in docs/errata.md: " + "; ".join(errata) + "."
    md = [
        "# fault_tolerant_design: the reference reproduced",
        "",
        f"Seed {seed}, {'quick' if quick else 'default'} sample sizes. {summary}",
        "",
    ]
    if not_run:
        md += [f"**PARTIAL REPORT** (interrupted): sections not run: {', '.join(not_run)}.", ""]
    md += _contents(sections)
    md += [_section_markdown(s) for s in sections]
    md_text = "\n".join(md)
    atomic_write_text(out / "report.md", md_text)
    import markdown as _markdown

    body = _markdown.markdown(md_text, extensions=["tables"])
    html = (
        "<!doctype html><html><head><meta charset='utf-8'><title>fault_tolerant_design report"
        "</title><style>body{font-family:sans-serif;max-width:70em;margin:auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}"
        "img{max-width:100%}</style></head><body>" + body + "</body></html>\n"
    )
    atomic_write_text(out / "report.html", html)
    results = {
        "partial": bool(not_run),
        "sections_not_run": not_run,
        "seed": seed,
        "quick": quick,
        "summary": {
            "errata": errata,
            "items": n_items,
            "within_tolerance": n_within,
            "differing": n_diff,
            "withheld": n_withheld,
        },
        "sections": {
            s.key: {
                "title": s.title,
                "comparisons": [
                    {
                        "item": c.item,
                        "ours": c.ours,
                        "published": c.published,
                        "difference": c.difference,
                        "tolerance": c.tolerance,
                        "holds": c.holds,
                        "basis": c.basis,
                        "errata": c.errata,
                    }
                    for c in s.comparisons
                ],
                "figures": list(s.figures),
                "data": s.data,
            }
            for s in sections
        },
    }
    atomic_write_json(out / "results.json", _clean(results))
    atomic_write_json(out / "timings.json", seconds)
    if not_run:
        raise KeyboardInterrupt(
            f"partial report of {len(sections)} of {len(keys)} section(s) written to {out}/report.md"
        )
    return ReproduceResult(
        out_dir=out,
        sections=tuple(sections),
        n_items=n_items,
        n_within=n_within,
        n_differing=n_diff,
        n_withheld=n_withheld,
        seconds=seconds,
        errata=tuple(errata),
    )
