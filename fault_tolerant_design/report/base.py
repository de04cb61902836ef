"""What a report section is: :class:`Section`, its :class:`Comparison` rows and the
:class:`ReportContext` every section function receives.

Section modules (``sections_*.py``) import from here and ``shared`` only; :mod:`~fault_tolerant_design.report.sections`
registers them and :mod:`~fault_tolerant_design.report.runner` runs them (on worker processes:
:mod:`~fault_tolerant_design.report.parallel`), so the data flows one way:
base <- shared <- sections_* <- sections <- parallel <- runner.
"""

from __future__ import annotations

import contextlib
import math
import zlib
from collections.abc import Callable, Hashable, Iterator, Mapping
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from fault_tolerant_design.angles import wrap_angle

if TYPE_CHECKING:
    from fault_tolerant_design.design.dh import DHTable

__all__ = [
    "Comparison",
    "ProgressFactory",
    "ReportContext",
    "Section",
    "SectionFunction",
    "SharedResults",
    "compare",
    "dh_comparisons",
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


T = TypeVar("T")


class SharedResults:
    """The computations of one report run that more than one section uses, by key.

    A key names a computation completely (what is computed, the arm, the derived seed and
    every sample size), so the value under a key is the same whichever section computes it:
    a section asks with :meth:`get` and the first asker computes. The report runner hands the
    results of the sections named in
    :data:`~fault_tolerant_design.report.sections.SHARES` forward to the sections that reuse
    them, also across worker processes; a section run alone computes what it needs itself.
    """

    def __init__(self, known: Mapping[Hashable, Any] | None = None) -> None:
        self._values: dict[Hashable, Any] = dict(known or {})
        self._computed: dict[Hashable, Any] = {}
        self.reused: list[Hashable] = []

    def __contains__(self, key: Hashable) -> bool:
        return key in self._values

    def get(self, key: Hashable, compute: Callable[[], T]) -> T:
        """The value under ``key``, computed by ``compute()`` (once per run) if not known."""
        if key in self._values:
            self.reused.append(key)
            value: T = self._values[key]
            return value
        value = compute()
        self._values[key] = self._computed[key] = value
        return value

    def computed(self) -> dict[Hashable, Any]:
        """What was computed here (not handed in), by key."""
        return dict(self._computed)


@dataclass(frozen=True)
class ReportContext:
    """What every section function receives.

    Attributes:
        out_dir: Output directory (exists).
        quick: Small samples (CI).
        seed: Base seed; sections derive their own seeds from it deterministically.
        progress_factory: Shows the progress of long steps (``None``: silent).
        shared: Results shared between sections (:class:`SharedResults`).
    """

    out_dir: Path
    quick: bool
    seed: int
    progress_factory: ProgressFactory | None = None
    shared: SharedResults = field(default_factory=SharedResults, compare=False, repr=False)

    def steps(self, total: int, desc: str) -> AbstractContextManager[Callable[[int], None]]:
        """A context manager yielding ``advance(n)`` for a long step of ``total`` units."""
        factory = self.progress_factory or _no_progress
        return factory(total, desc)

    def derive_seed(self, *labels: object) -> int:
        """A seed for one Monte Carlo step, a deterministic function of ``seed`` and ``labels``."""
        text = "/".join(str(x) for x in labels)
        return (self.seed * 1_000_003 + zlib.crc32(text.encode())) % (2**31 - 1)

    def relative(self, path: Path) -> str:
        """``path`` relative to ``out_dir`` (how sections name their figures)."""
        return str(path.relative_to(self.out_dir))

    def figure_path(self, name: str) -> Path:
        """``out_dir/figures/name`` (directory created)."""
        d = self.out_dir / "figures"
        d.mkdir(parents=True, exist_ok=True)
        return d / name


#: A section function: the context in, one section out.
SectionFunction = Callable[[ReportContext], Section]


def _decimals(v: float) -> int:
    text = repr(float(v))
    return len(text.split(".")[1]) if "." in text and not text.endswith(".0") else 0


def dh_comparisons(
    label: str,
    dh: DHTable,
    table: dict[str, Any],
    errata: dict[str, str] | None = None,
    *,
    exact_lengths: bool = False,
) -> list[Comparison]:
    """Entry-by-entry comparison of a DH table with a printed one (angles mod 360).

    Args:
        label: Prefix of each row's item (e.g. ``"Table 11"``).
        dh: The computed table.
        table: The printed one (``alpha_deg``, ``a``, ``d``, ``theta_deg`` lists).
        errata: Per entry name (``"a_4"``), the errata reference of a known discrepancy.
        exact_lengths: See below.

    ``exact_lengths``: the printed lengths are exact symbolic values (Table 8), compared to 1e-9.
    """
    errata = errata or {}
    out = []
    alpha = np.degrees(dh.alpha)
    theta = np.degrees(dh.theta)
    for i in range(dh.n):
        for key, ours_all, unit in (
            ("alpha", alpha, "deg"),
            ("a", dh.a, "m"),
            ("d", dh.d, "m"),
            ("theta", theta, "deg"),
        ):
            pub = float(table[key if unit == "m" else key + "_deg"][i])
            ours = float(ours_all[i])
            if unit == "deg":
                ours = pub + float(
                    wrap_angle(ours - pub, period=360.0, upper=True)
                )  # the representative nearest the printed one
                dec = 0
                basis = "angles: half a unit of the printed integer degree (mod 360)"
            elif exact_lengths:
                dec = 9
                basis = "lengths: exact symbolic values (sqrt 2, sqrt(3)/2, ...) to 1e-9"
            else:
                dec = max(2, _decimals(pub))
                basis = "lengths: half a unit of the last printed decimal"
            tol = 0.5 * 10.0**-dec if dec < 9 else 1e-9
            name = f"{key}_{i + 1}"
            out.append(
                compare(
                    f"{label}: {name} [{unit}]",
                    round(ours, 10),
                    pub,
                    tol,
                    basis,
                    errata.get(name, ""),
                )
            )
    return out
