"""Reading URDF input safely: the one validator every URDF passes before Pinocchio sees it.

urdfdom (through Pinocchio) answers malformed input with ``Error: ... model.cpp`` lines on the
process's stderr, a bare ``RuntimeError``, a meaningless model, or a segmentation fault (a model
without a movable joint). So every URDF is checked here first, with the Python XML parser and
without expanding any entity (a document declaring entities -- XXE, "billion laughs" -- is
refused, never expanded), and the Pinocchio build itself runs with the C++ stderr captured into
the error message (:func:`build_model`), so a caller sees one error and nothing else.

The checks (each failure is a :class:`~fault_tolerant_design.errors.URDFError` naming the joint
or link), all made in milliseconds before Pinocchio is called: at most :data:`MAX_URDF_BYTES`
bytes of UTF-8 text; well-formed XML with a ``<robot>`` root and no DTD (``<!DOCTYPE>``: no entity,
no default attribute); elements nested at most :data:`MAX_URDF_DEPTH` deep and at most
:data:`MAX_URDF_JOINTS` joints (counted while expat streams, before a tree is built); named, unique
links; joints with a known type, existing parent and child links, one parent per link, at most
:data:`MAX_URDF_CHILDREN` joints branching from one link and one root (no loop); joint axes of
three finite numbers with a norm in ``[1 / MAX_URDF_AXIS_NORM, MAX_URDF_AXIS_NORM]`` (refused,
never rescaled, outside); origins ``xyz`` / ``rpy`` of joints and of links' visual, collision and
inertial elements of three finite numbers
with ``|xyz| <= MAX_URDF_LENGTH`` [m] and ``|rpy| <= MAX_URDF_ANGLE`` [rad]; revolute and prismatic
joints with a ``<limit>`` whose ``lower < upper`` (both finite; a prismatic joint's within
``+-MAX_URDF_LENGTH`` [m]); at least one revolute, continuous or prismatic joint. Mimic joints are listed by :func:`mimic_joints`: Pinocchio would treat them as independent,
so the model builders refuse one on the chain that moves the tool.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from xml.parsers import expat

from fault_tolerant_design.errors import InputFileError, URDFError
from fault_tolerant_design.io import captured_stderr, read_input_bytes, short_path

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = [
    "MAX_URDF_ANGLE",
    "MAX_URDF_AXIS_NORM",
    "MAX_URDF_BYTES",
    "MAX_URDF_CHILDREN",
    "MAX_URDF_DEPTH",
    "MAX_URDF_JOINTS",
    "MAX_URDF_LENGTH",
    "build_model",
    "check_mesh_files",
    "check_urdf",
    "mimic_joints",
    "read_urdf_text",
]

#: Largest accepted ``|xyz|`` entry of a URDF origin [m].
MAX_URDF_LENGTH = 1e3
#: Largest accepted ``|rpy|`` entry of a URDF origin and ``|lower|``, ``|upper|`` limit [rad].
MAX_URDF_ANGLE = 1e3
#: Largest URDF read [bytes] (file or text; the largest example-robot-data URDF has 0.2 MB).
MAX_URDF_BYTES = 4 << 20
#: Most ``<joint>`` elements of a URDF (example-robot-data's largest, tiago_dual, has 129). An
#: analysis's memory grows with the square of the joints: 200 joints take 0.6 GB and 25 s for
#: ``ftd analyze``, 500 take 8 GB and 4 min; urdfdom's parser crashes from about 5,000.
MAX_URDF_JOINTS = 200
#: Most child joints of one link (the tree's width; example-robot-data's widest has 18).
MAX_URDF_CHILDREN = 64
#: Deepest nesting of XML elements in a URDF (a URDF needs about 6 levels).
MAX_URDF_DEPTH = 64
#: A joint axis's norm must lie in ``[1 / MAX_URDF_AXIS_NORM, MAX_URDF_AXIS_NORM]``; the gate
#: refuses, never rescales, one outside (urdfdom normalises it with overflowing squares).
MAX_URDF_AXIS_NORM = 1e9

_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_MOVABLE = ("revolute", "continuous", "prismatic")


def read_urdf_text(source: str | os.PathLike[str]) -> tuple[str, str]:
    """The URDF text and a label for messages, from a path or the XML text itself.

    Args:
        source: A path to a URDF file, or URDF XML text (starting with ``<``).

    Returns:
        ``(text, where)``: the text, and ``"<string>"`` or the path.

    Raises:
        InputFileError: If the path is empty, does not exist, is not a regular file, is larger
            than :data:`MAX_URDF_BYTES` or cannot be read.
        URDFError: If the file is not UTF-8 text.
    """
    s = os.fspath(source) if isinstance(source, os.PathLike) else source
    if not isinstance(s, str):
        raise InputFileError(
            f"a URDF is a file path or XML text; got {type(source).__name__}", None
        )
    if s.lstrip().startswith("<"):
        return s, "<string>"
    if not s.strip():
        raise InputFileError("empty URDF path; give a .urdf file", s)
    try:
        if not Path(s).is_file():
            raise InputFileError(f"cannot read URDF {s!r}: no such file", s)
    except (OSError, ValueError) as exc:
        if isinstance(exc, InputFileError):
            raise
        reason = getattr(exc, "strerror", None) or str(exc)
        raise InputFileError(f"cannot read URDF {short_path(s)!r}: {reason}", s) from None
    data = read_input_bytes(s, "URDF file", MAX_URDF_BYTES)
    try:
        return data.decode("utf-8"), s
    except UnicodeDecodeError as exc:
        raise URDFError(
            f"URDF {s!r} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})",
            s,
        ) from None


class _Refused(Exception):
    """Raised inside expat's callbacks: the document is refused (the message is the reason)."""


def _forbid_entities(*_args: Any) -> Any:
    raise _Refused("declares XML entities (DTD); they are refused, not expanded")


def _forbid_dtd(*_args: Any) -> Any:
    raise _Refused(
        "declares a DTD (<!DOCTYPE>); a URDF needs none (its declarations, such as default "
        "attributes, would be read differently by urdfdom), so it is refused"
    )


class _Counter:
    """expat's start/end element callbacks: element depth and the robot's joints and links."""

    def __init__(self) -> None:
        self.depth = 0
        self.joints = 0
        self.links = 0

    def start(self, tag: str, _attrs: Any) -> None:
        self.depth += 1
        if self.depth > MAX_URDF_DEPTH:
            raise _Refused(
                f"nests XML elements more than {MAX_URDF_DEPTH} deep; a URDF needs a few levels"
            )
        if self.depth == 2 and tag == "joint":
            self.joints += 1
            if self.joints > MAX_URDF_JOINTS:
                raise _Refused(
                    f"has more than {MAX_URDF_JOINTS} joints; at most {MAX_URDF_JOINTS} are "
                    "supported (an analysis's memory grows with the square of the joints)"
                )
        elif self.depth == 2 and tag == "link":
            self.links += 1
            if self.links > MAX_URDF_JOINTS + 1:
                raise _Refused(
                    f"has more than {MAX_URDF_JOINTS + 1} links; at most {MAX_URDF_JOINTS} joints "
                    f"(and {MAX_URDF_JOINTS + 1} links) are supported"
                )

    def end(self, _tag: str) -> None:
        self.depth -= 1


def _parse_safely(text: str, where: str) -> ET.Element:
    """Parse without expanding entities: any DTD (``<!DOCTYPE>``, hence any entity declaration,
    default attribute or external reference) is refused, and so are more than
    :data:`MAX_URDF_JOINTS` joints or elements nested deeper than :data:`MAX_URDF_DEPTH`, while
    expat streams, before any tree is built."""
    data = text.encode("utf-8", "surrogatepass")
    if len(data) > MAX_URDF_BYTES:
        raise URDFError(
            f"URDF {where} is larger than {MAX_URDF_BYTES} bytes ({len(data)} bytes)", where
        )
    p = expat.ParserCreate()
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.EndDoctypeDeclHandler = _forbid_dtd  # at its end: an entity declared in it is named first
    p.EntityDeclHandler = _forbid_entities
    p.UnparsedEntityDeclHandler = _forbid_entities
    p.ExternalEntityRefHandler = _forbid_entities
    p.AttlistDeclHandler = _forbid_dtd
    p.ElementDeclHandler = _forbid_dtd
    counter = _Counter()
    p.StartElementHandler = counter.start
    p.EndElementHandler = counter.end
    try:
        p.Parse(data, True)
    except _Refused as exc:
        raise URDFError(f"URDF {where} {exc}", where) from None
    except expat.ExpatError as exc:
        raise URDFError(f"URDF {where} is not well-formed XML: {exc}", where) from None
    # No DTD now, so ElementTree has nothing to expand or default.
    try:
        return ET.fromstring(text)
    except ET.ParseError as exc:  # pragma: no cover - expat accepted it above
        raise URDFError(f"URDF {where} is not well-formed XML: {exc}", where) from None


def _triple(text: str | None, what: str, where: str, default: float = 0.0) -> tuple[float, ...]:
    if text is None:
        return (default, default, default)
    try:
        vals = tuple(float(t) for t in text.split())
    except ValueError:
        vals = ()
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise URDFError(f"URDF {where}: {what} {text!r} is not three finite numbers", text)
    return vals


def _number(el: ET.Element, attr: str, what: str, where: str) -> float:
    raw = el.get(attr)
    try:
        v = float(raw) if raw is not None else 0.0
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise URDFError(f"URDF {where}: {what} {raw!r} is not a finite number", raw)
    return v


def _check_origin(el: ET.Element, what: str, where: str) -> None:
    o = el.find("origin")
    if o is None:
        return
    xyz = _triple(o.get("xyz"), f"{what} origin xyz", where)
    rpy = _triple(o.get("rpy"), f"{what} origin rpy", where)
    if max(abs(v) for v in xyz) > MAX_URDF_LENGTH:
        raise URDFError(
            f"URDF {where}: {what} origin xyz {o.get('xyz')!r} is beyond +-{MAX_URDF_LENGTH:g} m",
            o.get("xyz"),
        )
    if max(abs(v) for v in rpy) > MAX_URDF_ANGLE:
        raise URDFError(
            f"URDF {where}: {what} origin rpy {o.get('rpy')!r} is beyond +-{MAX_URDF_ANGLE:g} rad",
            o.get("rpy"),
        )


def _check_joint(j: ET.Element, links: set[str], where: str) -> tuple[str, str, str]:
    name = j.get("name")
    if not name:
        raise URDFError(f"URDF {where}: a <joint> has no name", where)
    jtype = j.get("type")
    if jtype not in _JOINT_TYPES:
        raise URDFError(
            f"URDF {where}: joint {name!r} has type {jtype!r}; valid: {', '.join(_JOINT_TYPES)}",
            name,
        )
    ends = []
    for tag in ("parent", "child"):
        el = j.find(tag)
        link = None if el is None else el.get("link")
        if not link or link not in links:
            raise URDFError(
                f"URDF {where}: joint {name!r} has {tag} link {link!r}, which is not a <link>",
                name,
            )
        ends.append(link)
    _check_origin(j, f"joint {name!r}", where)
    axis = j.find("axis")
    if axis is not None and jtype not in ("fixed", "floating"):
        v = _triple(axis.get("xyz"), f"joint {name!r} axis", where, default=1.0)
        norm = math.hypot(*v)  # no overflow for entries of 1e300
        if norm < 1 / MAX_URDF_AXIS_NORM:
            raise URDFError(
                f"URDF {where}: joint {name!r} has a zero axis {axis.get('xyz')!r}; give a "
                "non-zero direction",
                name,
            )
        if norm > MAX_URDF_AXIS_NORM:
            raise URDFError(
                f"URDF {where}: joint {name!r} has an axis {axis.get('xyz')!r} of norm {norm:.3g}; "
                f"give a direction of norm at most {MAX_URDF_AXIS_NORM:g} (a unit vector)",
                name,
            )
    if jtype in ("revolute", "prismatic"):
        lim = j.find("limit")
        if lim is None:
            raise URDFError(f"URDF {where}: {jtype} joint {name!r} has no <limit>", name)
        lo = _number(lim, "lower", f"joint {name!r} lower limit", where)
        hi = _number(lim, "upper", f"joint {name!r} upper limit", where)
        if not lo < hi:
            raise URDFError(
                f"URDF {where}: joint {name!r} has limits lower {lo:g} >= upper {hi:g}; give "
                "lower < upper",
                name,
            )
        if jtype == "revolute" and max(abs(lo), abs(hi)) > MAX_URDF_ANGLE:
            raise URDFError(
                f"URDF {where}: joint {name!r} limits [{lo:g}, {hi:g}] are beyond "
                f"+-{MAX_URDF_ANGLE:g} rad",
                name,
            )
        if jtype == "prismatic" and max(abs(lo), abs(hi)) > MAX_URDF_LENGTH:
            raise URDFError(
                f"URDF {where}: prismatic joint {name!r} limits [{lo:g}, {hi:g}] are beyond "
                f"+-{MAX_URDF_LENGTH:g} m",
                name,
            )
    return name, ends[0], ends[1]


def _check_tree(parent_of: dict[str, str], links: list[str], where: str) -> None:
    children: dict[str, int] = {}
    for parent in parent_of.values():
        children[parent] = children.get(parent, 0) + 1
    widest = max(children, key=lambda lk: children[lk], default=None)
    if widest is not None and children[widest] > MAX_URDF_CHILDREN:
        raise URDFError(
            f"URDF {where}: link {widest!r} is the parent of {children[widest]} joints; at most "
            f"{MAX_URDF_CHILDREN} joints may branch from one link",
            widest,
        )
    roots = [lk for lk in links if lk not in parent_of]
    if len(roots) != 1:
        raise URDFError(
            f"URDF {where} has {len(roots)} root links ({', '.join(roots[:5]) or 'none'}); a "
            "robot is one tree with one root link",
            where,
        )
    for link in links:
        seen = 0
        cur = link
        while cur in parent_of:
            cur = parent_of[cur]
            seen += 1
            if seen > len(links):
                raise URDFError(f"URDF {where}: the joints form a loop through {link!r}", link)


def check_urdf(text: str, where: str = "<string>") -> ET.Element:
    """Validate URDF text (see the module docstring for the checks) before Pinocchio reads it.

    Args:
        text: The URDF XML.
        where: A label for messages (a path or ``"<string>"``).

    Returns:
        The parsed ``<robot>`` element.

    Raises:
        URDFError: If any check fails.
    """
    root = _parse_safely(text, where)
    if root.tag != "robot":
        raise URDFError(f"URDF {where} has root <{root.tag}>, not <robot>", where)
    if not root.get("name"):
        raise URDFError(f"URDF {where}: <robot> has no name attribute", where)
    links: list[str] = []
    for lk in root.findall("link"):
        nm = lk.get("name")
        if not nm:
            raise URDFError(f"URDF {where}: a <link> has no name", where)
        if nm in links:
            raise URDFError(f"URDF {where}: link {nm!r} is defined twice", nm)
        for part in ("visual", "collision", "inertial"):
            for el in lk.findall(part):
                _check_origin(el, f"link {nm!r} {part}", where)
        links.append(nm)
    if not links:
        raise URDFError(f"URDF {where} has no <link>", where)
    link_set = set(links)
    parent_of: dict[str, str] = {}
    names: set[str] = set()
    movable = 0
    for j in root.findall("joint"):
        name, parent, child = _check_joint(j, link_set, where)
        if name in names:
            raise URDFError(f"URDF {where}: joint {name!r} is defined twice", name)
        names.add(name)
        if child in parent_of:
            raise URDFError(f"URDF {where}: link {child!r} is the child of two joints", child)
        parent_of[child] = parent
        movable += j.get("type") in _MOVABLE
    _check_tree(parent_of, links, where)
    if movable == 0:
        raise URDFError(
            f"URDF {where} has no revolute, continuous or prismatic joint; an arm needs at least "
            "one movable joint",
            where,
        )
    return root


def mimic_joints(root: ET.Element) -> dict[str, str]:
    """The mimic joints of a checked URDF: ``{mimic joint: the joint it follows}``.

    Pinocchio treats a ``<mimic>`` joint as independent, so a mimic joint must not be among the
    joints an analysis moves (callers refuse it once they know the chain to the tool frame).
    """
    out = {}
    for j in root.findall("joint"):
        m = j.find("mimic")
        if m is not None:
            out[str(j.get("name"))] = str(m.get("joint"))
    return out


def build_model(text: str, where: str = "<string>") -> pin.Model:
    """``pin.buildModelFromXML`` on text that passed :func:`check_urdf`, with urdfdom's C++
    stderr captured.

    Args:
        text: The URDF XML (checked with :func:`check_urdf` first).
        where: A label for messages.

    Returns:
        The ``pinocchio.Model``.

    Raises:
        URDFError: If Pinocchio rejects the text (the message carries urdfdom's own output, on
            one line).
    """
    import pinocchio as pin

    with captured_stderr() as native:  # urdfdom writes to file descriptor 2 directly
        try:
            model = pin.buildModelFromXML(text)
            failure = None
        except (RuntimeError, ValueError) as exc:
            failure = str(exc)
    if failure is not None:
        detail = " ".join(f"{failure} {native[0]}".split())[:300]
        raise URDFError(f"Pinocchio cannot build URDF {where}: {detail}", where)
    return model


def _inside(path: str, roots: Sequence[str]) -> bool:
    real = os.path.realpath(path)
    return any(os.path.commonpath([real, r]) == r for r in roots)


def _forbid_collada_dtd(*_args: Any) -> Any:
    raise _Refused(
        "declares a DTD (<!DOCTYPE>); a Collada mesh needs none (its entities would be expanded "
        "into the page), so it is refused"
    )


def _collada_images(dae: str, where: str) -> list[str]:
    """The ``<init_from>`` texts of a Collada file (its texture images), read with expat and no
    DTD (a document with one is refused, as a URDF's is)."""
    found: list[str] = []
    buf: list[str] | None = None

    def start(tag: str, _attrs: Any) -> None:
        nonlocal buf
        if tag.rsplit("}", 1)[-1].endswith("init_from"):
            buf = []

    def end(tag: str) -> None:
        nonlocal buf
        if buf is not None and tag.rsplit("}", 1)[-1].endswith("init_from"):
            found.append("".join(buf))
            buf = None

    def text(data: str) -> None:
        if buf is not None:
            buf.append(data)

    p = expat.ParserCreate()
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.StartDoctypeDeclHandler = _forbid_collada_dtd
    p.StartElementHandler = start
    p.EndElementHandler = end
    p.CharacterDataHandler = text
    try:
        with open(dae, "rb") as fh:
            p.ParseFile(fh)
    except _Refused as exc:
        raise URDFError(f"URDF {where}: mesh {dae!r} {exc}", dae) from None
    except (OSError, expat.ExpatError) as exc:
        raise URDFError(f"URDF {where}: mesh {dae!r} cannot be read: {exc}", dae) from None
    return found


def check_mesh_files(
    meshes: Sequence[tuple[str, str]], roots: Sequence[str | os.PathLike[str]], where: str
) -> None:
    """Refuse a mesh file (or a Collada mesh's texture image) outside ``roots``.

    A viewer page embeds every mesh and texture file it draws; a URDF from someone else must
    not copy a user's files into it. So every file must lie, after resolving symbolic links, in
    one of ``roots`` or below (the URDF's folder and its ``package://`` folders).

    Args:
        meshes: ``(geometry name, mesh file path)`` pairs (Pinocchio's resolved ``meshPath``;
            a primitive's, a bare name such as ``"BOX"`` or an empty one, is skipped).
        roots: The folders allowed.
        where: The URDF, for messages.

    Raises:
        URDFError: Naming the first file outside ``roots`` (its value), or a Collada mesh that
            cannot be read or declares a DTD.
    """
    allowed = list(dict.fromkeys(os.path.realpath(r) for r in roots))
    folders = ", ".join(repr(r) for r in allowed) or "none"
    for name, mesh in meshes:
        if not (os.path.isabs(mesh) or os.sep in mesh):
            continue  # a primitive: Pinocchio names it ("BOX", "CYLINDER"), no file
        files = [(mesh, f"mesh {mesh!r} of {name!r}")]
        if _inside(mesh, allowed) and mesh.lower().endswith(".dae"):
            base = os.path.dirname(mesh)
            files += [
                (
                    img if os.path.isabs(img) else os.path.join(base, img),
                    f"texture {img!r} of mesh {mesh!r}",
                )
                for img in _collada_images(mesh, where)
            ]
        for path, what in files:
            if not _inside(path, allowed):
                raise URDFError(
                    f"URDF {where}: {what} is outside the URDF's folder and package folders "
                    f"({folders}); a page embeds only files from there (pass "
                    "--allow-external-meshes, or allow_external_meshes=True, to embed it)",
                    path,
                )
