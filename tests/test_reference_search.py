"""The reference's manifold search (``search="reference"``): Section 6.4.2's five nearest cloud
seeds per point, each manifold's best traced sample, no polish -- beside the converged search.

The printed Table 7 W_K values are reproduced by this procedure (tests below, Monte Carlo
tolerances) while the converged search finds manifolds it misses (docs/errata.md).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from fault_tolerant_design.analysis.selfmotion.search_options import (
    SEARCH_MODES,
    SearchOptions,
    check_search_mode,
    reference_search_options,
)
from fault_tolerant_design.analysis.selfmotion.search_seeds import seed_configurations
from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.analysis.workspace import setup as WC
from fault_tolerant_design.cli import main
from fault_tolerant_design.design import positioning as P
from fault_tolerant_design.errors import InvalidArgumentError

TABLE8_DH = P.positioning_design(np.deg2rad(P.TABLE8_BETA_DEG)).dh


def test_reference_options():
    ref = reference_search_options(SearchOptions(effort=2))
    assert (ref.max_seeds, ref.restarts, ref.polish, ref.effort) == (10, False, False, 2)
    assert SearchOptions().restarts and SearchOptions().polish
    assert SEARCH_MODES == ("converged", "reference")
    with pytest.raises(InvalidArgumentError) as e:
        check_search_mode("nearest")
    assert "converged, reference" in str(e.value) and e.value.value == "nearest"


def test_reference_seeds_are_the_nearest_and_the_converged_ones_interleave_them():
    cloud = WC.workspace_cloud(TABLE8_DH, n_cloud=4000, seed=3)
    X = cloud.positions[:6] * 0.9  # reachable targets near cloud points
    kw = {"tolerance": 1e-9, "point_ids": np.arange(6)}
    ref, vr, _ = seed_configurations(
        cloud.task, cloud.seeds, X, reference_search_options(SearchOptions()), **kw
    )
    near10, _, _ = seed_configurations(
        cloud.task, cloud.seeds, X, SearchOptions(seeds_per_effort=10, restarts=False), **kw
    )
    conv, _, _ = seed_configurations(cloud.task, cloud.seeds, X, SearchOptions(), **kw)
    assert ref.shape == (6, 5, 4) and conv.shape == (6, 12, 4)
    np.testing.assert_array_equal(ref, near10[:, :5])  # nearest first, in order
    np.testing.assert_array_equal(conv[:, 0:10:2], ref)  # converged: nearest, restart, ...
    assert vr.any()


def test_reference_search_finds_a_subset_of_the_converged_verdicts():
    # Same cloud and points: the reference's five nearest seeds are among the converged
    # search's seeds, so every point it calls fault tolerant the converged search does too.
    kw = {"n_points": 300, "n_cloud": 20_000, "seed": 5}
    conv = W.estimate_workspace(TABLE8_DH, **kw)
    ref = W.estimate_workspace(TABLE8_DH, search="reference", **kw)
    assert (ref.search, conv.search, ref.n_starts, conv.n_starts) == (
        "reference", "converged", 5, 12,
    )  # fmt: skip
    np.testing.assert_array_equal(ref.reachable, conv.reachable)
    thr = conv.gamma * conv.k_max * (1 - 1e-12)
    ft_ref = ref.reachable & (np.nan_to_num(ref.max_K, nan=-1) >= thr)
    ft_conv = conv.reachable & (np.nan_to_num(conv.max_K, nan=-1) >= thr)
    assert not np.any(ft_ref & ~ft_conv)
    assert ref.n_fault_tolerant <= conv.n_fault_tolerant
    assert ref.to_dict()["search"] == "reference"


@pytest.mark.parametrize(("group", "printed"), [(4, 59.0), (7, 48.0)])
def test_reference_search_gives_the_printed_table7_values(group, printed):
    # Table 7 prints W_K to 1 %: half a unit plus 3.5 of our Monte Carlo standard errors.
    r = W.estimate_workspace(
        P.positioning_design(np.deg2rad(P.TABLE7_BETA_DEG[group])).dh,
        n_points=1500, n_cloud=50_000, seed=7, search="reference",
    )  # fmt: skip
    assert abs(r.W_K_pct - printed) <= 0.5 + 3.5 * r.W_K_stderr_pct


def test_setup_rejects_an_unknown_search():
    with pytest.raises(InvalidArgumentError, match="converged, reference"):
        WCh.workspace_setup(TABLE8_DH, n_points=5, n_cloud=50, search="exhaustive")  # type: ignore[arg-type]


def test_cli_search_option(capsys):
    args = ["workspace", "positioning_table8", "--points", "40", "--cloud", "3000", "--seed", "2"]
    assert main([*args, "--search", "reference", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["search"] == "reference" and d["n_starts"] == 5
    with pytest.raises(SystemExit) as e:
        main([*args, "--search", "exhaustive"])
    assert e.value.code == 2
    assert "converged" in capsys.readouterr().err
