"""``ftd reproduce``: the reference's results regenerated beside the published values.

A report is a sequence of :class:`~fault_tolerant_design.report.base.Section` objects, each
produced by one function registered in :mod:`fault_tolerant_design.report.sections`. A section
holds comparisons (our value, the published value, the difference, the tolerance and whether it
holds), free text, figures and the raw data. :func:`reproduce` runs the requested sections and
writes into a directory:

- ``report.md`` and ``report.html`` (one section per reproduced item);
- ``results.json``: every number, the seeds and sample counts -- identical across runs with the same
  seed and options (timings are kept out of it and go to ``timings.json``);
- ``figures/*.png``, ``urdf/`` (the catalog), ``viewer/*.html`` (static MeshCat scenes).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.io import atomic_write_json, atomic_write_text, check_output_dir
from fault_tolerant_design.report.base import ProgressFactory, ReportContext, Section
from fault_tolerant_design.report.parallel import handed_forward, run_section, run_sections_parallel
from fault_tolerant_design.report.render import (
    count_comparisons,
    report_html,
    report_markdown,
    results_json,
)
from fault_tolerant_design.report.sections import SECTIONS
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import integer

__all__ = [
    "ReproduceResult",
    "reproduce",
    "section_names",
]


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
    return tuple(SECTIONS)


def _checked_keys(only: Sequence[str] | None) -> list[str]:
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
    return keys


def _run_sections(
    ctx: ReportContext,
    keys: Sequence[str],
    progress: Callable[[str], None] | None,
    done: Callable[[str], None] | None,
) -> tuple[dict[str, Section], dict[str, float]]:
    """Run the sections in order, each handed the shared results of the sections it reuses
    (:data:`~fault_tolerant_design.report.sections.SHARES`, as in a parallel run); their wall
    times [s] go beside them (never into results). Ctrl-C stops the run: the sections finished
    so far are returned."""
    sections: dict[str, Section] = {}
    seconds: dict[str, float] = {}
    computed: dict[str, dict[Hashable, Any]] = {}
    try:
        for key in keys:
            if progress is not None:
                progress(key)
            sections[key], seconds[key], computed[key] = run_section(
                key, ctx, handed_forward(key, computed)
            )
            if done is not None:
                done(key)
    except KeyboardInterrupt:
        pass
    return sections, seconds


def reproduce(
    out_dir: str | Path = "report",
    *,
    quick: bool = False,
    seed: int | None = None,
    only: Sequence[str] | None = None,
    progress: Callable[[str], None] | None = None,
    progress_factory: ProgressFactory | None = None,
    workers: int = 1,
    done: Callable[[str], None] | None = None,
) -> ReproduceResult:
    """Regenerate the reference's results and write the report.

    Args:
        out_dir: Output directory (created).
        quick: Small samples; what CI runs.
        seed: Base seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        only: Section keys to run (default: all); see :func:`section_names`.
        progress: Called with a section key when that section starts.
        progress_factory: Progress of long steps inside sections (see
            :data:`~fault_tolerant_design.report.base.ProgressFactory`); serial runs only.
        workers: Sections run on this many worker processes (1: one after the other in this
            process; :mod:`~fault_tolerant_design.report.parallel`). ``results.json`` is the
            same for every value.
        done: Called with a section key when that section has finished.

    Returns:
        The result, with counts of items reproduced, within tolerance and differing.

    Raises:
        InvalidArgumentError: If ``only`` is empty, names an unknown section, or ``seed`` or
            ``workers`` is invalid.
        InputFileError: If ``out_dir`` is not a path that can be created and written.
        KeyboardInterrupt: Re-raised after an interruption, once report.md, report.html and
            results.json of the finished sections are written, marked partial.
    """
    seed = resolve_seed(seed)
    keys = _checked_keys(only)
    workers = integer(workers, "workers", minimum=1, maximum=64)
    out = check_output_dir(out_dir, "report directory")
    out.mkdir(parents=True, exist_ok=True)
    ctx = ReportContext(out_dir=out, quick=quick, seed=seed, progress_factory=progress_factory)
    if workers > 1 and len(keys) > 1:
        by_key, times = run_sections_parallel(ctx, keys, workers, progress, done)
    else:
        by_key, times = _run_sections(ctx, keys, progress, done)
    sections = [by_key[k] for k in keys if k in by_key]  # report order
    seconds = {k: times[k] for k in keys if k in times}
    not_run = [k for k in keys if k not in by_key]  # left out by an interruption
    md_text = report_markdown(sections, seed=seed, quick=quick)
    if not_run:
        note = f"**PARTIAL REPORT** (interrupted): sections not run: {', '.join(not_run)}."
        md_text = md_text.replace("\n\n", f"\n\n{note}\n\n", 1)
    results = results_json(sections, seed=seed, quick=quick)
    results["partial"], results["sections_not_run"] = bool(not_run), not_run
    atomic_write_text(out / "report.md", md_text)
    atomic_write_text(out / "report.html", report_html(md_text))
    atomic_write_json(out / "results.json", results)
    atomic_write_json(out / "timings.json", seconds)
    if not_run:
        raise KeyboardInterrupt(
            f"partial report of {len(sections)} of {len(keys)} section(s) written to {out}/report.md"
        )
    counts = count_comparisons(sections)
    return ReproduceResult(
        out_dir=out,
        sections=tuple(sections),
        n_items=counts.items,
        n_within=counts.within,
        n_differing=counts.differing,
        n_withheld=counts.withheld,
        seconds=seconds,
        errata=counts.errata,
    )
