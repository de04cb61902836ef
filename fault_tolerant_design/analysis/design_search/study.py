"""The optuna study of a design search: where evaluated candidates are stored and resumed from.

A search stores each evaluated candidate as one finished optuna trial (parameters: the
family's, e.g. ``index`` into a finite pool or the four betas; values: its objectives; user attributes: evaluation
number, batch, fidelity level, values and standard errors as JSON). Its settings are the study's
``config`` attribute; a study is continued only with the same settings. SQLite is the
embedded storage (one file, resumable, copied or shared between machines); without a path the
study lives in memory.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import optuna

from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.io import check_output_file

__all__ = ["STUDY_NAME", "StoredCandidate", "add_candidates", "open_study", "stored_candidates"]

#: The study name inside a storage (one search per storage).
STUDY_NAME = "ftd-optimize"

#: ``(number, params, batch, batch_size, rung, values, se)`` of a stored candidate.
StoredCandidate = tuple[int, dict[str, Any], int, int, int, list[float], list[float | None]]


def _storage_url(path: Path) -> str:
    return "sqlite:///" + str(path.resolve())


def open_study(
    storage: str | os.PathLike[str] | None,
    *,
    resume: bool,
    config: dict[str, Any],
    maximize: Sequence[bool],
) -> tuple[optuna.Study, str | None]:
    """Create or continue the study; ``(study, storage URL or None for memory)``.

    Raises:
        InvalidArgumentError: If ``resume`` has no ``storage``, a new study's file exists, or a
            continued study was run with other settings (the message names the setting).
        InputFileError: If the study file to continue does not exist or is not a study.
    """
    optuna.logging.set_verbosity(optuna.logging.WARNING)  # the library never prints
    directions = [
        optuna.study.StudyDirection.MAXIMIZE if m else optuna.study.StudyDirection.MINIMIZE
        for m in maximize
    ]
    if storage is None:
        if resume:
            raise InvalidArgumentError("resuming needs the study file (storage)", storage)
        study = optuna.create_study(study_name=STUDY_NAME, directions=directions)
        study.set_user_attr("config", config)
        return study, None
    path = Path(storage)
    if resume:
        if not path.is_file():
            raise InputFileError(f"study file {str(path)!r} does not exist", str(path))
        try:
            study = optuna.load_study(study_name=STUDY_NAME, storage=_storage_url(path))
        except (KeyError, ValueError, RuntimeError) as exc:
            raise InputFileError(
                f"{str(path)!r} is not a design-search study: {exc}", str(path)
            ) from None
        _check_config(study.user_attrs.get("config", {}), config, path)
        return study, _storage_url(path)
    if path.exists():
        raise InvalidArgumentError(
            f"study file {str(path)!r} exists; continue it with resume (--resume) or choose "
            "another path",
            str(path),
        )
    check_output_file(path, "study file")
    study = optuna.create_study(
        study_name=STUDY_NAME, storage=_storage_url(path), directions=directions
    )
    study.set_user_attr("config", config)
    return study, _storage_url(path)


def _check_config(stored: dict[str, Any], config: dict[str, Any], path: Path) -> None:
    for key, value in config.items():
        if stored.get(key) != value:
            raise InvalidArgumentError(
                f"study {str(path)!r} was run with {key}={stored.get(key)!r}, not {value!r}; "
                "continue it with the same settings",
                key,
            )


def stored_candidates(study: optuna.Study) -> list[StoredCandidate]:
    """The stored candidates, by evaluation number."""
    out: list[StoredCandidate] = []
    for t in study.get_trials(deepcopy=False):
        a = t.user_attrs
        if "number" not in a:
            continue
        values = [math.nan if v is None else float(v) for v in a["values"]]
        out.append(
            (int(a["number"]), dict(t.params), int(a["batch"]), int(a["batch_size"]),
             int(a["rung"]), values, list(a["se"]))
        )  # fmt: skip
    return sorted(out, key=lambda r: r[0])


def add_candidates(
    study: optuna.Study,
    space: dict[str, optuna.distributions.BaseDistribution],
    rows: Sequence[StoredCandidate],
) -> None:
    """Store candidates as finished trials (failed state where a value is not finite)."""
    for number, params, batch, size, rung, values, se in rows:
        finite = all(math.isfinite(v) for v in values)
        attrs = {
            "number": number,
            "batch": batch,
            "batch_size": size,
            "rung": rung,
            "values": [v if math.isfinite(v) else None for v in values],
            "se": se,
        }
        trial = optuna.trial.create_trial(
            params=params,
            distributions=space,
            values=values if finite else None,
            state=optuna.trial.TrialState.COMPLETE if finite else optuna.trial.TrialState.FAIL,
            user_attrs=attrs,
        )
        study.add_trial(trial)
