"""Multi-objective design search over a family's pool: the Pareto front of real arms.

:func:`optimize` evaluates candidates in batches of fixed size on the execution layer and keeps
every evaluation in an optuna study (:mod:`.study`). Batch 0 is a seeded random sample of the
pool; every later batch is proposed from the evaluated candidates by the surrogate of
:func:`~.pareto.propose` (a finite family) or by optuna's TPE sampler (:func:`~.pareto.propose_sampled`,
a family of continuous parameters, whose batch 0 is the sampler's random start), so each batch is a function of the seed and the batches before it:
the same seed gives the same front, at any worker count and after a resume from the study
(an interrupted batch is evaluated again). Candidate evaluations use the seed itself
(common random numbers), never their position in the run.

Cheap fidelity first (successive halving): a batch is evaluated at ``min_rung``; the members that
might be on the Pareto front of the evaluated candidates and the batch (within the slack of
:func:`~.pareto.promotion_mask`) are evaluated again one level higher, up to ``rung``. The
front is taken over the candidates evaluated at ``rung``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import optuna
from numpy.typing import NDArray

from fault_tolerant_design.analysis.design_search.families import Family, PoolFamily
from fault_tolerant_design.analysis.design_search.objectives import (
    ObjectiveSpec,
    ObjectiveValue,
    parse_objectives,
)
from fault_tolerant_design.analysis.design_search.pareto import (
    pareto_mask,
    promotion_mask,
    propose,
    propose_sampled,
)
from fault_tolerant_design.analysis.design_search.registry import make_family
from fault_tolerant_design.analysis.design_search.study import (
    StoredCandidate,
    add_candidates,
    open_study,
    stored_candidates,
)
from fault_tolerant_design.analysis.design_search.task import TaskRegion, load_task
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution import ChunkedJob, ExecutionConfig, run_chunked
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import check_work, finite_float, integer, positive_count

__all__ = ["Candidate", "OptimizationResult", "evaluate_all", "optimize"]

#: Default tie tolerance of the front (objective units).
DEFAULT_TIE_TOLERANCE = 1e-5


@dataclass(frozen=True)
class Candidate:
    """One evaluated arm.

    Attributes:
        number: Evaluation number (0-based, in run order).
        params: The family's search parameters (``index`` into a finite pool, or e.g. betas).
        index: Index in the family's pool (``None`` for a continuous family).
        batch: The batch it was proposed in.
        design: The family's parameters (JSON-ready: column order, link lengths, ...).
        objectives: Objective name -> value with standard error.
        rung: The fidelity level of these values.
    """

    number: int
    params: dict[str, Any]
    index: int | None
    batch: int
    design: dict[str, Any]
    objectives: dict[str, ObjectiveValue]
    rung: int

    def to_dict(self) -> dict[str, Any]:
        """``{"number", "index", "params", "batch", "rung", "design", "objectives"}``."""
        return {
            "number": self.number,
            "index": self.index,
            "params": self.params,
            "batch": self.batch,
            "rung": self.rung,
            "design": self.design,
            "objectives": {k: v.to_dict() for k, v in self.objectives.items()},
        }


@dataclass(frozen=True)
class OptimizationResult:
    """A design search: its front, every candidate and where the study is stored.

    Attributes:
        family: Family name.
        jacobian: The family's Jacobian (name, file or ``"array"``).
        objectives: The objectives, in order.
        seed: The seed.
        budget: Most candidates evaluated.
        n_evaluated: Candidates evaluated (``<= budget``; fewer when the pool is smaller).
        candidates: Every evaluated candidate, by evaluation number.
        front: The Pareto front (candidates at fidelity ``rung``), best first objective first.
        study: The study's storage URL (``sqlite:///...``) or ``None`` (in memory).
        rung: Fidelity level of the front; ``min_rung`` the level every candidate gets first.
        n_promoted: Re-evaluations at a higher level (successive halving).
        tie_tolerance: Objective differences within which candidates tie on the front.
        exhausted: Whether every candidate of the pool was evaluated.
        note: Set when no candidate is fault tolerant anywhere in the task region: says so, with
            the best coverage of the region found (``None`` otherwise).
    """

    family: str
    jacobian: str
    objectives: tuple[ObjectiveSpec, ...]
    seed: int
    budget: int
    n_evaluated: int
    candidates: tuple[Candidate, ...] = field(repr=False)
    front: tuple[Candidate, ...]
    study: str | None
    rung: int
    min_rung: int
    n_promoted: int
    tie_tolerance: float
    exhausted: bool
    note: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """The ``ftd optimize --json`` object (without URDF paths, which the CLI adds)."""
        return {
            "family": self.family,
            "jacobian": self.jacobian,
            "objectives": [o.label for o in self.objectives],
            "seed": self.seed,
            "budget": self.budget,
            "n_evaluated": self.n_evaluated,
            "front": [c.to_dict() for c in self.front],
            "study": self.study,
            "rung": self.rung,
            "min_rung": self.min_rung,
            "n_promoted": self.n_promoted,
            "tie_tolerance": self.tie_tolerance,
            "exhausted": self.exhausted,
            "note": self.note,
        }


@dataclass(frozen=True)
class _Batch:
    """What every chunk of one batch evaluation reads."""

    family: Family
    params: tuple[dict[str, Any], ...]
    names: tuple[str, ...]
    seed: int
    rung: int


def _batch_chunk(ctx: _Batch, index: int, rng: np.random.Generator) -> dict[str, FloatArray]:
    """Chunk ``index`` of a batch: ``{"values", "se"}`` of its candidates (pure; the candidates
    use the run's seed, not ``rng``: common random numbers)."""
    del rng
    c = ctx.family.chunk
    part = ctx.params[index * c : (index + 1) * c]
    v, s = ctx.family.evaluate(part, ctx.names, ctx.seed, ctx.rung)
    return {"values": v, "se": s}


def _evaluate(
    fam: Family,
    params: Sequence[dict[str, Any]],
    names: tuple[str, ...],
    seed: int,
    rung: int,
    execution: ExecutionConfig | None,
) -> tuple[FloatArray, FloatArray]:
    c = fam.chunk
    units = tuple(min(c, len(params) - lo) for lo in range(0, len(params), c))
    digest = hashlib.sha256(json.dumps(list(params), sort_keys=True).encode()).hexdigest()
    job = ChunkedJob(
        name="optimize",
        seed=seed,
        units=units,
        params={"family": fam.name, "rung": rung, "names": list(names), "params_sha256": digest},
        context=_Batch(fam, tuple(params), names, seed, rung),
        chunk=_batch_chunk,
    )
    parts, _ = run_chunked(job, execution)
    return np.concatenate([p["values"] for p in parts]), np.concatenate([p["se"] for p in parts])


def _signed(values: FloatArray, specs: Sequence[ObjectiveSpec]) -> FloatArray:
    return np.asarray(values, dtype=np.float64) * np.array([o.sign for o in specs])


@dataclass
class _Run:
    """The state of a search between batches."""

    fam: Family
    specs: tuple[ObjectiveSpec, ...]
    seed: int
    rung: int
    min_rung: int
    tol: float
    execution: ExecutionConfig | None
    rows: list[StoredCandidate]

    def signed(self) -> FloatArray:
        Y = np.array([r[5] for r in self.rows], dtype=np.float64).reshape(len(self.rows), -1)
        return _signed(Y, self.specs)

    def evaluate_batch(
        self, params: list[dict[str, Any]]
    ) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
        """Values, standard errors and fidelity level of a batch (successive halving)."""
        names = tuple(o.name for o in self.specs)
        vals, se = _evaluate(self.fam, params, names, self.seed, self.min_rung, self.execution)
        level = np.full(len(params), self.min_rung, dtype=np.intp)
        top = np.array([r[4] == self.rung for r in self.rows], dtype=bool)
        prior = self.signed()[top] if self.rows else np.zeros((0, len(names)))
        for r in range(self.min_rung + 1, self.rung + 1):
            active = np.flatnonzero(level == r - 1)
            mask = promotion_mask(prior, _signed(vals[active], self.specs), se[active], self.tol)
            up = active[mask]
            if up.size == 0:
                break
            sub = [params[int(i)] for i in up]
            vals[up], se[up] = _evaluate(self.fam, sub, names, self.seed, r, self.execution)
            level[up] = r
        return vals, se, level


def _propose(run: _Run, batch: int, size: int) -> list[dict[str, Any]]:
    fam = run.fam
    if not isinstance(fam, PoolFamily):
        maximize = [o.maximize for o in run.specs]
        prior = [(r[1], r[5]) for r in run.rows]
        return propose_sampled(fam.space(), prior, maximize, size, [run.seed, batch])
    rng = np.random.default_rng([run.seed, batch])
    seen = np.array([r[1]["index"] for r in run.rows], dtype=np.intp)
    if batch == 0:
        idx = np.asarray(rng.choice(fam.pool_size, size, replace=False), dtype=np.intp)
    else:
        rest = np.setdiff1d(np.arange(fam.pool_size, dtype=np.intp), seen)
        idx = propose(fam.features(seen), run.signed(), rest, fam.features, size, rng)
    return [{"index": int(i)} for i in idx]


def _candidate(fam: Family, specs: Sequence[ObjectiveSpec], row: StoredCandidate) -> Candidate:
    number, params, batch, _size, rung, values, se = row
    objs = {
        o.name: ObjectiveValue(float(v), None if s is None or math.isnan(s) else float(s))
        for o, v, s in zip(specs, values, se, strict=True)
    }
    index = int(params["index"]) if isinstance(fam, PoolFamily) else None
    return Candidate(number, dict(params), index, batch, fam.design(params), objs, rung)


def _check_rungs(
    fam: Family, rung: int | None, min_rung: int | None, specs: Sequence[ObjectiveSpec]
) -> tuple[int, int]:
    top = (
        fam.default_rung
        if rung is None
        else integer(rung, "rung", minimum=0, maximum=fam.rungs - 1)
    )
    sampled = any(o.name in fam.halving_objectives for o in specs)
    low_default = 0 if sampled else top
    low = low_default if min_rung is None else integer(min_rung, "min_rung", minimum=0, maximum=top)
    return int(top), int(min(low, top))


def optimize(
    family: str | Family,
    objectives: Sequence[str | ObjectiveSpec],
    task: str | os.PathLike[str] | Mapping[str, Any] | TaskRegion | None = None,
    *,
    budget: int = 100,
    seed: int | None = None,
    jacobian: str | None = None,
    batch: int = 16,
    initial: int | None = None,
    rung: int | None = None,
    min_rung: int | None = None,
    tie_tolerance: float = DEFAULT_TIE_TOLERANCE,
    storage: str | None = None,
    resume: bool = False,
    execution: ExecutionConfig | None = None,
    progress: Callable[[int], None] | None = None,
) -> OptimizationResult:
    """Search a design family for the Pareto front of ``objectives``.

    Args:
        family: A family name (``"planar"``, ``"column-orders"``, ``"positioning"``) or a
            :class:`~.families.Family`.
        objectives: ``"NAME"`` (maximised), ``"NAME:min"`` or specs; see
            :data:`~.objectives.OBJECTIVE_NAMES` and the family's ``objective_names``.
        task: A task region (file, object or :class:`~.task.TaskRegion`; the ``positioning``
            family only): ``ft`` then refers to the region's points.
        budget: Most candidates to evaluate (at least 1).
        seed: Seed (default :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`): batch 0's sample,
            the proposals' weights and every candidate's evaluation.
        jacobian: The family's Jacobian when ``family`` is a name (default: the family's own).
        batch: Candidates per later batch (results depend on it, not on the workers).
        initial: Size of the random batch 0 (default ``max(batch, budget // 5)``).
        rung: Fidelity level of the front (default the family's).
        min_rung: First fidelity level of every candidate (default 0 when an objective is one
            of the family's ``halving_objectives`` (Monte Carlo figures), else ``rung``).
        tie_tolerance: Objective differences within which candidates tie on the front.
        storage: SQLite file of the study (``None``: in memory).
        resume: Continue the study in ``storage`` (same settings; a larger budget continues it).
        execution: Where candidate evaluations run (default in-process); checkpoints are not
            used (the study is the checkpoint).
        progress: Called with the number of candidates finished after each batch.

    Returns:
        The :class:`OptimizationResult`.

    Raises:
        UnknownNameError: If the family or an objective is unknown (the message lists the
            valid names).
        InvalidArgumentError: If the budget, batch, levels, tolerance or seed is invalid, a task
            file field is missing or malformed, a task is given to another family, ``coverage``
            without a task, the execution config has a checkpoint, or the study cannot be
            continued.
        InvalidJacobianError: If the Jacobian does not fit the family.
        InputFileError: If the Jacobian, the task file or the study file cannot be read.
    """
    budget = positive_count(budget, "budget")
    batch = positive_count(batch, "batch")
    tol = finite_float(tie_tolerance, "tie_tolerance", minimum=0.0)
    if execution is not None and (execution.checkpoint is not None or execution.resume is not None):
        raise InvalidArgumentError(
            "a design search keeps its evaluations in the study; pass storage/resume, not an "
            "execution checkpoint",
            execution.checkpoint or execution.resume,
        )
    fam, specs = _family_and_specs(family, objectives, task, jacobian)
    top, low = _check_rungs(fam, rung, min_rung, specs)
    seed_used = resolve_seed(seed)
    limit = budget if fam.pool_size is None else min(budget, fam.pool_size)
    check_work(f"a design search of {limit} candidates", limit)
    n0 = min(
        limit,
        positive_count(initial, "initial") if initial is not None else max(batch, budget // 5),
    )
    config = {
        **fam.fingerprint,
        "objectives": [o.label for o in specs],
        "seed": seed_used,
        "batch": batch,
        "initial": n0,
        "rung": top,
        "min_rung": low,
        "tie_tolerance": tol,
    }
    study, url = open_study(
        storage, resume=resume, config=config, maximize=[o.maximize for o in specs]
    )
    run = _Run(fam, specs, seed_used, top, low, tol, execution, [])
    _continue(run, study, limit, n0, batch, progress)
    return _result(run, fam, specs, budget, url)


def _family_and_specs(
    family: str | Family,
    objectives: Sequence[str | ObjectiveSpec],
    task: str | os.PathLike[str] | Mapping[str, Any] | TaskRegion | None,
    jacobian: str | None,
) -> tuple[Family, tuple[ObjectiveSpec, ...]]:
    region = None if task is None else load_task(task)
    if isinstance(family, Family):
        if region is not None:
            raise InvalidArgumentError("give the task region to make_family with the family", task)
        fam = family
    else:
        fam = make_family(family, jacobian, region)
    specs = parse_objectives(objectives, fam.objective_names)
    if fam.region is None and any(o.name == "coverage" for o in specs):
        raise InvalidArgumentError(
            "objective 'coverage' needs a task region (task=...)", "coverage"
        )
    return fam, specs


def _continue(
    run: _Run,
    study: optuna.Study,
    limit: int,
    n0: int,
    batch: int,
    progress: Callable[[int], None] | None,
) -> None:
    """Keep the study's complete batches, then propose, evaluate and store batches until
    ``limit`` candidates (an interrupted batch is evaluated again; its stored rows are kept)."""
    stored = stored_candidates(study)
    batches = sorted({r[2] for r in stored})
    for b in batches:  # complete batches are kept; an interrupted one is evaluated again
        rows = [r for r in stored if r[2] == b]
        if len(rows) == rows[0][3]:
            run.rows.extend(rows)
        else:
            break
    have = {r[0] for r in stored}
    b = len({r[2] for r in run.rows})
    while len(run.rows) < limit:
        size = n0 if b == 0 else min(batch, limit - len(run.rows))
        params = _propose(run, b, size)
        vals, se, level = run.evaluate_batch(params)
        start = len(run.rows)
        new: list[StoredCandidate] = [
            (start + k, p, b, len(params), int(level[k]), [float(x) for x in vals[k]],
             [None if math.isnan(s) else float(s) for s in se[k]])
            for k, p in enumerate(params)
        ]  # fmt: skip
        add_candidates(study, run.fam.space(), [r for r in new if r[0] not in have])
        run.rows.extend(new)
        b += 1
        if progress is not None:
            progress(len(params))


def _result(
    run: _Run, fam: Family, specs: tuple[ObjectiveSpec, ...], budget: int, url: str | None
) -> OptimizationResult:
    cands = tuple(_candidate(fam, specs, r) for r in run.rows)
    promoted = sum(r[4] - run.min_rung for r in run.rows)  # re-evaluations one level up
    top = np.array([c.rung == run.rung for c in cands], dtype=bool)
    mask = np.zeros(len(cands), dtype=bool)
    if cands:
        Y = run.signed()
        mask[top] = pareto_mask(Y[top], run.tol)
        order = sorted(np.flatnonzero(mask), key=lambda i: (-Y[i, 0], cands[i].number))
    else:  # pragma: no cover - the budget is at least one
        order = []
    return OptimizationResult(
        family=fam.name, jacobian=fam.source, objectives=specs, seed=run.seed, budget=budget,
        n_evaluated=len(cands), candidates=cands, front=tuple(cands[i] for i in order),
        study=url, rung=run.rung, min_rung=run.min_rung, n_promoted=promoted,
        tie_tolerance=run.tol, exhausted=fam.pool_size is not None and len(cands) == fam.pool_size,
        note=_unreachable_note(run, cands),
    )  # fmt: skip


def _unreachable_note(run: _Run, cands: tuple[Candidate, ...]) -> str | None:
    """The note of a task region where no candidate is fault tolerant (best coverage)."""
    if run.fam.region is None or not cands:
        return None
    ft = [c.objectives["ft"].value for c in cands if "ft" in c.objectives]
    if not ft or max(ft) > 0:
        return None
    if "coverage" in cands[0].objectives:
        cover = [c.objectives["coverage"].value for c in cands]
    else:  # one extra evaluation of coverage per candidate, at the first level
        vals, _ = run.fam.evaluate([c.params for c in cands], ("coverage",), run.seed, run.min_rung)
        cover = [float(v) for v in vals[:, 0]]
    return (
        f"no candidate is fault tolerant anywhere in the task region ({len(cands)} evaluated); "
        f"the best reaches {max(cover):.1f} % of it"
    )


def evaluate_all(
    family: str | Family,
    objectives: Sequence[str | ObjectiveSpec],
    *,
    seed: int | None = None,
    jacobian: str | None = None,
    rung: int | None = None,
    tie_tolerance: float = DEFAULT_TIE_TOLERANCE,
    execution: ExecutionConfig | None = None,
) -> OptimizationResult:
    """Every candidate of a family at one fidelity level: the exhaustive front (the baseline
    the search is checked against).

    Raises:
        As :func:`optimize`.
    """
    fam = family if isinstance(family, Family) else make_family(family, jacobian)
    if not isinstance(fam, PoolFamily):
        raise InvalidArgumentError(
            f"family {fam.name!r} has continuous parameters; it cannot be evaluated exhaustively",
            fam.name,
        )
    specs = parse_objectives(objectives, fam.objective_names)
    top, _ = _check_rungs(fam, rung, rung, specs)
    return optimize(
        fam, specs, budget=fam.pool_size, seed=seed, initial=fam.pool_size, rung=top,
        min_rung=top, tie_tolerance=tie_tolerance, execution=execution,
    )  # fmt: skip
