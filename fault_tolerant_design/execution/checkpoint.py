"""Checkpoints of chunked Monte Carlo runs: one atomic, checksummed file per finished chunk.

A checkpoint directory holds ``run.json`` (the job name, seed, chunking, parameters and code
version of the run) and ``chunk-NNNNNN.bin`` per finished chunk. A chunk file is

``FTDCHUNK1 <sha256 hex>\\n`` followed by an ``.npz`` archive of the partial result's arrays,

where the checksum covers the chunk index and the archive, so a truncated, altered or renamed
file is detected and its chunk recomputed instead of trusted. Every file is written atomically
(:mod:`fault_tolerant_design.io`): a run killed at any instant leaves only complete files, so a
resumed run never loses or double-counts a sample.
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
from fault_tolerant_design.io import atomic_write_bytes, atomic_write_json, to_jsonable

__all__ = ["CheckpointStore", "code_version"]

_MAGIC = b"FTDCHUNK1 "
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


def _digest(index: int, payload: bytes) -> str:
    return hashlib.sha256(f"{index}\n".encode() + payload).hexdigest()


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
        d = Path(directory)
        if (d / _MANIFEST).exists():
            raise InvalidArgumentError(
                f"checkpoint directory {str(d)!r} already holds a run; resume it with --resume "
                "or choose another directory",
                str(d),
            )
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputFileError(f"cannot create {str(d)!r}: {exc.strerror}", str(d)) from None
        m = to_jsonable(manifest)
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
            InputFileError: If the directory holds no readable checkpoint.
        """
        d = Path(directory)
        path = d / _MANIFEST
        try:
            old = to_jsonable(json.loads(path.read_text(encoding="utf-8")))  # NaN, inf: null
        except FileNotFoundError:
            raise InputFileError(
                f"no checkpoint to resume in {str(d)!r} ({_MANIFEST} missing)", str(d)
            ) from None
        except (OSError, ValueError) as exc:
            raise InputFileError(f"cannot read {str(path)!r}: {exc}", str(path)) from None
        new = to_jsonable(manifest)
        diff = _differences(old, new)
        if diff:
            raise InvalidArgumentError(
                f"cannot resume {str(d)!r}: this run differs in " + "; ".join(diff),
                diff,
            )
        return cls(d, new)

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
        header = _MAGIC + _digest(index, payload).encode() + b"\n"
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
        """
        good: dict[int, Partial] = {}
        bad: list[int] = []
        for p in sorted(self.directory.iterdir()):
            m = _CHUNK_RE.match(p.name)
            if m is None or int(m.group(1)) >= n_chunks:
                continue
            i = int(m.group(1))
            part, corrupt = self._read(i, p)
            if part is not None:
                good[i] = part
            elif corrupt:
                bad.append(i)
        return good, tuple(bad)

    def _read(self, index: int, path: Path) -> tuple[Partial | None, bool]:
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            return None, False
        except OSError as exc:
            raise InputFileError(f"cannot read {str(path)!r}: {exc.strerror}", str(path)) from None
        head, sep, payload = data.partition(b"\n")
        if not sep or not head.startswith(_MAGIC):
            return None, True
        if head[len(_MAGIC) :].decode("ascii", "replace") != _digest(index, payload):
            return None, True
        try:
            with np.load(io.BytesIO(payload), allow_pickle=False) as z:
                return {k: z[k] for k in z.files}, False
        except (ValueError, OSError, zipfile.BadZipFile):
            return None, True
