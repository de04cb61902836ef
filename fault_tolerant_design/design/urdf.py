"""DH chain -> URDF text, with primitive geometry a viewer can draw.

The URDF of a :class:`~fault_tolerant_design.design.dh.DHTable` with ``n`` joints has the links
``base_link, link_1, ..., link_n, tool``:

* revolute joint ``joint_i`` (parent ``link_{i-1}``, ``link_0 = base_link``) rotates about the DH
  axis ``z_{i-1}``; its origin is the DH frame ``i-1`` expressed in the parent link frame, i.e.
  ``Tz(d_{i-1}) Tx(a_{i-1}) Rx(alpha_{i-1})`` (identity for ``joint_1``);
* the frame of ``link_i`` is DH frame ``i-1`` rotated by ``Rz(q_i)``;
* the fixed joint ``tool_joint`` puts the link ``tool`` at DH frame ``n``;
* a prismatic DH joint (``dh.joint_types``) becomes a ``prismatic`` URDF joint sliding along
  ``z_{i-1}``: ``link_i`` is DH frame ``i-1`` translated by ``Tz(q_i)``, and the next origin is
  ``Rz(theta_i) Tx(a_i) Rx(alpha_i)`` (``Rz`` and ``Tz`` commute, so this is the DH link with the
  joint variable in ``d_i``).

**Joint values.** The URDF joint value of ``joint_i`` is the DH joint angle ``q_i`` of
:mod:`fault_tolerant_design.design.dh` (one meaning): URDF ``q`` corresponds to
:func:`fault_tolerant_design.design.dh.dh_jacobian` ``(dh, q)``, and at ``q = dh.theta`` the model is
in its design configuration. The sidecar's ``design_q_rad`` is ``dh.theta``. A prismatic joint's
value is the DH offset ``d_i`` [m]; the design configuration is ``dh.design_q``.

**Limits.** Revolute joints need limits in URDF (a ``continuous`` joint would become a 2-variable
unit-complex joint in Pinocchio). The default is ``[-2 pi, 2 pi]`` so that every design angle of
the catalog (printed in ``(-360, 360)`` degrees) lies strictly inside; samplers that want one
covering of the circle should draw from ``[-pi, pi)``. Prismatic joints get
``[-prismatic_stroke, prismatic_stroke]`` [m]; the default stroke is
:data:`PRISMATIC_STROKE_FACTOR` times the arm's length bound ``sum(|a_i| + |d_i|)``
(:meth:`DHTable.reach <fault_tolerant_design.design.dh.DHTable.reach>`; 1 m when that is 0), so
every design offset ``d_i`` lies strictly inside.

**Geometry** (visual and collision, identical): a cylinder along each joint axis, a cylinder along
each offset ``d_i`` (along ``z_{i-1}``) and each common normal ``a_i`` (along ``x_i``), a box at the
base and a sphere at the tool, with named materials. Radii scale with the arm's size.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.errors import DHError, InvalidArgumentError
from fault_tolerant_design.validation import finite_float

__all__ = [
    "DEFAULT_JOINT_LIMIT",
    "PRISMATIC_STROKE_FACTOR",
    "TOOL_FRAME",
    "default_prismatic_stroke",
    "dh_to_urdf",
    "joint_names",
]

#: Default symmetric joint limit [rad] of :func:`dh_to_urdf`.
DEFAULT_JOINT_LIMIT = 2 * math.pi

#: Default prismatic stroke of :func:`dh_to_urdf`, in units of the arm's length bound.
PRISMATIC_STROKE_FACTOR = 2.0

#: Name of the tool link (and Pinocchio frame) in every URDF this module writes.
TOOL_FRAME = "tool"

_MATERIALS = {
    "ftd_base": "0.35 0.35 0.38 1",
    "ftd_joint": "0.90 0.45 0.10 1",
    "ftd_link": "0.20 0.45 0.80 1",
    "ftd_offset": "0.30 0.65 0.35 1",
    "ftd_tool": "0.85 0.15 0.15 1",
}


def joint_names(n: int) -> list[str]:
    """The joint names of an ``n``-joint URDF from :func:`dh_to_urdf`: ``joint_1..joint_n``."""
    return [f"joint_{i}" for i in range(1, n + 1)]


def default_prismatic_stroke(dh: DHTable) -> float:
    """Default symmetric stroke [m] of the prismatic joints of ``dh`` in :func:`dh_to_urdf`.

    ``PRISMATIC_STROKE_FACTOR * dh.reach()`` (``sum(|a_i| + |d_i|)``, which bounds every
    ``|d_i|``), or 1 m for an arm of zero size.
    """
    reach = dh.reach()
    return PRISMATIC_STROKE_FACTOR * reach if reach > 0 else 1.0


def _f(x: float) -> str:
    """Shortest round-tripping decimal of a float (exact in the URDF)."""
    return "0" if float(x) == 0.0 else repr(float(x))


def _xyz_rpy(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> str:
    return (
        f'xyz="{_f(xyz[0])} {_f(xyz[1])} {_f(xyz[2])}" rpy="{_f(rpy[0])} {_f(rpy[1])} {_f(rpy[2])}"'
    )


def _comment_text(text: str) -> str:
    # "--" is not allowed inside XML comments.
    while "--" in text:
        text = text.replace("--", "- -")
    return text.rstrip("-")


def _geometry_block(
    tag: str, origin: str, geometry: str, material: str | None, name: str
) -> list[str]:
    lines = [f'    <{tag} name="{name}">', f"      <origin {origin}/>"]
    lines.append(f"      <geometry>{geometry}</geometry>")
    if material is not None:
        lines.append(f'      <material name="{material}"/>')
    lines.append(f"    </{tag}>")
    return lines


def _shapes(name: str, shapes: list[tuple[str, str, str, str]], with_inertial: bool) -> list[str]:
    """A link with (label, origin, geometry, material) shapes as visual and collision (the
    inertial, when asked for, of 1 kg)."""
    lines = [f'  <link name="{name}">']
    if with_inertial:
        inertia = "0.01"
        lines += [
            "    <inertial>",
            '      <origin xyz="0 0 0" rpy="0 0 0"/>',
            '      <mass value="1.0"/>',
            f'      <inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/>',
            "    </inertial>",
        ]
    for label, origin, geom, mat in shapes:
        lines += _geometry_block("visual", origin, geom, mat, f"{name}_{label}")
    for label, origin, geom, _mat in shapes:
        lines += _geometry_block("collision", origin, geom, None, f"{name}_{label}")
    lines.append("  </link>")
    return lines


def _size_scale(dh: DHTable) -> float:
    lengths = np.concatenate([np.abs(dh.a), np.abs(dh.d)])
    lengths = lengths[lengths > 1e-9]
    return float(np.median(lengths)) if lengths.size else 1.0


def _check_options(name: str, joint_limit: float, radius: float | None, dh: DHTable) -> float:
    """Validate the options of :func:`dh_to_urdf`; returns the joint-cylinder radius [m]."""
    if not isinstance(dh, DHTable):
        raise DHError(f"expected a DHTable; got {type(dh).__name__}", dh)
    if not isinstance(name, str) or not name:
        raise InvalidArgumentError(f"robot name must be a non-empty string; got {name!r}", name)
    finite_float(joint_limit, "joint_limit [rad]", minimum=0.0, open_minimum=True)
    r = 0.06 * _size_scale(dh) if radius is None else finite_float(radius, "radius [m]")
    if not (math.isfinite(r) and r > 0):
        raise InvalidArgumentError(f"radius must be a positive length; got {radius!r}", radius)
    return r


def _check_stroke(dh: DHTable, stroke: float | None) -> float:
    """The prismatic stroke [m] of :func:`dh_to_urdf`, validated against the design offsets."""
    if stroke is None:
        return default_prismatic_stroke(dh)
    s = finite_float(stroke, "prismatic_stroke [m]", minimum=0.0, open_minimum=True)
    outside = [i for i in np.flatnonzero(dh.prismatic) if abs(dh.d[i]) >= s]
    if outside:
        i = int(outside[0])
        raise InvalidArgumentError(
            f"prismatic_stroke {s:g} m does not contain joint {i + 1}'s design offset "
            f"d = {dh.d[i]:g} m; give a stroke > {abs(dh.d[i]):g}",
            stroke,
        )
    return s


def _header(dh: DHTable, name: str, source: Mapping[str, Any] | None) -> list[str]:
    """XML declaration, the provenance comment (DH table and source as JSON), the materials."""
    convention = (
        "standard DH T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); "
        "URDF joint_i value = DH joint angle q_i; design q = theta"
    )
    if dh.prismatic.any():
        convention += (
            "; prismatic joint_i: T_i = Rz(theta_i) Tz(q_i) Tx(a_i) Rx(alpha_i), value = DH "
            "offset q_i = d_i [m], design q = d"
        )
    header = {
        "generator": "fault_tolerant_design.design.urdf.dh_to_urdf",
        "convention": convention,
        "dh": dh.to_dict(),
        "source": dict(source or {}),
    }
    comment = _comment_text(json.dumps(header, sort_keys=True, default=str))
    out = ['<?xml version="1.0"?>', f"<!-- {comment} -->", f"<robot name={quoteattr(name)}>"]
    for mat, rgba in _MATERIALS.items():
        out += [f'  <material name="{mat}">', f'    <color rgba="{rgba}"/>', "  </material>"]
    return out


def _link_shapes(
    a: float, d: float, r: float, theta: float | None = None
) -> list[tuple[str, str, str, str]]:
    """Shapes of one moving link: the joint axis, the offset ``d`` and the common normal ``a``.

    ``theta`` is given for a prismatic link (its frame slides with ``d``, so there is no offset
    cylinder and the normal points along ``Rz(theta) x``).
    """
    zero = _xyz_rpy((0, 0, 0), (0, 0, 0))
    shapes = [("axis", zero, f'<cylinder radius="{_f(r)}" length="{_f(4 * r)}"/>', "ftd_joint")]
    if theta is not None:
        if abs(a) > 1e-9:
            c, s = math.cos(theta), math.sin(theta)
            shapes.append(
                (
                    "normal",
                    _xyz_rpy((0.5 * a * c, 0.5 * a * s, 0), (0, math.pi / 2, theta)),
                    f'<cylinder radius="{_f(0.6 * r)}" length="{_f(abs(a))}"/>',
                    "ftd_link",
                )
            )
        return shapes
    if abs(d) > 1e-9:
        shapes.append(
            (
                "offset",
                _xyz_rpy((0, 0, 0.5 * d), (0, 0, 0)),
                f'<cylinder radius="{_f(0.6 * r)}" length="{_f(abs(d))}"/>',
                "ftd_offset",
            )
        )
    if abs(a) > 1e-9:
        shapes.append(
            (
                "normal",
                _xyz_rpy((0.5 * a, 0, d), (0, math.pi / 2, 0)),
                f'<cylinder radius="{_f(0.6 * r)}" length="{_f(abs(a))}"/>',
                "ftd_link",
            )
        )
    return shapes


def _links(dh: DHTable, r: float) -> list[str]:
    """``base_link`` (a box), ``link_1..link_n`` and ``tool`` (a sphere)."""
    base = (
        "base",
        _xyz_rpy((0, 0, -1.5 * r), (0, 0, 0)),
        f'<box size="{_f(6 * r)} {_f(6 * r)} {_f(r)}"/>',
        "ftd_base",
    )
    out = _shapes("base_link", [base], with_inertial=False)
    for i in range(dh.n):
        theta = float(dh.theta[i]) if dh.prismatic[i] else None
        shapes = _link_shapes(float(dh.a[i]), float(dh.d[i]), r, theta)
        out += _shapes(f"link_{i + 1}", shapes, with_inertial=True)
    tip = ("tip", _xyz_rpy((0, 0, 0), (0, 0, 0)), f'<sphere radius="{_f(1.2 * r)}"/>', "ftd_tool")
    return out + _shapes(TOOL_FRAME, [tip], with_inertial=False)


def _dh_origin(dh: DHTable, i: int) -> str:
    """DH frame ``i + 1`` in the frame of ``link_{i+1}`` (0-based ``i``): ``Tz(d) Tx(a)
    Rx(alpha)`` after a revolute joint, ``Rz(theta) Tx(a) Rx(alpha)`` after a prismatic one."""
    if dh.prismatic[i]:
        a, th = float(dh.a[i]), float(dh.theta[i])
        return _xyz_rpy((a * math.cos(th), a * math.sin(th), 0.0), (float(dh.alpha[i]), 0.0, th))
    return _xyz_rpy((float(dh.a[i]), 0.0, float(dh.d[i])), (float(dh.alpha[i]), 0.0, 0.0))


def _joints(dh: DHTable, joint_limit: float, stroke: float) -> list[str]:
    """The revolute / prismatic joints ``joint_1..joint_n`` and the fixed ``tool_joint``."""
    out = []
    for i in range(dh.n):
        parent = "base_link" if i == 0 else f"link_{i}"
        origin = _xyz_rpy((0, 0, 0), (0, 0, 0)) if i == 0 else _dh_origin(dh, i - 1)
        lim = _f(stroke if dh.prismatic[i] else joint_limit)
        out += [
            f'  <joint name="joint_{i + 1}" type="{dh.joint_types[i]}">',
            f'    <parent link="{parent}"/>',
            f'    <child link="link_{i + 1}"/>',
            f"    <origin {origin}/>",
            '    <axis xyz="0 0 1"/>',
            f'    <limit lower="-{lim}" upper="{lim}" effort="100" velocity="2"/>',
            "  </joint>",
        ]
    out += [
        f'  <joint name="{TOOL_FRAME}_joint" type="fixed">',
        f'    <parent link="link_{dh.n}"/>',
        f'    <child link="{TOOL_FRAME}"/>',
        f"    <origin {_dh_origin(dh, dh.n - 1)}/>",
        "  </joint>",
    ]
    return out


def dh_to_urdf(
    dh: DHTable,
    name: str,
    *,
    joint_limit: float = DEFAULT_JOINT_LIMIT,
    source: Mapping[str, Any] | None = None,
    radius: float | None = None,
    prismatic_stroke: float | None = None,
) -> str:
    """URDF text of a DH arm (see the module docstring for frames, joint values and geometry).

    Args:
        dh: The arm.
        name: Robot name (``<robot name=...>``).
        joint_limit: Symmetric joint limit ``[-joint_limit, joint_limit]`` [rad], ``> 0``, of
            the revolute joints.
        source: Where the design comes from (Jacobian name, column order, convention, ...),
            written with the DH table into an XML comment as JSON.
        radius: Radius of the joint cylinders [m]; default 6 % of the median non-zero length.
        prismatic_stroke: Symmetric limit ``[-stroke, stroke]`` [m], ``> 0``, of the prismatic
            joints; default :func:`default_prismatic_stroke`. It must contain every design
            offset ``d_i`` of a prismatic joint.

    Returns:
        The URDF document as a string.

    Raises:
        InvalidArgumentError: If ``name`` is empty, ``joint_limit``, ``radius`` or
            ``prismatic_stroke`` is not a positive finite number, or the stroke does not contain
            a prismatic joint's design offset.
    """
    r = _check_options(name, joint_limit, radius, dh)
    stroke = _check_stroke(dh, prismatic_stroke)
    out = _header(dh, name, source) + _links(dh, r) + _joints(dh, joint_limit, stroke)
    return "\n".join([*out, "</robot>", ""])
