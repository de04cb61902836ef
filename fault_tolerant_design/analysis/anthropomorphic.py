"""Sizing the modified anthropomorphic arm (Section 7.4.2, Tables 16-18, eqs 113-115, 125).

The PA-10 (Table 16) moves its third joint to the frame of the fourth (Table 17): twists
``(-90, 90, -90, 90, -90, 90, 0)`` degrees, ``a_2 = a_4 = a``, ``d_7`` free, every other length 0.

1. *Sizing* (eq 113): for ``a`` in ``{1, 2, 3}`` and ``d_7`` from 0 to 100 % of ``a`` in 10 % steps
   (33 arms), the mean over random configurations of ``sigma_ave = (1/6) sum sigma_i`` of the
   6 x 7 Jacobian, compared with ``sigma_ave`` of (98); the closest arm is chosen. All arms use the
   same configurations (common random numbers), uniform in ``[-pi, pi)^7``; each mean carries its
   standard error.
2. *d7 sweep* (eq 115): for ``a = 2`` and ``d_7 = 0, 0.1, ..., 2`` (21 arms), the ``K + I``
   null-space ascent (:func:`~fault_tolerant_design.analysis.selfmotion.ascent.ascend_in_nullspace`) from the
   ``starts`` configurations of a seeded cloud with the largest ``K``; the arm and configuration
   with the largest ``K`` at the ascent end points are chosen (eq 125). The reference ascends from
   all 10^6 configurations; pruning by ``K`` keeps the cost bounded, and the result is reported
   at two independent search efforts (:attr:`D7Sweep.K_half`) so its convergence can be judged.

Both sweeps are chunked over configurations as pure functions of (chunk index, generator from
``SeedSequence(seed).spawn``) with a summing combine step, as the execution layer expects.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fault_tolerant_design.analysis.selfmotion.ascent import ascend_in_nullspace
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measures import singular_values
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution.job import chunk_rng
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import check_work, positive_count

__all__ = [
    "PA10",
    "TABLE17_ALPHA_DEG",
    "AnthropomorphicStudy",
    "D7Sweep",
    "SizingSweep",
    "anthropomorphic_study",
    "d7_sweep",
    "modified_arm",
    "sigma_mean_chunk",
    "sizing_sweep",
]


#: Table 17's link twists [deg].
TABLE17_ALPHA_DEG = (-90.0, 90.0, -90.0, 90.0, -90.0, 90.0, 0.0)
#: Table 16: the Mitsubishi PA-10 (design pose from Fig. 36's joint values).
PA10 = DHTable.from_degrees(
    list(TABLE17_ALPHA_DEG), [0] * 7, [0, 0, 0.450, 0, 0.5, 0, 0.08], [0, 0, 0, -90, 0, 0, 0]
)
_CHUNK = 1 << 15
#: Section 7.4.2's d7 values for a = 2: 0 to 2 in steps of 0.1 [m].
_D7_VALUES = (
    0.0,
    0.1,
    0.2,
    0.3,
    0.4,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
    1.1,
    1.2,
    1.3,
    1.4,
    1.5,
    1.6,
    1.7,
    1.8,
    1.9,
    2.0,
)


def modified_arm(a: float, d7: float, theta_deg: Sequence[float] | None = None) -> DHTable:
    """Table 17's arm with ``a_2 = a_4 = a`` [m] and tool offset ``d_7`` [m].

    Raises:
        InvalidArgumentError: If ``a <= 0`` or ``d7 < 0`` or either is not finite.
    """
    if not (np.isfinite(a) and a > 0 and np.isfinite(d7) and d7 >= 0):
        raise InvalidArgumentError(f"need a > 0 and d7 >= 0; got a={a!r}, d7={d7!r}", (a, d7))
    th = [0.0] * 7 if theta_deg is None else list(theta_deg)
    return DHTable.from_degrees(
        list(TABLE17_ALPHA_DEG), [0, a, 0, a, 0, 0, 0], [0, 0, 0, 0, 0, 0, d7], th
    )


def _kin(dh: DHTable) -> Kinematics:
    return Kinematics(RobotModel.from_dh(dh), task="full")


# --------------------------------------------------------------------------- eq 113


def sigma_mean_chunk(
    kins: Sequence[Kinematics], rng: np.random.Generator, size: int
) -> tuple[FloatArray, FloatArray, int]:
    """One chunk of eq 113: ``(sum, sum of squares) of sigma_ave`` per arm over ``size`` shared
    configurations, and ``size`` (summable partial results)."""
    Q = rng.uniform(-np.pi, np.pi, size=(size, 7))
    s1, s2 = np.empty(len(kins)), np.empty(len(kins))
    for k, kin in enumerate(kins):
        J = kin.jacobian(Q)
        ev = np.linalg.eigvalsh(J @ np.swapaxes(J, 1, 2))
        sa = np.sqrt(np.maximum(ev, 0.0)).mean(axis=1)
        s1[k], s2[k] = sa.sum(), (sa * sa).sum()
    return s1, s2, size


@dataclass(frozen=True)
class SizingSweep:
    """Eq 113 over the 33 arms.

    Attributes:
        a: ``(A,)`` link lengths ``a_2 = a_4`` [m] per arm.
        d7: ``(A,)`` tool offsets [m] per arm.
        sigma_mean: ``(A,)`` mean ``sigma_ave`` over the configurations.
        sigma_stderr: ``(A,)`` its standard error.
        target: ``sigma_ave`` of (98).
        chosen: Index of the arm closest to the target.
        configurations: Configurations per arm (shared).
        seed: The seed.
    """

    a: FloatArray = field(repr=False)
    d7: FloatArray = field(repr=False)
    sigma_mean: FloatArray = field(repr=False)
    sigma_stderr: FloatArray = field(repr=False)
    target: float
    chosen: int
    configurations: int
    seed: int

    def rows(self) -> list[dict[str, float]]:
        """``[{"a", "d7", "sigma_mean", "sigma_stderr"}]`` (the CLI's ``sizing``)."""
        return [
            {"a": float(a), "d7": float(d), "sigma_mean": float(s), "sigma_stderr": float(e)}
            for a, d, s, e in zip(self.a, self.d7, self.sigma_mean, self.sigma_stderr, strict=True)
        ]


def _check_sizing_work(configurations: int, arms: int, chunk: int) -> None:
    """Refuse a sizing sweep of more SVDs than one request runs (before any work)."""
    check_work(
        f"--configurations {configurations} x {arms} arms (eq 113)",
        configurations * arms,
        min(chunk, configurations) * arms * 1024.0,
    )


def _check_d7_work(cloud: int, starts: int, iterations: int, arms: int) -> None:
    """Refuse a d7 sweep larger than one request runs: ``1.5 cloud`` K evaluations and
    ``1.5 starts x iterations`` ascent steps per arm (before any work)."""
    check_work(
        f"--cloud {cloud} and --starts {starts} x {iterations} iterations for {arms} arms (eq 115)",
        arms * (cloud + cloud // 2 + (starts + starts // 2) * iterations),
        (cloud + cloud // 2) * 1024.0,
    )


def sizing_sweep(
    *,
    a_values: Sequence[float] = (1.0, 2.0, 3.0),
    fractions: Sequence[float] = (0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
    configurations: int = 1_000_000,
    seed: int | None = None,
    chunk: int = _CHUNK,
    progress: Callable[[int], None] | None = None,
) -> SizingSweep:
    """Eq 113: mean ``sigma_ave`` of each ``(a, d7 = fraction a)`` arm; the closest to (98)'s.

    Raises:
        InvalidArgumentError: If a count, length or the seed is invalid, or ``configurations x``
            the arms exceed :data:`~fault_tolerant_design.validation.MAX_ITEMS`.
    """
    configurations = positive_count(configurations, "configurations")
    chunk = positive_count(chunk, "chunk")
    _check_sizing_work(configurations, len(a_values) * len(fractions), chunk)
    seed = resolve_seed(seed)
    a = np.array([float(x) for x in a_values for _ in fractions])
    d7 = np.array([float(x) * float(f) for x in a_values for f in fractions])
    kins = [_kin(modified_arm(ai, di)) for ai, di in zip(a, d7, strict=True)]
    S1, S2, N = np.zeros(len(a)), np.zeros(len(a)), 0
    for c in range(-(-configurations // chunk)):
        size = min(chunk, configurations - c * chunk)
        s1, s2, k = sigma_mean_chunk(kins, chunk_rng(seed, c), size)
        S1, S2, N = S1 + s1, S2 + s2, N + k
        if progress is not None:
            progress(size)
    mean = S1 / N
    var = np.maximum(S2 / N - mean**2, 0.0) * N / max(N - 1, 1)
    target = float(np.mean(singular_values(named_jacobian("eq98"))))
    return SizingSweep(
        a=a,
        d7=d7,
        sigma_mean=mean,
        sigma_stderr=np.sqrt(var / N),
        target=target,
        chosen=int(np.argmin(np.abs(mean - target))),
        configurations=N,
        seed=int(seed),
    )


# --------------------------------------------------------------------------- eq 115


def _ascend_best(
    kin: Kinematics, Q: FloatArray, starts: int, iterations: int
) -> tuple[float, FloatArray]:
    """``K + I`` ascents from the ``starts`` configurations of ``Q`` with the largest ``K``;
    the best ``K`` reached and its configuration."""
    K = np.asarray(kin.fault_tolerance(Q))
    idx = np.argsort(-K, kind="stable")[:starts]
    res = ascend_in_nullspace(kin, Q[idx], "K+I", max_iterations=iterations)
    Ka = np.asarray(kin.fault_tolerance(res.q))
    i = int(np.argmax(Ka))
    return float(Ka[i]), res.q[i]


@dataclass(frozen=True)
class D7Sweep:
    """Eq 115 over ``d_7`` for ``a_2 = a_4 = a``.

    Attributes:
        a: The link length [m].
        d7: ``(D,)`` tool offsets [m].
        K: ``(D,)`` largest ``K`` at the ``K + I`` ascent end points.
        K_half: ``(D,)`` the same from an independent cloud of half the size and half the
            starts (convergence check: the two agree only where the search has converged).
        q: ``(D, 7)`` the configuration of ``K`` [rad].
        chosen: Index of the largest ``K``.
        cloud: Cloud configurations per arm (shared).
        starts: Ascents per arm (the cloud's largest ``K``).
        seed: The seed.
    """

    a: float
    d7: FloatArray = field(repr=False)
    K: FloatArray = field(repr=False)
    K_half: FloatArray = field(repr=False)
    q: FloatArray = field(repr=False)
    chosen: int
    cloud: int
    starts: int
    seed: int

    def q_deg(self, i: int | None = None) -> list[float]:
        """Configuration of arm ``i`` (default the chosen one) in degrees, in ``[0, 360)``."""
        k = self.chosen if i is None else i
        return [float(x) for x in np.mod(np.rad2deg(self.q[k]), 360.0)]


def d7_sweep(
    *,
    a: float = 2.0,
    d7_values: Sequence[float] = _D7_VALUES,
    cloud: int = 200_000,
    starts: int = 256,
    iterations: int = 200,
    seed: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> D7Sweep:
    """Eq 115: ``K + I`` null-space ascent for each ``d_7``; the arm with the largest ``K``.

    Raises:
        InvalidArgumentError: If a count, length or the seed is invalid, or the work (cloud and
            ascents of every arm) exceeds :data:`~fault_tolerant_design.validation.MAX_ITEMS`
            or the memory.
    """
    cloud = positive_count(cloud, "cloud")
    starts = positive_count(starts, "starts")
    iterations = positive_count(iterations, "iterations")
    _check_d7_work(cloud, starts, iterations, len(d7_values))
    seed = resolve_seed(seed)
    full_ss, half_ss = np.random.SeedSequence(seed).spawn(2)
    Q = np.random.default_rng(full_ss).uniform(-np.pi, np.pi, size=(cloud, 7))
    Qh = np.random.default_rng(half_ss).uniform(-np.pi, np.pi, size=(max(1, cloud // 2), 7))
    d7 = np.array([float(x) for x in d7_values])
    best = []
    for dv in d7:
        kin = _kin(modified_arm(a, float(dv)))
        k_full, q_full = _ascend_best(kin, Q, starts, iterations)
        k_half, _ = _ascend_best(kin, Qh, max(1, starts // 2), iterations)
        best.append((k_full, k_half, q_full))
        if progress is not None:
            progress(1)
    Ks, Kh, qs = (np.array(x) for x in zip(*best, strict=True))
    return D7Sweep(
        a=float(a),
        d7=d7,
        K=Ks,
        K_half=Kh,
        q=qs,
        chosen=int(np.argmax(Ks)),
        cloud=cloud,
        starts=starts,
        seed=int(seed),
    )


@dataclass(frozen=True)
class AnthropomorphicStudy:
    """Section 7.4.2 end to end.

    Attributes:
        sizing: The eq 113 sweep.
        d7: The eq 115 sweep (with ``a`` = the sizing's chosen ``a``).
        K_eq125: ``K`` of Table 18's arm at the printed eq 125 angles (integer degrees).
        pa10_sigma_mean: PA-10's mean ``sigma_ave`` over the same number of configurations.
        pa10_K_design: PA-10's ``K`` at Fig. 36's pose.
        pa10_K_best: PA-10's largest ``K`` from the same eq 115 search.
    """

    sizing: SizingSweep
    d7: D7Sweep
    K_eq125: float
    pa10_sigma_mean: float
    pa10_K_design: float
    pa10_K_best: float

    def to_dict(self) -> dict[str, Any]:
        """The ``ftd anthropomorphic --json`` object."""
        s, d = self.sizing, self.d7
        return {
            "sizing": s.rows(),
            "sigma_target_eq98": s.target,
            "configurations": s.configurations,
            "chosen_a": float(s.a[s.chosen]),
            "chosen_sizing_d7": float(s.d7[s.chosen]),
            "d7_sweep": [
                {"d7": float(x), "K": float(k), "K_half_effort": float(h)}
                for x, k, h in zip(d.d7, d.K, d.K_half, strict=True)
            ],
            "chosen_d7": float(d.d7[d.chosen]),
            "K": float(d.K[d.chosen]),
            "q_deg": d.q_deg(),
            "cloud": d.cloud,
            "starts": d.starts,
            "K_eq125": self.K_eq125,
            "pa10": {
                "sigma_mean": self.pa10_sigma_mean,
                "K_design": self.pa10_K_design,
                "K_best": self.pa10_K_best,
            },
            "seed": s.seed,
        }


def anthropomorphic_study(
    *,
    configurations: int = 1_000_000,
    cloud: int = 200_000,
    starts: int = 256,
    seed: int | None = None,
    progress: Callable[[str, int], None] | None = None,
) -> AnthropomorphicStudy:
    """Sizing (eq 113), then the ``d_7`` sweep (eq 115) at the chosen ``a``; PA-10 beside them.

    Args:
        configurations: Configurations of the sizing sweep.
        cloud: Cloud of the ``d_7`` sweep.
        starts: Ascents per arm.
        seed: Seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`).
        progress: Called with ``(stage, amount)``.

    Returns:
        The :class:`AnthropomorphicStudy`.

    Raises:
        InvalidArgumentError: If a count or the seed is invalid, or the work of either stage
            exceeds :data:`~fault_tolerant_design.validation.MAX_ITEMS` or the memory.
    """

    def step(stage: str) -> Callable[[int], None] | None:
        return None if progress is None else (lambda k: progress(stage, k))

    configurations = positive_count(configurations, "configurations")
    cloud = positive_count(cloud, "cloud")
    starts = positive_count(starts, "starts")
    _check_sizing_work(configurations, 3 * 11, _CHUNK)  # both stages (3 a x 11 d7) first
    _check_d7_work(cloud, starts, 200, len(_D7_VALUES))
    sz = sizing_sweep(configurations=configurations, seed=seed, progress=step("sizing"))
    a = float(sz.a[sz.chosen])
    dw = d7_sweep(a=a, cloud=cloud, starts=starts, seed=seed, progress=step("d7"))
    t18 = _kin(modified_arm(2.0, 1.1))
    K125 = float(t18.fault_tolerance(np.deg2rad([0, 23, 132, 316, 307, 273, 114])))
    pk = _kin(PA10)
    s1, _, nn = sigma_mean_chunk([pk], chunk_rng(sz.seed, 0), min(configurations, _CHUNK))
    Qc = chunk_rng(sz.seed, 0).uniform(-np.pi, np.pi, size=(cloud, 7))
    pbest, _ = _ascend_best(pk, Qc, starts, 200)
    return AnthropomorphicStudy(
        sizing=sz,
        d7=dw,
        K_eq125=K125,
        pa10_sigma_mean=float(s1[0] / nn),
        pa10_K_design=float(pk.fault_tolerance(PA10.theta)),
        pa10_K_best=pbest,
    )
