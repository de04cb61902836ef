"""Typed seams: the facade's names are the real functions with their real parameters, the
keyword pass-throughs match the functions they forward to, and ``ChunkedJob`` is generic."""

import importlib
import inspect
import typing

import numpy as np

import fault_tolerant_design as ftd
from fault_tolerant_design.analysis.design_search import evaluate_design
from fault_tolerant_design.analysis.workspace import chunks as WC
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.design import column_order_runs as CR
from fault_tolerant_design.design import column_orders as CO
from fault_tolerant_design.execution import ChunkedJob, iter_chunks


def test_facade_names_are_the_objects_of_their_modules():
    assert ftd.estimate_workspace is W.estimate_workspace
    for name, module in ftd._EXPORTS.items():
        mod = importlib.import_module(f"fault_tolerant_design.{module}")
        assert getattr(ftd, name) is (mod if name == module else getattr(mod, name)), name


def test_facade_functions_show_their_real_parameters():
    sig = inspect.signature(ftd.estimate_workspace)
    assert list(sig.parameters)[:3] == ["robot", "n_points", "n_cloud"]
    assert {"seed", "measure", "search", "progress", "execution", "monitor"} <= set(sig.parameters)
    for name in ftd.__all__:
        obj = getattr(ftd, name)
        if inspect.isfunction(obj):
            kinds = {p.kind for p in inspect.signature(obj).parameters.values()}
            assert inspect.Parameter.VAR_KEYWORD not in kinds, name  # no hidden keywords
            assert inspect.Parameter.VAR_POSITIONAL not in kinds, name


def test_estimate_workspace_has_the_setup_parameters_and_defaults():
    setup = inspect.signature(WC.workspace_setup).parameters
    est = inspect.signature(W.estimate_workspace).parameters
    keywords = [n for n in setup if n != "robot"]
    assert keywords == list(W.WorkspaceOptions.__annotations__)
    for n in keywords:
        assert est[n].default == setup[n].default, n
        assert est[n].kind is inspect.Parameter.KEYWORD_ONLY, n


def test_keyword_pass_throughs_name_the_forwarded_parameters():
    plan = inspect.signature(CO.plan_column_orders).parameters
    assert [n for n in plan if n != "J"] == list(CR.ColumnOrderOptions.__annotations__)
    for fn in (W.iter_workspace, W.effort_check, evaluate_design):
        kw = inspect.signature(fn).parameters["kwargs"]
        assert "WorkspaceOptions" in str(kw.annotation), fn


def _scaled(context: float, index: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {"x": np.array([context * index])}


def test_chunked_job_is_generic_in_its_context():
    assert typing.get_origin(ChunkedJob[float]) is ChunkedJob
    job: ChunkedJob[float] = ChunkedJob("scaled", 1, (1, 1, 1), {}, 2.0, _scaled)
    assert sorted(float(ev.partial["x"][0]) for ev in iter_chunks(job)) == [0.0, 2.0, 4.0]
