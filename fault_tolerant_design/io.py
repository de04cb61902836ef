"""Atomic file output: write to a temporary file beside the target, then rename over it."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from fault_tolerant_design.errors import InputFileError

__all__ = ["atomic_write_bytes", "atomic_write_json", "atomic_write_text"]


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (no half-written file is ever visible).

    Args:
        path: Destination file.
        data: Content.

    Returns:
        The destination path.

    Raises:
        InputFileError: If the destination directory does not exist or is not writable.
    """
    dest = Path(path)
    directory = dest.parent if str(dest.parent) else Path(".")
    if not directory.is_dir():
        raise InputFileError(
            f"cannot write {str(dest)!r}: directory {str(directory)!r} does not exist", str(dest)
        )
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=directory)
    except OSError as exc:
        raise InputFileError(f"cannot write {str(dest)!r}: {exc.strerror}", str(dest)) from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, dest)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise InputFileError(f"cannot write {str(dest)!r}: {exc.strerror}", str(dest)) from None
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return dest


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically. See :func:`atomic_write_bytes`.

    Args:
        path: Destination file.
        text: Content.

    Returns:
        The destination path.

    Raises:
        InputFileError: If the destination cannot be written.
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike[str], obj: Any, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON (sorted keys for reproducibility) atomically.

    Args:
        path: Destination file.
        obj: JSON-serialisable object.
        indent: Indentation.

    Returns:
        The destination path.

    Raises:
        InputFileError: If the destination cannot be written.
    """
    return atomic_write_text(path, json.dumps(obj, indent=indent, sort_keys=True) + "\n")
