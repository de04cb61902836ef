"""Maximum reach ``R_max = max_q |p(q)|`` of serial revolute arms, batched over designs.

Section 7.4.1 of the reference orders the ``n!`` column orders of a Jacobian by their maximum reach
(Figure 32): the largest distance from the base origin to the tool point over the whole joint space.
It is found in two steps, both batched over designs *and* configurations:

1. A dense *cloud*: one set of ``cloud`` joint-angle vectors uniform in ``[-pi, pi)^n`` is shared
   by every design (the joint angles are the DH variables, so a shared uniform cloud is uniform for
   every arm). ``q_1`` is fixed at 0 because the base origin lies on the first joint axis: ``|p|``
   does not depend on ``q_1``. Tool positions of all designs come from one cheap point recursion
   ``p = A_1 (A_2 (... A_n 0))`` with the cloud's sines and cosines computed once.
2. A *local maximisation* from the ``candidates`` farthest cloud points of each design
   (:func:`maximize_distance`): a trust-region saddle-free Newton ascent of ``|p|^2 / 2`` with the
   analytic gradient and Hessian of a revolute chain, over rows that belong to different arms.

``R_max`` of a design is the largest refined candidate. :func:`max_reach_chunk` evaluates one chunk
of designs (a pure function of the designs and the seeded cloud) and :func:`combine_reach` joins
chunks, so the execution layer can run the sweep chunked; :func:`max_reach` runs them in turn.
:func:`maximize_distance` takes any batched position/Jacobian function, so a single Pinocchio arm
(:class:`~fault_tolerant_design.engine.kinematics.Kinematics`) goes through the same code.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.design.dh import DHTable, dh_link_transform
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.seeds import make_rng, resolve_seed
from fault_tolerant_design.validation import integer, positive_count

__all__ = [
    "DEFAULT_CANDIDATES",
    "DEFAULT_CLOUD",
    "PositionJacobian",
    "ReachResult",
    "combine_reach",
    "dh_positions",
    "dh_positions_and_jacobians",
    "max_reach",
    "max_reach_chunk",
    "maximize_distance",
    "reach_cloud",
]


#: A batched arm: ``f(Q (P, n), rows (P,)) -> (positions (P, 3) [m], Jacobians (P, 6, n))`` (the
#: geometric Jacobian at the tool point, base-aligned, linear rows first);
#: ``rows`` are indices into the candidate set (which design each row belongs to).
PositionJacobian = Callable[[FloatArray, NDArray[np.intp]], tuple[FloatArray, FloatArray]]

#: Cloud size and number of refined candidates per design used by the sweeps (doubling either
#: does not move any ``R_max`` of (98) or (99) by more than 1e-9; tests/test_reach.py).
DEFAULT_CLOUD = 2048
DEFAULT_CANDIDATES = 6
_CHUNK = 256


@dataclass(frozen=True)
class ReachResult:
    """Maximum reach of a batch of designs.

    Attributes:
        R_max: Maximum reach of each design, shape ``(D,)`` [m].
        q_at_R_max: DH joint angles (absolute ``theta``) attaining it, shape ``(D, n)`` [rad].
        cloud: Cloud configurations per design.
        candidates: Refined candidates per design.
        seed: Seed of the cloud.
    """

    R_max: FloatArray = field(repr=False)
    q_at_R_max: FloatArray = field(repr=False)
    cloud: int
    candidates: int
    seed: int


def _params(designs: Sequence[DHTable] | tuple[ArrayLike, ArrayLike, ArrayLike]) -> FloatArray:
    """``(D, 3, n)`` array of ``alpha, a, d`` from DH tables or an ``(alpha, a, d)`` triple."""
    if isinstance(designs, tuple) and len(designs) == 3 and not isinstance(designs[0], DHTable):
        P = np.stack([np.asarray(x, dtype=float) for x in designs], axis=-2)
        if P.ndim == 2:
            P = P[None]
    else:
        tables = list(designs)
        if not tables or not all(isinstance(t, DHTable) for t in tables):
            raise InvalidArgumentError(
                "designs must be a non-empty sequence of DHTable or an (alpha, a, d) triple", None
            )
        if len({t.n for t in tables}) != 1:
            raise InvalidArgumentError(
                f"all designs must have the same number of joints; got {sorted({t.n for t in tables})}",
                None,
            )
        P = np.stack([np.stack([t.alpha, t.a, t.d]) for t in tables])
    if P.ndim != 3 or P.shape[1] != 3 or P.shape[2] < 1 or not np.all(np.isfinite(P)):
        raise InvalidArgumentError(f"DH parameters must be finite (D, 3, n); got {P.shape}", None)
    return np.ascontiguousarray(P)


def reach_cloud(n: int, cloud: int = DEFAULT_CLOUD, seed: int | None = None) -> FloatArray:
    """The shared joint-angle cloud: ``(cloud, n)`` [rad], ``q_1 = 0``, the rest uniform.

    Raises:
        InvalidArgumentError: If ``n`` or ``cloud`` is not a positive integer, or the seed is bad.
    """
    n = positive_count(n, "n")
    cloud = positive_count(cloud, "cloud")
    Q = make_rng(seed).uniform(-np.pi, np.pi, size=(cloud, n))
    Q[:, 0] = 0.0
    return Q


def dh_positions(params: FloatArray, Q: FloatArray) -> FloatArray:
    """Tool positions of ``D`` arms at ``M`` shared joint angles: ``(D, M, 3)`` [m].

    ``p = A_1 (A_2 (... A_n 0))`` with ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``.

    Args:
        params: ``(D, 3, n)`` rows ``alpha`` [rad], ``a`` [m], ``d`` [m].
        Q: DH joint angles ``(M, n)`` [rad] shared by all arms.
    """
    ca, sa = np.cos(params[:, 0])[:, None, :], np.sin(params[:, 0])[:, None, :]
    a, d = params[:, 1][:, None, :], params[:, 2][:, None, :]
    ct, st = np.cos(Q)[None], np.sin(Q)[None]
    n = Q.shape[1]
    shape = (params.shape[0], Q.shape[0])
    x0, x1, x2 = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    for i in range(n - 1, -1, -1):
        y0 = x0 + a[..., i]
        y1 = ca[..., i] * x1 - sa[..., i] * x2
        y2 = sa[..., i] * x1 + ca[..., i] * x2 + d[..., i]
        x0 = ct[..., i] * y0 - st[..., i] * y1
        x1 = st[..., i] * y0 + ct[..., i] * y1
        x2 = y2
    return np.stack([x0, x1, x2], axis=-1)


def dh_positions_and_jacobians(params: FloatArray, Q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Tool positions ``(P, 3)`` and geometric Jacobians ``(P, 6, n)`` of ``P`` (arm, q) rows.

    Columns ``[z_{i-1} x (p - o_{i-1}); z_{i-1}]`` (eq 18), base frame, from :func:`~fault_tolerant_design.design.dh.
    dh_link_transform` chained over the rows.

    Args:
        params: ``(P, 3, n)`` DH ``alpha, a, d`` of each row's arm.
        Q: ``(P, n)`` DH joint angles [rad].
    """
    links = dh_link_transform(params[:, 0], params[:, 1], params[:, 2], Q)  # (P, n, 4, 4)
    P, n = Q.shape
    T = np.broadcast_to(np.eye(4), (P, 4, 4)).copy()
    z = np.empty((P, n, 3))
    o = np.empty((P, n, 3))
    for i in range(n):
        z[:, i], o[:, i] = T[:, :3, 2], T[:, :3, 3]
        T = T @ links[:, i]
    p = T[:, :3, 3]
    v = np.cross(z, p[:, None, :] - o)  # (P, n, 3)
    return p, np.concatenate([np.swapaxes(v, 1, 2), np.swapaxes(z, 1, 2)], axis=1)


def _hessian(p: FloatArray, J6: FloatArray) -> FloatArray:
    """Hessian of ``|p|^2 / 2`` for revolute chains: ``v_i . v_j + p . (w_i x v_j)`` (i <= j).

    Uses ``d^2 p / dq_i dq_j = w_i x v_j`` for ``i <= j`` (the columns ``[v; w]`` of the geometric
    Jacobian at the tool point, eq 18).
    """
    v, w = J6[:, :3], J6[:, 3:]
    G = np.einsum("pki,pkj->pij", v, v)
    pw = np.cross(p[:, :, None], w, axis=1)  # p x w_i: p . (w_i x v_j) = v_j . (p x w_i)
    C = np.einsum("pki,pkj->pij", pw, v)
    upper = np.triu(C)
    return G + upper + np.swapaxes(np.triu(C, 1), 1, 2)


def maximize_distance(
    arm: PositionJacobian,
    Q0: ArrayLike,
    *,
    iterations: int = 100,
    rtol: float = 1e-13,
) -> tuple[FloatArray, FloatArray]:
    """Locally maximise ``|p(q)|`` from each row of ``Q0`` (rows may belong to different arms).

    A saddle-free Newton iteration on ``f = |p|^2 / 2`` with the analytic gradient ``J_v^T p``
    and Hessian (:func:`_hessian`): the step is ``V |Lambda|^-1 V^T grad`` (eigenvalues floored at
    ``1e-9`` of the largest), clipped to a per-row trust radius that doubles after a step that
    increases ``f`` and shrinks fourfold otherwise. A row stops when the predicted gain is below
    ``rtol f`` or its radius below ``1e-12`` rad. Quadratic convergence at a regular maximum;
    the rule is the same for every row, so rows of different arms run in one batch.

    Args:
        arm: Batched position/Jacobian function (:data:`PositionJacobian`).
        Q0: Starting joint angles ``(P, n)`` [rad].
        iterations: Iteration limit.
        rtol: Relative predicted gain at which a row stops.

    Returns:
        ``(distance (P,) [m], q (P, n) [rad])`` at the local maxima.

    Raises:
        InvalidArgumentError: If ``Q0`` is not a finite ``(P, n)`` array or ``iterations < 1``.
    """
    Q = np.array(Q0, dtype=float, copy=True)
    if Q.ndim != 2 or not np.all(np.isfinite(Q)):
        raise InvalidArgumentError(f"Q0 must be a finite (P, n) array; got shape {Q.shape}", None)
    iterations = positive_count(iterations, "iterations")
    x, J6 = arm(Q, np.arange(Q.shape[0]))
    fval = 0.5 * np.einsum("pi,pi->p", x, x)
    radius = np.full(Q.shape[0], 0.5)
    live = np.ones(Q.shape[0], dtype=bool)
    for _ in range(iterations):
        act = np.flatnonzero(live)
        if act.size == 0:
            break
        g = np.einsum("pki,pk->pi", J6[act, :3], x[act])
        lam, V = np.linalg.eigh(_hessian(x[act], J6[act]))
        scale = np.maximum(np.abs(lam), 1e-9 * np.max(np.abs(lam), axis=1, keepdims=True) + 1e-300)
        dq = np.einsum("pij,pj->pi", V, np.einsum("pji,pj->pi", V, g) / scale)
        norm = np.linalg.norm(dq, axis=1)
        clip = np.minimum(1.0, radius[act] / np.maximum(norm, 1e-300))
        dq *= clip[:, None]
        gain = np.einsum("pi,pi->p", g, dq)
        done = (gain <= rtol * fval[act]) | (radius[act] < 1e-12)
        live[act[done]] = False
        keep = ~done
        act, dq = act[keep], dq[keep]
        if act.size == 0:
            break
        xn, Jn = arm(Q[act] + dq, act)
        fn = 0.5 * np.einsum("pi,pi->p", xn, xn)
        up = fn > fval[act]
        a_up, a_dn = act[up], act[~up]
        Q[a_up] += dq[up]
        x[a_up], J6[a_up], fval[a_up] = xn[up], Jn[up], fn[up]
        radius[a_up] = np.minimum(1.0, 2.0 * radius[a_up])
        radius[a_dn] *= 0.25
    return np.sqrt(2.0 * fval), Q


def max_reach_chunk(
    params: FloatArray,
    cloud_q: FloatArray,
    *,
    candidates: int = DEFAULT_CANDIDATES,
    iterations: int = 400,
) -> tuple[FloatArray, FloatArray]:
    """``R_max`` of one chunk of designs: cloud, then refinement of the farthest candidates.

    A pure function of its inputs (the execution layer can run chunks anywhere).

    Args:
        params: ``(D, 3, n)`` DH ``alpha, a, d`` of the chunk's designs.
        cloud_q: The shared cloud ``(M, n)`` [rad] (:func:`reach_cloud`).
        candidates: Farthest cloud points refined per design.
        iterations: Refinement iteration limit.

    Returns:
        ``(R_max (D,) [m], q_at_R_max (D, n) [rad])``.
    """
    candidates = positive_count(candidates, "candidates")
    iterations = integer(iterations, "iterations", minimum=0)
    D, n = params.shape[0], params.shape[2]
    r = np.linalg.norm(dh_positions(params, cloud_q), axis=-1)  # (D, M)
    k = min(candidates, r.shape[1])
    top = np.argpartition(-r, k - 1, axis=1)[:, :k]  # (D, k)
    Q0 = cloud_q[top].reshape(D * k, n)
    row_params = np.repeat(params, k, axis=0)

    def arm(Q: FloatArray, rows: NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
        return dh_positions_and_jacobians(row_params[rows], Q)

    dist, Qr = maximize_distance(arm, Q0, iterations=iterations)
    dist = dist.reshape(D, k)
    best = np.argmax(dist, axis=1)
    q_best = Qr.reshape(D, k, n)[np.arange(D), best]
    return dist[np.arange(D), best], wrap_angle(q_best)


def combine_reach(
    parts: Sequence[tuple[FloatArray, FloatArray]], *, cloud: int, candidates: int, seed: int
) -> ReachResult:
    """Join chunk results (in design order) into one :class:`ReachResult`."""
    return ReachResult(
        R_max=np.concatenate([p[0] for p in parts]),
        q_at_R_max=np.concatenate([p[1] for p in parts]),
        cloud=cloud,
        candidates=candidates,
        seed=seed,
    )


def max_reach(
    designs: Sequence[DHTable] | tuple[ArrayLike, ArrayLike, ArrayLike],
    *,
    cloud: int = DEFAULT_CLOUD,
    candidates: int = DEFAULT_CANDIDATES,
    seed: int | None = None,
    chunk: int = _CHUNK,
    progress: Callable[[int], None] | None = None,
) -> ReachResult:
    """Maximum reach of many arms at once (Section 7.4.1, Figure 32).

    Args:
        designs: DH tables with the same number of joints, or an ``(alpha, a, d)`` triple of
            ``(D, n)`` arrays [rad, m, m].
        cloud: Cloud configurations shared by every design.
        candidates: Farthest cloud points refined per design.
        seed: Seed of the cloud (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        chunk: Designs per chunk (results do not depend on it).
        progress: Called with the number of designs finished after each chunk.

    Returns:
        The :class:`ReachResult`.

    Raises:
        InvalidArgumentError: If the designs, ``cloud``, ``candidates``, ``chunk`` or ``seed`` are
            invalid.
    """
    params = _params(designs)
    candidates = positive_count(candidates, "candidates")
    chunk = positive_count(chunk, "chunk")
    seed = resolve_seed(seed)
    Q = reach_cloud(params.shape[2], cloud, seed)
    parts = []
    for lo in range(0, params.shape[0], chunk):
        parts.append(max_reach_chunk(params[lo : lo + chunk], Q, candidates=candidates))
        if progress is not None:
            progress(len(parts[-1][0]))
    return combine_reach(parts, cloud=int(cloud), candidates=candidates, seed=seed)
