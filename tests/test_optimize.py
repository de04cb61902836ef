"""The multi-objective design search (analysis.design_search.optimizer) and ``ftd optimize``.

Reach values are compared to the printed precision of Section 7.4.1 (6.036 and 12.099 m, three
decimals); the reach search itself converges to 1e-9 (tests/test_reach.py). Fronts of the search
are compared with the exhaustive front of the same evaluator (same seed, same fidelity level),
so they must be equal exactly.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.analysis.design_search import (
    ColumnOrderFamily,
    evaluate_all,
    load_task,
    optimize,
    pareto_mask,
    promotion_mask,
)
from fault_tolerant_design.analysis.design_search import optimizer as OPT
from fault_tolerant_design.cli import main
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError, UnknownNameError
from fault_tolerant_design.execution import ExecutionConfig


@pytest.fixture(scope="module")
def eq98() -> ColumnOrderFamily:
    return ColumnOrderFamily("eq98")


def _orders(result: OPT.OptimizationResult) -> list[list[int]]:
    return [c.design["order"] for c in result.front]


def test_pareto_mask_ties_and_nan() -> None:
    Y = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.4, 0.4], [1.0 - 1e-7, 0.0], [np.nan, 2.0]])
    assert pareto_mask(Y, 1e-5).tolist() == [True, True, True, False, True, False]
    assert pareto_mask(Y, 0.0).tolist() == [True, True, True, False, False, False]


def test_promotion_mask_slack() -> None:
    # ranges are 1 in both objectives: the slack is 0.05 unless 1.96 se is larger
    batch = np.array([[1.0, 1.0], [0.98, 0.98], [0.0, 0.0]])
    none = np.full_like(batch, np.nan)
    assert promotion_mask(np.zeros((0, 2)), batch, none).tolist() == [True, True, False]
    assert pareto_mask(batch).tolist() == [True, False, False]  # without the slack
    se = none.copy()
    se[2] = [0.6, 0.6]  # 1.96 se = 1.18: (1.18, 1.18) is not dominated
    assert promotion_mask(np.zeros((0, 2)), batch, se).tolist() == [True, True, True]
    prior = np.array([[3.0, 3.0]])  # dominates everything by far
    assert not promotion_mask(prior, batch, none).any()


def test_column_orders_max_reach_within_ten_percent(eq98: ColumnOrderFamily) -> None:
    # 504 = 10 % of the 5040 orders of (98); Section 7.4.1's largest R_max, 12.099 m.
    r = optimize(eq98, ["reach"], budget=504)
    assert r.n_evaluated == 504
    assert _orders(r) == [[2, 7, 3, 5, 4, 1, 6]]
    assert round(r.front[0].objectives["reach"].value, 3) == 12.099
    assert r.front[0].objectives["reach"].se == 0.0


def test_column_orders_min_reach_with_ties(eq98: ColumnOrderFamily) -> None:
    # the two smallest R_max (6.036 m) differ by 3.4e-7 m: a tie within 1e-5, both reported
    r = optimize(eq98, ["reach:min"], budget=504)
    assert _orders(r) == [[1, 2, 5, 7, 4, 3, 6], [1, 2, 5, 7, 4, 6, 3]]
    assert all(round(c.objectives["reach"].value, 3) == 6.036 for c in r.front)
    Y = -np.array([[c.objectives["reach"].value] for c in r.candidates])
    strict = [r.candidates[i].design["order"] for i in np.flatnonzero(pareto_mask(Y, 0.0))]
    assert strict == [[1, 2, 5, 7, 4, 3, 6]]  # without the tolerance only the smaller one


def test_same_seed_same_candidates(eq98: ColumnOrderFamily) -> None:
    a = optimize(eq98, ["reach", "size:min"], budget=40, batch=8, seed=5)
    b = optimize(eq98, ["reach", "size:min"], budget=40, batch=8, seed=5)
    assert [c.index for c in a.candidates] == [c.index for c in b.candidates]
    assert [c.index for c in a.front] == [c.index for c in b.front]
    c = optimize(eq98, ["reach", "size:min"], budget=40, batch=8, seed=6)
    assert [x.index for x in c.candidates] != [x.index for x in a.candidates]
    assert a.seed == 5 and a.study is None


def test_planar4r_cheap_objectives_pool_and_design() -> None:
    # reach and K need no max-K curve: the 14 arms of Table 3 in a few seconds
    r = optimize("planar", ["reach:min", "k-design"], budget=20, batch=4, initial=4)
    assert r.n_evaluated == 14 and r.exhausted  # the budget is capped at the pool
    assert sorted(c.design["number"] for c in r.candidates) == list(range(1, 15))
    # every arm of eq (41) has K = sin(22.5 deg) for two locked joints: the front is the shortest
    assert [c.design["number"] for c in r.front] == [1]
    assert round(r.front[0].objectives["reach"].value, 4) == 2.3307  # Table 4, robot 1: 2.33


@pytest.mark.slow
def test_planar3r_front_equals_exhaustive() -> None:
    # eq (32): the four 3R arms of Table 2
    ex = evaluate_all("planar", ["ft", "reach:min"], jacobian="eq32", rung=0)
    r = optimize(
        "planar", ["ft", "reach:min"], jacobian="eq32", budget=4, rung=0, batch=1, initial=2
    )
    assert r.exhausted and ex.exhausted
    assert [c.index for c in r.front] == [c.index for c in ex.front]
    assert all(c.objectives["ft"].se is None for c in r.front)


@pytest.mark.slow
def test_planar4r_front_equals_exhaustive() -> None:
    # the 14 arms of Table 3 (eq 41), FT % maximised and reach minimised: the compact arms
    ex = evaluate_all("planar", ["ft", "reach:min"], rung=0)
    r = optimize("planar", ["ft", "reach:min"], budget=14, rung=0, batch=4, initial=4)
    assert [c.index for c in r.front] == [c.index for c in ex.front]
    numbers = [c.design["number"] for c in r.front]
    assert numbers[0] == 14 and numbers[-1] == 1  # the largest arm tops FT %, the smallest reach


@pytest.mark.slow
def test_successive_halving_promotes_the_front_only() -> None:
    r = optimize("planar", ["ft", "reach:min"], jacobian="eq32", budget=4, rung=1, min_rung=0)
    top = [c for c in r.candidates if c.rung == 1]
    assert r.n_promoted == len(top) and 0 < len(top) <= 4
    assert {c.index for c in r.front} <= {c.index for c in top}


def test_resume_after_interruption_gives_same_front(tmp_path, eq98, monkeypatch) -> None:
    args = dict(budget=48, batch=8, seed=3)
    full = optimize(eq98, ["reach"], storage=str(tmp_path / "full.db"), **args)
    db = tmp_path / "cut.db"
    real = OPT.add_candidates
    calls = {"n": 0}

    def cut(study, pool, rows):  # store batch 2 half-way, then die
        calls["n"] += 1
        if calls["n"] == 3:
            real(study, pool, rows[: len(rows) // 2])
            raise KeyboardInterrupt
        real(study, pool, rows)

    monkeypatch.setattr(OPT, "add_candidates", cut)
    with pytest.raises(KeyboardInterrupt):
        optimize(eq98, ["reach"], storage=str(db), **args)
    monkeypatch.setattr(OPT, "add_candidates", real)
    resumed = optimize(eq98, ["reach"], storage=str(db), resume=True, **args)
    assert [c.index for c in resumed.candidates] == [c.index for c in full.candidates]
    assert [c.index for c in resumed.front] == [c.index for c in full.front]
    assert resumed.study is not None and resumed.study.endswith("cut.db")
    again = optimize(eq98, ["reach"], storage=str(db), resume=True, **args)  # nothing left
    assert [c.index for c in again.candidates] == [c.index for c in full.candidates]


def test_resume_refusals(tmp_path, eq98) -> None:
    db = tmp_path / "s.db"
    optimize(eq98, ["reach"], budget=8, batch=8, storage=str(db))
    with pytest.raises(InvalidArgumentError, match="exists"):
        optimize(eq98, ["reach"], budget=8, storage=str(db))
    with pytest.raises(InvalidArgumentError, match="seed"):
        optimize(eq98, ["reach"], budget=8, batch=8, seed=9, storage=str(db), resume=True)
    with pytest.raises(InputFileError, match="does not exist"):
        optimize(eq98, ["reach"], budget=8, storage=str(tmp_path / "no.db"), resume=True)


@pytest.mark.slow
def test_two_workers_same_front(eq98) -> None:
    a = optimize(eq98, ["reach", "size:min"], budget=32, batch=16, seed=4)
    b = optimize(eq98, ["reach", "size:min"], budget=32, batch=16, seed=4,
                 execution=ExecutionConfig(workers=2))  # fmt: skip
    assert [c.index for c in a.candidates] == [c.index for c in b.candidates]
    va = [c.objectives["reach"].value for c in a.candidates]
    vb = [c.objectives["reach"].value for c in b.candidates]
    assert va == vb


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(family="nope", objectives=["reach"]), UnknownNameError, "planar, column-orders"),
        (dict(family="column-orders", objectives=["speed"]), UnknownNameError, "reach, size"),
        (dict(family="planar", objectives=["ft3d"]), UnknownNameError, "not available"),
        (dict(family="column-orders", objectives=["reach:up"]), InvalidArgumentError, "min"),
        (
            dict(family="column-orders", objectives=["reach", "reach:min"]),
            InvalidArgumentError,
            "twice",
        ),
        (dict(family="column-orders", objectives=[]), InvalidArgumentError, "at least one"),
        (
            dict(family="column-orders", objectives=["reach"], budget=0),
            InvalidArgumentError,
            "budget",
        ),
        (
            dict(family="column-orders", objectives=["reach"], task={"box": 1}),
            InvalidArgumentError,
            "task",
        ),
        (dict(family="column-orders", objectives=["reach"], rung=7), InvalidArgumentError, "rung"),
    ],
)
def test_bad_input(kwargs, error, match) -> None:
    with pytest.raises(error, match=match):
        optimize(**kwargs)


@pytest.mark.slow
def test_nan_objective_is_stored_and_never_on_front() -> None:
    # planar 3R arm 1 of eq (32) has no fault-tolerant region: no joint motion (NaN)
    r = optimize("planar", ["motion:min"], jacobian="eq32", budget=4, rung=0)
    values = [c.objectives["motion"].value for c in r.candidates]
    assert any(math.isnan(v) for v in values)
    assert all(not math.isnan(c.objectives["motion"].value) for c in r.front)


# --------------------------------------------------------------------------- CLI
def test_cli_json_contract_tables_and_urdfs(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    argv = ["optimize", "column-orders", "--objective", "reach", "--objective", "size:min",
            "--budget", "24", "--batch", "8", "--seed", "2", "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) >= {"family", "objectives", "seed", "n_evaluated", "front", "study"}
    assert obj["family"] == "column-orders" and obj["objectives"] == ["reach", "size:min"]
    assert obj["seed"] == 2 and obj["n_evaluated"] == 24
    assert obj["study"].endswith("study.db") and (out / "study.db").is_file()
    for c in obj["front"]:
        assert set(c) >= {"design", "objectives", "urdf"}
        assert set(c["objectives"]["reach"]) == {"value", "se"}
        urdf = Path(c["urdf"])
        assert urdf.is_file() and urdf.with_suffix(".json").is_file()
        side = json.loads(urdf.with_suffix(".json").read_text())
        assert side["source"]["design"] == c["design"]
    rows = list(csv.DictReader((out / "candidates.csv").open()))
    assert len(rows) == 24 and sum(int(r["front"]) for r in rows) == len(obj["front"])
    assert len(list((out / "urdf").glob("*.urdf"))) == 24
    assert json.loads((out / "front.json").read_text())["front"] == obj["front"]
    assert obj["plot"].endswith("front.png") and (out / "front.png").stat().st_size > 1000
    # the same run resumed from its study: nothing new to evaluate, the same front
    assert main([*argv[:-3], "--resume", str(out / "study.db"), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert [c["design"] for c in again["front"]] == [c["design"] for c in obj["front"]]


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["nope", "--objective", "reach"], "valid: planar, column-orders"),
        (["column-orders", "--objective", "speed"], "valid: reach, size, k-design"),
        (["column-orders", "--objective", "reach", "--budget", "0"], "--budget"),
        (["planar", "--jacobian", "eq98", "--objective", "reach"], "2 rows"),
        (["column-orders", "--objective", "reach", "--resume", "/nonexistent/s.db"], "not exist"),
    ],
)
def test_cli_bad_input_one_line(argv, match, capsys) -> None:
    try:
        rc = main(["optimize", *argv])
    except SystemExit as exc:  # argparse's usage errors
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert match in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_positioning_family_continuous_betas_seeded() -> None:
    # the beta family of eq (46) through optuna's TPE proposals; W_K at the lowest level
    # (40 points): a Monte Carlo figure, so its standard error is positive where 0 < W_K < 100
    a = optimize("positioning", ["ft", "size:min"], budget=4, batch=2, rung=0, seed=1)
    b = optimize("positioning", ["ft", "size:min"], budget=4, batch=2, rung=0, seed=1)
    assert [c.params for c in a.candidates] == [c.params for c in b.candidates]
    assert a.n_evaluated == 4 and not a.exhausted and a.front
    for c in a.candidates:
        assert len(c.design["beta_deg"]) == 4 and c.index is None
        ft = c.objectives["ft"]
        assert 0.0 <= ft.value <= 100.0 and ft.se is not None
        assert (ft.se > 0) == (0.0 < ft.value < 100.0)
    with pytest.raises(InvalidArgumentError, match="continuous"):
        evaluate_all("positioning", ["ft"])


@pytest.mark.slow
def test_column_orders_v_ft_objective_with_intervals(eq98) -> None:
    # V_FT at the lowest level (32 positions x 4 orientations): Monte Carlo, so se > 0
    r = optimize(eq98, ["ft", "reach"], budget=4, batch=2, rung=0, seed=1)
    for c in r.candidates:
        ft = c.objectives["ft"]
        assert 0.0 <= ft.value <= 100.0 and ft.se is not None and ft.se > 0
    assert r.front


# --------------------------------------------------------------------------- task regions
@pytest.mark.parametrize(
    ("obj", "match"),
    [
        ({}, "missing field 'region'"),
        ({"region": {"box": {"min": [0, 0, 0]}}}, "'region.box': missing field 'max'"),
        ({"region": {"box": {"min": [0, 0], "max": [1, 1, 1]}}}, "'region.box.min' must be 3"),
        ({"region": {"box": {"min": [1, 0, 0], "max": [0, 1, 1]}}}, "min must be below max"),
        ({"region": {"sphere": {"center": [0, 0, 0], "radius": -1}}}, "positive number"),
        ({"region": {"cube": {}}}, "one of box, sphere, points"),
        ({"region": {"points": [[0, 0, 0], [1, 2]]}}, r"region.points\[1\]"),
        ({"region": {"points": []}, "poses": 1}, "unknown field 'poses'"),
    ],
)
def test_task_file_errors_name_the_field(obj, match) -> None:
    with pytest.raises(InvalidArgumentError, match=match):
        load_task(obj)


def test_task_region_sampling_and_round_trip() -> None:
    box = load_task({"region": {"box": {"min": [0, 0, 0], "max": [1, 2, 3]}}})
    X = box.sample(500, 1)
    assert X.shape == (500, 3) and np.all(X >= 0) and np.all(X <= [1, 2, 3])
    assert np.array_equal(X, box.sample(500, 1))
    ball = load_task({"region": {"sphere": {"center": [1, 0, 0], "radius": 0.5}}})
    assert np.all(np.linalg.norm(ball.sample(500, 2) - [1, 0, 0], axis=1) <= 0.5)
    assert load_task(box.to_dict()) == box


def test_positioning_in_a_task_region_and_unreachable_note() -> None:
    near = {"region": {"sphere": {"center": [0.8, 0.0, 0.3], "radius": 0.3}}}
    r = optimize("positioning", ["ft", "coverage"], task=near, budget=2, batch=2, rung=0)
    assert r.note is None
    for c in r.candidates:
        assert 0 <= c.objectives["ft"].value <= c.objectives["coverage"].value <= 100
    far = {"region": {"box": {"min": [50, 50, 50], "max": [51, 51, 51]}}}
    r = optimize("positioning", ["ft"], task=far, budget=2, batch=2, rung=0)
    assert r.note is not None and "no candidate" in r.note and "0.0 %" in r.note
    with pytest.raises(InvalidArgumentError, match="positioning family only"):
        optimize("column-orders", ["reach"], task=far)
    with pytest.raises(InvalidArgumentError, match="needs a task region"):
        optimize("positioning", ["coverage"])


def test_cli_bad_task_file_one_line(tmp_path, capsys) -> None:
    bad = tmp_path / "task.json"
    bad.write_text(json.dumps({"region": {"sphere": {"center": [0, 0, 0]}}}))
    assert main(["optimize", "positioning", "--objective", "ft", "--task", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "missing field 'radius'" in err and len(err.splitlines()) == 1
