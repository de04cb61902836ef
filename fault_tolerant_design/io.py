"""Atomic file output: write to a temporary file beside the target, then rename over it.

The temporary file is ``.NAME.PID.XXXXXXXX.tmp`` in the target's directory. A process killed
mid-write (SIGKILL, power loss) leaves it behind; the next write of the same target removes the
temporary files of that pattern whose process is gone. :func:`check_output_file` and
:func:`check_output_dir` tell before any work whether an output can be written at all.

Only regular files are written. A target that exists and is not a regular file -- a device node
(``/dev/null``), a FIFO, a socket, or a symlink resolving to one (``/proc/self/fd/1``) -- is
refused, never replaced by the rename and never written through. A path longer than the file
system allows (a name over ``NAME_MAX`` bytes, the whole over ``PATH_MAX``) is refused by
:func:`check_path`, which every check and write applies first. Every failure is an
:class:`~fault_tolerant_design.errors.InputFileError` naming the path and the reason.

:func:`captured_stderr` runs native code (urdfdom, Pinocchio's C++) with file descriptor 2
redirected into a buffer, so that its own lines never reach the user's terminal.

JSON. :func:`to_jsonable` is the one JSON policy of every output (``--json``, ``results.json``,
checkpoint manifests): plain Python values, non-finite floats as ``null``, so the text is strict
JSON (RFC 8259) that any parser reads.

Input files. :func:`read_input_bytes` and :func:`read_input_json` are the one reader of the small
files a user hands in (URDFs, sidecars, ``--limits``): only a regular file is opened (a FIFO, a
device such as ``/dev/zero`` or a directory is refused before reading, and the file is opened
non-blocking so one swapped in cannot hang), at most ``max_bytes`` are read, and JSON is UTF-8
text whose integers have at most :data:`MAX_JSON_DIGITS` digits and whose nesting fits the
interpreter. Every failure is one :class:`~fault_tolerant_design.errors.InputFileError`.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import stat
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path, PurePath
from typing import Any

import numpy as np

from fault_tolerant_design.errors import InputFileError

__all__ = [
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "captured_stderr",
    "check_output_dir",
    "check_output_file",
    "check_path",
    "read_input_bytes",
    "read_input_json",
    "remove_stale_temporaries",
    "short_path",
    "to_jsonable",
]


def to_jsonable(obj: Any) -> Any:
    """``obj`` as plain JSON values, the same for every output of the toolkit.

    Dicts keep their order with keys as text (``True``/``False``/``None`` spelt ``true``,
    ``false``, ``null`` as :func:`json.dumps` spells them; other keys by ``str``); lists, tuples
    and numpy arrays become lists; numpy scalars the Python scalar; paths their text; NaN and
    +-inf become ``None`` (``null``: strict JSON has no non-finite numbers).

    Args:
        obj: Nested dicts, lists, tuples, arrays, scalars, strings, paths and ``None``.

    Returns:
        The converted object; ``json.loads(json.dumps(result)) == result``.

    Raises:
        TypeError: For any other object (e.g. a dataclass: convert it with its ``to_dict``).
    """
    if isinstance(obj, dict):
        return {_json_key(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, PurePath):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _json_key(key: object) -> str:
    if isinstance(key, np.generic):
        key = key.item()
    if key is None or isinstance(key, bool):
        return json.dumps(key)
    return str(key)


#: Most digits of an integer in a JSON input file (a longer one is refused, not converted).
MAX_JSON_DIGITS = 100

_FILE_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _not_regular(mode: int) -> str | None:
    if stat.S_ISREG(mode):
        return None
    return next((name for test, name in _FILE_KINDS if test(mode)), "not a regular file")


def short_path(path: str) -> str:
    """A path for a message: a very long one shortened (its length named)."""
    return path if len(path) <= 200 else f"{path[:120]}...{path[-40:]} ({len(path)} characters)"


def read_input_bytes(path: str | os.PathLike[str], what: str, max_bytes: int) -> bytes:
    """The bytes of a small input file, read only if it is a regular file of at most
    ``max_bytes`` bytes.

    Args:
        path: The file.
        what: What the file is, for messages (``"limits file"``).
        max_bytes: The largest size read [bytes].

    Returns:
        The file's content.

    Raises:
        InputFileError: If the path is empty, does not exist, is not a regular file (a FIFO, a
            device, a directory), is larger than ``max_bytes`` or cannot be read.
    """
    s = os.fspath(path) if isinstance(path, (str, os.PathLike)) else None
    if not isinstance(s, str) or not s.strip() or "\0" in s:
        raise InputFileError(f"{what} must be a file path; got {path!r}", path)
    label = short_path(s)
    try:
        kind = _not_regular(os.stat(s).st_mode)
        if kind is not None:
            raise InputFileError(f"{what} {label!r} is {kind}; give a regular file", s)
        fd = os.open(s, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
        try:
            st = os.fstat(fd)
            kind = _not_regular(st.st_mode)  # replaced between the two looks
            if kind is not None:
                raise InputFileError(f"{what} {label!r} is {kind}; give a regular file", s)
            if st.st_size > max_bytes:
                raise InputFileError(
                    f"{what} {label!r} is larger than {max_bytes} bytes ({st.st_size} bytes)", s
                )
            with os.fdopen(os.dup(fd), "rb") as fh:
                data = fh.read(max_bytes + 1)
        finally:
            os.close(fd)
    except InputFileError:
        raise
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or " ".join(str(exc).split())[:200]
        raise InputFileError(f"cannot read {what} {label!r}: {reason}", s) from None
    if len(data) > max_bytes:  # it grew while being read
        raise InputFileError(f"{what} {label!r} is larger than {max_bytes} bytes", s)
    return data


def _json_int(text: str) -> int:
    digits = len(text.lstrip("-"))
    if digits > MAX_JSON_DIGITS:
        raise InputFileError(
            f"an integer with {digits} digits ({text[:12]}...); at most {MAX_JSON_DIGITS} digits",
            text[:40],
        )
    return int(text)


def read_input_json(path: str | os.PathLike[str], what: str, max_bytes: int = 1 << 20) -> Any:
    """The JSON value of a small input file (read with :func:`read_input_bytes`).

    Args:
        path: The file.
        what: What the file is, for messages (``"limits file"``).
        max_bytes: The largest size read [bytes] (default 1 MiB).

    Returns:
        The parsed value (``NaN`` and ``Infinity`` are read as floats; callers check finiteness).

    Raises:
        InputFileError: If the file cannot be read (see :func:`read_input_bytes`), is not UTF-8
            text, not JSON, nested too deeply or holds an integer of more than
            :data:`MAX_JSON_DIGITS` digits.
    """
    s = os.fspath(path)
    label = short_path(s)
    data = read_input_bytes(path, what, max_bytes)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputFileError(
            f"{what} {label!r} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})",
            s,
        ) from None
    try:
        return json.loads(text, parse_int=_json_int)
    except InputFileError as exc:
        raise InputFileError(f"{what} {label!r} holds {exc}", s) from None
    except RecursionError:
        raise InputFileError(f"{what} {label!r} is nested too deeply to be read", s) from None
    except json.JSONDecodeError as exc:
        raise InputFileError(
            f"{what} {label!r} is not JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})", s
        ) from None
    except ValueError as exc:  # pragma: no cover - json raises JSONDecodeError
        raise InputFileError(f"{what} {label!r} is not JSON: {exc}", s) from None


def _limit(name: str, default: int) -> int:
    try:
        return int(os.pathconf("/", name))
    except (OSError, ValueError):  # pragma: no cover - every POSIX system answers
        return default


NAME_MAX = _limit("PC_NAME_MAX", 255)
"""The longest file name (one path component) in bytes (``pathconf("/", NAME_MAX)``)."""
PATH_MAX = _limit("PC_PATH_MAX", 4096)
"""The longest path in bytes (``pathconf("/", PATH_MAX)``)."""


def check_path(path: str | os.PathLike[str] | None, what: str = "path") -> Path:
    """``path`` as a :class:`~pathlib.Path` if the operating system can name it at all.

    Args:
        path: A path given by the user (to read or to write).
        what: Its description in messages (e.g. ``"--urdf"``).

    Returns:
        The path.

    Raises:
        InputFileError: If ``path`` is not a path, is empty, contains a NUL byte, cannot be
            encoded for the file system, or has a component longer than :data:`NAME_MAX` bytes
            or is longer than :data:`PATH_MAX` bytes (``ENAMETOOLONG``).
    """
    if path is None or not isinstance(path, (str, os.PathLike)):
        raise InputFileError(f"{what} must be a path; got {path!r}", path)
    s = os.fspath(path)
    if not isinstance(s, str) or not s.strip():
        raise InputFileError(f"{what} is an empty path; give a name", s)
    if "\0" in s:
        raise InputFileError(f"{what} {s!r} contains a NUL byte", s)
    try:
        raw = os.fsencode(s)
    except UnicodeError:
        raise InputFileError(f"{what} {s!r} cannot be encoded for the file system", s) from None
    shown = s if len(s) <= 80 else s[:60] + "..." + s[-17:]
    longest = max(len(c) for c in raw.split(b"/"))
    if longest > NAME_MAX:
        raise InputFileError(
            f"{what} {shown!r}: a file name is {longest} bytes long, the file system allows "
            f"{NAME_MAX}",
            s,
        )
    if len(raw) >= PATH_MAX:
        raise InputFileError(
            f"{what} {shown!r} is {len(raw)} bytes long, the file system allows {PATH_MAX - 1}",
            s,
        )
    return Path(s)


def _nonempty(path: str | os.PathLike[str] | None, what: str) -> Path:
    return check_path(path, what)


def _kind(p: Path, what: str) -> str | None:
    """``None`` if nothing is at ``p`` (or a dangling symlink), else ``"file"``, ``"dir"`` or
    the name of a special file that must never be written through."""
    try:
        mode = os.stat(p).st_mode  # follows symlinks: /proc/self/fd/1 is what it points at
    except FileNotFoundError:
        return None
    except OSError as exc:
        if exc.errno in (errno.ENOTDIR, errno.ELOOP):
            return None if exc.errno == errno.ENOTDIR else "loop"
        raise InputFileError(f"cannot write {what} {str(p)!r}: {exc.strerror}", str(p)) from None
    name = _not_regular(mode)  # the one naming of file kinds, as for inputs
    return "file" if name is None else "dir" if name == "a directory" else name


def _refuse_special(p: Path, kind: str | None, what: str, hint: str = "a file name") -> None:
    if kind == "loop":
        raise InputFileError(f"cannot write {what} {str(p)!r}: a loop of symbolic links", str(p))
    if kind not in (None, "file", "dir"):
        via = f" (a link to {os.path.realpath(p)!r})" if os.path.islink(p) else ""
        raise InputFileError(
            f"cannot write {what} {str(p)!r}: it is {kind}{via}; only regular files and "
            f"directories are written (give {hint})",
            str(p),
        )


def _existing_ancestor(p: Path, what: str) -> Path:
    """The nearest existing ancestor of ``p``; it must be a directory."""
    cur = p.absolute()
    while True:
        cur = cur.parent
        if cur.exists():
            if not cur.is_dir():
                raise InputFileError(
                    f"cannot write {what} {str(p)!r}: {str(cur)!r} is a file", str(p)
                )
            return cur
        if cur == cur.parent:  # pragma: no cover - the root always exists
            return cur


def _probe(directory: Path, what: str, target: Path) -> None:
    try:
        fd, tmp = tempfile.mkstemp(prefix=".ftd-write-check.", dir=directory)
    except OSError as exc:
        raise InputFileError(
            f"cannot write {what} {str(target)!r}: {str(directory)!r} is not writable "
            f"({exc.strerror})",
            str(target),
        ) from None
    os.close(fd)
    os.unlink(tmp)


def check_output_file(path: str | os.PathLike[str], what: str = "output file") -> Path:
    """Check before any work that ``path`` can be written as a file (its directory must exist).

    Args:
        path: The file to be written.
        what: Its description in messages (e.g. ``"--urdf"``).

    Returns:
        The path.

    Raises:
        InputFileError: If the path is empty or too long (:func:`check_path`), is a directory,
            a device node, a FIFO, a socket or a symlink to one, its directory does not exist,
            lies under a file, or is not writable.
    """
    p = _nonempty(path, what)
    kind = _kind(p, what)
    if kind == "dir":
        raise InputFileError(f"cannot write {what} {str(p)!r}: it is a directory", str(p))
    _refuse_special(p, kind, what)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        anc = _existing_ancestor(p, what)
        raise InputFileError(
            f"cannot write {what} {str(p)!r}: directory {str(parent)!r} does not exist "
            f"(nearest existing: {str(anc)!r})",
            str(p),
        )
    _probe(parent, what, p)
    return p


def check_output_dir(path: str | os.PathLike[str], what: str = "output directory") -> Path:
    """Check before any work that ``path`` is, or can be created as, a writable directory.

    Args:
        path: The directory.
        what: Its description in messages (e.g. ``"--out"``).

    Returns:
        The path.

    Raises:
        InputFileError: If the path is empty or too long (:func:`check_path`), is a file or a
            special file, lies under a file, or cannot be written.
    """
    p = _nonempty(path, what)
    kind = _kind(p, what)
    if kind is not None:
        _refuse_special(p, kind, what, "a directory")
        if kind != "dir":
            raise InputFileError(f"cannot write {what} {str(p)!r}: it is a file", str(p))
        _probe(p, what, p)
        return p
    _probe(_existing_ancestor(p, what), what, p)
    return p


def remove_stale_temporaries(path: str | os.PathLike[str]) -> list[Path]:
    """Remove temporaries ``.NAME.PID.*.tmp`` of ``path`` left by writers that no longer run.

    Args:
        path: The target file.

    Returns:
        The removed files.
    """
    dest = Path(path)
    directory = dest.parent if str(dest.parent) else Path(".")
    prefix = f".{dest.name}."
    removed = []
    try:
        candidates = [c for c in directory.iterdir() if c.name.startswith(prefix)]
    except OSError:
        return []
    for c in candidates:
        rest = c.name[len(prefix) :]
        pid_text, _, tail = rest.partition(".")
        if not (c.name.endswith(".tmp") and pid_text.isdigit() and tail):
            continue
        if int(pid_text) != os.getpid() and _alive(int(pid_text)):
            continue
        if int(pid_text) == os.getpid():
            continue  # our own (possibly concurrent thread's) temporary
        try:
            c.unlink()
            removed.append(c)
        except OSError:
            pass
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True
    return True


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (no half-written file is ever visible).

    Stale temporaries of earlier, killed writes of the same target are removed first.

    Args:
        path: Destination file.
        data: Content.

    Returns:
        The destination path.

    Raises:
        InputFileError: If the path is empty or too long, a directory, a device node, a FIFO, a
            socket or a symlink to one (never replaced, never written through), the destination
            directory does not exist or is not writable, or the write fails (e.g. the device is
            full); no partial file remains then.
    """
    dest = _nonempty(path, "output file")
    kind = _kind(dest, "output file")
    if kind == "dir":
        raise InputFileError(f"cannot write {str(dest)!r}: it is a directory", str(dest))
    _refuse_special(dest, kind, "output file")
    directory = dest.parent if str(dest.parent) else Path(".")
    if not directory.is_dir():
        raise InputFileError(
            f"cannot write {str(dest)!r}: directory {str(directory)!r} does not exist", str(dest)
        )
    remove_stale_temporaries(dest)
    try:
        fd, tmp = tempfile.mkstemp(
            prefix=f".{dest.name}.{os.getpid()}.", suffix=".tmp", dir=directory
        )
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


@contextlib.contextmanager
def captured_stderr(limit: int = 4000) -> Iterator[list[str]]:
    """Run the block with file descriptor 2 redirected into a temporary file.

    Native code (urdfdom, Pinocchio's C++ parsers) writes its diagnostics straight to file
    descriptor 2, past ``sys.stderr``; inside this block they are kept instead.

    Args:
        limit: At most this many bytes of the captured output are kept.

    Yields:
        A list that holds, after the block, the captured text (one string, possibly empty).
    """
    out: list[str] = []
    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.flush()
    with tempfile.TemporaryFile() as sink:
        saved = os.dup(2)
        try:
            os.dup2(sink.fileno(), 2)
            yield out
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            out.append(sink.read(limit).decode("utf-8", "replace"))
