"""Reading URDF input safely: the one validator every URDF passes before Pinocchio sees it.

urdfdom (through Pinocchio) answers malformed input with ``Error: ... model.cpp`` lines on the
process's stderr, a bare ``RuntimeError``, a meaningless model, or a segmentation fault (a model
without a movable joint). So every URDF is checked here first, with the Python XML parser and
without expanding any entity (a document declaring entities -- XXE, "billion laughs" -- is
refused, never expanded), and the Pinocchio build itself runs with the C++ stderr captured into
the error message (:func:`build_model`), so a caller sees one error and nothing else.

The checks (each failure is a :class:`~fault_tolerant_design.errors.URDFError` naming the joint
or link): UTF-8 text; well-formed XML with a ``<robot>`` root; named, unique links; joints with a
known type, existing parent and child links, one parent per link and one root (no loop); joint
axes of three finite numbers with a non-zero norm; origins ``xyz`` / ``rpy`` of three finite numbers
with ``|xyz| <= MAX_URDF_LENGTH`` [m] and ``|rpy| <= MAX_URDF_ANGLE`` [rad]; revolute and prismatic
joints with a ``<limit>`` whose ``lower < upper`` (both finite; a prismatic joint's within
``+-MAX_URDF_LENGTH`` [m]); at least one revolute, continuous or prismatic joint. Mimic joints are listed by :func:`mimic_joints`: Pinocchio would treat them as independent,
so the model builders refuse one on the chain that moves the tool.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING, Any
from xml.parsers import expat

from fault_tolerant_design.errors import InputFileError, URDFError

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = [
    "MAX_URDF_ANGLE",
    "MAX_URDF_BYTES",
    "MAX_URDF_LENGTH",
    "build_model",
    "check_urdf",
    "mimic_joints",
    "read_urdf_text",
]

#: Largest accepted ``|xyz|`` entry of a URDF origin [m].
MAX_URDF_LENGTH = 1e3
#: Largest accepted ``|rpy|`` entry of a URDF origin and ``|lower|``, ``|upper|`` limit [rad].
MAX_URDF_ANGLE = 1e3
#: Largest URDF read [bytes].
MAX_URDF_BYTES = 32 << 20

_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_MOVABLE = ("revolute", "continuous", "prismatic")


def read_urdf_text(source: str | os.PathLike[str]) -> tuple[str, str]:
    """The URDF text and a label for messages, from a path or the XML text itself.

    Args:
        source: A path to a URDF file, or URDF XML text (starting with ``<``).

    Returns:
        ``(text, where)``: the text, and ``"<string>"`` or the path.

    Raises:
        InputFileError: If the path is empty, does not exist, is not a file or cannot be read.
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
    path = Path(s)
    try:
        if not path.is_file():
            raise InputFileError(f"cannot read URDF {s!r}: no such file", s)
        if path.stat().st_size > MAX_URDF_BYTES:
            raise InputFileError(f"URDF file {s!r} is larger than {MAX_URDF_BYTES} bytes", s)
        data = path.read_bytes()
    except (OSError, ValueError) as exc:
        if isinstance(exc, InputFileError):
            raise
        raise InputFileError(f"cannot read URDF {s!r}: {exc}", s) from None
    try:
        return data.decode("utf-8"), s
    except UnicodeDecodeError as exc:
        raise URDFError(
            f"URDF {s!r} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})",
            s,
        ) from None


def _forbid(*_args: Any) -> Any:
    raise URDFError("entities", None)


def _parse_safely(text: str, where: str) -> ET.Element:
    """Parse without expanding entities: any entity declaration or external reference is refused."""
    p = expat.ParserCreate()
    p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    p.EntityDeclHandler = _forbid
    p.UnparsedEntityDeclHandler = _forbid
    p.ExternalEntityRefHandler = _forbid
    try:
        p.Parse(text.encode("utf-8"), True)
    except URDFError:
        raise URDFError(
            f"URDF {where} declares XML entities (DTD); they are refused, not expanded", where
        ) from None
    except expat.ExpatError as exc:
        raise URDFError(f"URDF {where} is not well-formed XML: {exc}", where) from None
    # No entity can be declared now, so ElementTree has nothing to expand.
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
        if math.sqrt(sum(x * x for x in v)) < 1e-9:
            raise URDFError(
                f"URDF {where}: joint {name!r} has a zero axis {axis.get('xyz')!r}; give a "
                "non-zero direction",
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

    sys.stderr.flush()
    with tempfile.TemporaryFile() as sink:
        saved = os.dup(2)
        try:
            os.dup2(sink.fileno(), 2)
            try:
                model = pin.buildModelFromXML(text)
                failure = None
            except (RuntimeError, ValueError) as exc:
                failure = str(exc)
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        sink.seek(0)
        captured = sink.read(4000).decode("utf-8", "replace")
    if failure is not None:
        detail = " ".join(f"{failure} {captured}".split())[:300]
        raise URDFError(f"Pinocchio cannot build URDF {where}: {detail}", where)
    return model
