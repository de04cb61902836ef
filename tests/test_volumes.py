"""Six-dimensional volumes (Section 7.3.4): estimator, chunks, A vs B, R_max of Table 19, CLI.

Monte Carlo tolerances are stated per test: agreement of two independent estimates within 2.5
combined standard errors of their difference (the 95 % intervals of both runs overlap with room),
R_max to the printed precision of Table 19 (0.1 m).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from fault_tolerant_design.analysis.volumes import chunks as VC
from fault_tolerant_design.analysis.volumes import estimate as V
from fault_tolerant_design.analysis.volumes import result as VE
from fault_tolerant_design.analysis.volumes import setup as VS
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.execution import job as CJ


@pytest.fixture(scope="module")
def ctx_mod() -> VC.VolumeContext:
    return VS.prepare_volumes(
        "modified_arm", n_cloud=20_000, chunk_points=32, fiber_starts=8, fiber_cloud=20_000
    )


def test_estimator_scales_means_to_volumes(ctx_mod: VC.VolumeContext) -> None:
    # Per-position values r, t, o, f of 4 positions, by hand.
    vals = np.array([[1, 1, 0.5, 0.25], [1, 0, 1.0, 0.0], [0, 0, 0, 0], [1, 1, 0.5, 0.5]])
    comb = {
        "n": 4,
        "sum": vals.sum(0),
        "sumsq": (vals**2).sum(0),
        "positions": np.zeros((4, 3)),
        "values": vals,
    }
    r = VE.result_from(ctx_mod, comb)
    ball = 4 / 3 * math.pi * ctx_mod.radius**3
    assert r.volumes["V_r"] == pytest.approx(0.75 * ball)
    assert r.volumes["V_6d"] == pytest.approx(0.5 * ball * math.pi**2)  # eq 101
    assert r.volumes["V_FT"] == pytest.approx(0.1875 * ball * math.pi**2)  # eq 112
    # Percentages of 4/3 pi R_max^3 (Table 15), the ball is 1.1 R_max.
    assert r.pct["V_r"] == pytest.approx(75 * 1.1**3)
    se = np.std(vals[:, 0], ddof=1) / 2
    assert r.ci95["V_r"] == pytest.approx(1.959963984540054 * se * ball)


def test_r_max_matches_table_19(ctx_mod: VC.VolumeContext) -> None:
    # Table 19 prints R_max to 0.1 m: modified arm 5.1, min robot of (98) 6.0.
    assert ctx_mod.R_max == pytest.approx(5.1, abs=0.05)
    ctx = VS.prepare_volumes("7r_eq98_min", n_cloud=50_000)
    assert ctx.R_max == pytest.approx(6.0, abs=0.05)


@pytest.mark.slow  # over 20 s (Monte Carlo chunks)
def test_chunks_are_pure_and_combine_in_any_order(ctx_mod: VC.VolumeContext) -> None:
    a = V.volume_chunk(ctx_mod, 3, CJ.chunk_rng(ctx_mod.seed, 3))
    b = V.volume_chunk(ctx_mod, 3, CJ.chunk_rng(ctx_mod.seed, 3))
    np.testing.assert_array_equal(a["values"], b["values"])
    c = V.volume_chunk(ctx_mod, 4, CJ.chunk_rng(ctx_mod.seed, 4))
    one, two = VE.sum_partials([a, c]), VE.sum_partials([c, a])
    np.testing.assert_array_equal(one["values"], two["values"])
    np.testing.assert_allclose(one["sum"], a["sum"] + c["sum"])
    v = a["values"]
    assert np.all(v[:, 1] <= v[:, 0]) and np.all(v[:, 3] <= v[:, 2] + 1e-12)  # FT within reach


@pytest.mark.slow
def test_algorithms_a_and_b_agree_on_v6d() -> None:
    # Independent seeds; |A - B| within 2.5 standard errors of the difference.
    kw = dict(n_cloud=30_000, fiber_starts=4, fiber_cloud=20_000, k_threshold=0.2)
    ra = list(
        V.iter_volumes(
            VS.prepare_volumes("modified_arm", algorithm="A", seed=11, chunk_points=64, **kw),
            points=512,
        )
    )[-1]
    rb = list(
        V.iter_volumes(
            VS.prepare_volumes(
                "modified_arm", algorithm="B", n_orientations=8, seed=12, chunk_points=32, **kw
            ),
            points=96,
        )
    )[-1]
    se = math.hypot(ra.ci95_pct["V_6d"], rb.ci95_pct["V_6d"]) / 1.959963984540054
    assert abs(ra.pct["V_6d"] - rb.pct["V_6d"]) < 2.5 * se
    assert (
        abs(ra.pct["V_r"] - rb.pct["V_r"])
        < 2.5 * math.hypot(ra.ci95_pct["V_r"], rb.ci95_pct["V_r"]) / 1.96 + 1e-9
    )


@pytest.mark.slow  # over 20 s (runs to a CI target)
def test_target_ci_stops_at_the_requested_half_width(ctx_mod: VC.VolumeContext) -> None:
    runs = list(V.iter_volumes(ctx_mod, target_ci=30.0, min_points=32))
    last = runs[-1]
    assert last.complete and last.max_ci95_pct <= 30.0


def test_bad_input_raises() -> None:
    with pytest.raises(ModelError, match="ftd workspace"):
        VS.prepare_volumes("planar4r_1")
    with pytest.raises(InvalidArgumentError, match="orientations"):
        VS.prepare_volumes("modified_arm", n_orientations=0)
    with pytest.raises(InvalidArgumentError, match="algorithm"):
        VS.prepare_volumes("modified_arm", algorithm="C")


def _ftd(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.slow  # over 20 s (runs ftd volumes)
def test_cli_json_contract() -> None:
    p = _ftd(
        "volumes",
        "modified_arm",
        "--points",
        "16",
        "--cloud",
        "5000",
        "--fiber-starts",
        "4",
        "--fiber-cloud",
        "5000",
        "--orientations",
        "2",
        "--json",
    )
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for k in (
        "R_max",
        "V_r_pct",
        "V_FT3d_pct",
        "V_6d_pct",
        "V_FT_pct",
        "V_r",
        "V_FT3d",
        "V_6d",
        "V_FT",
        "points",
        "orientations",
        "algorithm",
        "k_threshold",
        "seed",
    ):
        assert k in d
    assert set(d["ci95_pct"]) == {"V_r_pct", "V_FT3d_pct", "V_6d_pct", "V_FT_pct"}
    assert d["points"] == 16 and d["orientations"] == 2 and d["algorithm"] == "B"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("volumes", "planar4r_1"), "ftd workspace"),
        (("volumes", "modified_arm", "--orientations", "0"), "--orientations"),
        (("volumes", "modified_arm", "--target-ci", "0"), "--target-ci"),
        (("volumes", "modified_arm", "--fiber-starts", "-1"), "--fiber-starts"),
        (("trajectory", "modified_arm", "--span", "1:2"), "--span"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(args: tuple[str, ...], needle: str) -> None:
    p = _ftd(*args)
    assert p.returncode == 2
    assert needle in p.stderr and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.slow
@pytest.mark.parametrize(
    ("robot", "printed"),
    [
        ("7r_eq98_min", {"V_r": 99.0, "V_6d": 49.0, "V_FT": 27.0}),
        ("modified_arm", {"V_r": 100.0, "V_FT3d": 78.0, "V_6d": 49.0, "V_FT": 10.0}),
    ],
)
def test_table_19_small_sample(robot: str, printed: dict[str, float]) -> None:
    # Table 19. Tolerance: the criterion, the run's 95 % interval (384 samples: about
    # +-6 points) or 3 points, plus half a printed unit. The min robot's V_FT3d (printed 81) is
    # an erratum: the printed value is a lower bound from 1000 sampled orientations and the
    # converged 4-D search gives more (docs/errata.md); it is checked not to fall below it.
    ctx = VS.prepare_volumes(robot, algorithm="A", n_cloud=50_000, chunk_points=128, seed=5)
    r = list(V.iter_volumes(ctx, points=384))[-1]
    for key, value in printed.items():
        assert abs(r.pct[key] - value) <= max(r.ci95_pct[key], 3.0) + 0.5, (key, r.pct[key])
    if robot == "7r_eq98_min":
        assert r.pct["V_FT3d"] + r.ci95_pct["V_FT3d"] >= 81.0 - 0.5, r.pct["V_FT3d"]
