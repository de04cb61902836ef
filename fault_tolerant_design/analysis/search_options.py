"""Options and result of the manifold search: :class:`SearchOptions` (effort, stopping rule)
and :class:`ManifoldSearch` (the best ``K`` over every manifold found at each point).

The search itself is :func:`~fault_tolerant_design.analysis.manifold_search.search_manifolds`
(Section 6.4.2, 7.3.4.4 of the reference).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.analysis.manifold_traces import ManifoldTrace
from fault_tolerant_design.analysis.trace_types import TraceOptions
from fault_tolerant_design.errors import InvalidArgumentError

__all__ = [
    "ManifoldSearch",
    "SearchOptions",
    "reference_search",
]

FloatArray = NDArray[np.float64]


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
            (:func:`reference_search`).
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
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise InvalidArgumentError(f"{name} must be a positive integer; got {v!r}", v)
        self.trace.check()

    @property
    def max_seeds(self) -> int:
        """Seed cap per point."""
        return int(self.effort * self.seeds_per_effort)

    @property
    def needed(self) -> int:
        """Confirmations a converged point needs."""
        return int(self.effort * self.confirmations)


def reference_search(options: SearchOptions) -> SearchOptions:
    """The reference's search (Sections 6.4.2, 7.3.4.4): the ``5 x effort`` cloud
    configurations nearest each point, no restarts, each manifold through them traced and its
    best sample kept (no polish).

    It misses manifolds whose configurations lie far from the nearest cloud points and the
    maxima between samples, so its ``W_K`` is biased low (docs/errata.md); it exists to
    reproduce the printed figures.
    """
    return replace(options, seeds_per_effort=5, confirmations=1, restarts=False, polish=False)


@dataclass(frozen=True)
class ManifoldSearch:
    """Best ``K`` over every manifold found at each of ``P`` task points.

    Attributes:
        targets: Task points ``(P, point_dim)``.
        reachable: Whether any seed reached the point ``(P,)``.
        K_max: Best ``K`` ``(P,)`` (``nan`` where unreachable).
        q_max: A configuration attaining it ``(P, n)`` [rad] (NaN where unreachable).
        manifolds: Distinct manifolds found per point ``(P,)``.
        open_manifolds: Of those, open ones (joint limits or singular ends) ``(P,)``.
        confirmations: Valid seeds after the one that found the last new manifold ``(P,)``.
        traces: Traces run per point ``(P,)`` (duplicates included).
        capped: Reachable, below the threshold, and fewer confirmations than needed ``(P,)``.
        reached_threshold: ``K_max >= threshold`` ``(P,)``.
        effort: The effort multiplier.
        seed: Seed of the cloud the seeds came from.
        found: Per point, the distinct manifolds with all samples (only with ``record=True``).
        measure: The maximised local measure (:func:`~fault_tolerant_design.analysis.objective.measure_name`;
            ``"k"``, or the caller's objective); ``K_max`` holds its values.
    """

    targets: FloatArray
    reachable: NDArray[np.bool_]
    K_max: FloatArray
    q_max: FloatArray
    manifolds: NDArray[np.int64]
    open_manifolds: NDArray[np.int64]
    confirmations: NDArray[np.int64]
    traces: NDArray[np.int64]
    capped: NDArray[np.bool_]
    reached_threshold: NDArray[np.bool_]
    effort: int
    seed: int | None
    found: tuple[tuple[ManifoldTrace, ...], ...] = field(repr=False, default=())
    measure: str = "k"
