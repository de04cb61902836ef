"""Where numba keeps its compiled kernels: beside the sources, or in the user's cache directory.

numba caches a ``cache=True`` kernel in the ``__pycache__`` beside its module. When the
installed package cannot be written (a system-wide install, a read-only image), the cache goes
to ``$XDG_CACHE_HOME/fault_tolerant_design/numba`` (default ``~/.cache/...``), or, if that cannot
be created either, to a private ``fault_tolerant_design-numba-<uid>`` in the temporary directory,
so that the kernels are compiled once per user, not on every run. A ``NUMBA_CACHE_DIR`` the
user set is always kept. Every kernel module gets numba from :func:`load_numba`, which runs
:func:`use_user_cache_if_needed` before the first ``import numba``; importing the package does
nothing.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from collections.abc import MutableMapping
from pathlib import Path
from types import ModuleType

__all__ = ["cache_candidates", "load_numba", "package_writable", "use_user_cache_if_needed"]

_PACKAGE = Path(__file__).resolve().parents[1]  # fault_tolerant_design/


def package_writable(package: Path = _PACKAGE) -> bool:
    """Whether numba can write its cache beside the kernels' sources (``__pycache__``)."""
    target = package / "__pycache__"
    where = target if target.is_dir() else package
    return os.access(where, os.W_OK | os.X_OK)


def cache_candidates(environ: MutableMapping[str, str] = os.environ) -> list[Path]:
    """The user cache directories to try, best first."""
    base = environ.get("XDG_CACHE_HOME", "").strip()
    root = Path(base) if base and os.path.isabs(base) else Path.home() / ".cache"
    uid = os.getuid() if hasattr(os, "getuid") else 0
    return [
        root / "fault_tolerant_design" / "numba",
        Path(tempfile.gettempdir()) / f"fault_tolerant_design-numba-{uid}",
    ]


def _usable(d: Path, private: bool) -> bool:
    try:
        d.mkdir(parents=True, exist_ok=True, mode=0o700)
        st = d.stat()
        if private and (st.st_uid != os.getuid() or st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)):
            return False  # a shared temporary directory: only our own, private one
        return os.access(d, os.W_OK | os.X_OK)
    except (OSError, RuntimeError):
        return False


def use_user_cache_if_needed(
    environ: MutableMapping[str, str] = os.environ, *, writable: bool | None = None
) -> Path | None:
    """Point numba's cache at the user's cache directory if the package cannot be written.

    Args:
        environ: The environment to read and set ``NUMBA_CACHE_DIR`` in.
        writable: Whether the package is writable (default: :func:`package_writable`).

    Returns:
        The directory chosen, or ``None`` if nothing was changed (the package is writable,
        ``NUMBA_CACHE_DIR`` is set already, or no candidate can be written).
    """
    if environ.get("NUMBA_CACHE_DIR"):
        return None
    try:
        if package_writable() if writable is None else writable:
            return None
        candidates = cache_candidates(environ)
    except (OSError, RuntimeError, KeyError):
        return None
    for i, d in enumerate(candidates):
        if _usable(d, private=i > 0):
            environ["NUMBA_CACHE_DIR"] = str(d)
            config = sys.modules.get("numba.core.config")  # numba imported already
            if config is not None:
                config.CACHE_DIR = str(d)  # type: ignore[attr-defined]
            return d
    return None


def load_numba() -> ModuleType:
    """numba, imported after its cache directory is chosen (:func:`use_user_cache_if_needed`)."""
    if "numba" not in sys.modules:
        use_user_cache_if_needed()
    import numba

    return numba
