"""MkDocs hook: the package's docstrings cite objects with Sphinx roles (``:func:`name```).

mkdocstrings renders Markdown, so a role arrives as ``:func:<code>name</code>``. This hook drops
the role; a full dotted path (``fault_tolerant_design.x.y``, ``~`` shows its last part only)
becomes an optional cross-reference, which autorefs turns into a link when the object has a page
and leaves as code otherwise (never a warning). A paragraph ending in reST's literal-block marker
``::`` ends in one colon.
"""

from __future__ import annotations

import re
from typing import Any

_ROLE = re.compile(r":(?:func|class|mod|meth|data|attr|exc|obj|const):<code>(~?)([^<]+)</code>")


def _replace(match: re.Match[str]) -> str:
    tilde, target = match.group(1), match.group(2)
    title = target.rsplit(".", 1)[-1] if tilde else target
    if target.startswith("fault_tolerant_design."):
        return f'<autoref identifier="{target}" optional><code>{title}</code></autoref>'
    return f"<code>{title}</code>"


def on_page_content(html: str, **kwargs: Any) -> str:
    """Rewrite every Sphinx role of a rendered page (see the module docstring)."""
    return _ROLE.sub(_replace, html).replace("::</p>", ":</p>")
