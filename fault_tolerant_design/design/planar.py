"""Planar nR arms from a planar Jacobian or Gram matrix, and their enumeration (Ch. 2.3, 4.3, 5.3).

A planar nR arm with link lengths ``a_i`` and joint angles ``theta_i`` has the positional
Jacobian (eq 8, any ``n``)

    j_i = sum_{k >= i} a_k (-sin phi_k, cos phi_k),   phi_k = theta_1 + ... + theta_k,

so the differences ``j*_i = j_i - j_{i+1}`` (``j*_n = j_n``, eq 12) are the link vectors turned by
90 degrees: ``a_i = ||j*_i||`` (eq 13) and the absolute link angle is
``phi_i = arctan2(-j*_{1i}, j*_{2i})``. The design joint angles are the *relative* angles
``theta_i = phi_i - phi_{i-1}`` (``phi_0 = 0``), wrapped to ``(-180, 180]`` degrees. This is the
convention that reproduces Table 2; eq (15) as printed, ``arctan2(j*_{1i}, j*_{2i})``, gives
``-phi_i``, the absolute link angles of the mirror image (docs/errata.md).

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

from fault_tolerant_design.core.jacobians import as_jacobian, gram, named_jacobian, unit_scale
from fault_tolerant_design.core.signed_permutations import signed_permutations
from fault_tolerant_design.errors import InvalidArgumentError, NotPlanarError
from fault_tolerant_design.validation import finite_array, finite_float

__all__ = [
    "MAX_PLANAR_JOINTS",
    "NUMBERING_TABLE_2",
    "NUMBERING_TABLE_3",
    "PlanarArm",
    "PlanarConfiguration",
    "PlanarDesign",
    "link_lengths_from_gram",
    "planar_arm",
    "planar_arm_from_gram",
    "planar_designs",
    "planar_jacobian",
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
class PlanarArm:
    """A planar nR arm in one configuration.

    Attributes:
        link_lengths: ``a_i``, shape ``(n,)`` [m] (eq 13).
        theta: Joint angles ``theta_i`` (relative, ``theta_1`` from the base x-axis), shape
            ``(n,)`` [rad], each in ``(-pi, pi]``.
    """

    link_lengths: NDArray[np.float64]
    theta: NDArray[np.float64]

    @property
    def theta_deg(self) -> NDArray[np.float64]:
        """``theta`` in degrees, shape ``(n,)``."""
        return np.degrees(self.theta)

    @property
    def reach(self) -> float:
        """Maximum reach, the sum of the link lengths [m]."""
        return float(np.sum(self.link_lengths))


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


def _planar(J: ArrayLike, *, batched: bool = False) -> NDArray[np.float64]:
    A = as_jacobian(J, batched=batched)
    if A.shape[-2] != 2:
        raise NotPlanarError(
            f"a planar positional Jacobian has 2 rows (x, y); got shape {A.shape}", A.shape
        )
    if A.shape[-1] < 2:
        raise NotPlanarError(
            f"a planar arm Jacobian needs at least 2 columns; got shape {A.shape}", A.shape
        )
    return A


def _wrap(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap angles to ``(-pi, pi]``."""
    y = np.arctan2(np.sin(x), np.cos(x))
    return np.where(y <= -math.pi + 1e-15, math.pi, y)


def _arm_arrays(A: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Link lengths and relative joint angles of planar Jacobians ``(..., 2, n)``."""
    star = A.copy()
    star[..., :, :-1] -= A[..., :, 1:]  # j*_i = j_i - j_{i+1}, j*_n = j_n (eq 12)
    a = np.hypot(star[..., 0, :], star[..., 1, :])  # eq 13
    phi = np.arctan2(-star[..., 0, :], star[..., 1, :])  # absolute link angles (eq 15 corrected)
    scale = np.max(np.abs(A), axis=(-2, -1), keepdims=True)[..., 0]
    zero = a <= 1e-14 * np.maximum(scale, 1e-300)
    if np.any(zero):  # a zero-length link keeps the direction of the previous link
        phi = phi.copy()
        phi[..., 0] = np.where(zero[..., 0], 0.0, phi[..., 0])
        for i in range(1, phi.shape[-1]):
            phi[..., i] = np.where(zero[..., i], phi[..., i - 1], phi[..., i])
    rel = phi.copy()
    rel[..., 1:] -= phi[..., :-1]
    return a, _wrap(rel)


def planar_arm(J: ArrayLike) -> PlanarArm:
    """Link lengths and joint angles of the planar nR arm whose Jacobian is ``J`` (eqs 12-15).

    The angle convention is the one that reproduces Table 2 (see the module docstring); a link of
    zero length gets the angle that keeps its direction along the previous link.

    Args:
        J: Planar positional Jacobian, shape ``(2, n)``, rows ``(x, y)`` [m/rad].

    Returns:
        The arm: ``link_lengths`` [m] and ``theta`` [rad].

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 2-D array.
        NotPlanarError: If ``J`` does not have 2 rows and at least 2 columns.
    """
    A = _planar(J)
    a, theta = _arm_arrays(A)
    return PlanarArm(link_lengths=a, theta=theta)


def planar_jacobian(link_lengths: ArrayLike, theta: ArrayLike) -> NDArray[np.float64]:
    """Positional Jacobian of a planar nR arm (eq 8 for any ``n``), batched over ``theta``.

    Args:
        link_lengths: ``a_i``, shape ``(n,)`` [m].
        theta: Joint angles, shape ``(..., n)`` [rad].

    Returns:
        Shape ``(..., 2, n)`` [m/rad], rows ``(x, y)`` in the base frame.

    Raises:
        InvalidArgumentError: If the shapes do not match or entries are not finite.
    """
    a = finite_array(link_lengths, "link_lengths")
    q = finite_array(theta, "theta")
    if a.ndim != 1 or q.ndim < 1 or q.shape[-1] != a.shape[0]:
        raise InvalidArgumentError(
            f"link_lengths must have shape (n,) and theta (..., n); got {a.shape} and {q.shape}",
            (a.shape, q.shape),
        )
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(q))):
        raise InvalidArgumentError("link_lengths and theta must be finite", (a, q))
    phi = np.cumsum(q, axis=-1)
    vx = -a * np.sin(phi)
    vy = a * np.cos(phi)
    # j_i = sum_{k >= i} of the turned link vectors: reverse cumulative sum
    jx = np.flip(np.cumsum(np.flip(vx, -1), -1), -1)
    jy = np.flip(np.cumsum(np.flip(vy, -1), -1), -1)
    return np.stack([jx, jy], axis=-2)


def link_lengths_from_gram(G: ArrayLike) -> NDArray[np.float64]:
    """Link lengths of the planar nR arms with Gram matrix ``G`` (eqs 16-17).

    ``a_i^2 = g_ii + g_{i+1,i+1} - 2 g_{i,i+1}`` for ``i < n`` and ``a_n^2 = g_nn``.

    Args:
        G: Symmetric positive semi-definite Gram matrix, shape ``(..., n, n)`` [m^2].

    Returns:
        Shape ``(..., n)`` [m].

    Raises:
        InvalidArgumentError: If ``G`` is not a finite square (stack of) matrix.
    """
    g = finite_array(G, "Gram matrix G")
    if g.ndim < 2 or g.shape[-1] != g.shape[-2] or not np.all(np.isfinite(g)):
        raise InvalidArgumentError(
            f"Gram matrix must be a finite (..., n, n) array; got shape {g.shape}", g.shape
        )
    diag = np.diagonal(g, axis1=-2, axis2=-1)
    sup = np.diagonal(g, offset=1, axis1=-2, axis2=-1)
    sq = np.concatenate([diag[..., :-1] + diag[..., 1:] - 2.0 * sup, diag[..., -1:]], axis=-1)
    return np.sqrt(np.clip(sq, 0.0, None))


def planar_arm_from_gram(G: ArrayLike, *, atol: float = 1e-9) -> PlanarArm:
    """The planar arm with Gram matrix ``G``, in a normalised base frame.

    ``G`` fixes the arm up to a base rotation and a mirror image (Ch. 2.3). This returns the
    member with ``theta_1 = 0`` (first link along the base x-axis) and the first non-zero
    relative angle in ``(0, pi]``. Link lengths are those of eqs (16)-(17).

    Args:
        G: Gram matrix ``J^T J`` of a planar Jacobian, shape ``(n, n)`` [m^2].
        atol: Absolute tolerance on ``G``'s symmetry and on its eigenvalues beyond the second.

    Returns:
        The arm.

    Raises:
        InvalidArgumentError: If ``G`` is not a finite symmetric square matrix.
        NotPlanarError: If ``G`` has rank above 2 or a negative eigenvalue (beyond ``atol``).
    """
    g = finite_array(G, "Gram matrix G")
    if g.ndim != 2 or g.shape[0] != g.shape[1] or g.shape[0] < 2 or not np.all(np.isfinite(g)):
        raise InvalidArgumentError(
            f"Gram matrix must be a finite (n, n) array with n >= 2; got shape {g.shape}", g.shape
        )
    if not np.allclose(g, g.T, atol=atol, rtol=0.0):
        raise InvalidArgumentError("Gram matrix must be symmetric", g)
    lam, V = np.linalg.eigh(g)
    if lam[0] < -atol or (g.shape[0] > 2 and lam[-3] > atol):
        raise NotPlanarError(
            "Gram matrix is not that of a planar Jacobian (needs rank <= 2, positive "
            f"semi-definite); eigenvalues {np.round(lam, 12).tolist()}",
            g,
        )
    J = np.sqrt(np.clip(lam[-2:], 0.0, None))[:, None] * V[:, -2:].T
    arm = planar_arm(J)
    theta = arm.theta.copy()
    theta[0] = 0.0
    nz = np.flatnonzero(np.abs(theta[1:]) > 1e-12)
    if nz.size and theta[1 + nz[0]] < 0:
        theta = -theta
        theta[theta <= -math.pi + 1e-15] = math.pi
    return PlanarArm(link_lengths=link_lengths_from_gram(g), theta=theta)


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
    a_all, theta_all = _arm_arrays(Js)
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
    A, unit = unit_scale(_planar(J))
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
