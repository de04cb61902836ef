"""The 4-D fiber search of ``V_FT3d`` (eq 110): is there a configuration at a position with K >= G?

At a tool position a 7-joint arm has a 4-D set of configurations (its *fiber*,
``{q : x(q) = x_i}``, ``7 - 3``). eq (110) counts the position as fault tolerant when some
configuration of the fiber has ``K`` (of the full 6 x 7 Jacobian, one locked joint) at or above
the threshold. The reference explores the fiber only through sampled orientations (Figure 28);
:func:`fiber_search` searches it directly:

1. A :class:`FiberCloud` of random configurations (default 10^6, the size of the reference's own
   cloud) is drawn once, with their tool positions and ``K``.
2. For a position, the ``64 S`` cloud configurations nearest it are ranked by their own ``K``.
3. In rounds of ``rounds`` seeds, the next ranked seeds are driven onto the position by
   position-only IK and climb ``K`` by gradient projection in the null space of the position
   Jacobian (:func:`~fault_tolerant_design.analysis.selfmotion.ascent.ascend_in_nullspace`).
4. A position leaves once it passes, so the effort goes to positions near the boundary of the
   fault-tolerant volume. Every value is witnessed by the configuration returned with it.

Ranking by ``K`` is what makes the answer converge: the maximum over the fiber has many local
maxima, and seeds drawn at random among the neighbours needed about eight times the starts
(docs/volumes.md gives the measurements).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction, check_measure
from fault_tolerant_design.validation import positive_count

if TYPE_CHECKING:
    from fault_tolerant_design.engine.kinematics import Kinematics

__all__ = ["FiberCloud", "fiber_search", "reach_position"]

_IK_TOL = 1e-6  # [m]: a position counts as reached below this error
_BLOCK = 65536  # configurations per engine call when drawing the cloud


@dataclass(frozen=True)
class FiberCloud:
    """Random configurations, their tool positions and full-task ``K``, indexed by position.

    Attributes:
        kinematics: Engine ``Kinematics`` of the full 6-D task (``K`` is of its ``6 x n`` Jacobian).
        position_kinematics: Engine ``Kinematics`` of the position task (the fiber's constraint).
        q: ``(F, n)`` configurations [rad].
        K: ``(F,)`` their value of ``measure`` (``K`` by default).
        tree: ``cKDTree`` over their tool positions [m].
        seed: The seed the cloud was drawn with.
        measure: The local measure searched for: ``"k"`` (default), ``"relative-manipulability"``
            or a callable on Jacobian stacks (no gradient: projected seeds are evaluated, not
            ascended).
    """

    kinematics: Kinematics = field(repr=False)
    position_kinematics: Kinematics = field(repr=False)
    q: FloatArray = field(repr=False)
    K: FloatArray = field(repr=False)
    tree: object = field(repr=False)
    seed: int
    measure: LocalMeasure | MeasureFunction = "k"

    @classmethod
    def draw(
        cls,
        kinematics: Kinematics,
        position_kinematics: Kinematics,
        count: int,
        seed: int,
        measure: LocalMeasure | MeasureFunction = "k",
    ) -> FiberCloud:
        """Draw ``count`` configurations uniformly within the joint limits (``seed``).

        Raises:
            InvalidArgumentError: If ``measure`` is not a known measure or a callable.
        """
        from scipy.spatial import cKDTree

        measure = check_measure(measure)
        Q = kinematics.robot.random_angles(count, seed)
        X = np.empty((count, 3))
        K = np.empty(count)
        for i in range(0, count, _BLOCK):
            X[i : i + _BLOCK] = kinematics.tool_position(Q[i : i + _BLOCK])
            K[i : i + _BLOCK] = kinematics.local_measure(Q[i : i + _BLOCK], measure)
        return cls(kinematics, position_kinematics, Q, K, cKDTree(X), int(seed), measure)

    def value_and_gradient(self, Q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The measure and its gradient ``(N,), (N, n)`` [1/rad] (``K``: min-norm subgradient).

        Raises:
            InvalidArgumentError: If the measure has no gradient (a callable).
        """
        if self.measure == "k":
            r = self.kinematics.fault_tolerance_details(Q)
            return r.K, r.gradient
        return self.kinematics.local_measure_and_gradient(Q, self.measure)  # type: ignore[arg-type]

    @property
    def size(self) -> int:
        """Number of configurations ``F``."""
        return int(self.q.shape[0])

    def nearest(self, positions: FloatArray, k: int) -> NDArray[np.intp]:
        """Indices ``(P, k)`` of the ``k`` configurations nearest each position."""
        k = min(k, self.size)
        _, near = self.tree.query(positions, k=k)  # type: ignore[attr-defined]
        return np.asarray(near, dtype=np.intp).reshape(positions.shape[0], k)


def reach_position(cloud: FiberCloud, positions: FloatArray, starts: int = 16) -> NDArray[np.bool_]:
    """Whether position-only IK from the ``starts`` nearest configurations reaches each position.

    Args:
        cloud: The fiber cloud.
        positions: ``(P, 3)`` tool positions [m].
        starts: Seeds per position.

    Returns:
        ``(P,)`` reached to 1e-6 m.
    """
    starts = positive_count(starts, "starts")
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik

    P = positions.shape[0]
    near = cloud.nearest(positions, starts)
    k = near.shape[1]
    ik = solve_ik(
        cloud.position_kinematics,
        cloud.q[near.reshape(P * k)],
        np.repeat(positions, k, axis=0),
        max_iterations=60,
        tolerance=_IK_TOL,
    )
    return np.asarray(ik.converged.reshape(P, k).any(axis=1))


def _ascend(
    cloud: FiberCloud, seeds: FloatArray, targets: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Project ``seeds`` onto their ``targets``, then ascend the measure on the fiber: ``(K, q)``.

    ``K`` is ``-1`` (and ``q`` the seed) where the projection failed. A measure without a
    gradient is evaluated at the projected seeds.
    """
    from fault_tolerant_design.analysis.selfmotion.ascent import ascend_in_nullspace
    from fault_tolerant_design.analysis.selfmotion.ik import solve_ik

    kin_p = cloud.position_kinematics
    ik = solve_ik(kin_p, seeds, targets, max_iterations=60, tolerance=_IK_TOL)
    best = np.full(seeds.shape[0], -1.0)
    q = np.array(seeds, dtype=np.float64)
    ok = np.flatnonzero(ik.converged)
    if ok.size == 0:
        return best, q
    if callable(cloud.measure):
        best[ok], q[ok] = cloud.kinematics.local_measure(ik.q[ok], cloud.measure), ik.q[ok]
        return best, q

    asc = ascend_in_nullspace(
        kin_p, ik.q[ok], cloud.value_and_gradient, step=0.3, max_iterations=60
    )
    best[ok], q[ok] = asc.best_value, asc.best_q
    return best, q


def fiber_search(
    cloud: FiberCloud,
    positions: FloatArray,
    *,
    starts: int,
    passes: Callable[[FloatArray], NDArray[np.bool_]],
    rounds: int = 16,
) -> tuple[FloatArray, FloatArray]:
    """Best full-task ``K`` (or the cloud's measure) on the fiber ``{q : x(q) = x_i}`` (eq 110).

    Args:
        cloud: The fiber cloud.
        positions: ``(P, 3)`` reachable tool positions [m].
        starts: Seeds per position ``S`` (``0``: no search); ranked from the ``64 S`` nearest.
        passes: ``K -> bool`` the threshold test; a position that passes leaves the search.
        rounds: Seeds per position and round.

    Returns:
        ``K (P,)``, the largest ``K`` found (``-1`` where no seed reached the position), and
        ``q (P, n)`` [rad], the configuration that has it (at the position to 1e-6 m).
    """
    P = positions.shape[0]
    total = min(int(starts), cloud.size)
    best = np.full(P, -1.0)
    best_q = np.zeros((P, cloud.q.shape[1]))
    if P == 0 or total == 0:
        return best, best_q
    near = cloud.nearest(positions, 64 * total)
    ranked = np.take_along_axis(near, np.argsort(-cloud.K[near], axis=1, kind="stable"), 1)
    live = np.arange(P)
    for start in range(0, total, rounds):
        r = min(rounds, total - start)
        seeds = cloud.q[ranked[live, start : start + r]].reshape(live.size * r, -1)
        K, Q = _ascend(cloud, seeds, np.repeat(positions[live], r, axis=0))
        K, Q = K.reshape(live.size, r), Q.reshape(live.size, r, -1)
        j = np.argmax(K, axis=1)
        Kj = K[np.arange(live.size), j]
        up = Kj > best[live]
        best[live[up]], best_q[live[up]] = Kj[up], Q[np.flatnonzero(up), j[up]]
        live = live[~passes(best[live])]
        if live.size == 0:
            break
    return best, best_q
