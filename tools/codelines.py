"""Code lines of a package: excluding docstrings, comments and blank lines."""

import ast
import io
import sys
import tokenize
from pathlib import Path


def code_lines(path: Path) -> int:
    src = path.read_text()
    tree = ast.parse(src)
    doc_lines = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if (
                body
                and isinstance(body[0], ast.Expr)
                and isinstance(getattr(body[0], "value", None), ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                doc_lines.update(range(body[0].lineno, body[0].end_lineno + 1))
    lines = set()
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type in (
            tokenize.COMMENT,
            tokenize.NL,
            tokenize.NEWLINE,
            tokenize.INDENT,
            tokenize.DEDENT,
            tokenize.ENDMARKER,
        ):
            continue
        for l in range(tok.start[0], tok.end[0] + 1):
            lines.add(l)
    return len(lines - doc_lines)


root = Path(sys.argv[1] if len(sys.argv) > 1 else "fault_tolerant_design")
total = sum(code_lines(p) for p in root.rglob("*.py"))
phys = sum(len(p.read_text().splitlines()) for p in root.rglob("*.py"))
print(f"code lines {total}, physical lines {phys}, files {len(list(root.rglob('*.py')))}")
