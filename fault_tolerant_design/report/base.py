"""What a report section is: :class:`Section`, its :class:`Comparison` rows and the
:class:`ReportContext` every section function receives.

Section modules (``sections_*.py``) import from here only; :mod:`~fault_tolerant_design.report.sections`
registers them and :mod:`~fault_tolerant_design.report.runner` runs them, so the data flows one way:
base <- sections_* <- sections <- runner.
"""

from __future__ import annotations

import contextlib
import math
import zlib
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = [
    "Comparison",
    "ProgressFactory",
    "ReportContext",
    "Section",
    "SectionFunction",
    "compare",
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


#: A section function: the context in, one section out.
SectionFunction = Callable[[ReportContext], Section]
