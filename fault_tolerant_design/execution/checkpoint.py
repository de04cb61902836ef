"""Checkpoints of chunked Monte Carlo runs: one atomic, checksummed file per finished chunk.

A checkpoint directory holds ``run.json`` (the job name, seed, chunking, parameters and code
version of the run, and ``run_sha256``, the digest of all of them: :func:`run_digest`) and
``chunk-NNNNNN.bin`` per finished chunk. A chunk file is

``FTDCHUNK2 <run sha256 hex> <sha256 hex>\\n`` followed by an ``.npz`` archive of the partial
result's arrays,

where the checksum covers the run digest, the chunk index and the archive. A truncated, altered
or renamed file fails its checksum and its chunk is recomputed instead of trusted; an intact
chunk of another run (another seed, parameters or code, copied in by hand) carries another run
digest and the resume is refused, naming the files: it is a mixed-up directory, not damage, and
only the user knows which run they meant. ``run.json`` itself is schema-checked on resume.
Every file is written atomically (:mod:`fault_tolerant_design.io`): a run killed at any instant
leaves only complete files, so a resumed run never loses or double-counts a sample.
"""

from __future__ import annotations

import functools
import hashlib
import io
import json
import os
import re
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.execution.job import Partial
from fault_tolerant_design.io import (
    atomic_write_bytes,
    atomic_write_json,
    check_output_dir,
    to_jsonable,
)

__all__ = ["CheckpointStore", "check_checkpoint_dir", "code_version", "run_digest"]

_MAGIC = b"FTDCHUNK2 "
_MANIFEST = "run.json"
_CHUNK_RE = re.compile(r"^chunk-(\d{6,})\.bin$")


@functools.cache
def code_version() -> str:
    """The package version plus a digest of its Python sources (``"0.1.0+<12 hex>"``).

    Two installations compute the same chunk identically only if they run the same code, so a
    checkpoint records this string and a resume (or a Dask worker) with another is refused.
    """
    from importlib.metadata import PackageNotFoundError, version

    try:
        release = version("fault_tolerant_design")
    except PackageNotFoundError:  # a source tree on sys.path, not installed
        release = "source"
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return f"{release}+{h.hexdigest()[:12]}"


def run_digest(manifest: dict[str, Any]) -> str:
    """SHA-256 (hex) of a run's identity: its manifest as canonical JSON, ``run_sha256`` excluded.

    The manifest holds the job name, seed, chunking, parameters (with the ``*_sha256``
    fingerprints of the job's data, :func:`~fault_tolerant_design.execution.job.arrays_sha256`)
    and :func:`code_version`, so two runs share a digest only if every chunk of one is the same
    chunk of the other.

    Args:
        manifest: The run's identity (JSON-serialisable).

    Returns:
        64 hex digits.
    """
    m = {k: v for k, v in to_jsonable(manifest).items() if k != "run_sha256"}
    text = json.dumps(m, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def _digest(run: str, index: int, payload: bytes) -> str:
    return hashlib.sha256(f"{run}\n{index}\n".encode() + payload).hexdigest()


#: The keys of ``run.json`` and their types (``run_sha256`` is optional for the schema).
_SCHEMA: dict[str, type] = {
    "job": str,
    "seed": int,
    "n_chunks": int,
    "units": list,
    "params": dict,
    "code_version": str,
}


_JSON_TYPES = {
    list: "array",
    str: "string",
    type(None): "null",
    int: "number",
    float: "number",
    bool: "boolean",
}


def _check_manifest(old: Any, path: Path) -> dict[str, Any]:
    """``old`` if it has the shape of a ``run.json``, else one-line InputFileError."""

    def bad(why: str) -> InputFileError:
        return InputFileError(
            f"{str(path)!r} is not a checkpoint manifest ({why}); resume a directory written "
            "by --checkpoint",
            str(path),
        )

    if not isinstance(old, dict):
        raise bad(f"a JSON {_JSON_TYPES.get(type(old), type(old).__name__)}, not an object")
    missing = [k for k in _SCHEMA if k not in old]
    if missing:
        raise bad("missing " + ", ".join(missing))
    for key, kind in _SCHEMA.items():
        v = old[key]
        if not isinstance(v, kind) or isinstance(v, bool):
            raise bad(f"{key} is {type(v).__name__}, not {kind.__name__}")
    units = old["units"]
    if old["seed"] < 0 or old["n_chunks"] < 1 or len(units) != old["n_chunks"]:
        raise bad("seed, n_chunks and units do not agree")
    if not all(isinstance(u, int) and not isinstance(u, bool) and u >= 1 for u in units):
        raise bad("units are not positive integers")
    digest = old.get("run_sha256")
    if digest is not None and (not isinstance(digest, str) or digest != run_digest(old)):
        raise bad("run_sha256 does not match its contents")
    return old


def _read_manifest(d: Path) -> dict[str, Any]:
    path = d / _MANIFEST
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputFileError(
            f"no checkpoint to resume in {str(d)!r} ({_MANIFEST} missing)", str(d)
        ) from None
    except IsADirectoryError:
        raise InputFileError(f"cannot read {str(path)!r}: it is a directory", str(path)) from None
    except (OSError, ValueError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise InputFileError(f"cannot read {str(path)!r}: {why}", str(path)) from None
    try:
        raw = json.loads(text)
    except (ValueError, RecursionError) as exc:
        why = " ".join(str(exc).split())[:120] if not isinstance(exc, RecursionError) else "nested"
        raise InputFileError(f"cannot read {str(path)!r}: not JSON ({why})", str(path)) from None
    return _check_manifest(to_jsonable(raw), path)  # NaN, inf: null


def check_checkpoint_dir(
    checkpoint: str | os.PathLike[str] | None, resume: str | os.PathLike[str] | None
) -> None:
    """Refuse, before any work and in milliseconds, a checkpoint that cannot be used.

    ``checkpoint`` must be (or be creatable as) a writable directory holding no run yet;
    ``resume`` an existing, writable directory with a well-formed ``run.json``. Writability is
    probed by writing (and removing) a temporary file, as for every output
    (:func:`fault_tolerant_design.io.check_output_dir`). Nothing is created.

    Args:
        checkpoint: ``--checkpoint`` (or ``None``).
        resume: ``--resume`` (or ``None``).

    Raises:
        InputFileError: If the directory is empty, not a directory, not writable, or (resume)
            holds no well-formed checkpoint.
        InvalidArgumentError: If ``checkpoint`` already holds a run.
    """
    if checkpoint is not None:
        d = check_output_dir(checkpoint, "checkpoint directory")
        if (d / _MANIFEST).exists():
            raise _already(d)
    if resume is not None:
        d = check_output_dir(resume, "checkpoint directory")
        if not d.is_dir():
            raise InputFileError(
                f"no checkpoint to resume in {str(d)!r} (no such directory)", str(d)
            )
        _read_manifest(d)


def _already(d: Path) -> InvalidArgumentError:
    return InvalidArgumentError(
        f"checkpoint directory {str(d)!r} already holds a run; resume it with --resume "
        "or choose another directory",
        str(d),
    )


def _differences(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """Human-readable ``key (checkpoint X, this run Y)`` for every differing entry.

    Derived entries (the chunking and ``*_sha256`` fingerprints) are named only when no
    parameter a user sets explains the difference.
    """

    def entry(key: str, a: Any, b: Any) -> str:
        return f"{key} (checkpoint {a!r}, this run {b!r})"

    po, pn = old.get("params", {}), new.get("params", {})
    primary: list[str] = []
    derived: list[str] = []
    for key in ("job", "code_version", "seed"):
        if old.get(key) != new.get(key):
            primary.append(entry(key, old.get(key), new.get(key)))
    for key in sorted(set(po) | set(pn)):
        if po.get(key) != pn.get(key):
            (derived if key.endswith("_sha256") else primary).append(
                entry(key, po.get(key), pn.get(key))
            )
    for key in ("n_chunks", "units"):
        if old.get(key) != new.get(key):
            derived.append(entry(key, old.get(key), new.get(key)))
    return primary or derived


class CheckpointStore:
    """The chunk files of one run in a directory (see the module docstring).

    Use :meth:`create` for a new run and :meth:`resume` to continue one.
    """

    def __init__(self, directory: Path, manifest: dict[str, Any]) -> None:
        self.directory = directory
        self.manifest = manifest
        self._run = run_digest(manifest)

    @classmethod
    def create(cls, directory: str | os.PathLike[str], manifest: dict[str, Any]) -> CheckpointStore:
        """Start a checkpoint in ``directory`` (created if missing) and write its manifest.

        Args:
            directory: A new or empty directory.
            manifest: The run's identity (JSON-serialisable).

        Returns:
            The store.

        Raises:
            InvalidArgumentError: If ``directory`` already holds a run (use resume).
            InputFileError: If the directory cannot be created or written.
        """
        d = check_output_dir(directory, "checkpoint directory")
        if (d / _MANIFEST).exists():
            raise _already(d)
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputFileError(f"cannot create {str(d)!r}: {exc.strerror}", str(d)) from None
        m = to_jsonable(manifest)
        m["run_sha256"] = run_digest(m)
        atomic_write_json(d / _MANIFEST, m)
        return cls(d, m)

    @classmethod
    def resume(cls, directory: str | os.PathLike[str], manifest: dict[str, Any]) -> CheckpointStore:
        """Open the checkpoint in ``directory`` for a run with identity ``manifest``.

        Args:
            directory: A directory written by :meth:`create`.
            manifest: This run's identity; must equal the recorded one.

        Returns:
            The store.

        Raises:
            InvalidArgumentError: If the recorded run differs (the message names every
                differing parameter with both values).
            InputFileError: If the directory holds no readable, well-formed checkpoint.
        """
        d = Path(directory)
        old = _read_manifest(d)
        new = to_jsonable(manifest)
        new["run_sha256"] = run_digest(new)
        diff = _differences(old, new)
        if diff:
            raise InvalidArgumentError(
                f"cannot resume {str(d)!r}: this run differs in " + "; ".join(diff),
                diff,
            )
        return cls(d, new)

    @property
    def run_sha256(self) -> str:
        """The digest binding this store's chunk files to its run (:func:`run_digest`)."""
        return self._run

    def path(self, index: int) -> Path:
        """File of chunk ``index``."""
        return self.directory / f"chunk-{index:06d}.bin"

    def save(self, index: int, partial: Partial) -> None:
        """Write chunk ``index`` atomically with its checksum.

        Raises:
            InputFileError: If the file cannot be written.
        """
        buf = io.BytesIO()
        np.savez(buf, **partial)  # type: ignore[arg-type]
        payload = buf.getvalue()
        run = self.run_sha256
        header = _MAGIC + f"{run} {_digest(run, index, payload)}".encode() + b"\n"
        atomic_write_bytes(self.path(index), header + payload)

    def load(self, index: int) -> Partial | None:
        """Chunk ``index`` if its file exists and passes its checksum, else ``None``.

        Raises:
            InputFileError: If the file exists but cannot be read.
        """
        return self._read(index, self.path(index))[0]

    def load_all(self, n_chunks: int) -> tuple[dict[int, Partial], tuple[int, ...]]:
        """Every valid chunk below ``n_chunks`` and the indices of corrupt chunk files.

        Raises:
            InputFileError: If a chunk file exists but cannot be read.
            InvalidArgumentError: If an intact chunk file belongs to another run (another
                seed, parameters or code): the message names the files.
        """
        good: dict[int, Partial] = {}
        bad: list[int] = []
        foreign: list[str] = []
        try:
            entries = sorted(self.directory.iterdir())
        except OSError as exc:
            d = str(self.directory)
            raise InputFileError(f"cannot read {d!r}: {exc.strerror}", d) from None
        for p in entries:
            m = _CHUNK_RE.match(p.name)
            if m is None or int(m.group(1)) >= n_chunks:
                continue
            i = int(m.group(1))
            part, state = self._read_state(i, p)
            if part is not None:
                good[i] = part
            elif state == "corrupt":
                bad.append(i)
            elif state == "foreign":
                foreign.append(p.name)
        if foreign:
            shown = ", ".join(foreign[:5]) + (
                f" and {len(foreign) - 5} more" if len(foreign) > 5 else ""
            )
            raise InvalidArgumentError(
                f"cannot resume {str(self.directory)!r}: chunk files {shown} belong to another "
                "run (another seed, parameters or code); remove them or resume the directory "
                "of that run",
                foreign,
            )
        return good, tuple(bad)

    def _read(self, index: int, path: Path) -> tuple[Partial | None, bool]:
        part, state = self._read_state(index, path)
        return part, state != "missing" and part is None

    def _read_state(self, index: int, path: Path) -> tuple[Partial | None, str]:
        """``(partial or None, "ok" | "missing" | "corrupt" | "foreign")``."""
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            return None, "missing"
        except OSError as exc:
            raise InputFileError(f"cannot read {str(path)!r}: {exc.strerror}", str(path)) from None
        head, sep, payload = data.partition(b"\n")
        if not sep or not head.startswith(_MAGIC):
            return None, "corrupt"
        run, _, check = head[len(_MAGIC) :].decode("ascii", "replace").partition(" ")
        if check != _digest(run, index, payload):
            return None, "corrupt"
        if run != self.run_sha256:
            return None, "foreign"
        try:
            with np.load(io.BytesIO(payload), allow_pickle=False) as z:
                return {k: z[k] for k in z.files}, "ok"
        except (ValueError, OSError, zipfile.BadZipFile):
            return None, "corrupt"
