"""The equivalence study of synthesised Jacobians (Section 8.2's open question).

Are all optima of one synthesis approach the same arm family? Two Jacobians belong to one family
when ``J2 = Q J1 S`` for an orthogonal ``Q`` and a signed permutation ``S`` (Chapter 2: equal Gram
matrices up to a signed permutation), decided by
:func:`~fault_tolerant_design.core.signed_permutations.align_jacobians`. :func:`synthesis_study` runs the
starts of :func:`~fault_tolerant_design.design.synthesis.synthesize`, clusters the optima greedily
(each optimum joins the first cluster whose representative it aligns with) and, for 6 x 7, compares
the best optimum with the printed (98) or (99) after the best alignment.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index, singular_values
from fault_tolerant_design.core.signed_permutations import align_jacobians
from fault_tolerant_design.design.dh_from_jacobian import nearest_revolute_jacobian
from fault_tolerant_design.design.synthesis import (
    Approach,
    Optimum,
    approach_cost,
    best_optimum,
    eq6_bound,
    synthesize,
)

__all__ = [
    "CLUSTER_TOLERANCE",
    "PRINTED",
    "Cluster",
    "PrintedComparison",
    "SynthesisStudy",
    "cluster_jacobians",
    "compare_with_printed",
    "synthesis_study",
]

#: Gram-entry tolerance of one family (optima converge to ~1e-9; distinct local optima differ by
#: more than 1e-3).
CLUSTER_TOLERANCE = 1e-5
#: The printed Jacobian of each approach for 6 x 7 (Section 7.2).
PRINTED: dict[str, str] = {"isotropy": "eq98", "max-k": "eq99"}


@dataclass(frozen=True)
class Cluster:
    """One family of optima.

    Attributes:
        members: Indices (into the optima list) of the optima in the family.
        representative: Index of the first member.
        K_min, K_max: Range of ``K`` over the members.
        objective_min, objective_max: Range of the objective over the members.
        max_alignment_distance: Largest ``||Q J_rep S - J||_F`` over the members.
    """

    members: tuple[int, ...]
    representative: int
    K_min: float
    K_max: float
    objective_min: float
    objective_max: float
    max_alignment_distance: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {
            "count": len(self.members),
            "members": list(self.members),
            "representative": self.representative,
            "K": [self.K_min, self.K_max],
            "objective": [self.objective_min, self.objective_max],
            "max_alignment_distance": self.max_alignment_distance,
        }


def cluster_jacobians(
    jacobians: Sequence[NDArray[np.float64]], *, atol: float = CLUSTER_TOLERANCE
) -> list[tuple[list[int], list[float]]]:
    """Greedy families: ``(members, alignment distances to the representative)`` per cluster."""
    clusters: list[tuple[list[int], list[float]]] = []
    for i, J in enumerate(jacobians):
        for members, dists in clusters:
            a = align_jacobians(jacobians[members[0]], J, atol=atol)
            if a is not None:
                members.append(i)
                dists.append(a.distance)
                break
        else:
            clusters.append(([i], [0.0]))
    return clusters


@dataclass(frozen=True)
class PrintedComparison:
    """The best optimum against the printed Jacobian of its approach.

    Attributes:
        name: ``"eq98"`` or ``"eq99"``.
        K_printed: ``K`` of the printed (4-decimal) matrix.
        sigma_printed: Its singular values, descending ``(6,)``.
        objective_printed: The approach's objective at the printed matrix projected onto the
            revolute constraints.
        K_best: ``K`` of the best optimum.
        distance: ``||Q J_best S - J_printed||_F`` after the best alignment (``nan`` if none).
        max_entry_error: ``max |Q J_best S - J_printed|`` (``nan`` if no alignment).
        columns: The signed permutation ``S`` of the alignment (empty if none).
        beats: Whether the best optimum has a larger ``K`` than the printed matrix (by more than
            ``1e-6``).
    """

    name: str
    K_printed: float
    sigma_printed: NDArray[np.float64] = field(repr=False)
    objective_printed: float
    K_best: float
    distance: float
    max_entry_error: float
    columns: tuple[int, ...]
    beats: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d.update(sigma_printed=self.sigma_printed.tolist(), columns=list(self.columns))
        return d


def compare_with_printed(
    best: Optimum, approach: Approach, *, atol: float = 3e-3
) -> PrintedComparison:
    """Compare an optimum of a 6 x 7 synthesis with the printed (98) / (99).

    Args:
        best: The optimum (shape ``(6, 7)``).
        approach: Its approach (selects (98) or (99)).
        atol: Gram-entry tolerance of the alignment (the printed matrices have 4 decimals).

    Returns:
        The :class:`PrintedComparison`.
    """
    name = PRINTED[approach]
    P = named_jacobian(name)
    Pr, _ = nearest_revolute_jacobian(P)
    K_p = float(fault_tolerance_index(P))
    a = align_jacobians(best.jacobian, P, atol=atol)
    return PrintedComparison(
        name=name,
        K_printed=K_p,
        sigma_printed=np.asarray(singular_values(P), dtype=float),
        objective_printed=float(approach_cost(Pr.reshape(-1), 6, 7, approach)[0]),
        K_best=best.K,
        distance=float("nan") if a is None else a.distance,
        max_entry_error=float("nan") if a is None else a.max_entry_error,
        columns=() if a is None else a.columns,
        beats=best.K > K_p + 1e-6,
    )


@dataclass(frozen=True)
class SynthesisStudy:
    """Optima of one approach from many starts, their families and the printed comparison.

    Attributes:
        rows, joints: ``m`` and ``n``.
        approach: ``"isotropy"`` or ``"max-k"``.
        seed: The seed of the starts.
        starts: Number of starts.
        method: scipy method.
        optima: One :class:`~fault_tolerant_design.design.synthesis.Optimum` per start.
        best: The feasible optimum with the best objective.
        clusters: Families of optima (:class:`Cluster`), largest first.
        bound: The eq 6 bound ``sigma sqrt((n - m) / n)`` for isotropic ``sigma``.
        printed: Comparison with (98) / (99) for 6 x 7, else ``None``.
    """

    rows: int
    joints: int
    approach: str
    seed: int
    starts: int
    method: str
    optima: list[Optimum] = field(repr=False)
    best: Optimum
    clusters: list[Cluster]
    bound: float
    printed: PrintedComparison | None

    def to_dict(self) -> dict[str, Any]:
        """The ``ftd synthesize --json`` object."""
        return {
            "rows": self.rows,
            "joints": self.joints,
            "approach": self.approach,
            "seed": self.seed,
            "starts": self.starts,
            "method": self.method,
            "bound": self.bound,
            "best": self.best.to_dict(),
            "optima": [o.to_dict() for o in self.optima],
            "clusters": [c.to_dict() for c in self.clusters],
            "printed": None if self.printed is None else self.printed.to_dict(),
        }


def synthesis_study(
    *,
    rows: int = 6,
    joints: int = 7,
    approach: Approach = "isotropy",
    starts: int = 8,
    seed: int | None = None,
    method: str = "auto",
    cluster_tolerance: float = CLUSTER_TOLERANCE,
    progress: Callable[[int], None] | None = None,
) -> SynthesisStudy:
    """Synthesise from ``starts`` seeded starts, cluster the optima and compare with the print.

    Args:
        rows: Task rows ``m`` (2, 3 or 6).
        joints: Joints ``n > m``.
        approach: ``"isotropy"`` (eq 98) or ``"max-k"`` (eq 99).
        starts: Number of random starts.
        seed: Seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        method: scipy method (:data:`~fault_tolerant_design.design.synthesis.METHODS`).
        cluster_tolerance: Gram-entry tolerance of one family.
        progress: Called with 1 after each start.

    Returns:
        The :class:`SynthesisStudy`.

    Raises:
        UnknownNameError: If ``rows``, ``approach`` or ``method`` is not supported.
        InvalidArgumentError: If ``joints <= rows``, ``starts < 1`` or the seed is invalid.
    """
    optima, used = synthesize(
        rows=rows,
        joints=joints,
        approach=approach,
        starts=starts,
        seed=seed,
        method=method,
        progress=progress,
    )
    groups = cluster_jacobians([o.jacobian for o in optima], atol=cluster_tolerance)
    clusters = []
    for members, dists in groups:
        Ks = [optima[i].K for i in members]
        objs = [optima[i].objective for i in members]
        clusters.append(
            Cluster(
                members=tuple(members),
                representative=members[0],
                K_min=min(Ks),
                K_max=max(Ks),
                objective_min=min(objs),
                objective_max=max(objs),
                max_alignment_distance=max(dists),
            )
        )
    clusters.sort(key=lambda c: (-len(c.members), c.objective_min))
    best = best_optimum(optima)
    printed = compare_with_printed(best, approach) if (rows, joints) == (6, 7) else None
    return SynthesisStudy(
        rows=rows,
        joints=joints,
        approach=approach,
        seed=used,
        starts=int(starts),
        method=method,
        optima=optima,
        best=best,
        clusters=clusters,
        bound=eq6_bound(rows, joints),
        printed=printed,
    )
