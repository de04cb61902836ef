"""Every distinct planar arm of a planar Jacobian by signed column permutations (Ch. 2.3, 4.3, 5.3).

**What counts as the same arm.** A signed column permutation ``S`` turns ``J`` into ``J S``
(similar Jacobians, same local fault tolerance). Two levels are distinguished:

1. ``J S`` and ``Q J S`` (``Q`` orthogonal) describe the same arm in the same configuration seen
   from a rotated base (``theta_1`` changes, eq 9) or in a mirror (all angles negated, eq 10).
   They have the same Gram matrix ``S^T G S``; in particular ``S`` and ``-S`` always do (a base
   rotation by 180 degrees, the "robot below the x-axis" of Section 4.3). One Gram matrix is one
   :class:`PlanarConfiguration`.
2. A planar arm *as hardware* is its list of link lengths (eqs 16-17, read off the Gram matrix);
   the joint angles are a configuration. Two Gram matrices with the same link lengths are the
   same arm in two different optimal design configurations. One link-length list is one
   :class:`PlanarDesign` -- the reference's count: 4 arms for eq (32) (Table 2), 14 for eq (41)
   (Table 3, "14 different link length combinations"; eq (41) has 24 Gram classes).

Link lengths and Gram matrices are compared after scaling by the largest column norm of ``J``,
rounded to 8 decimals.

**Numbering.** For a Jacobian equivalent to eq (32) (equal Gram matrix) the designs are numbered
in Table 2's column order ``J123, J1(-2)3, J1(-2)(-3), J12(-3)`` and each design's angles are those
of that printed permutation. For a Jacobian equivalent to eq (41) they are numbered as the rows
of Table 3, by an explicit mapping of Table 3's symbolic rows (``L_a..L_d`` of Section 5.3) to
the enumerated link-length lists (:data:`NUMBERING_TABLE_3`); the reference gives no rule. Otherwise
designs are ordered by reach, then by link lengths (lexicographic). Every design's
representative permutation, unless fixed by Table 2, is the first one in the order of
:func:`~fault_tolerant_design.core.signed_permutations.signed_permutations` that yields it; its angles are
computed from ``J S``, never taken from a table.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import gram, named_jacobian, unit_scale
from fault_tolerant_design.core.signed_permutations import signed_permutations
from fault_tolerant_design.design.planar import as_planar_jacobian, planar_arm_arrays
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import finite_float

__all__ = [
    "MAX_PLANAR_JOINTS",
    "NUMBERING_TABLE_2",
    "NUMBERING_TABLE_3",
    "PlanarConfiguration",
    "PlanarDesign",
    "planar_designs",
    "reference_planar_designs",
]


#: Largest ``n`` for :func:`planar_designs` (``7! 2^7 = 645120`` signed permutations).
MAX_PLANAR_JOINTS = 7

#: Table 2's column order for eq (32): the printed signed permutations, designs 1..4.
NUMBERING_TABLE_2: tuple[tuple[int, ...], ...] = ((1, 2, 3), (1, -2, 3), (1, -2, -3), (1, 2, -3))

#: Table 3's rows for eq (41), designs 1..14, in the link lengths of Section 5.3:
#: ``a = sqrt(1 - 1/sqrt 2)``, ``b = 1/sqrt 2``, ``c = 1``, ``d = sqrt(1 + 1/sqrt 2)``.
#: Data, not a rule: the designs are sorted by reach, but the reference orders designs of equal
#: reach (rows 3-5, 7-8, 9-11) by no rule we can derive, so the printed order is kept here to
#: number the designs as the reference does. Provenance: Table 3 of the reference (the published
#: copy that the report compares against is ``report.published.TABLE_3_ROWS``).
NUMBERING_TABLE_3: tuple[str, ...] = (
    "aaab",
    "acab",
    "daab",
    "aadb",
    "adab",
    "cacb",
    "acdb",
    "dcab",
    "addb",
    "ddab",
    "dadb",
    "cdcb",
    "dcdb",
    "dddb",
)
_SECTION_5_3_LENGTHS = {
    "a": math.sqrt(1 - 1 / math.sqrt(2)),
    "b": 1 / math.sqrt(2),
    "c": 1.0,
    "d": math.sqrt(1 + 1 / math.sqrt(2)),
}
_KEY_DECIMALS = 8


@dataclass(frozen=True)
class PlanarConfiguration:
    """One design configuration of a planar arm: one Gram matrix ``S^T G S``.

    Attributes:
        theta: Design joint angles of ``representative``, shape ``(n,)`` [rad].
        representative: The signed permutation (signed 1-based columns) ``theta`` comes from.
        permutations: Every signed permutation with this Gram matrix (always in ``+-S`` pairs),
            in :func:`~fault_tolerant_design.core.signed_permutations.signed_permutations` order.
        gram: The Gram matrix ``(J S)^T (J S)``, shape ``(n, n)`` [m^2].
    """

    theta: NDArray[np.float64]
    representative: tuple[int, ...]
    permutations: tuple[tuple[int, ...], ...]
    gram: NDArray[np.float64]


@dataclass(frozen=True)
class PlanarDesign:
    """One physically distinct planar arm obtained from ``J`` by signed column permutations.

    Attributes:
        number: Stable number, 1-based (Table 2 / Table 3 order where they apply).
        link_lengths: ``a_i``, shape ``(n,)`` [m].
        theta: Design joint angles of ``representative``, shape ``(n,)`` [rad] in ``(-pi, pi]``.
        reach: Sum of the link lengths [m].
        representative: The signed permutation ``theta`` comes from.
        permutations: Every signed permutation yielding this arm (all its configurations),
            in :func:`~fault_tolerant_design.core.signed_permutations.signed_permutations` order.
        configurations: The arm's distinct design configurations (Gram classes); the first
            contains ``representative``.
        label: ``"J1(-2)3"`` style name of ``representative`` (the reference's notation).
    """

    number: int
    link_lengths: NDArray[np.float64]
    theta: NDArray[np.float64]
    reach: float
    representative: tuple[int, ...]
    permutations: tuple[tuple[int, ...], ...]
    configurations: tuple[PlanarConfiguration, ...]
    label: str

    @property
    def theta_deg(self) -> NDArray[np.float64]:
        """``theta`` in degrees, shape ``(n,)``."""
        return np.degrees(self.theta)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary: number, link_lengths, theta_deg, reach, permutations, ..."""
        return {
            "number": self.number,
            "label": self.label,
            "link_lengths": self.link_lengths.tolist(),
            "theta_deg": self.theta_deg.tolist(),
            "reach": self.reach,
            "representative": list(self.representative),
            "permutations": [list(p) for p in self.permutations],
            "configurations": [
                {
                    "theta_deg": np.degrees(c.theta).tolist(),
                    "representative": list(c.representative),
                    "permutations": [list(p) for p in c.permutations],
                }
                for c in self.configurations
            ],
        }


def _label(perm: Sequence[int]) -> str:
    return "J" + "".join(str(p) if p > 0 else f"({p})" for p in perm)


def _groups(x: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Group equal rows of ``x`` (rounded): (group id per row, first row index per group)."""
    key = np.round(x, _KEY_DECIMALS) + 0.0
    _u, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return inv.reshape(-1), first


def _reference_table(A: NDArray[np.float64], atol: float) -> str | None:
    """``"eq32"`` / ``"eq41"`` if ``A`` is equivalent to that Jacobian (equal Gram matrices)."""
    G = gram(A)
    for name in ("eq32", "eq41"):
        ref = named_jacobian(name)
        if ref.shape == A.shape and np.allclose(G, gram(ref), atol=atol, rtol=0.0):
            return name
    return None


@dataclass(frozen=True)
class _Enumeration:
    """Every ``J S`` of a planar Jacobian: arms and Gram classes, in enumeration order.

    Attributes:
        perms: The signed permutations (1-based), ``N`` of them.
        link_lengths: ``(N, n)`` [m]; theta: ``(N, n)`` design angles [rad]; gram: ``(N, n, n)``.
        arm_of, arm_first: Arm id of each permutation; first permutation of each arm.
        conf_of, conf_first: Gram-class id of each permutation; first permutation of each class.
        scale: Largest column norm of ``J`` (keys are compared after dividing by it).
    """

    perms: list[tuple[int, ...]]
    link_lengths: NDArray[np.float64]
    theta: NDArray[np.float64]
    gram: NDArray[np.float64]
    arm_of: NDArray[np.intp]
    arm_first: NDArray[np.intp]
    conf_of: NDArray[np.intp]
    conf_first: NDArray[np.intp]
    scale: float


def _enumerate(A: NDArray[np.float64]) -> _Enumeration:
    """Apply all ``n! 2^n`` signed permutations at once and group the results."""
    perms = list(signed_permutations(A.shape[1]))
    P = np.array(perms, dtype=np.intp)  # (N, n), signed 1-based
    Js = np.moveaxis(A[:, np.abs(P) - 1] * np.sign(P), 1, 0)  # (N, 2, n): J S for every S
    a_all, theta_all = planar_arm_arrays(Js)
    G_all = np.swapaxes(Js, -1, -2) @ Js
    norms = np.linalg.norm(A, axis=0)
    scale = float(norms.max()) if norms.max() > 0 else 1.0
    arm_of, arm_first = _groups(a_all / scale)
    conf_of, conf_first = _groups(G_all.reshape(len(perms), -1) / scale**2)
    return _Enumeration(
        perms=perms,
        link_lengths=a_all,
        theta=theta_all,
        gram=G_all,
        arm_of=arm_of,
        arm_first=arm_first,
        conf_of=conf_of,
        conf_first=conf_first,
        scale=scale,
    )


def _numbering(
    e: _Enumeration, A: NDArray[np.float64], atol: float
) -> tuple[list[int], NDArray[np.intp]]:
    """Arm ids in design-number order, and the representative permutation of each arm."""
    table = _reference_table(A, atol)
    rep_of_arm = e.arm_first.copy()  # first permutation (in enumeration order) of each arm
    if table == "eq32":
        reps = [e.perms.index(p) for p in NUMBERING_TABLE_2]
        order = [int(e.arm_of[i]) for i in reps]
        rep_of_arm[order] = reps
    elif table == "eq41":
        rows = np.array([[_SECTION_5_3_LENGTHS[c] for c in row] for row in NUMBERING_TABLE_3])
        row_of, _ = _groups(np.concatenate([rows, e.link_lengths[e.arm_first]]) / e.scale)
        lookup = {int(g): i for i, g in enumerate(row_of[len(rows) :])}
        order = [lookup[int(g)] for g in row_of[: len(rows)]]
    else:
        reach = e.link_lengths[e.arm_first].sum(-1)
        keys = np.round(e.link_lengths[e.arm_first] / e.scale, _KEY_DECIMALS)
        order = sorted(range(len(e.arm_first)), key=lambda g: (round(reach[g], 7), *keys[g]))
    if sorted(order) != list(range(len(e.arm_first))):
        raise InvalidArgumentError(  # pragma: no cover - guarded by the tests on eq32/eq41
            "internal error: the reference numbering does not cover the enumerated arms", order
        )
    return order, rep_of_arm


def _design(
    e: _Enumeration, number: int, rep: int, members: NDArray[np.intp], unit: float = 1.0
) -> PlanarDesign:
    """One design: its representative permutation and its Gram classes (configurations);
    lengths multiplied by ``unit`` (the exact scaling of :func:`planar_designs`)."""
    cm = e.conf_of[members]
    rep_conf = int(e.conf_of[rep])
    conf_ids = sorted({int(c) for c in cm}, key=lambda c: (c != rep_conf, int(e.conf_first[c])))
    confs = []
    for c in conf_ids:
        ix = members[cm == c]
        r = rep if c == rep_conf else int(ix[0])
        confs.append(
            PlanarConfiguration(
                theta=e.theta[r].copy(),
                representative=e.perms[r],
                permutations=tuple(e.perms[j] for j in ix),
                gram=_scaled(_scaled(e.gram[r], unit), unit),
            )
        )
    return PlanarDesign(
        number=number,
        link_lengths=_scaled(e.link_lengths[rep], unit),
        theta=e.theta[rep].copy(),
        reach=float(np.sum(e.link_lengths[rep])) * unit,
        representative=e.perms[rep],
        permutations=tuple(e.perms[j] for j in members),
        configurations=tuple(confs),
        label=_label(e.perms[rep]),
    )


def planar_designs(
    J: ArrayLike,
    *,
    atol: float = 1e-9,
    progress: Callable[[int], None] | None = None,
) -> tuple[PlanarDesign, ...]:
    """Every physically distinct planar arm obtainable from ``J`` by signed column permutations.

    All ``n! 2^n`` signed permutations ``S`` are applied; each ``J S`` gives an arm (eqs 12-15).
    Arms with equal link lengths are the same arm (see the module docstring for the rules, the
    numbering and the representative permutation).

    Args:
        J: Planar positional Jacobian, shape ``(2, n)`` with ``2 <= n <= 7``.
        atol: Absolute tolerance for recognising ``J`` as equivalent to eq (32) or eq (41)
            (Gram matrices equal), which selects the Table 2 / Table 3 numbering.
        progress: Called with the number of signed permutations assigned as each design is
            built (they sum to ``n! 2^n``); the library never prints.

    Returns:
        The designs, numbered 1.. in the stable order.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array.
        NotPlanarError: If ``J`` does not have 2 rows and at least 2 columns.
        InvalidArgumentError: If ``J`` has more than :data:`MAX_PLANAR_JOINTS` columns.
    """
    # Exact power-of-two scaling: entries near 1e308 / 1e-308 neither overflow nor underflow;
    # lengths are scaled back at the end (Gram matrices by unit**2).
    atol = finite_float(atol, "atol", minimum=0.0)
    A, unit = unit_scale(as_planar_jacobian(J))
    n = A.shape[1]
    if n > MAX_PLANAR_JOINTS:
        raise InvalidArgumentError(
            f"planar design enumeration supports at most {MAX_PLANAR_JOINTS} joints "
            f"({MAX_PLANAR_JOINTS}! 2^{MAX_PLANAR_JOINTS} signed permutations); got {n}",
            n,
        )
    e = _enumerate(A)
    order, rep_of_arm = _numbering(e, A, atol)
    by_arm = np.argsort(e.arm_of, kind="stable")  # members of each arm, in enumeration order
    arm_members = np.split(by_arm, np.flatnonzero(np.diff(e.arm_of[by_arm])) + 1)
    designs = []
    for number, g in enumerate(order, start=1):
        designs.append(_design(e, number, int(rep_of_arm[g]), arm_members[g], unit))
        if progress is not None:
            progress(len(arm_members[g]))
    return tuple(designs)


def _scaled(x: NDArray[np.float64], factor: float) -> NDArray[np.float64]:
    with np.errstate(over="ignore"):  # a Gram matrix of lengths near 1e308 is out of range
        return np.asarray(x * factor, dtype=np.float64)


def reference_planar_designs() -> dict[str, PlanarDesign]:
    """The reference's planar arms under catalog names: ``planar3r_1..4`` (Table 2, from eq 32)
    and ``planar4r_1..14`` (Table 3, from eq 41).

    Each value gives ``link_lengths`` [m] and the design joint angles ``theta`` [rad]: a planar
    DH chain with ``alpha = d = 0``, ``a = link_lengths`` and joint angles ``theta`` realises the
    Jacobian ``J S`` of the design's representative permutation at that configuration.

    Returns:
        Name -> design, in catalog order.
    """
    out: dict[str, PlanarDesign] = {}
    for prefix, name in (("planar3r", "eq32"), ("planar4r", "eq41")):
        for d in planar_designs(named_jacobian(name)):
            out[f"{prefix}_{d.number}"] = d
    return out
