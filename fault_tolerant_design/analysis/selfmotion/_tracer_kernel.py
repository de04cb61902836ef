"""Compiled single-manifold tracer: the algorithm of :func:`~fault_tolerant_design.analysis.selfmotion.tracer.trace`
as one numba loop per manifold (numba, ``cache=True``, compiled on first use).

Used by ``trace`` for full-pose engine tasks with the one-failure K or relative manipulability
when no samples are recorded.
Kinematics and K come from the engine's compiled lanes (``fk_range``, ``k1_range``: the arm as
read from the Pinocchio model); the corrector is the DLS of eq 126 with the task error of
:class:`~fault_tolerant_design.analysis.selfmotion.task.EngineTask` (position error, and the SO(3)
logarithm of ``R_D R_A^T`` for the full pose); the null vector is the generalised cross product
of :func:`~fault_tolerant_design.analysis.selfmotion.tracer.null_vector`. ``tests/test_manifolds.py``
checks it against the numpy path.

The small wrappers around the engine kernels (``_kval``, ``_value``, ``_residual``) are inlined at
numba's IR level: numba re-optimises every linked callee in each compiled caller's module, so each
separately compiled wrapper would cost one more optimisation of the whole K or FK kernel on a
fresh install.
"""

from __future__ import annotations

import math

import numpy as np

from fault_tolerant_design.analysis.selfmotion.trace_options import (
    END_JOINT_LIMIT,
    END_MAX_STEPS,
    END_SINGULARITY,
    END_THRESHOLD,
)
from fault_tolerant_design.core._numba_cache import load_numba
from fault_tolerant_design.engine._batched_kinematics import fk_range, k1_range

nb = load_numba()  # the cache directory is chosen before numba is imported

__all__: list[str] = []


@nb.njit(cache=True, nogil=True)
def _log3(R, w):  # pragma: no cover - compiled
    """Rotation vector of ``R`` into ``w`` (as ``pin.log3``)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    c = min(1.0, max(-1.0, 0.5 * (tr - 1.0)))
    th = math.acos(c)
    v0, v1, v2 = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    if th < 1e-5:
        f = 0.5 * (1.0 + th * th / 6.0)
        w[0], w[1], w[2] = f * v0, f * v1, f * v2
    elif math.pi - th > 1e-4:
        f = th / (2.0 * math.sin(th))
        w[0], w[1], w[2] = f * v0, f * v1, f * v2
    else:
        k = 0
        for i in range(1, 3):
            if R[i, i] > R[k, k]:
                k = i
        a = np.zeros(3)
        a[k] = math.sqrt(max(0.0, (R[k, k] - c) / (1.0 - c)))
        for j in range(3):
            if j != k:
                a[j] = (R[k, j] + R[j, k]) / (2.0 * (1.0 - c) * a[k])
        if a[0] * v0 + a[1] * v1 + a[2] * v2 < 0:
            a = -a
        w[0], w[1], w[2] = th * a[0], th * a[1], th * a[2]


@nb.njit(cache=True, nogil=True, inline="always")
def _residual(q, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J):  # pragma: no cover
    """Task error ``e (m,)`` and Jacobian ``J (m, n)`` at ``q``; returns ``||e||``."""
    n = q.shape[0]
    CQ, _unused, POS, ROT, J6, RR, w = S
    for j in range(n):
        CQ[0, j] = q[j]  # the engine kernels take angles (cos/sin computed inside)
    fk_range(0, 1, 1, CQ, Xr, Xp, Tr, Tp, POS, ROT, J6)
    m = len(rows)  # rows: a tuple (the engine kernels specialise on it)
    for r in range(m):
        for c in range(n):
            J[r, c] = J6[0, rows[r], c]
    npos = 3 if full else m
    for a in range(npos):
        e[a] = TP[a] - POS[0, a]
    if full:
        for a in range(3):
            for b in range(3):
                s = 0.0
                for c in range(3):
                    s += TR[a, c] * ROT[0, b, c]
                RR[a, b] = s
        _log3(RR, w)
        e[3], e[4], e[5] = w[0], w[1], w[2]
    s = 0.0
    for a in range(m):
        s += e[a] * e[a]
    return math.sqrt(s)


@nb.njit(cache=True, nogil=True)
def _dls(J, e, damping, dq):  # pragma: no cover - compiled
    """``dq = J^T (J J^T + damping I)^-1 e`` (eq 126)."""
    A = J @ J.T
    for i in range(A.shape[0]):
        A[i, i] += damping
    y = np.linalg.solve(A, e)
    dq[:] = J.T @ y


@nb.njit(cache=True, nogil=True)
def _newton(q, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J, dq, iters, tol, damping, max_step):
    """Corrector: up to ``iters`` DLS steps; returns the final error (J, e at the final q)."""
    err = _residual(q, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J)
    for _ in range(iters):
        if err <= tol:
            return err
        _dls(J, e, damping, dq)
        nrm = math.sqrt(np.sum(dq * dq))
        if max_step > 0 and nrm > max_step:
            dq *= max_step / nrm
        q += dq
        err = _residual(q, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J)
    return err


@nb.njit(cache=True, nogil=True)
def _null(J, t):  # pragma: no cover - compiled
    """Unit null vector of ``(n - 1, n)`` ``J`` by signed minors; returns its norm before scaling."""
    m, n = J.shape
    sub = np.empty((m, m))
    s = 0.0
    for j in range(n):
        for r in range(m):
            k = 0
            for c in range(n):
                if c != j:
                    sub[r, k] = J[r, c]
                    k += 1
        d = np.linalg.det(sub)
        t[j] = d if j % 2 == 0 else -d
        s += t[j] * t[j]
    s = math.sqrt(s)
    if s > 0:
        t /= s
    return s


@nb.njit(cache=True, nogil=True, inline="always")
def _kval(q, rows, Xr, Xp, Tr, Tp, KS):  # pragma: no cover - compiled
    CQ, _unused, K, SIG, LOW, GRAD = KS
    for j in range(q.shape[0]):
        CQ[0, j] = q[j]
    k1_range(0, 1, 1, CQ, Xr, Xp, Tr, Tp, rows, False, False, K, SIG, LOW, GRAD)
    return K[0]


@nb.njit(cache=True, nogil=True, inline="always")
def _value(q, t, rm, rows, Xr, Xp, Tr, Tp, KS):  # pragma: no cover - compiled
    """The traced measure at ``q``: the one-failure ``K``, or (``rm``) the worst-case relative
    manipulability ``min_f |t_f|`` of the unit null vector ``t`` at ``q`` (for a 1-D null space
    ``prod sigma(^f J) / prod sigma(J) = |t_f|``, :mod:`~fault_tolerant_design.core.local_measures`)."""
    if rm:
        return np.min(np.abs(t))
    return _kval(q, rows, Xr, Xp, Tr, Tp, KS)


@nb.njit(cache=True, nogil=True)
def _wrapped_dist(a, b):  # pragma: no cover - compiled
    s = 0.0
    for j in range(a.shape[0]):
        d = (a[j] - b[j] + math.pi) % (2 * math.pi) - math.pi
        s += d * d
    return math.sqrt(s)


@nb.njit(cache=True, nogil=True)
def _passes_start(q, qn, q0, tn, t0, h):  # pragma: no cover - compiled
    """Closure: the step ``q -> qn`` passes within ``h / 4`` of ``q0`` (angles wrapped), heading
    the start's way."""
    a = (q - q0 + math.pi) % (2 * math.pi) - math.pi
    b = (qn - q0 + math.pi) % (2 * math.pi) - math.pi
    seg = b - a
    ss = np.sum(seg * seg)
    u = min(1.0, max(0.0, -np.sum(a * seg) / max(ss, 1e-300)))
    return math.sqrt(np.sum((a + u * seg) ** 2)) <= 0.25 * h and np.sum(tn * t0) > 0


@nb.njit(cache=True, nogil=True)
def _mark_probes(probes, q, radius, hit):  # pragma: no cover - compiled
    """Mark the probes ``(S, n)`` within ``radius`` of ``q`` in ``hit (S,)``."""
    for s in range(probes.shape[0]):
        if not hit[s] and _wrapped_dist(probes[s], q) <= radius:
            hit[s] = True


@nb.njit(cache=True, nogil=True)
def _step(q, t, h, qn, tn, TP, TR, full, rows, arm, S, e, J, dq, opts, lo, hi, use_limits):
    """Predictor ``q + h t`` corrected into ``qn``, null vector ``tn`` (sign kept); returns the
    corrector's error, whether the step is good, and whether it left the limits."""
    max_turn, tol, iters, damping = opts[2], opts[4], opts[5], opts[6]
    Xr, Xp, Tr, Tp = arm
    qp = q + h * t
    qn[:] = qp
    err = _newton(qn, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J, dq, iters, tol, damping, 0.5)
    nrm = _null(J, tn)
    dot = np.sum(tn * t)
    if dot < 0:
        tn *= -1.0
        dot = -dot
    turn = math.acos(min(1.0, dot))
    stray = math.sqrt(np.sum((qn - qp) ** 2))
    good = err <= tol and turn <= max_turn and stray <= 0.5 * h and nrm > 0
    out = good and use_limits and (np.any(qn < lo) or np.any(qn > hi))
    return err, good, out


@nb.njit(cache=True, nogil=True)
def _trace_one(q0, TP, TR, full, rows, arm, S, KS, e, J, dq, opts, lo, hi, use_limits, rm, thr,
               probes, radius, hit, ends, qend, err0):  # fmt: skip  # pragma: no cover
    """Trace one manifold from the corrected start ``q0`` (null vector in ``S``'s ``J``);
    returns ``(K_max, q_max, closed, length, steps, max_error)``."""
    step, min_step, max_steps = opts[0], opts[1], opts[3]
    Xr, Xp, Tr, Tp = arm
    n = q0.shape[0]
    t = np.empty(n)
    tn = np.empty(n)
    qn = np.empty(n)
    _null(J, t)
    t0 = t.copy()
    kbest = _value(q0, t, rm, rows, Xr, Xp, Tr, Tp, KS)
    qbest = q0.copy()
    _mark_probes(probes, q0, radius, hit)
    phase, q, h, length, steps, closed, max_err = 0, q0.copy(), step, 0.0, 0, False, err0
    if kbest >= thr:
        ends[0] = END_THRESHOLD
        qend[0] = q0
        phase = 2
    while phase < 2:
        if steps >= max_steps:
            ends[phase] = END_MAX_STEPS
            qend[phase] = q
            break
        steps += 1
        err, good, out = _step(
            q, t, h, qn, tn, TP, TR, full, rows, arm, S, e, J, dq, opts, lo, hi, use_limits
        )
        if not good or out:  # a failed step, or a limit crossed: bisect towards it
            h *= 0.5
            if h < min_step:
                ends[phase] = END_JOINT_LIMIT if out else END_SINGULARITY
                qend[phase] = q
                if phase == 0:
                    phase, q, t, h = 1, q0.copy(), -t0, step
                else:
                    phase = 2
            continue
        if phase == 0 and length >= 3 * step and _passes_start(q, qn, q0, tn, t0, h):
            closed = True
            break
        k = _value(qn, tn, rm, rows, Xr, Xp, Tr, Tp, KS)
        length += math.sqrt(np.sum((qn - q) ** 2))
        q = qn.copy()
        t = tn.copy()
        max_err = max(max_err, err)
        h = min(step, 1.5 * h)
        if k > kbest:
            kbest = k
            qbest = q.copy()
        _mark_probes(probes, q, radius, hit)
        if k >= thr:
            ends[phase] = END_THRESHOLD
            qend[phase] = q
            break
    return kbest, qbest, closed, length, steps, max_err


@nb.njit(cache=True, nogil=True)
def trace_batch(
    Q0, TPs, TRs, full, rows, Xr, Xp, Tr, Tp, opts, lo, hi, use_limits, rm, thr, P, radius,
    o_start, o_ok, o_K, o_Q, o_closed, o_ends, o_len, o_steps, o_err, o_hit, o_qend,
):  # fmt: skip  # pragma: no cover - compiled
    """Trace every manifold of the batch, one after the other (outputs ``o_*`` by row); the
    traced measure is ``K`` or (``rm``) relative manipulability, one failure."""
    M, n = Q0.shape
    m = len(rows)  # rows: a tuple (the engine kernels specialise on it)
    tol, damping = opts[4], opts[6]
    arm = (Xr, Xp, Tr, Tp)
    S = (np.empty((1, n)), np.empty((1, n)), np.empty((1, 3)), np.empty((1, 3, 3)),
         np.empty((1, 6, n)), np.empty((3, 3)), np.empty(3))  # fmt: skip
    KS = (np.empty((1, n)), np.empty((1, n)), np.empty(1), np.empty((1, n)),
          np.empty(1, dtype=np.bool_), np.empty((1, n)))  # fmt: skip
    e = np.empty(m)
    J = np.empty((m, n))
    dq = np.empty(n)
    for i in range(M):
        TP, TR = TPs[i], TRs[i]
        q0 = Q0[i].copy()
        err = _newton(q0, TP, TR, full, rows, Xr, Xp, Tr, Tp, S, e, J, dq, 50, tol, damping, 0.5)
        o_start[i] = q0
        o_err[i] = err
        if err > tol or (use_limits and (np.any(q0 < lo) or np.any(q0 > hi))):
            o_ok[i] = False
            o_K[i] = -np.inf
            o_Q[i] = q0
            continue
        o_ok[i] = True
        o_K[i], o_Q[i], o_closed[i], o_len[i], o_steps[i], o_err[i] = _trace_one(
            q0, TP, TR, full, rows, arm, S, KS, e, J, dq, opts, lo, hi, use_limits, rm, thr[i],
            P[i], radius, o_hit[i], o_ends[i], o_qend[i], err,
        )  # fmt: skip
