"""Count bare ``Any`` in the public signatures of a package.

Usage: python3 any_count.py [PACKAGE_DIR] [-v]   (default: ./fault_tolerant_design)

Public: a module-level function/class, or a method/field of a public class, whose name does not
start with ``_`` (dunders such as ``__init__``/``__call__`` of public classes count as public).
Nested functions are not counted. Signature slots: each parameter (incl. ``*args``/``**kwargs``),
the return annotation, and each annotated field (``AnnAssign``) of a public class body.
A slot is *bare Any* when its annotation is ``Any`` itself or a union with ``Any`` as a member
(``Any | None``, ``Optional[Any]``); ``dict[str, Any]`` and other ``Any`` nested in a generic are
not bare and are counted separately as "nested". Quoted annotations are parsed.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path


def _is_any(node: ast.expr) -> bool:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        try:
            node = ast.parse(node.value, mode="eval").body
        except SyntaxError:
            return False
    if isinstance(node, ast.Name):
        return node.id == "Any"
    if isinstance(node, ast.Attribute):
        return node.attr == "Any"
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.BitOr):
        return _is_any(node.left) or _is_any(node.right)
    if isinstance(node, ast.Subscript) and getattr(
        node.value, "id", getattr(node.value, "attr", "")
    ) in (
        "Optional",
        "Union",
    ):
        s = node.slice
        return any(_is_any(e) for e in (s.elts if isinstance(s, ast.Tuple) else [s]))
    return False


def _has_any(node: ast.expr) -> bool:
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        try:
            node = ast.parse(node.value, mode="eval").body
        except SyntaxError:
            return False
    return any(
        (isinstance(n, ast.Name) and n.id == "Any")
        or (isinstance(n, ast.Attribute) and n.attr == "Any")
        for n in ast.walk(node)
    )


def _public(name: str) -> bool:
    return not name.startswith("_") or (name.startswith("__") and name.endswith("__"))


def _slots(fn: ast.FunctionDef | ast.AsyncFunctionDef):
    a = fn.args
    for arg in [*a.posonlyargs, *a.args, *a.kwonlyargs]:
        yield arg.arg, arg.annotation
    if a.vararg:
        yield "*" + a.vararg.arg, a.vararg.annotation
    if a.kwarg:
        yield "**" + a.kwarg.arg, a.kwarg.annotation
    yield "return", fn.returns


def scan(path: Path, rel: str):
    tree = ast.parse(path.read_text(), str(path))
    out = []

    def visit(body, prefix: str, in_class: bool) -> None:
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and _public(node.name):
                for slot, ann in _slots(node):
                    if ann is not None:
                        out.append((f"{rel}:{node.lineno} {prefix}{node.name}({slot})", ann))
            elif isinstance(node, ast.ClassDef) and _public(node.name):
                visit(node.body, f"{prefix}{node.name}.", True)
            elif in_class and isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                if _public(node.target.id):
                    out.append((f"{rel}:{node.lineno} {prefix}{node.target.id}", node.annotation))
            elif isinstance(node, ast.If):  # e.g. version switches at module level
                visit(node.body + node.orelse, prefix, in_class)

    visit(tree.body, "", False)
    return out


def main() -> None:
    args = [a for a in sys.argv[1:] if a != "-v"]
    root = Path(args[0] if args else "fault_tolerant_design")
    bare, nested = [], []
    for p in sorted(root.rglob("*.py")):
        for where, ann in scan(p, str(p.relative_to(root.parent))):
            if _is_any(ann):
                bare.append(f"{where}: {ast.unparse(ann)}")
            elif _has_any(ann):
                nested.append(f"{where}: {ast.unparse(ann)}")
    if "-v" in sys.argv:
        print("\n".join(bare))
        print("--- nested ---")
        print("\n".join(nested))
    kw = sum("(**" in b or "(*" in b for b in bare)
    print(
        f"bare Any in public signatures: {len(bare)} (of which *args/**kwargs: {kw}); nested Any: {len(nested)}"
    )


if __name__ == "__main__":
    main()
