"""Issue 12: hostile command lines. Each listed case gives one stderr line and exit 2 (or the right
answer), no traceback, no partial output.

Cases run in-process through ``cli.main`` with the file descriptors captured (urdfdom writes to
fd 2 directly, so ``capfd``, not ``capsys``); the cases that once crashed the interpreter
(segfaults) or concern signals run in a subprocess.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from fuzz_inputs import BAD_SIDECARS, BAD_URDFS, write_inputs

from fault_tolerant_design.cli import main
from fault_tolerant_design.core.jacobians import named_jacobian
from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.errors import InvalidJacobianError

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return write_inputs(tmp_path_factory.mktemp("fuzz"))


def run(argv: list[str], capfd: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse usage errors
        rc = int(exc.code or 0)
    out, err = capfd.readouterr()
    return rc, out, err


def assert_one_line_error(rc: int, out: str, err: str, match: str | None = None) -> None:
    assert rc == 2, (rc, out, err)
    assert out == "", out  # no partial output
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "model.cpp" not in err
    assert "error:" in lines[0]
    if match is not None:
        assert match.lower() in lines[0].lower(), lines[0]


# ---------------------------------------------------------------------------------------------
# URDFs: urdfdom's own "Error: ... model.cpp" lines never reach stderr; one line each.
_URDF_MESSAGES = {
    "no_movable_joint": "no revolute, continuous or prismatic joint",
    "fixed_joints_only": "no revolute, continuous or prismatic joint",
    "zero_axis": "zero axis",
    "origin_1e308": "beyond",
    "mimic_joint": "mimic",
    "limits_equal": "lower 0 >= upper 0",
    "limits_reversed": "lower 1 >= upper -1",
    "non_utf8": "not UTF-8",
    "xxe_entity": "entities",
    "billion_laughs": "entities",
}


@pytest.mark.parametrize("name", sorted(BAD_URDFS))
def test_bad_urdf_one_line(name, inputs, capfd):
    rc, out, err = run(["analyze", inputs[f"urdf:{name}"], "--samples", "5"], capfd)
    assert_one_line_error(rc, out, err, _URDF_MESSAGES.get(name))


@pytest.mark.parametrize("name", ["zero_axis", "mimic_joint", "non_utf8", "billion_laughs"])
def test_bad_urdf_view_and_dh(name, inputs, capfd, tmp_path):
    html = tmp_path / "x.html"
    rc, out, err = run(["view", inputs[f"urdf:{name}"], "--html", html], capfd)
    assert_one_line_error(rc, out, err, _URDF_MESSAGES.get(name))
    assert not html.exists()
    rc, out, err = run(["dh", "--from-urdf", inputs[f"urdf:{name}"], "--q", "0,0,0"], capfd)
    assert_one_line_error(rc, out, err, _URDF_MESSAGES.get(name))


@pytest.mark.parametrize("name", ["no_movable_joint", "fixed_joints_only"])
def test_no_movable_joint_is_no_segfault(name, inputs):
    # once a segmentation fault in the Jacobian call on a zero-joint model
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "fault_tolerant_design",
            "dh",
            "--from-urdf",
            str(inputs[f"urdf:{name}"]),
            "--q",
            "",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert_one_line_error(
        p.returncode, p.stdout, p.stderr, "no revolute, continuous or prismatic joint"
    )


def test_entities_are_never_expanded(inputs, capfd):
    for name in ("xxe_entity", "billion_laughs"):
        rc, out, err = run(["analyze", inputs[f"urdf:{name}"]], capfd)
        assert rc == 2 and out == ""
        assert "root:" not in err and "aaaaaaaaaa" not in err  # /etc/passwd, the laughs
        assert len(err) < 400


# ---------------------------------------------------------------------------------------------
# Sidecars: one reader, one rule -- analyze and view refuse the same malformed sidecar.
@pytest.mark.parametrize("name", sorted(BAD_SIDECARS))
def test_bad_sidecar_analyze_and_view_agree(name, inputs, capfd, tmp_path):
    urdf = inputs[f"sidecar:{name}"]
    rc, out, err_a = run(["analyze", urdf, "--samples", "5"], capfd)
    assert_one_line_error(rc, out, err_a, "sidecar")
    rc, out, err_v = run(["view", urdf, "--html", tmp_path / "v.html"], capfd)
    assert_one_line_error(rc, out, err_v, "sidecar")
    assert err_a.split("error:", 1)[1] == err_v.split("error:", 1)[1]
    assert not (tmp_path / "v.html").exists()


# ---------------------------------------------------------------------------------------------
# Jacobian files.
_JAC_CASES = {
    "empty.npy": "empty",
    "deep.json": "nested too deeply",
    "bigint.json": "too large",
    "string.json": "real numbers",
    "object.json": "real numbers",
    "ragged.json": "not a numeric array",
    "empty_list.json": "empty",
    "inf.json": "non-finite",
    "nan.csv": "non-finite",
    "text.csv": "cannot read",
    "latin1.csv": "cannot read",
    "scalar.json": "shape",
    "bad.txt": "suffix",
    "complex.npy": "complex128",
    "datetime.npy": "datetime64",
    "three_d.npy": "shape",
}


@pytest.mark.parametrize("name", sorted(_JAC_CASES))
def test_bad_jacobian_file(name, inputs, capfd):
    for cmd in ("measure", "planar-designs", "dh"):
        rc, out, err = run([cmd, inputs[f"jac:{name}"]], capfd)
        assert_one_line_error(rc, out, err, _JAC_CASES[name])
    assert "Warning" not in err  # no ComplexWarning / RuntimeWarning lines before the error


def test_sizes_that_cannot_fit_are_refused_naming_the_size(inputs, capfd):
    rc, out, err = run(["measure", inputs["jac:wide_2x2000000.npy"]], capfd)
    assert_one_line_error(rc, out, err, "2 x 2000000")
    rc, out, err = run(["planar-designs", inputs["jac:wide_2x2000000.npy"]], capfd)
    assert_one_line_error(rc, out, err, "2000000")
    t0 = time.perf_counter()
    rc, out, err = run(["measure", inputs["jac:cols30.npy"], "--failures", "15"], capfd)
    assert_one_line_error(rc, out, err, "1.551e+08")  # binom(30, 15) failure sets
    assert time.perf_counter() - t0 < 30  # refused before working (once: minutes)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["analyze", "planar3r_1", "--samples", "1000000000000"], "1e+12"),
        (["analyze", "planar3r_1", "--samples", "1e12"], "1e+12"),
        (["analyze", "planar3r_1", "--samples", "1.5"], "not an integer"),
        (["analyze", "planar3r_1", "--samples", "0"], "positive"),
        (["workspace", "positioning_table8", "--points", "1e12"], "1e+12"),
        (["workspace", "positioning_table8", "--cloud", "1000000000000"], "1e+12"),
        (["positioning-groups", "--evaluate", "--points", "1e12"], "1e+12"),
        (["planar-analysis", "planar3r_1", "--distances", "0.5:1.5:100000000"], "100000000"),
        (["planar-analysis", "planar3r_1", "--distances", "0.5:10:5"], "outside the workspace"),
        (["planar-analysis", "planar3r_1", "--distances", "nan:1:5"], "START"),
        (["reproduce", "--only", ","], "names no section"),
        (["reproduce", "--only", "nosuch"], "unknown section"),
        (["dh", "eq98", "--urdf", ""], "empty path"),
        (["dh", "--from-urdf", "", "--q", "1"], "empty URDF path"),
        (["view", "planar3r_1", "--html", ""], "empty path"),
        (["measure", "eq32", "--failures", "3"], "failures"),
        (["measure", ""], "neither a built-in"),
        (["measure", "a\0b"], "neither a built-in"),
    ],
    ids=lambda v: " ".join(v) if isinstance(v, list) else None,
)
def test_bad_options(argv, match, capfd):
    rc, out, err = run(argv, capfd)
    assert_one_line_error(rc, out, err, match)


def test_q_beyond_range_is_refused(inputs, capfd, tmp_path):
    rc, out, err = run(["dh", "--from-urdf", inputs["urdf:good"], "--q", "1e308,0,0"], capfd)
    assert_one_line_error(rc, out, err, "1e+06 rad")
    rc, out, err = run(
        ["view", "planar3r_1", "--q", "1e308,0,0", "--html", tmp_path / "x.html"], capfd
    )
    assert_one_line_error(rc, out, err, "1e+06 rad")
    assert not (tmp_path / "x.html").exists()


# ---------------------------------------------------------------------------------------------
# Output locations are checked before any work.
@pytest.mark.parametrize(
    "make_argv",
    [
        lambda f: ["reproduce", "--out", f, "--only", "jacobians"],
        lambda f: ["reproduce", "--out", f / "sub", "--only", "jacobians"],
        lambda f: ["reproduce", "--out", "/proc/ftd-report", "--only", "jacobians"],
        lambda f: ["positioning-groups", "--evaluate", "--figures", f],
        lambda f: ["positioning-groups", "--figures", f / "sub"],
        lambda f: ["dh", "eq98", "--urdf", f / "x.urdf"],
        lambda f: ["dh", "eq98", "--urdf", f.parent],
        lambda f: ["positioning-design", "0", "0", "0", "0", "--urdf", "/proc/x.urdf"],
        lambda f: ["view", "planar3r_1", "--html", f / "x.html"],
        lambda f: ["workspace", "positioning_table8", "--figure", f / "w.png"],
        lambda f: ["planar-analysis", "planar3r_1", "--plot", f / "p.png"],
    ],
)
def test_unwritable_outputs_are_refused_before_the_work(make_argv, inputs, capfd):
    t0 = time.perf_counter()
    rc, out, err = run(make_argv(inputs["file"]), capfd)
    assert_one_line_error(rc, out, err, "cannot write")
    assert time.perf_counter() - t0 < 20  # not after the computation (once: after 97 s)


# ---------------------------------------------------------------------------------------------
# Magnitudes: K scales exactly with J; planar-designs still finds the 4 arms of Table 2.
@pytest.mark.parametrize("name, factor", [("eq32_x1e308.npy", 1e308), ("eq32_x1e-308.npy", 1e-308)])
def test_extreme_scalings_give_the_scaled_answer(name, factor, inputs, capfd):
    rc, out, err = run(["measure", inputs[f"jac:{name}"], "--json"], capfd)
    assert rc == 0 and err == "", err
    d = json.loads(out)
    K32 = measure(named_jacobian("eq32")).K
    # 1e308: exact up to the rounding of the stored entries (<= 2 ulp); 1e-308: the entries
    # are subnormal (about 51 significant bits), so the stored J itself is off by ~1e-16
    assert d["K"] == pytest.approx(K32 * factor, rel=1e-15 if factor > 1 else 1e-14)
    assert d["optimal"] is True
    rc, out, err = run(["planar-designs", inputs[f"jac:{name}"], "--json"], capfd)
    assert rc == 0, err
    designs = json.loads(out)["designs"]
    assert len(designs) == 4
    lengths = sorted(sorted(x / factor for x in des["link_lengths"]) for des in designs)
    ref = sorted(sorted(des["link_lengths"]) for des in json.loads(_designs_json("eq32", capfd)))
    np.testing.assert_allclose(lengths, ref, rtol=1e-13)


def _designs_json(name: str, capfd: pytest.CaptureFixture[str]) -> str:
    rc, out, _ = run(["planar-designs", name, "--json"], capfd)
    assert rc == 0
    return json.dumps(json.loads(out)["designs"])


def test_non_optimal_tiny_jacobian_is_not_called_optimal(inputs, capfd):
    rc, out, err = run(["measure", inputs["jac:skew_x1e-308.npy"], "--json"], capfd)
    assert rc == 0 and err == ""
    assert json.loads(out)["optimal"] is False


def test_eq98_times_1e300_converges(inputs, capfd):
    rc, out, err = run(["measure", inputs["jac:eq98_x1e300.npy"], "--json"], capfd)
    assert rc == 0 and "Traceback" not in err
    assert json.loads(out)["K"] == pytest.approx(
        measure(named_jacobian("eq98")).K * 1e300, rel=1e-12
    )


# ---------------------------------------------------------------------------------------------
# The CLI's last line of defence, warnings, interruption.
def test_unexpected_errors_are_one_line_naming_a_bug_report(monkeypatch, capfd):
    import fault_tolerant_design.cli.cmd_measure as cm

    def boom(*a, **k):
        raise ZeroDivisionError("synthetic")

    monkeypatch.setattr(cm, "measure", boom)
    rc, out, err = run(["measure", "eq32"], capfd)
    assert rc == 1 and out == "" and len(err.splitlines()) == 1
    assert "bug" in err and "ZeroDivisionError" in err and "Traceback" not in err
    rc, out, err = run(["--debug", "measure", "eq32"], capfd)
    assert rc == 1 and "Traceback" in err


def test_library_error_under_debug_stays_one_line(capfd):
    # --debug is for bugs: an input error is one line with or without it
    rc, out, err = run(["--debug", "measure", "nosuch"], capfd)
    assert rc == 2 and out == "" and "Traceback" not in err
    assert len(err.splitlines()) == 1 and err.startswith("ftd measure: error")


def test_keyboard_interrupt_during_start_up(monkeypatch, capfd):
    import fault_tolerant_design.cli as cli

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", interrupted)
    rc, out, err = run(["analyze", "panda"], capfd)
    assert rc == 130 and out == "" and err == "ftd analyze: interrupted\n"


def test_sigint_during_start_up_subprocess():
    p = subprocess.Popen(
        [sys.executable, "-m", "fault_tolerant_design", "analyze", "planar3r_1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # as from a terminal: a shell's background jobs would inherit SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    time.sleep(0.6)  # inside start-up: imports, parser construction, model loading
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert out == ""
    assert "Traceback" not in err and len(err.splitlines()) == 1


def test_warnings_are_not_printed_before_an_error(monkeypatch, capfd):
    import warnings

    import fault_tolerant_design.cli.cmd_measure as cm

    def warn_then_fail(*a, **k):
        warnings.warn("overflow encountered", RuntimeWarning, stacklevel=1)
        np.complex128(1 + 1j).astype(float)  # ComplexWarning
        raise InvalidJacobianError("synthetic failure")

    monkeypatch.setattr(cm, "measure", warn_then_fail, raising=False)
    rc, out, err = run(["measure", "eq32"], capfd)
    assert_one_line_error(rc, out, err, "synthetic failure")


def test_stale_temporary_of_a_killed_view_html_is_removed(tmp_path):
    target = tmp_path / "arms.html"
    code = (
        "import os, tempfile, sys; d, n = sys.argv[1], sys.argv[2];"
        "fd, t = tempfile.mkstemp(prefix=f'.{n}.{os.getpid()}.', suffix='.tmp', dir=d);"
        "os.write(fd, b'x' * 100000); os.kill(os.getpid(), 9)"
    )
    subprocess.run([sys.executable, "-c", code, str(tmp_path), target.name], timeout=60)
    assert len(list(tmp_path.glob(".arms.html.*.tmp"))) == 1  # what SIGKILL leaves behind
    rc = main(["view", "planar3r_1", "--html", str(target)])
    assert rc == 0 and target.is_file()
    assert list(tmp_path.glob(".*.tmp")) == []


def test_reproduce_interrupted_writes_the_finished_sections_marked_partial(
    tmp_path, monkeypatch, capfd
):
    import fault_tolerant_design.report.runner as runner

    real = runner.reproduce

    def interrupt_at_second(*a, progress=None, **k):
        calls: list[str] = []

        def prog(key: str) -> None:
            calls.append(key)
            if len(calls) == 2:
                raise KeyboardInterrupt
            if progress is not None:
                progress(key)

        return real(*a, progress=prog, **k)

    monkeypatch.setattr(runner, "reproduce", interrupt_at_second)
    rc, out, err = run(
        ["reproduce", "--out", tmp_path / "r", "--quick", "--only", "jacobians,table2"], capfd
    )
    assert rc == 130 and out == "" and len(err.splitlines()) == 1
    assert "partial report of 1 of 2" in err
    results = json.loads((tmp_path / "r" / "results.json").read_text())
    assert results["partial"] is True and results["sections_not_run"] == ["table2"]
    assert list(results["sections"]) == ["jacobians"]
    assert "PARTIAL REPORT" in (tmp_path / "r" / "report.md").read_text()


def test_view_html_empty_starts_no_server(capfd):
    rc, out, err = run(["view", "planar3r_1", "--html", ""], capfd)
    assert_one_line_error(rc, out, err, "--html")
    assert "MeshCat" not in out
