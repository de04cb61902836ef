"""The robot groups of the positioning family (Table 6).

Every combination of the twists ``alpha_1..alpha_3`` in ``{+-90, 0, 180}`` degrees is a
pattern of parallel and perpendicular consecutive axes; each pattern (group) is solved exactly
for its ``beta`` with the twist constraints, mirror images identified. Angles are in degrees
where a name ends in ``_deg``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.angles import wrap_angle
from fault_tolerant_design.design.positioning import (
    TABLE8_BETA_DEG,
    positioning_design,
    twist_cosines,
)
from fault_tolerant_design.design.twist_constraints import (
    parallel_beta_pairs,
    perpendicular_beta,
    perpendicular_beta_previous,
    round_deg,
)
from fault_tolerant_design.validation import finite_float

__all__ = [
    "GROUP_AXES",
    "GroupArm",
    "RobotGroup",
    "group8_arms",
    "robot_groups",
    "twist_combinations",
]

#: Table 6: the axis relations (``"||"`` parallel, ``"⊥"`` perpendicular) of joints
#: ``(i, i+1)`` for ``i = 1, 2, 3`` of each robot group; the fourth relation (joint 4 and the
#: tool frame) is always parallel (eq 77).
GROUP_AXES: dict[int, tuple[str, str, str]] = {
    1: ("||", "||", "||"),
    2: ("||", "||", "⊥"),
    3: ("⊥", "||", "||"),
    4: ("||", "⊥", "||"),
    5: ("||", "⊥", "⊥"),
    6: ("⊥", "||", "⊥"),
    7: ("⊥", "⊥", "||"),
    8: ("⊥", "⊥", "⊥"),
}

_TOL_DEG = 1e-7  # tolerance for identifying equal beta values [deg]


@dataclass(frozen=True)
class GroupArm:
    """One physically distinct arm of a robot group (mirror images identified).

    Attributes:
        beta_deg: ``(beta_1, ..., beta_4)`` [deg], each in ``[0, 360)``, ``beta_1 < 180``.
        twist_cos: ``cos(alpha_i) = omega_i . omega_{i+1}``, shape ``(3,)``; exactly
            ``0`` or ``+-1`` for the arms of groups 1-8.
        branch: For group 8, the ``k`` choices ``(k_2, k_3, k_4)`` of eqs 84-86 that produced
            ``beta_2..beta_4`` from ``beta_1``; ``None`` otherwise.
    """

    beta_deg: tuple[float, float, float, float]
    twist_cos: tuple[float, float, float]
    branch: tuple[int, int, int] | None = None

    @property
    def beta(self) -> NDArray[np.float64]:
        """``beta`` [rad], shape ``(4,)``."""
        return np.deg2rad(np.array(self.beta_deg))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        d: dict[str, Any] = {"beta_deg": list(self.beta_deg), "twist_cos": list(self.twist_cos)}
        if self.branch is not None:
            d["branch"] = list(self.branch)
        return d


@dataclass(frozen=True)
class RobotGroup:
    """One of the eight robot groups of Table 6.

    Attributes:
        group: Group number 1..8.
        axes: Relations of joint axes ``(1,2), (2,3), (3,4), (4,tool)``: ``"||"`` or ``"⊥"``.
        size: Number of physically distinct arms; ``None`` means infinitely many (group 8,
            a one-parameter family in ``beta_1``).
        arms: The distinct arms (for group 8: the eight branches at the ``beta_1`` asked for).
    """

    group: int
    axes: tuple[str, str, str, str]
    size: int | None
    arms: tuple[GroupArm, ...] = field(default_factory=tuple)

    @property
    def axes_text(self) -> str:
        """``"(||, ⊥, ||, ||)"``."""
        return "(" + ", ".join(self.axes) + ")"


def _canonical(beta_deg: Sequence[float]) -> tuple[float, float, float, float]:
    """Representative of ``{beta, mirror(beta)}`` with ``beta_1`` in ``[0, 180)``."""
    b = [round_deg(x) for x in beta_deg]
    if b[0] >= 180.0 - _TOL_DEG:
        b = [round_deg(x + 180.0) for x in b]
    return (b[0], b[1], b[2], b[3])


def _solve_group(axes: Sequence[str], beta1_deg: float | None) -> list[GroupArm]:
    """Every beta in [0, 360)^4 with the given axis relations, mirror images identified."""
    fixed_choices: list[list[dict[int, float]]] = []
    for i, rel in enumerate(axes, start=1):
        if rel == "||":
            opts = []
            for alpha in (0, 180):
                for b_i, b_n in parallel_beta_pairs(i, alpha):
                    opts.append({i: b_i, i + 1: b_n})
            fixed_choices.append(opts)
    partials: list[dict[int, float]] = []
    for combo in itertools.product(*fixed_choices):
        merged: dict[int, float] = {}
        ok = True
        for d in combo:
            for j, v in d.items():
                if j in merged and abs(wrap_angle(merged[j] - v, period=360.0)) > _TOL_DEG:
                    ok = False
                merged.setdefault(j, v)
        if ok:
            partials.append(merged)
    if not fixed_choices:
        if beta1_deg is None:
            return []
        partials = [{1: float(beta1_deg) % 360.0}]

    def propagate(assign: dict[int, float], branch: tuple[int, ...]) -> list[tuple[dict, tuple]]:
        for i, rel in enumerate(axes, start=1):
            if rel != "⊥":
                continue
            have_i, have_n = i in assign, (i + 1) in assign
            if have_i and have_n:
                c = twist_cosines(np.deg2rad(_full(assign)))[i - 1]
                if abs(c) > 1e-9:
                    return []
            elif have_i:
                sols = perpendicular_beta(i, np.deg2rad(assign[i]))
                out = []
                for k, s in enumerate(sols):
                    out += propagate({**assign, i + 1: float(np.rad2deg(s))}, (*branch, k))
                return out
            elif have_n:
                sols = perpendicular_beta_previous(i, np.deg2rad(assign[i + 1]))
                out = []
                for k, s in enumerate(sols):
                    out += propagate({**assign, i: float(np.rad2deg(s))}, (*branch, k))
                return out
        return [(assign, branch)]

    arms: dict[tuple[float, ...], GroupArm] = {}
    for p in partials:
        for assign, branch in propagate(p, ()):
            if len(assign) != 4:
                continue
            full = _full(assign)
            canon = _canonical(full)
            if canon in arms:
                continue
            cosines = twist_cosines(np.deg2rad(canon))
            tc = tuple(float(np.round(c, 12)) + 0.0 for c in cosines)
            arms[canon] = GroupArm(
                canon,
                (tc[0], tc[1], tc[2]),
                tuple(branch) if not fixed_choices else None,  # type: ignore[arg-type]
            )
    return sorted(arms.values(), key=lambda a: a.beta_deg)


def _full(assign: dict[int, float]) -> list[float]:
    return [assign.get(j, 0.0) for j in (1, 2, 3, 4)]


def group8_arms(beta1: float) -> list[GroupArm]:
    """The eight group-8 arms (all three twists ``+-90`` degrees) for a given ``beta_1``.

    ``beta_2, beta_3, beta_4`` follow from eqs 84-86 with ``k = 0, 1`` each. ``beta_1`` and
    ``beta_1 + pi`` give mirror images, so ``beta_1`` in ``[0, pi)`` spans the family.

    Args:
        beta1: ``beta_1`` [rad].

    Returns:
        Eight arms, with their branch ``(k_2, k_3, k_4)``.

    Raises:
        InvalidArgumentError: If ``beta1`` is not a finite number.
    """
    b1 = finite_float(beta1, "beta1 [rad]")
    out = []
    for k2, k3, k4 in itertools.product((0, 1), repeat=3):
        b2 = perpendicular_beta(1, b1)[k2]
        b3 = perpendicular_beta(2, b2)[k3]
        b4 = perpendicular_beta(3, b3)[k4]
        deg = np.rad2deg([b1, b2, b3, b4])
        beta_deg = tuple(round_deg(x) for x in deg)
        tc = np.round(twist_cosines(np.deg2rad(beta_deg)), 12) + 0.0
        out.append(
            GroupArm(
                (beta_deg[0], beta_deg[1], beta_deg[2], beta_deg[3]),
                (float(tc[0]), float(tc[1]), float(tc[2])),
                (k2, k3, k4),
            )
        )
    return out


def robot_groups(beta1_group8_deg: float = TABLE8_BETA_DEG[0]) -> list[RobotGroup]:
    """The eight robot groups of Table 6 with their physically distinct arms.

    Every assignment of ``alpha_1..alpha_3`` to ``{+-90, 0, 180}`` degrees falls in the group
    of its parallel/perpendicular pattern. Parallel links fix their two ``beta`` to the pairs
    of :func:`parallel_beta_pairs`; perpendicular links relate consecutive ``beta`` by
    :func:`perpendicular_beta` (two solutions each); the solutions are enumerated exactly and
    mirror images (:func:`mirror_beta`) identified. Groups 1-3 have two consecutive parallel
    links, whose ``beta`` requirements conflict: no arm. Groups 4-7 have eight arms each;
    group 8 is a one-parameter family in ``beta_1`` (eight branches per ``beta_1``).

    Args:
        beta1_group8_deg: The ``beta_1`` [deg] at which group 8's eight branches are listed.

    Returns:
        Eight groups in order.

    Raises:
        InvalidArgumentError: If ``beta1_group8_deg`` is not a finite number.
    """
    beta1_group8_deg = finite_float(beta1_group8_deg, "beta1_group8_deg")
    groups = []
    for g, rel in GROUP_AXES.items():
        axes = (*rel, "||")
        if g == 8:
            arms = group8_arms(math.radians(float(beta1_group8_deg)))
            groups.append(RobotGroup(g, axes, None, tuple(arms)))
        else:
            arms = _solve_group(rel, None)
            groups.append(RobotGroup(g, axes, len(arms), tuple(arms)))
    return groups


def twist_combinations(beta1_grid_deg: ArrayLike | None = None) -> list[dict[str, Any]]:
    """Every combination of ``alpha_1..alpha_3`` in ``{90, -90, 0, 180}`` degrees: feasible or not.

    Feasibility is a property of the parallel/perpendicular pattern (the group of Table 6):
    the sign of a ``+-90`` twist is a convention -- for intersecting axes (``a_i = 0``) it is
    the free choice of the direction of ``x_i``, for skew axes it flips with the mirror image.
    ``n_arms_signed`` counts the group's arms whose twists have exactly these signs in the DH
    solver's ``"away"`` convention (as in Table 8) for the mirror representative listed by
    :func:`robot_groups`; group 8's arms are sampled over ``beta1_grid_deg``.

    Args:
        beta1_grid_deg: ``beta_1`` values [deg] for group 8 (default every 5 degrees in
            ``[0, 180)``).

    Returns:
        64 dicts ``{"alpha_deg": [a1, a2, a3, 0], "group": g, "feasible": bool,
        "n_arms_group": int | "inf", "n_arms_signed": int | "inf"}``.
    """
    grid = np.arange(0.0, 180.0, 5.0) if beta1_grid_deg is None else np.asarray(beta1_grid_deg)
    counts: dict[tuple[int, ...], int] = {}
    inf: set[tuple[int, ...]] = set()

    def signs(beta_deg: Sequence[float]) -> tuple[int, ...]:
        al = np.rad2deg(positioning_design(np.deg2rad(beta_deg)).dh.alpha[:3])
        r = [round(float(x)) % 360 for x in al]
        r = [x - 360 if x > 180 else x for x in r]
        return tuple(r)

    groups = robot_groups()
    for g in groups:
        if g.size:
            for arm in g.arms:
                key = signs(arm.beta_deg)
                counts[key] = counts.get(key, 0) + 1
    for b1 in grid:
        for arm in group8_arms(math.radians(float(b1))):
            inf.add(signs(arm.beta_deg))
    out = []
    rel = {0: "||", 180: "||", 90: "⊥", -90: "⊥"}
    pattern_to_group = {v: k for k, v in GROUP_AXES.items()}
    for combo in itertools.product((90, -90, 0, 180), repeat=3):
        grp = pattern_to_group[(rel[combo[0]], rel[combo[1]], rel[combo[2]])]
        size = groups[grp - 1].size
        signed: int | str = "inf" if combo in inf else counts.get(combo, 0)
        out.append(
            {
                "alpha_deg": [*combo, 0],
                "group": grp,
                "feasible": size is None or size > 0,
                "n_arms_group": "inf" if size is None else size,
                "n_arms_signed": signed,
            }
        )
    return out
