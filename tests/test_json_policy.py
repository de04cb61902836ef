"""One JSON policy (``io.to_jsonable``) for ``--json``, ``results.json`` and checkpoint manifests."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import fault_tolerant_design.execution as E
from fault_tolerant_design.cli.common import emit_json
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution.checkpoint import CheckpointStore
from fault_tolerant_design.io import to_jsonable
from fault_tolerant_design.report.base import Comparison, Section
from fault_tolerant_design.report.render import results_json

RAW = {
    "nan": math.nan,
    "inf": [math.inf, -math.inf, np.float64("nan")],
    "np": (np.int64(3), np.float32(0.5), np.bool_(True), np.str_("s")),
    "array": np.array([[1.0, np.nan], [np.inf, 2.0]]),
    "ints": np.arange(3),
    "path": Path("figures") / "a.png",
    3: "int key",
    None: "none key",
    True: "bool key",
    "plain": [None, "x", -0.0, 10**20],
}
PLAIN = {
    "nan": None,
    "inf": [None, None, None],
    "np": [3, 0.5, True, "s"],
    "array": [[1.0, None], [None, 2.0]],
    "ints": [0, 1, 2],
    "path": "figures/a.png",
    "3": "int key",
    "null": "none key",
    "true": "bool key",
    "plain": [None, "x", -0.0, 10**20],
}


def test_to_jsonable_is_plain_strict_json():
    out = to_jsonable(RAW)
    assert out == PLAIN and list(out) == list(PLAIN)  # order kept
    assert type(out["np"][0]) is int and type(out["np"][1]) is float
    text = json.dumps(out, allow_nan=False)  # strict JSON: no NaN / Infinity tokens
    assert json.loads(text) == out


@pytest.mark.parametrize("bad", [{1, 2}, 1j, object()])
def test_to_jsonable_refuses_other_objects(bad):
    @dataclass(frozen=True)
    class D:
        x: float = 1.0

    for obj in (bad, D(), {"k": [D()]}):
        with pytest.raises(TypeError, match="not JSON serialisable"):
            to_jsonable(obj)


def test_cli_json_and_results_json_share_the_policy(capsys):
    emit_json(RAW)
    printed = capsys.readouterr().out
    assert json.loads(printed) == PLAIN and "NaN" not in printed and "Infinity" not in printed
    comp = Comparison(item="x", ours=math.nan, published=1.0, tolerance=0.1, holds=False)
    sec = Section(key="k", title="t", comparisons=(comp,), data=dict(RAW))
    res = results_json([sec], seed=5, quick=True)
    assert res["sections"]["k"]["data"] == PLAIN
    assert res["sections"]["k"]["comparisons"][0]["ours"] is None


def _job(limit: float) -> E.ChunkedJob:
    return E.ChunkedJob(
        name="toy",
        seed=1,
        units=(2, 2),
        params={"limit": limit, "shape": (2, 3)},
        context=None,
        chunk=lambda ctx, i, rng: {"x": rng.random(2)},
        estimate=lambda parts: E.RunningEstimate("x", float(len(parts)), 0.0, 0.0),
    )


@pytest.mark.parametrize("value", [math.inf, math.nan])
def test_checkpoint_manifest_is_strict_and_resumes(tmp_path, value):
    """run.json holds null for a non-finite parameter; one written before (``Infinity``,
    ``NaN`` tokens) still resumes, and so does a run with a NaN parameter."""
    ck = tmp_path / "ck"
    full, _ = E.run_chunked(_job(value), E.ExecutionConfig(checkpoint=ck))
    text = (ck / "run.json").read_text()
    assert json.loads(text)["params"] == {"limit": None, "shape": [2, 3]}
    old = text.replace('"limit": null', f'"limit": {json.dumps(value)}')
    assert "Infinity" in old or "NaN" in old
    (ck / "run.json").write_text(old)
    again, t = E.run_chunked(_job(value), E.ExecutionConfig(resume=ck))
    assert t.chunks_loaded == 2 and t.chunks_computed == 0
    for a, b in zip(full, again, strict=True):
        np.testing.assert_array_equal(a["x"], b["x"])
    with pytest.raises(InvalidArgumentError, match="limit"):
        CheckpointStore.resume(ck, {**json.loads(text), "params": {"limit": 1.0, "shape": [2, 3]}})
