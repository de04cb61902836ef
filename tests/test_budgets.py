"""Up-front budgets and contradicting options: refused with one line and exit 2, before any work.

Every request's size is computed from all of its options (products, the effort multiplier, step
counts) and from file headers before loading (:func:`fault_tolerant_design.validation.check_work`);
work that cannot finish is bounded (synthesis joints, column orders, path points, the adaptive
sample cap of the volumes); options that would be ignored or contradict each other are refused.
Small stand-ins stand for huge inputs: a ``.npy`` whose header lies, a tiny ``MAX_ITEMS``.
"""

from __future__ import annotations

import random
import time
from pathlib import Path

import numpy as np
import pytest
from numpy.lib import format as npy_format

from fault_tolerant_design import validation
from fault_tolerant_design.analysis.anthropomorphic import d7_sweep, sizing_sweep
from fault_tolerant_design.analysis.joint_space import analyze
from fault_tolerant_design.analysis.volumes import setup as VS
from fault_tolerant_design.analysis.volumes.trajectory import MAX_PATH_POINTS, _grid
from fault_tolerant_design.analysis.workspace.chunks import check_workspace_work
from fault_tolerant_design.cli import main
from fault_tolerant_design.core.jacobians import load_jacobian, named_jacobian
from fault_tolerant_design.design.column_orders import MAX_ORDERS, column_orders, order_count
from fault_tolerant_design.design.positioning import as_beta, positioning_design
from fault_tolerant_design.design.synthesis import MAX_SYNTHESIS_JOINTS, synthesize
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError

#: A refusal is decided before the work: well within the README's 5 s, in-process.
FAST = 5.0


def run(argv: list[str], capfd: pytest.CaptureFixture[str]) -> tuple[int, str, str, float]:
    t0 = time.perf_counter()
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse usage errors
        rc = int(exc.code or 0)
    dt = time.perf_counter() - t0
    out, err = capfd.readouterr()
    return rc, out, err, dt


def assert_refused(
    argv: list[str], capfd: pytest.CaptureFixture[str], match: str | None = None
) -> str:
    rc, out, err, dt = run(argv, capfd)
    assert rc == 2, (argv, rc, out, err)
    assert out == "", out
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "error:" in lines[0]
    if match is not None:
        assert match.lower() in lines[0].lower(), lines[0]
    assert dt < FAST, (argv, dt)
    return lines[0]


def lying_npy(path: Path, shape: tuple[int, ...], data_bytes: int = 96) -> Path:
    """A ``.npy`` file whose header claims ``shape`` float64 but holds ``data_bytes`` bytes."""
    with open(path, "wb") as fh:
        npy_format.write_array_header_1_0(
            fh, {"descr": "<f8", "fortran_order": False, "shape": shape}
        )
        fh.write(b"\0" * data_bytes)
    return path


# ---------------------------------------------------------------------------------------------
# Files: the header and the CSV fields are checked before anything is allocated or parsed.
def test_npy_header_claiming_1e10_elements_is_refused_naming_the_size(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    f = lying_npy(tmp_path / "huge.npy", (100_000, 100_000))
    line = assert_refused(["measure", f], capfd, "(100000, 100000)")
    assert "1e+10 items" in line
    with pytest.raises(InvalidArgumentError, match="1e\\+10 items"):
        load_jacobian(f)


def test_npy_header_larger_than_the_file_is_refused(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    f = lying_npy(tmp_path / "short.npy", (6, 700))
    assert_refused(["measure", f], capfd, "33600 bytes")
    with pytest.raises(InputFileError, match="96 bytes"):
        load_jacobian(f)


def test_npy_header_over_the_memory_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = lying_npy(tmp_path / "mem.npy", (6, 1000))
    monkeypatch.setattr(validation, "available_memory_bytes", lambda: 1024)
    with pytest.raises(InvalidArgumentError, match="GiB of memory"):
        load_jacobian(f)


def test_npy_object_dtype_and_garbage_header_are_input_errors(tmp_path: Path) -> None:
    f = tmp_path / "obj.npy"
    with open(f, "wb") as fh:
        npy_format.write_array_header_1_0(
            fh, {"descr": "|O", "fortran_order": False, "shape": (2, 3)}
        )
        fh.write(b"\0" * 48)
    with pytest.raises(InputFileError, match="dtype object"):
        load_jacobian(f)
    g = tmp_path / "garbage.npy"
    g.write_bytes(b"\x93NUMPY\x01\x00\x10\x00{'descr': 1}   \n")
    with pytest.raises(InputFileError, match=r"\.npy header"):
        load_jacobian(g)


def test_valid_npy_still_loads(tmp_path: Path) -> None:
    np.save(tmp_path / "ok.npy", named_jacobian("eq98"))
    assert np.array_equal(load_jacobian(tmp_path / "ok.npy"), named_jacobian("eq98"))


@pytest.mark.parametrize("text", ['"1\n2",0,0,0\n0,1,0,0\n', '"1\r\n",0,0,0\n0,1,0,0\n'])
def test_csv_field_with_a_line_break_is_refused(
    tmp_path: Path, capfd: pytest.CaptureFixture[str], text: str
) -> None:
    # csv over splitlines() once joined '"1' and '2"' into the single number 12.
    f = tmp_path / "nl.csv"
    f.write_text(text, newline="")
    assert_refused(["measure", f], capfd, "spanning lines")


def test_valid_csv_with_quotes_and_blank_lines_still_loads(tmp_path: Path) -> None:
    f = tmp_path / "ok.csv"
    f.write_text('"1",0,0,0\n\n0,"1",0,0\n', newline="")
    assert load_jacobian(f).tolist() == [[1, 0, 0, 0], [0, 1, 0, 0]]


# ---------------------------------------------------------------------------------------------
# Products of options: refused before the robot, the clouds or a worker.
@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["volumes", "7r_eq98", "--points", "1e8", "--orientations", "1e8"], "8e+16 items"),
        (["volumes", "7r_eq98", "--effort", "1e6"], "effort 1000000"),
        (["volumes", "7r_eq98", "--fiber-cloud", "1e8", "--effort", "100"], "items"),
        (["volumes", "7r_eq98", "--target-ci", "1e-9"], "200000 positions"),
        (["workspace", "positioning_table8", "--effort", "1e6"], "12000000 seeds"),
        (["workspace", "positioning_table8", "--points", "1e7", "--effort-check"], "items"),
        (["trajectory", "7r_eq98", "--span", "-0.1:0.1", "--step", "1e-12"], "path points"),
        (["anthropomorphic", "--configurations", "1e8"], "33 arms"),
        (["anthropomorphic", "--cloud", "1e8"], "eq 115"),
        (["positioning-groups", "--evaluate", "--points", "1e8"], "arms"),
        (["synthesize", "--rows", "6", "--joints", "100000"], f"at most {MAX_SYNTHESIS_JOINTS}"),
        (["synthesize", "--rows", "6", "--joints", "60"], f"at most {MAX_SYNTHESIS_JOINTS}"),
        (["synthesize", "--rows", "6", "--joints", "1000"], "joints"),
    ],
)
def test_work_that_cannot_fit_or_finish_is_refused_up_front(
    argv: list[str], match: str, capfd: pytest.CaptureFixture[str]
) -> None:
    assert_refused(argv, capfd, match)


def test_permutations_limit_is_bounded_by_9_factorial(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    J = np.hstack([named_jacobian("eq98"), named_jacobian("eq99")[:, :5]])  # 6 x 12
    np.save(tmp_path / "j12.npy", J)
    assert_refused(["permutations", tmp_path / "j12.npy", "--limit", "1e8"], capfd, "362880")
    assert_refused(["permutations", tmp_path / "j12.npy"], capfd, "--limit")
    with pytest.raises(InvalidArgumentError, match=str(MAX_ORDERS)):
        order_count(12, MAX_ORDERS + 1)
    assert order_count(12, MAX_ORDERS) == MAX_ORDERS
    assert order_count(7) == 5040 and order_count(7, 10**8) == 5040  # a limit above n! is n!
    with pytest.raises(InvalidArgumentError, match="positive integer"):
        list(column_orders(4, limit=True))  # type: ignore[arg-type]


def test_volume_budget_counts_every_option() -> None:
    VS.check_volume_work(256)  # the defaults run
    VS.check_volume_work(VS.MAX_ADAPTIVE_POINTS)  # and so does the adaptive cap
    with pytest.raises(InvalidArgumentError, match="items"):
        VS.check_volume_work(256, n_orientations=10**5)
    with pytest.raises(InvalidArgumentError, match="items"):
        VS.check_volume_work(256, fiber_starts=10**6)
    with pytest.raises(InvalidArgumentError, match="items"):
        VS.prepare_volumes("7r_eq98", effort=10**6)  # before the cloud is drawn
    VS.check_volume_work(256, fiber_cloud=10**9, technique="gradient")  # no fiber cloud there


def test_adaptive_target_below_the_cap_floor_is_refused() -> None:
    floor = VS.adaptive_floor_pct()
    assert floor == pytest.approx(100 * 1.331 * 1.959963984540054 / 200_000)
    assert VS.check_target_ci(2 * floor) == 2 * floor
    with pytest.raises(InvalidArgumentError, match="sample cap"):
        VS.check_target_ci(floor / 2)
    with pytest.raises(InvalidArgumentError, match="sample cap"):
        VS.check_target_ci(0.5, max_points=100)  # a smaller cap reaches less
    with pytest.raises(InvalidArgumentError, match="target_ci"):
        VS.check_target_ci(True)


def test_workspace_budget_counts_effort_and_arms(monkeypatch: pytest.MonkeyPatch) -> None:
    check_workspace_work(10_000, 200_000, 1, 1000)  # the defaults run
    with pytest.raises(InvalidArgumentError, match="effort 1000"):
        check_workspace_work(10_000, 200_000, 1000, 1000)
    with pytest.raises(InvalidArgumentError, match="for 7 arms"):
        check_workspace_work(2_000_000, 1, 1, 1000, arms=7)
    monkeypatch.setattr(validation, "available_memory_bytes", lambda: 1 << 20)
    with pytest.raises(InvalidArgumentError, match="GiB of memory"):
        check_workspace_work(10_000, 200_000, 1, 1000)


def test_trajectory_path_points_are_bounded() -> None:
    s, i0 = _grid((-6.0, 8.0), 0.05)
    assert s.size == 281 and s[i0] == 0.0  # the default path is unchanged
    with pytest.raises(InvalidArgumentError, match=str(MAX_PATH_POINTS)):
        _grid((-0.1, 0.1), 1e-12)
    with pytest.raises(InvalidArgumentError, match="step"):
        _grid((-0.1, 0.1), True)  # type: ignore[arg-type]


def test_anthropomorphic_stages_are_checked_before_either_runs() -> None:
    with pytest.raises(InvalidArgumentError, match="33 arms"):
        sizing_sweep(configurations=10**8)
    with pytest.raises(InvalidArgumentError, match="eq 115"):
        d7_sweep(cloud=10**8)
    with pytest.raises(InvalidArgumentError, match="iterations"):
        d7_sweep(iterations=True)  # type: ignore[arg-type]


def test_analyze_counts_samples_times_failure_sets(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(validation, "MAX_ITEMS", 1000)
    with pytest.raises(InvalidArgumentError, match="7 failure sets"):
        analyze("7r_eq98", samples=200)  # 1400 > 1000
    with pytest.raises(InvalidArgumentError, match="starts"):
        analyze("7r_eq98", samples=10, starts=-1)
    with pytest.raises(InvalidArgumentError, match="starts"):
        analyze("7r_eq98", samples=10, starts=True)  # type: ignore[arg-type]


def test_synthesis_joint_bound_in_the_library() -> None:
    with pytest.raises(InvalidArgumentError, match=f"at most {MAX_SYNTHESIS_JOINTS}"):
        synthesize(rows=6, joints=MAX_SYNTHESIS_JOINTS + 1)
    with pytest.raises(InvalidArgumentError, match="starts"):
        synthesize(rows=6, joints=7, starts=True)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Options ignored or contradicting each other.
@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["synthesize", "--rows", "2", "--task", "full"], "contradict"),
        (["synthesize", "--rows", "3", "--task", "planar"], "contradict"),
        (["analyze", "7r_eq98", "--starts", "-1"], "--starts"),
        (["dh", "eq98", "--degrees"], "--degrees is only valid with --from-urdf"),
        (["positioning-groups", "--points", "10"], "--points is only read with --evaluate"),
        (["positioning-groups", "--cloud", "10", "--seed", "1"], "--cloud, --seed are only"),
        (["positioning-design", "1e20", "0", "0", "0"], "360 deg"),
        (["positioning-design", "0", "0", "-361", "0"], "360 deg"),
        (["planar-analysis", "planar4r_14", "--failures", "1", "--only-failure", "1,4"], "set"),
    ],
)
def test_ignored_or_contradicting_options_are_refused(
    argv: list[str], match: str, capfd: pytest.CaptureFixture[str]
) -> None:
    assert_refused(argv, capfd, match)


def test_consistent_rows_and_task_are_accepted(capfd: pytest.CaptureFixture[str]) -> None:
    rc, out, err, _ = run(["synthesize", "--rows", "2", "--task", "planar", "--starts", "1",
                           "--joints", "3"], capfd)  # fmt: skip
    assert rc == 0, err
    assert out.startswith("2 x 3")


def test_beta_bound_keeps_every_angle_of_a_turn() -> None:
    for deg in (-360.0, -180.0, 0.0, 90.0, 359.9, 360.0):
        positioning_design(np.deg2rad([deg, 0.0, 0.0, 0.0]))
    with pytest.raises(InvalidArgumentError, match="2 pi"):
        as_beta(np.deg2rad([0.0, 0.0, 0.0, 360.1]))


# ---------------------------------------------------------------------------------------------
# Generated cases: random hostile option combinations and lying headers, each one line, exit 2,
# fast. Each generated command has at least one factor that alone breaks the budget, the others
# drawn from valid values.
_HUGE = ["1e8", "99999999", "5e7"]
#: (command, valid options with values, the options one of which gets a huge value, and the
#: huge values that break the budget alone for that option when not the default list).
_COMMANDS: list[tuple[list[str], dict[str, list[str]], list[str], dict[str, list[str]]]] = [
    (
        ["volumes", "7r_eq98"],
        {"--orientations": ["1", "8", "64"], "--starts": ["1", "8"], "--cloud": ["1000", "2e5"]},
        ["--orientations", "--effort", "--fiber-starts", "--fiber-cloud", "--points"],
        {"--effort": ["1e4", "1e6", "99999"], "--fiber-cloud": ["1e8", "99999999"]},
    ),
    (
        ["workspace", "positioning_table8"],
        {"--points": ["10", "1e4"], "--cloud": ["100", "2e5"], "--chunk-size": ["1", "1000"]},
        ["--effort", "--points"],
        {"--effort": ["1e7", "1e8"]},
    ),
    (["anthropomorphic"], {"--starts": ["1", "256"]}, ["--configurations", "--cloud"], {}),
    (["positioning-groups", "--evaluate"], {"--cloud": ["100", "1e5"]}, ["--points"], {}),
]


def _generated_cases(seed: int, count: int) -> list[list[str]]:
    rng = random.Random(seed)
    cases = []
    for _ in range(count):
        base, valid, huge, values = rng.choice(_COMMANDS)
        big = rng.choice(huge)
        argv = list(base)
        for opt, choices in valid.items():
            if opt != big and rng.random() < 0.5:
                argv += [opt, rng.choice(choices)]
        if big == "--points" and base[0] == "volumes" and "--orientations" not in argv:
            argv += ["--orientations", "8"]
        cases.append([*argv, big, rng.choice(values.get(big, _HUGE))])
    return cases


@pytest.mark.parametrize("argv", _generated_cases(23, 24))
def test_generated_huge_products_are_one_line_exit_2_fast(
    argv: list[str], capfd: pytest.CaptureFixture[str]
) -> None:
    line = assert_refused(argv, capfd)
    assert "items" in line or "GiB" in line, line


@pytest.mark.parametrize("seed", range(12))
def test_generated_lying_npy_headers_are_refused_fast(
    seed: int, tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    rng = random.Random(seed)
    ndim = rng.choice([2, 2, 3, 1])
    shape = tuple(rng.choice([6, 7, 10 ** rng.randint(3, 7)]) for _ in range(ndim))
    if all(d < 100 for d in shape):
        shape = (6, 10**6)
    f = lying_npy(tmp_path / "x.npy", shape, data_bytes=rng.choice([0, 8, 96, 4096]))
    line = assert_refused([rng.choice(["measure", "dh", "permutations"]), f], capfd)
    assert "header" in line and str(shape[0]) in line, line


@pytest.mark.slow  # over 20 s (draws a volume context and runs two chunks)
def test_adaptive_run_stops_at_its_cap_and_says_so() -> None:
    from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
    from fault_tolerant_design.cli.cmd_volumes import summary

    ctx = VS.prepare_volumes(
        "modified_arm", n_cloud=2_000, chunk_points=32, fiber_starts=2, fiber_cloud=2_000
    )
    target = 1.01 * VS.adaptive_floor_pct(64)  # reachable in principle, not with 64 points
    last = list(iter_volumes(ctx, target_ci=target, max_points=64, min_points=32))[-1]
    assert last.points == 64 and last.complete and last.target_reached is False
    d = last.to_dict()
    assert d["target_reached"] is False and d["target_ci"] == target
    assert "STOPPED at the sample cap of 64 positions" in summary(last)
    fixed = list(iter_volumes(ctx, points=32))[-1]
    assert fixed.target_reached is None and "target_reached" not in fixed.to_dict()


def test_text_jacobian_is_budgeted_by_its_size(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = tmp_path / "j.json"
    f.write_text("[[1, 0, 0], [0, 1, 0]]")
    assert load_jacobian(f).shape == (2, 3)
    monkeypatch.setattr(validation, "available_memory_bytes", lambda: 100)
    for suffix in (".json", ".csv"):
        g = f.with_suffix(suffix)
        g.write_text("1,0,0\n0,1,0\n" if suffix == ".csv" else f.read_text())
        with pytest.raises(InvalidArgumentError, match="bytes of text"):
            load_jacobian(g)


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--algorithm", "A", "--orientations", "4"], "--orientations is only read by"),
        (["--technique", "gradient", "--effort", "2"], "--effort only tunes the manifold"),
        (["--technique", "pseudoinverse", "--starts", "2", "--fiber-cloud", "9"], "them"),
        (["--technique", "gradient", "--fiber-starts", "0"], "--fiber-starts"),
    ],
)
def test_volume_options_the_run_would_ignore_are_refused(
    argv: list[str], match: str, capfd: pytest.CaptureFixture[str]
) -> None:
    assert_refused(["volumes", "7r_eq98", *argv], capfd, match)
