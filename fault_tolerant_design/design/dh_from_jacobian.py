"""DH parameters of an arm with a prescribed Jacobian (Chapter 3 of the reference).

Given a 6 x n revolute (or mixed revolute/prismatic, see below) Jacobian with columns ``j_i = [v_i; w_i]`` at the hand (tool) point, the
joint axis ``z_{i-1}`` is the line with direction ``w_i`` through the point
``p'_{i-1} = w_i x v_i`` (eq 21, relative to the hand point), and the hand frame is DH frame
``n`` (footnote 3: an extra column ``[0 0 0 0 0 1]`` in hand coordinates, so ``alpha_n = 0`` and
``a_n = ||v_n||``). Common normals give ``x_i`` (eqs 19-22), then ``alpha_i`` (eq 27), ``a_i``
(eq 28), ``theta_i`` (eq 29) and ``d_i`` (eqs 30-31); ``theta_1 = d_1 = 0`` (the base frame is
free).

All geometry is computed directly in the coordinates of the input; since every step is a
rotation-covariant construction, the result is the same whether the input is given in the base or
the hand frame (eqs 23-26 only rotate the input), and the Jacobian of the resulting DH arm at its
design configuration (``q = 0``) is ``blockdiag(R, R) @ J`` for the proper rotation ``R`` reported
in :attr:`DHSolution.rotation`.

Sign conventions for ``x_i`` (eq 19):

* ``"away"`` (Section 3.2.1, the default, used by the reference's Tables 8, 11 and 13):
  ``x_i`` points from ``z_{i-1}`` towards ``z_i`` (eq 20), so ``a_i >= 0`` and ``alpha_i`` takes
  either sign.
* ``"positive"`` (Section 3.2.3): always the ``+`` sign of eq 19, so ``alpha_i`` is in
  ``[0, pi]`` and ``a_i`` takes either sign.

Rules where the reference leaves a choice (deterministic, documented in docs/dh.md):

* Intersecting axes (``|a_i| <= intersect_tol``, eq 20 undefined): ``x_i = +w_i x w_{i+1} /
  ||.||``, so ``alpha_i`` is in ``(0, pi)`` and ``a_i = 0``.
* Parallel axes (``||w_i x w_{i+1}|| <= parallel_tol``): ``x_i`` along the perpendicular from
  ``z_{i-1}`` to ``z_i`` (eq 22), ``alpha_i`` is ``0`` or ``pi``, and ``d_i = 0``.
* Coincident axes (parallel and on one line), including a tool point on the last axis:
  ``x_i = x_{i-1}`` (``theta_i = 0``); for ``i = 1`` the unit vector ``w_1 x e_k`` for the
  coordinate axis ``e_k`` least aligned with ``w_1``.

Prismatic joints (Section 8.2's extension): a column ``[v; 0]`` with ``||v|| = 1`` is a prismatic
joint sliding along ``z_{i-1} = v``; its joint variable is ``d_i`` (the design value in
``dh.d``; ``dh.theta[i]`` is then a fixed angle). Its axis *line* is free (the column does not
depend on it), so it is placed through the point of the previous axis line (the two axes
intersect, ``a = 0`` unless they are parallel, when they coincide), and for joint 1 through the
point ``w x v`` of the first revolute axis (the hand point if every joint is prismatic). The
rules above then apply unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.core.jacobians import as_jacobian
from fault_tolerant_design.core.signed_permutations import (
    apply_signed_permutation,
    parse_signed_permutation,
)
from fault_tolerant_design.design.dh import DHTable, dh_jacobian
from fault_tolerant_design.errors import (
    DHError,
    InvalidArgumentError,
    InvalidJacobianError,
    NotRevoluteError,
)
from fault_tolerant_design.validation import finite_float

__all__ = [
    "CONVENTIONS",
    "DEFAULT_REVOLUTE_TOLERANCE",
    "DHSolution",
    "dh_from_jacobian",
    "nearest_revolute_jacobian",
]

Convention = Literal["away", "positive"]
InputFrame = Literal["base", "hand"]

#: The sign conventions of eq (19) accepted by :func:`dh_from_jacobian`.
CONVENTIONS: dict[str, str] = {
    "away": "x_i points away from z_{i-1} (Section 3.2.1): a_i >= 0; the reference's tables",
    "positive": "always the + sign of eq 19 (Section 3.2.3): alpha_i in [0, pi]",
}

#: Default tolerance on ``| ||w_i|| - 1 |`` and ``|v_i . w_i| / ||w_i||``: the printed
#: 4-decimal Jacobians (98) and (99) violate the revolute conditions by about 1e-4.
DEFAULT_REVOLUTE_TOLERANCE = 1e-3


@dataclass(frozen=True)
class DHSolution:
    """The DH parameters of an arm with a prescribed Jacobian, and how well it matches.

    Attributes:
        dh: The arm; ``dh.theta`` is its design configuration.
        residual: Frobenius norm ``||J_in - J_rev||`` between the (column-reordered) input and
            the nearest exact (revolute/prismatic) Jacobian that was solved [mixed units]; 0 for
            exact input.
        jacobian: ``J_rev``, the exact Jacobian that was solved, shape ``(6, n)``, in the
            input's coordinates and column order (after ``columns``).
        rotation: ``R``, shape ``(3, 3)``, a proper rotation with
            ``dh_jacobian(dh) == blockdiag(R, R) @ jacobian`` (base-frame Jacobian at ``q = 0``).
        reconstruction_error: ``max |dh_jacobian(dh) - blockdiag(R, R) @ jacobian|``, a
            numerical self-check (about 1e-15 times the arm's size).
        columns: The signed permutation applied to the input's columns (1-based).
        convention: ``"away"`` or ``"positive"``.
        frame: The frame the input was declared in (``"base"`` or ``"hand"``); it does not change
            the result.
    """

    dh: DHTable
    residual: float
    jacobian: NDArray[np.float64]
    rotation: NDArray[np.float64]
    reconstruction_error: float
    columns: tuple[int, ...]
    convention: str
    frame: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: the DH table ([deg], [m]), convention, residual and columns."""
        out: dict[str, Any] = dict(self.dh.to_dict())
        out["convention"] = self.convention
        out["residual"] = self.residual
        out["columns"] = list(self.columns)
        out["frame"] = self.frame
        out["reconstruction_error"] = self.reconstruction_error
        return out


def _nearest_revolute_column(
    v: NDArray[np.float64], w: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Nearest ``(v', w')`` with ``||w'|| = 1``, ``v' . w' = 0`` in the Euclidean norm.

    With ``v' = v - (v . w') w'`` the cost is ``(v . w')^2 - 2 w . w' + const`` on the unit sphere,
    a trust-region subproblem: ``(v v^T + mu I) w' = w`` with ``mu > 0`` and ``||w'|| = 1``,
    solved by bisection on ``mu`` (``||w'(mu)||`` decreases monotonically).
    """
    vv = float(v @ v)
    vw = float(v @ w)

    def w_of(mu: float) -> NDArray[np.float64]:
        return (w - (vw / (mu + vv)) * v) / mu

    lo, hi = 0.0, max(float(np.linalg.norm(w)), 1e-300)
    if np.linalg.norm(w_of(1e-300 + 1e-12 * hi)) < 1.0:  # pragma: no cover - w parallel to v
        wn = w / np.linalg.norm(w)
    else:
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if np.linalg.norm(w_of(mid)) > 1.0:
                lo = mid
            else:
                hi = mid
        wn = w_of(hi)
        wn = wn / np.linalg.norm(wn)
    vn = v - (v @ wn) * wn
    return vn, wn


def _project_columns(
    A: NDArray[np.float64], tolerance: float, allow_prismatic: bool
) -> tuple[NDArray[np.float64], float, tuple[str, ...]]:
    """Nearest exact joint columns of ``A``: ``(J_exact, ||A - J_exact||_F, joint types)``."""
    valid = (
        "revolute (||omega|| = 1, v . omega = 0) or prismatic (omega = 0, ||v|| = 1)"
        if allow_prismatic
        else "revolute (||omega|| = 1, v . omega = 0)"
    )
    out = np.empty_like(A)
    types = []
    for i in range(A.shape[1]):
        v, w = A[:3, i], A[3:, i]
        nw = float(np.linalg.norm(w))
        if allow_prismatic and nw <= max(tolerance, 1e-12):
            nv = float(np.linalg.norm(v))
            if abs(nv - 1.0) > tolerance:
                raise NotRevoluteError(
                    f"column {i + 1} has omega = 0 but ||v|| = {nv:.6g}, which differs from 1 by "
                    f"more than the tolerance {tolerance:g}; every column must be {valid}",
                    i + 1,
                )
            out[:3, i] = v / nv
            out[3:, i] = 0.0
            types.append("prismatic")
            continue
        if nw <= 1e-12:
            raise NotRevoluteError(
                f"column {i + 1} has omega = 0 (a prismatic or locked joint); every column of a "
                "revolute Jacobian needs a unit omega",
                i + 1,
            )
        if abs(nw - 1.0) > tolerance:
            raise NotRevoluteError(
                f"column {i + 1} is not revolute: ||omega|| = {nw:.6g} differs from 1 by more than "
                f"the tolerance {tolerance:g}; every column must be {valid}",
                i + 1,
            )
        perp = abs(float(v @ w)) / nw
        if perp > tolerance:
            raise NotRevoluteError(
                f"column {i + 1} is not revolute: v . omega / ||omega|| = {perp:.6g} exceeds the "
                f"tolerance {tolerance:g} (v must be perpendicular to omega); every column must "
                f"be {valid}",
                i + 1,
            )
        vn, wn = _nearest_revolute_column(v, w)
        out[:3, i] = vn
        out[3:, i] = wn
        types.append("revolute")
    return out, float(np.linalg.norm(A - out)), tuple(types)


def nearest_revolute_jacobian(
    J: ArrayLike, *, tolerance: float = DEFAULT_REVOLUTE_TOLERANCE
) -> tuple[NDArray[np.float64], float]:
    """Project a 6 x n Jacobian onto the exact revolute ones, column by column.

    Args:
        J: Jacobian with columns ``[v_i; w_i]``, shape ``(6, n)``.
        tolerance: Largest accepted ``| ||w_i|| - 1 |`` and ``|v_i . w_i| / ||w_i||``.

    Returns:
        ``(J_rev, residual)``: the nearest exact revolute Jacobian (each column the nearest point
        with ``||w|| = 1`` and ``v . w = 0``) and the Frobenius norm ``||J - J_rev||``.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        InvalidArgumentError: If ``tolerance`` is negative or not finite.
        NotRevoluteError: If a column has ``w = 0`` or violates a condition by more than
            ``tolerance`` (the message names the 1-based column and the condition).
    """
    A = _six_rows(J)
    tolerance = finite_float(tolerance, "revolute tolerance", minimum=0.0)
    out, residual, _ = _project_columns(A, tolerance, allow_prismatic=False)
    return out, residual


def _six_rows(J: ArrayLike) -> NDArray[np.float64]:
    A = as_jacobian(J, batched=False)
    if A.shape[0] != 6:
        raise InvalidJacobianError(
            f"a spatial Jacobian has 6 rows [v; w]; got shape {A.shape}", A.shape
        )
    return A


def _exact_types(A: NDArray[np.float64]) -> tuple[str, ...]:
    """Joint types of an exact Jacobian (each column checked to ``1e-12``)."""
    nw = np.linalg.norm(A[3:], axis=0)
    prism = nw <= 1e-12
    bad = np.where(
        prism,
        np.abs(np.linalg.norm(A[:3], axis=0) - 1.0),
        np.maximum(np.abs(nw - 1.0), np.abs(np.sum(A[:3] * A[3:], axis=0))),
    )
    if np.any(bad > 1e-12):
        k = int(np.argmax(bad))
        raise NotRevoluteError(
            f"column {k + 1} is not exactly revolute (||omega|| = 1, v . omega = 0) or prismatic "
            f"(omega = 0, ||v|| = 1) (violation {bad[k]:.3g} > 1e-12); pass exact=False to "
            "project it",
            k + 1,
        )
    return tuple("prismatic" if p else "revolute" for p in prism)


def _unit(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return x / np.linalg.norm(x)


def _any_perpendicular(z: NDArray[np.float64]) -> NDArray[np.float64]:
    e = np.zeros(3)
    e[int(np.argmin(np.abs(z)))] = 1.0
    return _unit(np.cross(z, e))


def _closest_points(
    p0: NDArray[np.float64],
    z0: NDArray[np.float64],
    p1: NDArray[np.float64],
    z1: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Feet of the common normal of two non-parallel lines ``p0 + s z0`` and ``p1 + t z1``."""
    w0 = p0 - p1
    b = float(z0 @ z1)
    dd = float(z0 @ w0)
    e = float(z1 @ w0)
    den = 1.0 - b * b
    s = (b * e - dd) / den
    t = (e - b * dd) / den
    return p0 + s * z0, p1 + t * z1


def _axis_lines(
    J: NDArray[np.float64], types: tuple[str, ...]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Axis lines ``z_0..z_n``: directions ``Z`` and points ``P`` (relative to the hand point).

    Revolute column: direction ``w``, point ``w x v`` (eq 21). Prismatic column: direction ``v``;
    its line is free (the column is translation-invariant), so it is put through the point of
    the previous axis line (it intersects that axis), and for joint 1 through the point of the
    first revolute axis (the hand point if there is none). ``z_n`` is the tool axis.
    """
    n = J.shape[1]
    v, w = J[:3].T, J[3:].T
    prism = np.array([t == "prismatic" for t in types])
    Z = np.where(prism[:, None], v, w)
    P = np.where(prism[:, None], 0.0, np.cross(w, v))
    revolute = np.flatnonzero(~prism)
    for k in range(n):
        if prism[k]:
            P[k] = P[k - 1] if k > 0 else (P[revolute[0]] if revolute.size else 0.0)
    return np.vstack([Z, Z[-1:]]), np.vstack([P, np.zeros((1, 3))])


def _solve_exact(
    J: NDArray[np.float64],
    convention: str,
    parallel_tol: float,
    intersect_tol: float,
    types: tuple[str, ...],
) -> tuple[DHTable, NDArray[np.float64]]:
    n = J.shape[1]
    Z, P = _axis_lines(J, types)
    X = np.zeros((n + 1, 3))
    O = np.zeros((n + 1, 3))
    alpha = np.zeros(n)
    a = np.zeros(n)
    d = np.zeros(n)
    theta = np.zeros(n)
    for i in range(1, n + 1):
        z0, z1 = Z[i - 1], Z[i]
        diff = P[i] - P[i - 1]
        c = np.cross(z0, z1)
        s = float(np.linalg.norm(c))
        tool = i == n
        parallel = tool or s <= parallel_tol
        if not parallel:
            x = c / s
            if convention == "away" and float(x @ diff) < -intersect_tol:
                x = -x
            alpha[i - 1] = float(np.arctan2(x @ c, z0 @ z1))
        else:
            perp = diff - (z0 @ diff) * z0
            if np.linalg.norm(perp) > intersect_tol:
                x = _unit(perp)
            elif i > 1:
                x = X[i - 1]
            else:
                x = _any_perpendicular(z0)
            alpha[i - 1] = 0.0 if (tool or z0 @ z1 > 0) else np.pi
        a[i - 1] = float(x @ diff)
        if abs(a[i - 1]) <= intersect_tol:
            a[i - 1] = 0.0
        X[i] = x
        if i == 1:
            X[0] = x
        else:
            xp = X[i - 1]
            theta[i - 1] = float(np.arctan2(z0 @ np.cross(xp, x), xp @ x))
        # Origins: O[i] on line i; O[0] on line 0 with d_1 = 0.
        if tool:
            O[i] = P[i]
        elif not parallel:
            foot0, foot1 = _closest_points(P[i - 1], z0, P[i], z1)
            O[i] = foot1
            if i == 1:
                O[0] = foot0
        elif i == 1:
            O[1] = P[1]
            O[0] = P[0] + (z0 @ (O[1] - P[0])) * z0
        else:
            O[i] = P[i] + (z1 @ (O[i - 1] - P[i])) * z1
        if i > 1:
            d[i - 1] = float((O[i] - O[i - 1]) @ z0)
    y0 = np.cross(Z[0], X[0])
    R_base_in_input = np.column_stack([X[0], y0, Z[0]])
    dh = DHTable(alpha=alpha, a=a, d=d, theta=theta, joint_types=types)
    return dh, R_base_in_input.T


def dh_from_jacobian(
    J: ArrayLike,
    *,
    frame: InputFrame = "base",
    convention: Convention = "away",
    columns: Sequence[int] | str | None = None,
    tolerance: float = DEFAULT_REVOLUTE_TOLERANCE,
    parallel_tol: float = 1e-9,
    intersect_tol: float = 1e-9,
    exact: bool = False,
) -> DHSolution:
    """DH parameters of an arm whose Jacobian at its design configuration is ``J`` up to a rotation.

    Args:
        J: Manipulator Jacobian at the tool point, columns ``[v_i; w_i]``, shape ``(6, n)``;
            each column revolute (``||w_i|| = 1``, ``v_i . w_i = 0``) or prismatic
            (``w_i = 0``, ``||v_i|| = 1``).
        frame: Frame of the input, ``"base"`` or ``"hand"`` (eqs 23-26); recorded only, since the
            arm is determined up to a rotation of the base frame either way.
        convention: ``"away"`` (Section 3.2.1, default) or ``"positive"`` (Section 3.2.3); see
            :data:`CONVENTIONS`.
        columns: Optional signed permutation of ``1..n`` applied to the columns first, e.g.
            ``"1,2,-5,7,4,3,6"`` (column ``k`` of the solved Jacobian is ``sign * j_|c_k|``).
        tolerance: Largest accepted violation of ``||w_i|| = 1`` and ``v_i . w_i = 0`` (a
            column with ``||w_i|| <= tolerance`` is prismatic and must have ``||v_i|| = 1``
            within it); within it the nearest exact Jacobian is solved and its distance reported as
            :attr:`DHSolution.residual`.
        parallel_tol: ``||w_i x w_{i+1}||`` at or below which consecutive axes count as parallel.
        intersect_tol: ``|a_i|`` [m] at or below which consecutive axes count as intersecting.
        exact: The input is already an exact joint Jacobian (e.g. a column order of a
            projected one): skip the projection after checking the conditions to ``1e-12``.

    Returns:
        The solution.

    Raises:
        InvalidJacobianError: If ``J`` is not a finite 6 x n array.
        NotRevoluteError: If a column is neither revolute nor prismatic within ``tolerance``
            (within ``1e-12`` if ``exact``); the message names the column and the valid forms.
        InvalidArgumentError: If ``frame``, ``convention``, ``columns`` or a tolerance is invalid.
        DHError: If the constructed arm does not reproduce the Jacobian (an internal check).
    """
    _check_options(frame, convention, parallel_tol, intersect_tol)
    A = _six_rows(J)
    n = A.shape[1]
    perm = tuple(range(1, n + 1)) if columns is None else parse_signed_permutation(columns, n)
    A = apply_signed_permutation(A, perm)
    if exact:
        types = _exact_types(A)
        Jrev, residual = A, 0.0
    else:
        tolerance = finite_float(tolerance, "revolute tolerance", minimum=0.0)
        Jrev, residual, types = _project_columns(A, tolerance, allow_prismatic=True)
    dh, R = _solve_exact(Jrev, convention, parallel_tol, intersect_tol, types)
    err = _reconstruction_error(dh, R, Jrev)
    return DHSolution(
        dh=dh,
        residual=residual,
        jacobian=Jrev,
        rotation=R,
        reconstruction_error=err,
        columns=perm,
        convention=convention,
        frame=frame,
    )


def _check_options(frame: str, convention: str, parallel_tol: float, intersect_tol: float) -> None:
    """Raise :class:`InvalidArgumentError` on a bad frame, convention or tolerance."""
    if frame not in ("base", "hand"):
        raise InvalidArgumentError(f"frame must be 'base' or 'hand'; got {frame!r}", frame)
    if convention not in CONVENTIONS:
        raise InvalidArgumentError(
            f"unknown DH sign convention {convention!r}; use one of {', '.join(CONVENTIONS)}",
            convention,
        )
    for name, tol in (("parallel_tol", parallel_tol), ("intersect_tol", intersect_tol)):
        if not (np.isfinite(tol) and tol >= 0):
            raise InvalidArgumentError(f"{name} must be a finite number >= 0; got {tol!r}", tol)


def _reconstruction_error(dh: DHTable, R: NDArray[np.float64], Jrev: NDArray[np.float64]) -> float:
    """Largest entry of ``J_DH - R J`` (the internal check of the construction).

    Raises:
        DHError: If it exceeds ``1e-7`` (relative to the largest entry of ``J``).
    """
    Jdh = dh_jacobian(dh)
    expected = np.vstack([R @ Jrev[:3], R @ Jrev[3:]])
    err = float(np.max(np.abs(Jdh - expected)))
    scale = max(1.0, float(np.max(np.abs(Jrev))))
    if err > 1e-7 * scale:  # pragma: no cover - guards the construction itself
        raise DHError(
            f"internal check failed: the DH arm reproduces the Jacobian only to {err:.3g}", err
        )
    return err
