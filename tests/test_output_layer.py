"""The output layer: files and streams that cannot be written give one line and a non-zero status.

Files (:mod:`fault_tolerant_design.io`): a name longer than the file system allows is refused up
front by every writing option; device nodes, FIFOs, sockets and links to them are never written
through nor replaced. Streams (:mod:`fault_tolerant_design.cli.common`): a standard output on a
full device, closed, or with an encoding that cannot hold the text is one line and exit 2; a
reader that went away is a quiet 141; a standard error that cannot be written never fails a run.
In-process through ``cli.main`` where possible; real streams (``/dev/full``, a closed descriptor,
a pipe closed early) in subprocesses.
"""

from __future__ import annotations

import errno
import io
import os
import random
import socket
import stat
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

import fault_tolerant_design.cli.common as common
from fault_tolerant_design.cli import EXIT_BROKEN_PIPE, main
from fault_tolerant_design.errors import InputFileError
from fault_tolerant_design.io import (
    NAME_MAX,
    PATH_MAX,
    atomic_write_text,
    captured_stderr,
    check_output_dir,
    check_output_file,
    check_path,
)

REPO = Path(__file__).resolve().parents[1]


def run(argv: list[str], capfd: pytest.CaptureFixture[str]) -> tuple[int, str, str, float]:
    t0 = time.monotonic()
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:
        rc = int(exc.code or 0)
    out, err = capfd.readouterr()
    return rc, out, err, time.monotonic() - t0


def assert_refused(rc: int, out: str, err: str, seconds: float, match: str = "") -> None:
    assert rc == 2, (rc, out, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "error:" in lines[0] and "Traceback" not in err and "internal" not in err
    assert match.lower() in lines[0].lower(), lines[0]
    assert seconds < 5, seconds


# Every option that writes, in a command line that is cheap up to the write (the refusal must
# come before the work). ``{}`` is the hostile target.
FILE_OPTIONS = {
    "dh --urdf": ["dh", "eq98", "--urdf", "{}"],
    "positioning-design --urdf": ["positioning-design", "90", "90", "90", "90", "--urdf", "{}"],
    "view --html": ["view", "7r_eq98", "--html", "{}"],
    "planar-analysis --plot": ["planar-analysis", "planar3r_1", "--plot", "{}"],
    "workspace --figure": ["workspace", "positioning_table8", "--points", "20", "--figure", "{}"],
}
DIR_OPTIONS = {
    "positioning-groups --figures": ["positioning-groups", "--figures", "{}"],
    "reproduce --out": ["reproduce", "--quick", "--only", "jacobians", "--out", "{}"],
    "permutations --urdf-dir": ["permutations", "eq98", "--urdf-dir", "{}"],
    "workspace --checkpoint": [
        "workspace",
        "positioning_table8",
        "--points",
        "20",
        "--checkpoint",
        "{}",
    ],
    "volumes --checkpoint": ["volumes", "positioning_table8", "--checkpoint", "{}"],
}
ALL_OPTIONS = {**FILE_OPTIONS, **DIR_OPTIONS}


def argv_for(option: str, target: object) -> list[str]:
    return [str(target) if a == "{}" else a for a in ALL_OPTIONS[option]]


# ---------------------------------------------------------------------------------------------
# Names too long


@pytest.mark.parametrize("option", sorted(ALL_OPTIONS))
def test_a_name_too_long_is_refused_up_front(option, tmp_path, capfd):
    target = tmp_path / ("n" * (NAME_MAX + 20) + ".out")
    rc, out, err, s = run(argv_for(option, target), capfd)
    assert_refused(rc, out, err, s, f"{NAME_MAX + 24} bytes long")


def test_a_path_too_long_is_refused_up_front(tmp_path, capfd):
    target = tmp_path.joinpath(*["d" * 200] * (PATH_MAX // 200 + 1), "x.urdf")
    rc, out, err, s = run(argv_for("dh --urdf", target), capfd)
    assert_refused(rc, out, err, s, "the file system allows")


def test_analyze_reading_a_name_too_long(tmp_path, capfd):
    rc, out, err, s = run(["analyze", tmp_path / ("a" * 300 + ".npy")], capfd)
    assert_refused(rc, out, err, s, "file name too long")
    rc, out, err, s = run(["measure", tmp_path / ("a" * 300 + ".npy")], capfd)
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err


def test_check_path_limits():
    assert check_path("a" * NAME_MAX) == Path("a" * NAME_MAX)
    with pytest.raises(InputFileError, match="bytes long"):
        check_path("a" * (NAME_MAX + 1))
    with pytest.raises(InputFileError, match="bytes long"):  # UTF-8 bytes count, not characters
        check_path("\u00e4" * (NAME_MAX // 2 + 1))
    with pytest.raises(InputFileError, match="bytes long"):
        check_path("/".join(["b" * 100] * (PATH_MAX // 100 + 1)))
    with pytest.raises(InputFileError, match="NUL"):
        check_path("a\0b")


# ---------------------------------------------------------------------------------------------
# Special files are never written through nor replaced


@pytest.fixture
def specials(tmp_path: Path) -> Iterator[dict[str, Path]]:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    sock_path = tmp_path / "sock"
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(sock_path))
    links = {}
    for name, dest in (("link_null", "/dev/null"), ("link_fifo", fifo), ("link_sock", sock_path)):
        links[name] = tmp_path / name
        links[name].symlink_to(dest)
    chain = tmp_path / "link_link_fifo"
    chain.symlink_to(links["link_fifo"])
    try:
        yield {
            "/dev/null": Path("/dev/null"),
            "/dev/zero": Path("/dev/zero"),
            "/proc/self/fd/1": Path("/proc/self/fd/1"),
            "fifo": fifo,
            "socket": sock_path,
            **links,
            "link_link_fifo": chain,
        }
    finally:
        sock.close()


def _mode(p: Path) -> int:
    return os.stat(p).st_mode


@pytest.mark.parametrize("option", sorted(ALL_OPTIONS))
def test_every_output_option_refuses_special_files(option, specials, capfd):
    for name in ("/dev/null", "fifo", "socket", "link_null", "link_fifo"):
        target = specials[name]
        before = _mode(target)
        rc, out, err, s = run(argv_for(option, target), capfd)
        assert_refused(rc, out, err, s, "cannot write")
        assert _mode(target) == before, name  # still the same kind of file
        assert not stat.S_ISREG(_mode(target))


def test_proc_self_fd_is_never_replaced(specials, capfd):
    rc, out, err, s = run(argv_for("dh --urdf", "/proc/self/fd/1"), capfd)
    assert_refused(rc, out, err, s, "cannot write")


def test_atomic_writes_refuse_special_files(specials):
    for name, target in specials.items():
        if name == "/proc/self/fd/1" and stat.S_ISREG(_mode(target)):
            continue  # stdout redirected to a regular file: writable as any file
        before = _mode(target)
        with pytest.raises(InputFileError, match="only regular files"):
            atomic_write_text(target, "x")
        with pytest.raises(InputFileError, match="only regular files"):
            check_output_file(target)
        with pytest.raises(InputFileError):
            check_output_dir(target)
        assert _mode(target) == before


def test_regular_files_and_new_paths_as_before(tmp_path, capfd):
    new = tmp_path / "arm.urdf"
    rc, _out, _err, _ = run(["dh", "eq98", "--urdf", new], capfd)
    assert rc == 0 and stat.S_ISREG(_mode(new)) and "<robot" in new.read_text()
    link = tmp_path / "link.urdf"
    link.symlink_to(new)  # a link to a regular file is replaced by the file, as before
    rc, _out, _err, _ = run(["dh", "eq98", "--urdf", link], capfd)
    assert rc == 0 and not link.is_symlink() and 'name="link"' in link.read_text()
    dangling = tmp_path / "dangling.urdf"
    dangling.symlink_to(tmp_path / "nowhere")
    assert atomic_write_text(dangling, "x") == dangling and dangling.read_text() == "x"


@pytest.mark.parametrize("code", ["ENOSPC", "EDQUOT", "EIO", "EROFS", "EACCES", "EFBIG"])
@pytest.mark.parametrize("where", ["fsync", "replace", "mkstemp"])
def test_write_errors_are_one_line_and_leave_nothing(code, where, tmp_path, capfd, monkeypatch):
    import fault_tolerant_design.io as ftd_io

    number = getattr(errno, code)

    def fail(*a, **k):  # type: ignore[no-untyped-def]
        raise OSError(number, os.strerror(number))

    target = {"fsync": ftd_io.os, "replace": ftd_io.os, "mkstemp": ftd_io.tempfile}[where]
    dest = tmp_path / "arm.urdf"
    with monkeypatch.context() as m:
        if where == "mkstemp":  # the up-front probe passes, the write itself fails
            real = ftd_io.tempfile.mkstemp

            def mkstemp(*a, **k):  # type: ignore[no-untyped-def]
                if str(k.get("prefix", "")).startswith(".ftd-write-check"):
                    return real(*a, **k)
                fail()

            m.setattr(target, "mkstemp", mkstemp)
        else:
            m.setattr(target, where, fail)
        rc, _out, err, _ = run(["dh", "eq98", "--urdf", dest], capfd)
    assert rc == 2 and len(err.splitlines()) == 1, err
    assert os.strerror(number).lower() in err.lower() and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no partial file, no temporary


# ---------------------------------------------------------------------------------------------
# Streams, in-process


class _FailingStream(io.StringIO):
    def __init__(self, exc: BaseException, after: int = 0) -> None:
        super().__init__()
        self.exc, self.after = exc, after

    def write(self, s: str) -> int:
        if self.tell() >= self.after:
            raise self.exc
        return super().write(s)

    def flush(self) -> None:
        if self.tell() >= self.after:
            raise self.exc

    def isatty(self) -> bool:
        return False


def _closed_stream() -> io.StringIO:
    s = io.StringIO()
    s.close()
    return s


def _run_with(stdout, stderr, argv):  # type: ignore[no-untyped-def]
    saved = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = stdout, stderr
    try:
        try:
            return main(argv)
        except SystemExit as exc:
            return int(exc.code or 0)
    finally:
        sys.stdout, sys.stderr = saved


STDOUT_FAULTS = {
    "ENOSPC": (
        lambda: _FailingStream(OSError(errno.ENOSPC, "No space left on device")),
        2,
        "no space left",
    ),
    "EIO": (lambda: _FailingStream(OSError(errno.EIO, "Input/output error")), 2, "input/output"),
    "EBADF": (lambda: _FailingStream(OSError(errno.EBADF, "Bad file descriptor")), 2, "bad file"),
    "closed": (_closed_stream, 2, "closed file"),
    "EPIPE": (
        lambda: _FailingStream(BrokenPipeError(errno.EPIPE, "Broken pipe")),
        EXIT_BROKEN_PIPE,
        None,
    ),
    "EPIPE later": (
        lambda: _FailingStream(BrokenPipeError(errno.EPIPE, "Broken pipe"), 30),
        EXIT_BROKEN_PIPE,
        None,
    ),
}
COMMANDS = [
    ["measure", "eq98"],
    ["measure", "eq98", "--json"],
    ["dh", "eq98", "--json"],
    ["--help"],
    ["measure", "--help"],
]


@pytest.mark.parametrize("fault", sorted(STDOUT_FAULTS))
@pytest.mark.parametrize("argv", COMMANDS, ids=" ".join)
def test_stdout_faults(fault, argv):
    make, status, match = STDOUT_FAULTS[fault]
    err = io.StringIO()
    assert _run_with(make(), err, argv) == status
    lines = err.getvalue().splitlines()
    if match is None:
        assert lines == []  # a broken pipe ends quietly
    else:
        assert len(lines) == 1 and match in lines[0].lower(), lines
        assert "cannot write stdout" in lines[0] and "Traceback" not in err.getvalue()


def test_stdout_encoding_that_cannot_hold_a_name(tmp_path):
    urdf = (REPO / "urdf" / "7r_eq98.urdf").read_text()
    arm = tmp_path / "arm.urdf"
    arm.write_text(urdf.replace('<robot name="7r_eq98"', '<robot name="arm_\u00e4"'), "utf-8")
    ascii_out = io.TextIOWrapper(io.BytesIO(), encoding="ascii")
    err = io.StringIO()
    rc = _run_with(ascii_out, err, ["view", str(arm), "--html", str(tmp_path / "a.html")])
    assert rc == 2
    lines = err.getvalue().splitlines()
    assert len(lines) == 1 and "encoding 'ascii'" in lines[0] and "PYTHONIOENCODING" in lines[0]


@pytest.mark.parametrize(
    "stderr",
    [
        _FailingStream(OSError(errno.ENOSPC, "No space left on device")),
        _closed_stream(),
        _FailingStream(BrokenPipeError(errno.EPIPE, "Broken pipe")),
    ],
    ids=["full", "closed", "broken"],
)
def test_stderr_that_cannot_be_written_never_fails_a_run(stderr):
    out = io.StringIO()
    assert _run_with(out, stderr, ["measure", "eq98", "--json"]) == 0
    assert '"K"' in out.getvalue()
    assert _run_with(io.StringIO(), stderr, ["measure", "nosuch"]) == 2  # the status still says


def test_debug_on_an_input_error_is_one_line(capfd):
    for argv in (["--debug", "measure", "nosuch"], ["--debug", "dh", "eq98", "--urdf", ""]):
        rc, _out, err, _ = run(argv, capfd)
        assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    rc, _out, err, _ = run(["--debug", "measure", "--failures", "x", "eq98"], capfd)
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err


def test_debug_on_a_bug_shows_the_traceback(capfd, monkeypatch):
    import fault_tolerant_design.cli.cmd_measure as cm

    def boom(*a, **k):  # type: ignore[no-untyped-def]
        raise ZeroDivisionError("synthetic")

    monkeypatch.setattr(cm, "measure", boom)
    rc, _out, err, _ = run(["--debug", "measure", "eq98"], capfd)
    assert rc == 1 and "Traceback" in err and "ZeroDivisionError" in err.splitlines()[-1]


# ---------------------------------------------------------------------------------------------
# Progress bars and native stderr


def test_bars_only_on_a_terminal(monkeypatch):
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(sys, "stderr", io.StringIO())
    with common.new_bar(10, "x") as bar:
        assert bar.disable
    monkeypatch.setattr(sys, "stderr", Tty())
    with common.new_bar(10, "x") as bar:
        assert not bar.disable


def test_execution_progress_uses_the_one_bar(monkeypatch):
    from fault_tolerant_design.cli import execution_options

    made = []

    def fake(total, desc):  # type: ignore[no-untyped-def]
        made.append((total, desc))
        return common.new_bar(total, desc)

    monkeypatch.setattr(execution_options, "new_bar", fake)

    class Update:
        estimate = None
        units_new = 3

    with execution_options.execution_progress(10, "points") as monitor:
        monitor(Update())  # type: ignore[arg-type]
    assert made == [(10, "points")]


def test_captured_stderr_keeps_native_lines(capfd):
    with captured_stderr() as native:
        os.write(2, b"Error:   from C++\n")
    assert native == ["Error:   from C++\n"]
    assert capfd.readouterr().err == ""


@pytest.mark.parametrize("geometry", ["", "<mesh/>", '<mesh filename="x.stl" scale="1 1"/>'])
def test_view_of_a_bad_visual_is_one_warning(tmp_path, capfd, geometry):
    text = (REPO / "urdf" / "7r_eq98.urdf").read_text()
    link = '<link name="base_link">'
    assert link in text
    bad = f"{link}<visual><geometry>{geometry}</geometry></visual>"
    arm = tmp_path / "bad_visual.urdf"
    arm.write_text(text.replace(link, bad, 1))
    rc, _out, err, _ = run(["view", arm, "--html", tmp_path / "v.html"], capfd)
    assert rc == 0, err
    lines = err.splitlines()
    assert len(lines) == 1 and "warning: the visual geometry" in lines[0], err
    assert "link.cpp" not in err


# ---------------------------------------------------------------------------------------------
# Real streams (subprocesses)


def _ftd(*args: str, **kw) -> subprocess.CompletedProcess[bytes]:  # type: ignore[no-untyped-def]
    env = dict(os.environ, PYTHONPATH=str(REPO))
    env.update(kw.pop("env", {}))
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args], cwd=REPO, env=env, **kw
    )


def test_stdout_on_a_full_device():
    with open("/dev/full", "w") as full:
        p = _ftd("measure", "eq98", "--json", stdout=full, stderr=subprocess.PIPE)
    assert p.returncode == 2
    assert p.stderr.decode().splitlines() == [
        "ftd measure: error: cannot write stdout: No space left on device"
    ]


def test_stdout_closed():
    p = _ftd(
        "measure",
        "eq98",
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: os.close(1),
    )
    assert p.returncode == 2
    lines = p.stderr.decode().splitlines()
    assert len(lines) == 1 and "stdout is closed" in lines[0]


@pytest.mark.parametrize("args", [("measure", "eq98", "--json"), ("--help",)])
def test_a_pipe_closed_early_is_a_quiet_141(args):
    r, w = os.pipe()
    os.close(r)  # the reader went away (``| head -c 20`` after its 20 bytes)
    try:
        p = _ftd(*args, stdout=w, stderr=subprocess.PIPE)
    finally:
        os.close(w)
    assert p.returncode == EXIT_BROKEN_PIPE == 141
    assert p.stderr == b""  # no "Exception ignored", no traceback


def test_stderr_on_a_full_device_does_not_fail_the_run():
    with open("/dev/full", "w") as full:
        p = _ftd("measure", "eq98", stdout=subprocess.PIPE, stderr=full)
        assert p.returncode == 0 and b"K" in p.stdout
        p = _ftd("measure", "nosuch", stdout=subprocess.PIPE, stderr=full)
        assert p.returncode == 2


def test_fifo_output_does_not_hang(tmp_path):
    fifo = tmp_path / "out.urdf"
    os.mkfifo(fifo)
    p = _ftd("dh", "eq98", "--urdf", str(fifo), capture_output=True, timeout=60)
    assert p.returncode == 2 and b"FIFO" in p.stderr and stat.S_ISFIFO(_mode(fifo))


def test_ascii_stdout_with_a_non_ascii_name(tmp_path):
    urdf = (REPO / "urdf" / "7r_eq98.urdf").read_text()
    arm = tmp_path / "arm.urdf"
    arm.write_text(urdf.replace('<robot name="7r_eq98"', '<robot name="arm_\u00e4"'), "utf-8")
    p = _ftd(
        "view",
        str(arm),
        "--html",
        str(tmp_path / "a.html"),
        capture_output=True,
        env={"PYTHONIOENCODING": "ascii"},
    )
    assert p.returncode == 2
    lines = p.stderr.decode().splitlines()
    assert len(lines) == 1 and "encoding 'ascii'" in lines[0]


# ---------------------------------------------------------------------------------------------
# Generated cases: random hostile output paths and stream states


def _hostile_target(rng: random.Random, base: Path, specials: dict[str, Path]) -> Path:
    kind = rng.choice(
        ["long_name", "long_path", "special", "dir_is_file", "under_file", "existing_dir"]
    )
    alphabet = "abcXYZ019_-.\u00e4\u20ac "
    if kind == "long_name":
        n = rng.randint(NAME_MAX + 1, NAME_MAX + 200)
        name = "".join(rng.choice(alphabet) for _ in range(n))
        return base / ("x" + name)
    if kind == "long_path":
        parts = [
            "".join(rng.choice(alphabet) for _ in range(rng.randint(100, NAME_MAX)))
            for _ in range(PATH_MAX // 100 + 1)
        ]
        return base.joinpath(*parts)
    if kind == "special":
        return specials[rng.choice(sorted(k for k in specials if k != "/proc/self/fd/1"))]
    if kind == "existing_dir":
        d = base / f"dir{rng.randint(0, 10**6)}"
        d.mkdir(exist_ok=True)
        return d
    blocker = base / f"file{rng.randint(0, 10**6)}"
    blocker.write_text("x")
    if kind == "dir_is_file":
        return blocker
    return blocker / "below" / "out"


def test_generated_hostile_outputs(specials, tmp_path, capfd):
    rng = random.Random(23)
    names = sorted(ALL_OPTIONS)
    for _ in range(30):
        option = rng.choice(names)
        target = _hostile_target(rng, tmp_path, specials)
        if option in FILE_OPTIONS and target.name.startswith("file") and target.is_file():
            continue  # an existing regular file is a valid file target
        if option in DIR_OPTIONS and target.name.startswith("dir") and target.is_dir():
            continue  # an existing directory is a valid directory target
        before = {k: _mode(p) for k, p in specials.items()}
        rc, out, err, s = run(argv_for(option, target), capfd)
        assert_refused(rc, out, err, s)
        assert {k: _mode(p) for k, p in specials.items()} == before


def test_generated_stream_states():
    rng = random.Random(2323)
    for _ in range(20):
        fault = rng.choice(sorted(STDOUT_FAULTS))
        make, status, match = STDOUT_FAULTS[fault]
        argv = rng.choice(COMMANDS)
        stderr_broken = rng.random() < 0.3
        err = _FailingStream(OSError(errno.ENOSPC, "full")) if stderr_broken else io.StringIO()
        assert _run_with(make(), err, argv) == status, (fault, argv)
        if not stderr_broken:
            lines = err.getvalue().splitlines()
            assert len(lines) == (0 if match is None else 1), (fault, argv, lines)


def test_a_loop_of_links_is_refused(tmp_path, capfd):
    a, b = tmp_path / "a.urdf", tmp_path / "b.urdf"
    a.symlink_to(b)
    b.symlink_to(a)
    rc, out, err, s = run(argv_for("dh --urdf", a), capfd)
    assert_refused(rc, out, err, s, "loop of symbolic links")
    assert a.is_symlink() and b.is_symlink()


def test_a_reader_leaving_mid_write_is_a_quiet_141():
    # ``ftd planar-designs eq41 --json | head -c 20``: 80 kB, more than a pipe holds; the
    # reader takes 20 bytes and leaves while ftd writes (CPython's TextIOWrapper alone would
    # drop the rest silently and exit 0)
    p = subprocess.Popen(
        [sys.executable, "-m", "fault_tolerant_design", "planar-designs", "eq41", "--json"],
        cwd=REPO,
        env=dict(os.environ, PYTHONPATH=str(REPO)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert p.stdout is not None and p.stderr is not None
    assert len(os.read(p.stdout.fileno(), 20)) > 0
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=60) == EXIT_BROKEN_PIPE
    assert err == b""


def test_long_writes_reach_a_pipe_whole():
    r, w = os.pipe()
    out = io.TextIOWrapper(io.FileIO(w, "w"), encoding="utf-8")
    guard = common._GuardedStream(out, "stdout", quiet=False)
    text = "".join(f"line {i} \u00e4\n" for i in range(20000))
    got = bytearray()
    import threading

    def drain() -> None:
        while chunk := os.read(r, 65536):
            got.extend(chunk)

    t = threading.Thread(target=drain)
    t.start()
    guard.write("start\n")
    guard.write(text)
    guard.flush()
    out.close()
    t.join()
    os.close(r)
    assert got.decode() == "start\n" + text
