"""The package's layering, read from the source (no import): imports point down the layer order only.

Layer order (docs/architecture.md): the leaf utilities (``errors``, ``seeds``, ``io``, ``validation``), then
``execution``, ``core``,
``design``, ``engine``, ``analysis``, ``viewer``, ``report``, ``cli``. A module may import its own
layer or a layer before it, never ``cli`` from library code, and no two modules may import each
other, directly or through a chain. Every import counts: module level, inside functions, under
``TYPE_CHECKING`` and string arguments of ``importlib.import_module``.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

PACKAGE = "fault_tolerant_design"
ROOT = Path(__file__).resolve().parents[1] / PACKAGE

#: Layer of each top-level name of the package, in import order.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "seeds", "io", "validation", "arrays", "angles"),
    ("execution",),
    ("core",),
    ("design",),
    ("engine",),
    ("analysis",),
    ("viewer",),
    ("report",),
    ("cli", "__main__"),
)
RANK: dict[str, int] = {name: rank for rank, names in enumerate(LAYERS) for name in names}
NAMES: tuple[str, ...] = tuple(" / ".join(names) for names in LAYERS)

#: Back-edges being removed by their owners' work on issue 11 (see /work/wt/NOTES-B.md); each
#: entry is ``(importing module, imported module)`` without the package prefix. The test fails
#: when an entry no longer occurs, so the list only shrinks.
KNOWN_BACK_EDGES: frozenset[tuple[str, str]] = frozenset()  # A's merged work removed the last


#: Third-party packages and the first layer that may import each (docs/architecture.md): core/ and
#: design/ are numpy and scipy (and numba for core's compiled kernels); Pinocchio from engine/ on.
THIRD_PARTY: dict[str, str] = {
    "numpy": "errors",
    "scipy": "errors",
    "distributed": "execution",
    "dask": "execution",
    "numba": "core",
    "pinocchio": "engine",
    "h5py": "analysis",  # fault-tolerance map files (reuleaux's HDF5 layout)
    "example_robot_data": "engine",
    "yourdfpy": "engine",
    "meshcat": "viewer",
    "zmq": "viewer",  # meshcat's transport
    "umsgpack": "viewer",  # meshcat's wire format
    "optuna": "analysis",  # the design search's study storage (analysis.design_search)
    "matplotlib": "report",
    "markdown": "report",
    "tqdm": "cli",
}


@dataclass(frozen=True)
class Edge:
    """One import found in a source file."""

    source: str  # importing module, dotted
    target: str  # imported module, dotted (the longest prefix that is a module of the package)
    line: int


def module_name(path: Path, root: Path) -> str:
    """Dotted module name of a file under ``root`` (a package ``__init__`` names its package)."""
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _resolve(module: str, level: int, source: str, is_package: bool) -> str:
    """Absolute name of ``from <level dots><module> import ...`` written in ``source``."""
    if level == 0:
        return module
    base = source.split(".")
    if not is_package:
        base = base[:-1]
    if level > 1:
        base = base[: -(level - 1)]
    return ".".join([*base, module] if module else base)


def _import_module_string(node: ast.Call) -> str | None:
    """The literal module name of ``importlib.import_module("x")`` / ``import_module("x")``."""
    func = node.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
    if name != "import_module" or not node.args:
        return None
    arg = node.args[0]
    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
        return arg.value
    # f"{PACKAGE}.x..." or f"{__name__}..." prefixes: keep the literal head if it names the package.
    if isinstance(arg, ast.JoinedStr) and arg.values:
        head = arg.values[0]
        if isinstance(head, ast.Constant) and str(head.value).startswith(PACKAGE + "."):
            return str(head.value).rstrip(".")
    return None


def imports_of(path: Path, root: Path, modules: set[str]) -> list[Edge]:
    """Every import of a package module written in ``path`` (all scopes)."""
    source = module_name(path, root)
    is_package = path.name == "__init__.py"
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: list[tuple[str, int]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _resolve(node.module or "", node.level, source, is_package)
            # ``from pkg import sub`` imports the submodule ``pkg.sub`` when one exists.
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                found.append((sub if sub in modules else base, node.lineno))
        elif isinstance(node, ast.Call):
            name = _import_module_string(node)
            if name is not None:
                found.append((name, node.lineno))
    edges = []
    for target, line in found:
        if not target.startswith(PACKAGE):
            continue
        while target not in modules and "." in target:
            target = target.rsplit(".", 1)[0]
        if target != source:
            edges.append(Edge(source, target, line))
    return edges


def third_party_imports(path: Path, root: Path) -> list[Edge]:
    """Every import of a non-stdlib, non-package top-level module written in ``path``."""
    import sys

    source = module_name(path, root)
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: list[Edge] = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        for name in names:
            top = name.split(".")[0]
            if top != PACKAGE and top not in sys.stdlib_module_names and top != "__future__":
                found.append(Edge(source, top, node.lineno))
    return found


def third_party_violations(root: Path) -> list[str]:
    """Imports of a third-party package below the first layer allowed to use it."""
    out = []
    for path in sorted(root.rglob("*.py")):
        for edge in third_party_imports(path, root):
            layer = layer_of(edge.source) or "errors"
            first = THIRD_PARTY.get(edge.target)
            if first is None:
                out.append(
                    f"{edge.source}:{edge.line} imports {edge.target!r}, in no THIRD_PARTY row"
                )
            elif RANK.get(layer, 0) < RANK[first]:
                out.append(
                    f"{edge.source}:{edge.line} imports {edge.target}: layer {NAMES[RANK[layer]]!r} "
                    f"may not import it (first allowed in {NAMES[RANK[first]]!r})"
                )
    return out


def package_edges(root: Path) -> list[Edge]:
    """All import edges between modules of the package under ``root``."""
    files = sorted(root.rglob("*.py"))
    modules = {module_name(p, root) for p in files}
    return [edge for path in files for edge in imports_of(path, root, modules)]


def layer_of(module: str) -> str:
    """Top-level name of a dotted module name (``fault_tolerant_design.core.x`` -> ``core``)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def layer_violations(edges: list[Edge]) -> list[str]:
    """Edges from a lower layer to a higher one, and imports of ``cli`` from library code."""
    out = []
    for edge in edges:
        src, dst = layer_of(edge.source), layer_of(edge.target)
        if src == "":
            continue  # the top-level __init__ is the lazy facade over every layer
        if dst == "":
            out.append(f"{edge.source}:{edge.line} imports the top-level facade; name the module")
            continue
        if src not in RANK or dst not in RANK:
            out.append(f"{edge.source}:{edge.line}: {src!r} or {dst!r} is in no layer")
        elif dst == "cli" and src != "cli" and src != "__main__":
            out.append(f"{edge.source}:{edge.line} imports the CLI ({edge.target})")
        elif RANK[dst] > RANK[src]:
            out.append(
                f"{edge.source}:{edge.line} imports {edge.target}: layer {NAMES[RANK[src]]!r} "
                f"may not import the later layer {NAMES[RANK[dst]]!r}"
            )
    return out


def cycles(edges: list[Edge]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan), each sorted."""
    graph: dict[str, set[str]] = {}
    for edge in edges:
        graph.setdefault(edge.source, set()).add(edge.target)
        graph.setdefault(edge.target, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_scanner_sees_every_import_form(tmp_path: Path) -> None:
    pkg = tmp_path / PACKAGE
    for sub in ("core", "report", "cli"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "report" / "a.py").write_text("")
    (pkg / "cli" / "b.py").write_text("")
    (pkg / "core" / "x.py").write_text(
        "import importlib\n"
        "from fault_tolerant_design.report import a\n"
        "def f():\n"
        "    from ..cli import b\n"
        "    return importlib.import_module('fault_tolerant_design.report.a')\n"
    )
    (pkg / "core" / "y.py").write_text("from . import z\n")
    (pkg / "core" / "z.py").write_text("from fault_tolerant_design.core.y import q\n")
    edges = package_edges(pkg)
    src = f"{PACKAGE}.core.x"
    assert {(e.target, e.line) for e in edges if e.source == src} == {
        (f"{PACKAGE}.report.a", 2),
        (f"{PACKAGE}.cli.b", 4),
        (f"{PACKAGE}.report.a", 5),
    }
    bad = layer_violations(edges)
    assert len(bad) == 3 and sum("imports the CLI" in b for b in bad) == 1, bad
    assert cycles(edges) == [[f"{PACKAGE}.core.y", f"{PACKAGE}.core.z"]]


@pytest.fixture(scope="module")
def edges() -> list[Edge]:
    return package_edges(ROOT)


def test_every_module_is_in_a_layer(edges: list[Edge]) -> None:
    tops = {module_name(p, ROOT).split(".")[1] for p in ROOT.rglob("*.py") if p.parent != ROOT}
    tops |= {p.stem for p in ROOT.glob("*.py") if p.stem != "__init__"}
    assert tops <= set(RANK), sorted(tops - set(RANK))
    assert len(edges) > 50  # the scanner found the package's imports


def _short(module: str) -> str:
    return module.removeprefix(PACKAGE + ".")


def test_imports_point_down_the_layers(edges: list[Edge]) -> None:
    known = [e for e in edges if (_short(e.source), _short(e.target)) in KNOWN_BACK_EDGES]
    bad = layer_violations([e for e in edges if e not in known])
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)
    stale = KNOWN_BACK_EDGES - {(_short(e.source), _short(e.target)) for e in known}
    assert not stale, f"fixed back-edges still listed in KNOWN_BACK_EDGES: {sorted(stale)}"


def test_no_import_cycles(edges: list[Edge]) -> None:
    found = cycles(edges)
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_third_party_imports_respect_the_layers() -> None:
    bad = third_party_violations(ROOT)
    assert not bad, "third-party imports against the layer order:\n" + "\n".join(bad)


def test_third_party_scanner_sees_pinocchio_below_engine(tmp_path: Path) -> None:
    pkg = tmp_path / PACKAGE
    (pkg / "design").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "design" / "__init__.py").write_text("")
    (pkg / "design" / "x.py").write_text("import numpy\ndef f():\n    import pinocchio as pin\n")
    bad = third_party_violations(pkg)
    assert bad == [
        f"{PACKAGE}.design.x:3 imports pinocchio: layer 'design' may not import it "
        "(first allowed in 'engine')"
    ]
