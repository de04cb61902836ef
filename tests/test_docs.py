"""The documentation runs as printed and names only what exists.

- Every ```python block of README.md and docs/*.md is executed: one page's blocks in order, in
  one namespace, in a temporary working directory; a failure names the page and the block. A
  block that cannot run here (a Dask cluster, a live MeshCat server) is preceded by
  ``<!-- no-run: reason -->``; every other block runs.
- No docstring or page cites a tracker number ("issue N").
- Every dotted path ``fault_tolerant_design.x.y`` and every file path ``x/y.py`` in the pages
  (the API pages' ``:::`` directives included) resolves to a real module, object or file.
- docs/architecture.md's module table lists every public module of the package, and the API
  reference (docs/api/) documents every public module.
"""

from __future__ import annotations

import ast
import importlib
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "fault_tolerant_design"
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
GUIDES = [p for p in PAGES if "api" not in p.relative_to(ROOT).parts]

_FENCE = re.compile(r"^```(\S*)")
_NO_RUN = re.compile(r"^<!--\s*no-run:\s*(\S.*?)\s*-->$")


@dataclass(frozen=True)
class Block:
    """One ```python block: its number on the page (1-based), first line, source, no-run reason."""

    number: int
    line: int
    source: str
    no_run: str | None


def python_blocks(page: Path) -> list[Block]:
    """The page's ```python blocks in order; fails on Python under another fence name."""
    lines = page.read_text().splitlines()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        fence = _FENCE.match(lines[i])
        if not fence:
            i += 1
            continue
        lang, start = fence.group(1), i
        i += 1
        while i < len(lines) and not lines[i].startswith("```"):
            i += 1
        assert lang not in {"py", "python3", "pycon", "ipython"}, (
            f"{page.name}:{start + 1}: write Python blocks as ```python (so that they run)"
        )
        if lang == "python":
            before = [ln for ln in lines[:start] if ln.strip()]
            marker = _NO_RUN.match(before[-1].strip()) if before else None
            source = "\n".join(lines[start + 1 : i]) + "\n"
            blocks.append(
                Block(len(blocks) + 1, start + 1, source, marker.group(1) if marker else None)
            )
        i += 1
    return blocks


def run_page(page: Path) -> dict[str, object]:
    """Execute the page's runnable blocks in one namespace; a failure names page and block."""
    namespace: dict[str, object] = {"__name__": "__docs__"}
    rel = page.relative_to(ROOT)
    for block in python_blocks(page):
        if block.no_run is not None:
            continue
        code = compile(block.source, f"{rel} block {block.number} (line {block.line})", "exec")
        try:
            exec(code, namespace)
        except Exception as exc:
            raise AssertionError(
                f"{rel}: Python block {block.number} (line {block.line}) failed: "
                f"{type(exc).__name__}: {exc}"
            ) from exc
    return namespace


PAGES_WITH_CODE = [p for p in GUIDES if any(b.no_run is None for b in python_blocks(p))]


@pytest.mark.parametrize("page", PAGES_WITH_CODE, ids=lambda p: str(p.relative_to(ROOT)))
def test_python_blocks_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = run_page(page)
    if page.name == "README.md":
        rep = namespace["rep"]
        assert abs(rep.K - 3**-0.5) < 1e-12 and rep.optimal  # eq (34): K = sqrt(1/3)


def test_every_python_block_runs_or_says_why_not():
    blocks = {p: python_blocks(p) for p in GUIDES}
    ran = sum(b.no_run is None for bs in blocks.values() for b in bs)
    skipped = [(p.name, b.number, b.no_run) for p, bs in blocks.items() for b in bs if b.no_run]
    assert ran >= 7, f"only {ran} Python blocks run"
    assert len(skipped) <= 2, f"more blocks marked no-run than expected: {skipped}"
    assert {p.name for p in PAGES_WITH_CODE} >= {"README.md", "core.md", "engine.md"}
    # a no-run marker stands right before a python block, nowhere else
    for page in GUIDES:
        lines = page.read_text().splitlines()
        for i, ln in enumerate(lines):
            if _NO_RUN.match(ln.strip()):
                nxt = next((x for x in lines[i + 1 :] if x.strip()), "")
                assert nxt.startswith("```python"), f"{page.name}:{i + 1}: stray no-run marker"


def _resolves(dotted: str) -> bool:
    """A dotted path is a module, or a module's attribute chain (classes' members included)."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for name in parts[cut:]:
            if not hasattr(obj, name):
                fields = getattr(obj, "__dataclass_fields__", {})
                if name not in fields and name not in getattr(obj, "__annotations__", {}):
                    return False
                return name == parts[-1]
            obj = getattr(obj, name)
        return True
    return False


_DOTTED = re.compile(r"\bfault_tolerant_design(?:\.[A-Za-z_]\w*)+")
_FILE = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)+[\w-]+\.py)\b")


def test_dotted_paths_resolve():
    missing = [
        f"{p.relative_to(ROOT)}: {m}"
        for p in PAGES
        for m in sorted(set(_DOTTED.findall(p.read_text())))
        if m != "fault_tolerant_design.catalog_files" and not _resolves(m)
    ]
    assert not missing, "stale module paths in the docs:\n" + "\n".join(missing)


def test_file_paths_resolve():
    missing = []
    for p in PAGES:
        for m in sorted(set(_FILE.findall(p.read_text()))):
            if not any((base / m).exists() for base in (ROOT, PACKAGE, p.parent)):
                missing.append(f"{p.relative_to(ROOT)}: {m}")
    assert not missing, "stale file paths in the docs:\n" + "\n".join(missing)


def _public_modules() -> set[str]:
    """Every public module of the package as ``layer/sub/name`` (no ``_private``, no dunder)."""
    return {
        str(f.relative_to(PACKAGE).with_suffix(""))
        for f in PACKAGE.rglob("*.py")
        if not any(part.startswith("_") for part in f.relative_to(PACKAGE).parts)
    }


def _architecture_table() -> set[str]:
    """The modules the architecture table names: ``a/b`` sets the folder of bare names after it."""
    names: set[str] = set()
    text = (ROOT / "docs" / "architecture.md").read_text()
    for row in re.findall(r"^\| (`[^|]+`) \|", text, flags=re.M):
        folder = ""
        for item in re.findall(r"`([^`]+)`", row):
            if "/" in item:
                folder, _, _ = item.rpartition("/")
                names.add(item)
            else:
                names.add(f"{folder}/{item}" if folder else item)
    return names


def test_architecture_table_matches_the_package():
    names = _architecture_table()
    for name in names:
        pattern = name.replace("NAME", "*")
        found = list(PACKAGE.glob(pattern + ".py")) + list(PACKAGE.glob(pattern + "/__init__.py"))
        assert found, f"docs/architecture.md names `{name}`, which is no module"
    listed = {m for m in _public_modules() for n in names if Path(m).match(n.replace("NAME", "*"))}
    unlisted = sorted(_public_modules() - listed - {"__init__", "__main__"})
    assert not unlisted, f"docs/architecture.md's table does not list: {unlisted}"


def test_api_reference_covers_every_public_module():
    documented = set()
    for page in (ROOT / "docs" / "api").glob("*.md"):
        documented |= set(re.findall(r"^::: fault_tolerant_design\.(\S+)$", page.read_text(), re.M))
    public = {m.replace("/", ".") for m in _public_modules()}
    assert public - documented == set(), "modules without an API page: " + ", ".join(
        sorted(public - documented)
    )


_LAYERS = (
    "errors|seeds|io|validation|arrays|execution|core|design|engine|analysis|viewer|report|cli"
)
_SHORT_DOTTED = re.compile(rf"`((?:{_LAYERS})(?:\.[A-Za-z_]\w*)+)")
_SHORT_FILE = re.compile(rf"`((?:{_LAYERS})(?:/[A-Za-z_]\w*)+)/?`")


def _modules_by_stem() -> dict[str, list[str]]:
    """Module or sub-package name -> the dotted modules of that name (``search`` -> ``...selfmotion.search``)."""
    out: dict[str, list[str]] = {}
    for f in PACKAGE.rglob("*.py"):
        rel = f.relative_to(PACKAGE).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        if parts and not parts[-1].startswith("_"):
            out.setdefault(parts[-1], []).append("fault_tolerant_design." + ".".join(parts))
    return out


# names that are also variables in the guides' prose (`dh.design_q`, `model.jointPlacements`)
_NOT_MODULES = {"dh", "model", "report", "ftd", "kin", "robot", "sol", "des", "rep"}
_MEMBER = re.compile(r"`([A-Za-z_]\w*)((?:\.[A-Za-z_]\w*)+)")


def test_short_module_paths_resolve():
    """`design.positioning`, `search.max_k_on_manifolds`, `core/measures` name what exists."""
    stems = _modules_by_stem()
    missing = []
    for p in PAGES:
        text = p.read_text()
        for head, rest in sorted(set(_MEMBER.findall(text))):
            if rest == ".py":  # a bare file name: a module of the package or a file of the repo
                if head not in stems and not any(ROOT.glob(f"[!.]*/**/{head}.py")):
                    missing.append(f"{p.relative_to(ROOT)}: {head}{rest}")
            elif (
                head in stems
                and head not in _NOT_MODULES
                and not rest.endswith((".md", ".html", ".json"))
            ):
                if not any(_resolves(mod + rest) for mod in stems[head]):
                    missing.append(f"{p.relative_to(ROOT)}: {head}{rest}")
        for m in sorted(set(_SHORT_DOTTED.findall(text))):
            if m.endswith((".md", ".html", ".json")):  # the report's output files
                continue
            if not _resolves("fault_tolerant_design." + m):
                missing.append(f"{p.relative_to(ROOT)}: {m}")
        for m in sorted(set(_SHORT_FILE.findall(text))):
            if m.endswith("/NAME") or m.endswith("cmd_NAME"):
                continue
            if not ((PACKAGE / (m + ".py")).exists() or (PACKAGE / m).is_dir()):
                missing.append(f"{p.relative_to(ROOT)}: {m}")
    assert not missing, "stale module paths in the docs:\n" + "\n".join(missing)


_ISSUE = re.compile(r"\bissues? #?\d+", re.I)


def test_no_tracker_numbers():
    """Docstrings and guides cite the reference's sections and the docs, never "issue N"."""
    found = [f"{p.relative_to(ROOT)}" for p in PAGES if _ISSUE.search(p.read_text())]
    for f in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
                doc = ast.get_docstring(node) or ""
                if _ISSUE.search(doc):
                    found.append(f"{f.relative_to(ROOT)}: {getattr(node, 'name', '<module>')}")
    assert not found, "tracker numbers in docstrings or docs:\n" + "\n".join(found)
