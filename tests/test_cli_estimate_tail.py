"""The end of ``ftd workspace`` / ``ftd volumes``: output, partial note and exit status, one rule."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from fault_tolerant_design.cli.execution_options import finish_estimate


@dataclass(frozen=True)
class _Result:
    complete: bool
    n: int = 3
    timings: dict[str, Any] = field(default_factory=dict)


def _finish(drained, show=lambda r: {"n": r.n, "x": float("nan")}):
    return finish_estimate("toy", drained, show, done=lambda r: f"{r.n} points")


def test_complete_run_prints_json_and_exits_0(capsys):
    assert _finish((_Result(True), False)) == 0
    out = capsys.readouterr()
    assert json.loads(out.out) == {"n": 3, "x": None} and out.err == ""


def test_partial_run_prints_its_estimate_and_exits_130(capsys):
    assert _finish((_Result(False), True), show=lambda r: f"text {r.n}") == 130
    out = capsys.readouterr()
    assert out.out == "text 3\n"
    assert out.err == "ftd toy: interrupted; partial estimate from 3 points\n"


def test_interrupted_after_the_last_chunk_counts_as_complete(capsys):
    assert _finish((_Result(True), True)) == 0
    assert capsys.readouterr().err == ""


def test_interrupted_before_any_chunk(capsys):
    assert _finish((None, True)) == 130
    out = capsys.readouterr()
    assert out.out == "" and out.err == "ftd toy: interrupted before any chunk finished\n"


def test_corrupt_chunks_are_named_before_the_output(capsys):
    assert _finish((_Result(True, timings={"chunks_corrupt": (1, 4)}), False)) == 0
    assert "checkpoint chunks 1, 4 failed their checksum" in capsys.readouterr().err
