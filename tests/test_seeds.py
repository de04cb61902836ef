"""Seeds: one rule (``resolve_seed``) for every seeded procedure and for ``--seed``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fault_tolerant_design.analysis.anthropomorphic import d7_sweep, sizing_sweep
from fault_tolerant_design.analysis.workspace.setup import uniform_ball
from fault_tolerant_design.design.reach import reach_cloud
from fault_tolerant_design.design.synthesis import synthesize
from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.execution import chunk_rng
from fault_tolerant_design.report.runner import reproduce
from fault_tolerant_design.seeds import DEFAULT_SEED, make_rng, resolve_seed

ROOT = Path(__file__).resolve().parents[1]
BAD = [1.5, 1.0, np.float64(2.0), True, False, np.bool_(True), -1, np.int64(-3), "3", [1], 1j]


def test_resolve_seed_defaults_and_converts():
    assert resolve_seed() == resolve_seed(None) == DEFAULT_SEED
    for s in (0, 5, np.int64(5), np.uint32(5), 2**70):
        v = resolve_seed(s)
        assert type(v) is int and v == int(s)


@pytest.mark.parametrize("bad", BAD, ids=repr)
def test_resolve_seed_refuses_non_integers_bools_and_negatives(bad):
    with pytest.raises(InvalidArgumentError) as exc:
        resolve_seed(bad)
    msg = str(exc.value)
    assert "non-negative integer" in msg and repr(bad) in msg  # names the value and what is valid
    assert exc.value.value is bad


def test_make_rng_is_pcg64_of_the_resolved_seed():
    np.testing.assert_array_equal(make_rng(7).random(5), np.random.default_rng(7).random(5))
    np.testing.assert_array_equal(make_rng().random(3), make_rng(DEFAULT_SEED).random(3))
    with pytest.raises(InvalidArgumentError):
        make_rng(1.5)


@pytest.mark.parametrize(
    "call",
    [
        lambda s: reach_cloud(3, 10, s),
        lambda s: uniform_ball(4, 1.0, seed=s),
        lambda s: synthesize(rows=2, joints=3, starts=1, seed=s),
        lambda s: sizing_sweep(configurations=10, seed=s),
        lambda s: d7_sweep(cloud=10, starts=1, seed=s),
        lambda s: chunk_rng(s, 0),
    ],
    ids=["reach_cloud", "uniform_ball", "synthesize", "sizing_sweep", "d7_sweep", "chunk_rng"],
)
@pytest.mark.parametrize("bad", [1.5, True, -1], ids=repr)
def test_entry_points_refuse_bad_seeds(call, bad):
    """``seed=1.5`` and ``seed=True`` are refused, not run as seed 1."""
    with pytest.raises(InvalidArgumentError, match="seed must be a non-negative integer"):
        call(bad)


def test_reproduce_refuses_a_float_seed(tmp_path):
    with pytest.raises(InvalidArgumentError, match="seed"):
        reproduce(tmp_path / "r", quick=True, seed=1.5, only=["jacobians"])  # type: ignore[arg-type]
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    "args",
    [
        ("analyze", "planar3r_1", "--seed", "1.5"),
        ("workspace", "positioning_table8", "--seed", "-1"),
        ("synthesize", "--seed", "True"),
        ("reproduce", "--seed", "x"),
    ],
)
def test_cli_seed_is_one_usage_error(args):
    r = subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "--seed" in r.stderr and "Traceback" not in r.stderr


def test_every_seeded_command_declares_the_shared_option():
    from fault_tolerant_design.cli import build_parser

    sub = build_parser()._subparsers._group_actions[0].choices  # type: ignore[union-attr]
    seeded = {
        name for name, p in sub.items() if any("--seed" in a.option_strings for a in p._actions)
    }
    assert seeded >= {"analyze", "workspace", "volumes", "reproduce", "synthesize", "trajectory"}
    for name in seeded:
        (act,) = [a for a in sub[name]._actions if "--seed" in a.option_strings]
        assert act.default is None and act.metavar == "S" and str(DEFAULT_SEED) in act.help
