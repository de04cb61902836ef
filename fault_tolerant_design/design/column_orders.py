"""All ``n!`` column orders of a revolute Jacobian as arms, ordered by maximum reach (Section 7.4.1).

Permuting the columns of an optimally fault-tolerant Jacobian keeps every local property and gives a
different arm (Chapter 2). :func:`sweep_column_orders` solves the DH parameters of every order
(Chapter 3, :func:`~fault_tolerant_design.design.dh_from_jacobian.dh_from_jacobian`), finds each
arm's maximum reach ``R_max`` (:func:`~fault_tolerant_design.design.reach.max_reach`, batched over
the designs) and picks the minimum, median and maximum designs from the data. Designs whose
``R_max`` is within ``tie_tolerance`` of a chosen value are reported as ties; the representative of
a tie group is the first order in lexicographic order (so the choice is reproducible).

Orders are tuples of 1-based column numbers, in :func:`itertools.permutations` order. The input is
first projected onto the exact revolute Jacobians (column by column, so projecting commutes with
permuting); every order is then solved from the projected matrix.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import (
    DEFAULT_REVOLUTE_TOLERANCE,
    dh_from_jacobian,
    nearest_revolute_jacobian,
)
from fault_tolerant_design.design.reach import (
    DEFAULT_CANDIDATES,
    DEFAULT_CLOUD,
    max_reach_chunk,
    reach_cloud,
)
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import check_work, finite_float, positive_count

__all__ = [
    "DEFAULT_TIE_TOLERANCE",
    "MAX_ORDERS",
    "MAX_UNLIMITED_JOINTS",
    "ColumnOrderPlan",
    "ColumnOrderSweep",
    "column_orders",
    "finish_sweep",
    "order_count",
    "order_designs",
    "plan_chunk",
    "plan_column_orders",
    "reference_sweep",
    "sweep_chunk",
    "sweep_column_orders",
]

#: ``|R_max - R_chosen|`` [m] at or below which two designs count as tied.
DEFAULT_TIE_TOLERANCE = 1e-6
#: Largest ``n`` swept without an explicit ``limit`` (``9! = 362880``; ``10!`` is 3.6 million).
MAX_UNLIMITED_JOINTS = 9
#: Most column orders one sweep evaluates (``9!``), with or without a limit.
MAX_ORDERS = math.factorial(MAX_UNLIMITED_JOINTS)
_CHUNK = 256


def order_count(n: int, limit: int | None = None) -> int:
    """How many column orders a sweep of ``n`` columns (the first ``limit``) evaluates.

    Raises:
        InvalidArgumentError: If ``n < 1``, ``limit < 1``, ``n > 9`` without a ``limit``, or
            the count exceeds :data:`MAX_ORDERS` (each order is a DH solve and a reach search;
            ``9!`` is the largest sweep run).
    """
    n = positive_count(n, "n")
    if limit is not None:
        limit = positive_count(limit, "limit")
    if limit is None and n > MAX_UNLIMITED_JOINTS:
        raise InvalidArgumentError(
            f"{n} columns have {math.factorial(n)} orders; pass an explicit limit for n > "
            f"{MAX_UNLIMITED_JOINTS}",
            n,
        )
    count = math.factorial(n) if limit is None else min(limit, math.factorial(min(n, 20)))
    if count > MAX_ORDERS:
        raise InvalidArgumentError(
            f"limit {limit} asks for {count} column orders of {n} columns; at most {MAX_ORDERS} "
            f"(= {MAX_UNLIMITED_JOINTS}!) are swept in one request (each is a DH solve and a "
            "reach search); ask for fewer",
            limit,
        )
    check_work(f"{count} column orders of {n} columns", count, count * n * 8.0 * 16)
    return count


def column_orders(n: int, limit: int | None = None) -> Iterator[tuple[int, ...]]:
    """The column orders of ``1..n`` in lexicographic order (the first ``limit`` of them).

    Raises:
        InvalidArgumentError: As :func:`order_count`.
    """
    order_count(n, limit)
    return itertools.islice(itertools.permutations(range(1, n + 1)), limit)


def order_designs(
    J: ArrayLike,
    orders: list[tuple[int, ...]] | NDArray[np.int64],
    *,
    tolerance: float = DEFAULT_REVOLUTE_TOLERANCE,
) -> list[DHTable]:
    """DH tables of the arms of ``J`` with the given column orders (Chapter 3 solver).

    Args:
        J: Revolute Jacobian, shape ``(6, n)``.
        orders: Column orders (1-based), each a permutation of ``1..n``.
        tolerance: Revolute tolerance of the projection.

    Returns:
        One :class:`~fault_tolerant_design.design.dh.DHTable` per order.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        NotRevoluteError: If a column is not revolute within ``tolerance``.
        InvalidArgumentError: If an order is not a permutation of ``1..n``.
    """
    Jrev, _ = nearest_revolute_jacobian(J, tolerance=tolerance)
    return [dh_from_jacobian(Jrev, columns=[int(c) for c in o], exact=True).dh for o in orders]


def sweep_chunk(
    Jrev: NDArray[np.float64],
    orders: NDArray[np.int64],
    cloud_q: NDArray[np.float64],
    *,
    candidates: int = DEFAULT_CANDIDATES,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``R_max`` of one chunk of column orders: a pure function for the execution layer.

    Args:
        Jrev: Exact revolute Jacobian ``(6, n)``.
        orders: ``(C, n)`` 1-based column orders.
        cloud_q: Shared cloud ``(M, n)`` [rad] (:func:`~fault_tolerant_design.design.reach.reach_cloud`).
        candidates: Refined candidates per design.

    Returns:
        ``(R_max (C,) [m], q_at_R_max (C, n) [rad])``.
    """
    tables = [dh_from_jacobian(Jrev, columns=[int(c) for c in o], exact=True).dh for o in orders]
    params = np.stack([np.stack([t.alpha, t.a, t.d]) for t in tables])
    return max_reach_chunk(params, cloud_q, candidates=candidates)


@dataclass(frozen=True)
class ColumnOrderSweep:
    """``R_max`` of every column order of a Jacobian, with the min / median / max designs.

    Attributes:
        orders: ``(N, n)`` 1-based column orders, lexicographic.
        R_max: ``(N,)`` maximum reach of each order's arm [m].
        q_at_R_max: ``(N, n)`` DH joint angles attaining it [rad].
        residual: Distance of the input to the exact revolute Jacobian that was solved.
        min_index, median_index, max_index: Chosen designs (index into ``orders``): the first in
            lexicographic order among the designs tied with the smallest, the lower-median and the
            largest ``R_max``.
        ties: For ``"min"``, ``"median"``, ``"max"``: the indices tied with the chosen design.
        tie_tolerance: ``|dR|`` [m] counted as a tie.
        seed, cloud, candidates: Settings of the reach search.
        complete: Whether all ``n!`` orders were swept (``False`` with a ``limit``).
    """

    orders: NDArray[np.int64] = field(repr=False)
    R_max: NDArray[np.float64] = field(repr=False)
    q_at_R_max: NDArray[np.float64] = field(repr=False)
    residual: float
    min_index: int
    median_index: int
    max_index: int
    ties: dict[str, list[int]]
    tie_tolerance: float
    seed: int
    cloud: int
    candidates: int
    complete: bool

    def entry(self, i: int) -> dict[str, Any]:
        """``{"order": [1-based], "R_max": m}`` of design ``i``."""
        return {"order": [int(c) for c in self.orders[i]], "R_max": float(self.R_max[i])}

    def index_of(self, order: tuple[int, ...] | list[int]) -> int:
        """Index of a column order in :attr:`orders`.

        Raises:
            InvalidArgumentError: If the order was not swept.
        """
        hit = np.flatnonzero(np.all(self.orders == np.asarray(order), axis=1))
        if hit.size == 0:
            raise InvalidArgumentError(f"column order {list(order)} was not swept", order)
        return int(hit[0])

    def chosen(self, which: str) -> int:
        """Index of the ``"min"``, ``"median"`` or ``"max"`` design.

        Raises:
            InvalidArgumentError: If ``which`` is not one of them.
        """
        table = {"min": self.min_index, "median": self.median_index, "max": self.max_index}
        if which not in table:
            raise InvalidArgumentError(f"unknown choice {which!r}; valid: min, median, max", which)
        return table[which]

    def to_dict(self) -> dict[str, Any]:
        """The ``ftd permutations --json`` object."""
        out: dict[str, Any] = {
            "designs": [self.entry(i) for i in range(len(self.R_max))],
            "n_designs": len(self.R_max),
            "complete": self.complete,
            "residual": self.residual,
            "tie_tolerance": self.tie_tolerance,
            "seed": self.seed,
            "cloud": self.cloud,
            "candidates": self.candidates,
        }
        for k in ("min", "median", "max"):
            out[k] = self.entry(self.chosen(k))
            out[f"{k}_ties"] = [self.entry(i) for i in self.ties[k]]
        return out


def _choose(R: NDArray[np.float64], tol: float) -> tuple[dict[str, int], dict[str, list[int]]]:
    rank = np.argsort(R, kind="stable")
    picks = {"min": rank[0], "median": rank[(len(R) - 1) // 2], "max": rank[-1]}
    chosen, ties = {}, {}
    for k, i in picks.items():
        group = np.flatnonzero(np.abs(R - R[i]) <= tol)
        chosen[k] = int(group[0])
        ties[k] = [int(g) for g in group]
    return chosen, ties


@dataclass(frozen=True)
class ColumnOrderPlan:
    """A column-order sweep before it runs: what every chunk reads (the execution layer's
    context; :func:`plan_chunk` is its chunk function).

    Attributes:
        Jrev: Exact revolute Jacobian ``(6, n)`` every order is solved from.
        residual: Distance of the input to ``Jrev``.
        orders: ``(N, n)`` 1-based column orders, lexicographic.
        cloud_q: Shared reach cloud ``(M, n)`` [rad].
        chunk: Designs per chunk.
        candidates: Refined candidates per design.
        seed: Seed of the cloud.
        cloud: Cloud size.
    """

    Jrev: NDArray[np.float64] = field(repr=False)
    residual: float
    orders: NDArray[np.int64] = field(repr=False)
    cloud_q: NDArray[np.float64] = field(repr=False)
    chunk: int
    candidates: int
    seed: int
    cloud: int

    @property
    def chunk_sizes(self) -> tuple[int, ...]:
        """Designs in each chunk."""
        N, c = len(self.orders), self.chunk
        return tuple(min(c, N - lo) for lo in range(0, N, c))


def plan_column_orders(
    J: ArrayLike,
    *,
    limit: int | None = None,
    cloud: int = DEFAULT_CLOUD,
    candidates: int = DEFAULT_CANDIDATES,
    seed: int | None = None,
    tolerance: float = DEFAULT_REVOLUTE_TOLERANCE,
    chunk: int = _CHUNK,
) -> ColumnOrderPlan:
    """Project ``J``, list the orders and draw the reach cloud (see :func:`sweep_column_orders`).

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        NotRevoluteError: If a column is not revolute within ``tolerance``.
        InvalidArgumentError: If ``limit``, ``cloud``, ``candidates``, ``chunk`` or the seed is
            invalid, or ``n > 9`` without ``limit``.
    """
    cloud = positive_count(cloud, "cloud")
    candidates = positive_count(candidates, "candidates")
    Jrev, residual = nearest_revolute_jacobian(J, tolerance=tolerance)
    n = Jrev.shape[1]
    chunk = positive_count(chunk, "chunk")
    orders = np.array(list(column_orders(n, limit)), dtype=np.int64)
    seed = resolve_seed(seed)
    Q = reach_cloud(n, cloud, seed)
    return ColumnOrderPlan(Jrev, residual, orders, Q, int(chunk), int(candidates), seed, int(cloud))


def plan_chunk(
    plan: ColumnOrderPlan, index: int, rng: np.random.Generator | None = None
) -> dict[str, NDArray[np.float64]]:
    """Chunk ``index`` of a sweep: ``{"R_max": (C,), "q": (C, n)}`` (pure; ``rng`` unused, the
    only randomness is the plan's cloud)."""
    del rng
    lo = index * plan.chunk
    R, q = sweep_chunk(
        plan.Jrev, plan.orders[lo : lo + plan.chunk], plan.cloud_q, candidates=plan.candidates
    )
    return {"R_max": np.asarray(R), "q": np.asarray(q)}


def finish_sweep(
    plan: ColumnOrderPlan,
    parts: list[dict[str, NDArray[np.float64]]],
    *,
    tie_tolerance: float = DEFAULT_TIE_TOLERANCE,
) -> ColumnOrderSweep:
    """The :class:`ColumnOrderSweep` from every chunk's part, in chunk order.

    Raises:
        InvalidArgumentError: If ``tie_tolerance`` is not a number >= 0.
    """
    finite_float(tie_tolerance, "tie_tolerance", minimum=0.0)
    R_all = np.concatenate([p["R_max"] for p in parts])
    chosen, ties = _choose(R_all, float(tie_tolerance))
    return ColumnOrderSweep(
        orders=plan.orders,
        R_max=R_all,
        q_at_R_max=np.concatenate([p["q"] for p in parts]),
        residual=plan.residual,
        min_index=chosen["min"],
        median_index=chosen["median"],
        max_index=chosen["max"],
        ties=ties,
        tie_tolerance=float(tie_tolerance),
        seed=plan.seed,
        cloud=plan.cloud,
        candidates=plan.candidates,
        complete=len(plan.orders) == math.factorial(plan.Jrev.shape[1]),
    )


def sweep_column_orders(
    J: ArrayLike,
    *,
    limit: int | None = None,
    cloud: int = DEFAULT_CLOUD,
    candidates: int = DEFAULT_CANDIDATES,
    seed: int | None = None,
    tie_tolerance: float = DEFAULT_TIE_TOLERANCE,
    tolerance: float = DEFAULT_REVOLUTE_TOLERANCE,
    chunk: int = _CHUNK,
    progress: Callable[[int], None] | None = None,
) -> ColumnOrderSweep:
    """Every column order of ``J`` through the DH solver and the maximum-reach search (Figure 32).

    In this process, chunk after chunk; ``design.column_order_runs`` runs the same chunks on
    the execution layer (Dask, checkpoints) with the same result.

    Args:
        J: Revolute Jacobian, shape ``(6, n)``.
        limit: Sweep only the first ``limit`` orders (required for ``n > 9``).
        cloud: Cloud size of the reach search.
        candidates: Refined candidates per design.
        seed: Seed of the cloud (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        tie_tolerance: ``|dR|`` [m] counted as a tie.
        tolerance: Revolute tolerance of the projection.
        chunk: Designs per chunk (results do not depend on it).
        progress: Called with the number of designs finished after each chunk.

    Returns:
        The :class:`ColumnOrderSweep`.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        NotRevoluteError: If a column is not revolute within ``tolerance``.
        InvalidArgumentError: If ``limit``, ``cloud``, ``candidates``, ``chunk``, the seed or
            ``tie_tolerance`` is invalid, or ``n > 9`` without ``limit``.
    """
    finite_float(tie_tolerance, "tie_tolerance", minimum=0.0)
    plan = plan_column_orders(
        J, limit=limit, cloud=cloud, candidates=candidates, seed=seed, tolerance=tolerance,
        chunk=chunk,
    )  # fmt: skip
    parts = []
    for i, size in enumerate(plan.chunk_sizes):
        parts.append(plan_chunk(plan, i))
        if progress is not None:
            progress(size)
    return finish_sweep(plan, parts, tie_tolerance=tie_tolerance)


@functools.lru_cache(maxsize=8)
def reference_sweep(name: str) -> ColumnOrderSweep:
    """The default-settings sweep of a built-in Jacobian (e.g. ``"eq98"``), cached per process.

    Raises:
        UnknownNameError: If ``name`` is not a built-in Jacobian.
        NotRevoluteError: If it is not revolute.
    """
    return sweep_column_orders(named_jacobian(name))
