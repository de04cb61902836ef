"""Options of the manifold search: :class:`SearchOptions` (effort, stopping rule) and the two
search modes a Monte Carlo estimate can run (:data:`SEARCH_MODES`).

The search itself is :func:`~fault_tolerant_design.analysis.selfmotion.search.search_manifolds`
(Section 6.4.2, 7.3.4.4 of the reference). Search modes: ``"converged"`` is the toolkit's search (nearest seeds alternating with restarts, every seed
explained, :mod:`~fault_tolerant_design.analysis.selfmotion.search`); ``"reference"`` is Section
6.4.2's: the five cloud configurations nearest each point
(:func:`~fault_tolerant_design.analysis.selfmotion.search_options.reference_search_options`: no restarts and no
polish of the traced maxima), kept to reproduce
the printed figures, which it biases low (docs/errata.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal, get_args

from fault_tolerant_design.analysis.selfmotion.trace_options import TraceOptions
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import positive_count

__all__ = [
    "SEARCH_MODES",
    "SearchMode",
    "SearchOptions",
    "check_search_mode",
    "reference_search_options",
]


SearchMode = Literal["converged", "reference"]
#: The search modes, in the order the CLI lists them.
SEARCH_MODES: tuple[SearchMode, ...] = get_args(SearchMode)


def check_search_mode(search: object) -> SearchMode:
    """Validate a search mode name.

    Raises:
        InvalidArgumentError: If ``search`` is not one of :data:`SEARCH_MODES` (the message
            lists them).
    """
    if isinstance(search, str) and search in SEARCH_MODES:
        return search  # type: ignore[return-value]
    raise InvalidArgumentError(
        f"unknown search {search!r}; valid: {', '.join(SEARCH_MODES)}", search
    )


@dataclass(frozen=True)
class SearchOptions:
    """Effort and stopping rule of the manifold search.

    Attributes:
        effort: Effort multiplier (1, 2, 4, ...): scales the seeds and the confirmations.
        seeds_per_effort: Seeds per point per unit of effort.
        confirmations: Confirming seeds after the last new manifold, per unit of effort, below
            which a point counts as capped.
        radius_factor: Seed radius in units of the cloud's median nearest-neighbour spacing.
        refine_margin: Only manifolds whose sampled ``K`` is within this fraction below the
            threshold are polished (all, without a threshold).
        trace: Step control of the tracer.
        restarts: Alternate the nearest cloud seeds with random whole-cloud restarts (default);
            ``False`` seeds from the nearest cloud configurations only, as the reference did
            (:func:`reference_search_options`).
        polish: Polish manifold maxima by local maximisation (default); ``False`` keeps the
            best traced sample, as the reference did.
    """

    effort: int = 1
    seeds_per_effort: int = 12
    confirmations: int = 3
    radius_factor: float = 2.0
    refine_margin: float = 0.25
    trace: TraceOptions = field(default_factory=TraceOptions)
    restarts: bool = True
    polish: bool = True

    def check(self) -> None:
        """Raise :class:`InvalidArgumentError` on a non-positive count."""
        for name in ("effort", "seeds_per_effort", "confirmations"):
            positive_count(getattr(self, name), name)
        self.trace.check()

    @property
    def max_seeds(self) -> int:
        """Seed cap per point."""
        return int(self.effort * self.seeds_per_effort)

    @property
    def needed(self) -> int:
        """Confirmations a converged point needs."""
        return int(self.effort * self.confirmations)


def reference_search_options(options: SearchOptions) -> SearchOptions:
    """The reference's search (Sections 6.4.2, 7.3.4.4): the ``5 x effort`` cloud
    configurations nearest each point, no restarts, each manifold through them traced and its
    best sample kept (no polish).

    It misses manifolds whose configurations lie far from the nearest cloud points and the
    maxima between samples, so its ``W_K`` is biased low (docs/errata.md); it exists to
    reproduce the printed figures.
    """
    return replace(options, seeds_per_effort=5, confirmations=1, restarts=False, polish=False)
