"""The `ftd` entry point: usage errors are one line on stderr with exit status 2."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _ftd(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "fault_tolerant_design", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )


@pytest.mark.parametrize(
    "args",
    [
        ("measure", "eq32", "--failures", "0"),
        ("measure", "eq32", "--failures", "x"),
        ("no-such-command",),
        (),
    ],
)
def test_usage_errors_are_one_line(args):
    out = _ftd(*args)
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert "error:" in lines[0] and "Traceback" not in out.stderr


def test_help_lists_every_command():
    out = _ftd("--help")
    assert out.returncode == 0
    for cmd in ("measure", "planar-designs", "dh", "analyze", "reproduce"):
        assert cmd in out.stdout
