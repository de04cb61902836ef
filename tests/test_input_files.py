"""The one reader of small input files (io.read_input_bytes / read_input_json) and its users:
``--limits FILE`` and the sidecar ``NAME.json``: FIFOs, devices, huge, non-UTF-8, deeply nested
files and 400-digit integers are refused with one line and exit status 2, in milliseconds."""

from __future__ import annotations

import json
import os
import random
import threading
import time

import pytest
from fuzz_inputs import GOOD

from fault_tolerant_design.cli import main
from fault_tolerant_design.design.sidecar import read_sidecar
from fault_tolerant_design.engine.limits import MAX_LIMIT, read_limits
from fault_tolerant_design.errors import InputFileError
from fault_tolerant_design.io import MAX_JSON_DIGITS, read_input_bytes, read_input_json

DEEP = '{"joint1": ' + "[" * 100_000 + "]" * 100_000 + "}"


def _hostile_limits(tmp_path):
    """name -> (path, a phrase of the message)."""
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    cases = {
        "fifo": (fifo, "is a FIFO; give a regular file"),
        "dev_zero": ("/dev/zero", "is a character device; give a regular file"),
        "directory": (tmp_path, "is a directory; give a regular file"),
        "missing": (tmp_path / "none.json", "No such file or directory"),
    }
    texts = {
        "digits_400": ('{"joint1": [-' + "9" * 400 + ", 1]}", "an integer with 400 digits"),
        "digits_5000": ('{"joint1": [' + "9" * 5000 + ", 1]}", "an integer with 5000 digits"),
        "deeply_nested": (DEEP, "is nested too deeply to be read"),
        "float_overflow": ('{"joint1": [-1e400, 1]}', "limits must be finite"),
        "beyond_cap": ('{"joint1": [-1e99, 1]}', f"are beyond +-{MAX_LIMIT:g}"),
        "int_beyond_cap": ('{"joint1": [-' + "9" * 99 + ", 1]}", f"are beyond +-{MAX_LIMIT:g}"),
    }
    for name, (text, phrase) in texts.items():
        p = tmp_path / f"{name}.json"
        p.write_text(text)
        cases[name] = (p, phrase)
    latin = tmp_path / "latin1.json"
    latin.write_bytes('{"joint1": [-1, 1], "note": "caf\xe9"}'.encode("latin-1"))
    cases["latin1"] = (latin, "is not UTF-8 text (byte 0xe9 at offset")
    return cases


def test_read_limits_refuses_hostile_files_fast(tmp_path):
    for name, (path, phrase) in _hostile_limits(tmp_path).items():
        t0 = time.perf_counter()
        with pytest.raises(InputFileError) as info:
            read_limits(path)
        assert time.perf_counter() - t0 < 0.5, name
        assert phrase in str(info.value), (name, str(info.value))
        assert "\n" not in str(info.value)


def test_limits_cli_refuses_hostile_files_with_one_line_exit_2(tmp_path, capsys):
    for name, (path, phrase) in _hostile_limits(tmp_path).items():
        assert main(["analyze", "planar3r_1", "--samples", "10", "--limits", str(path)]) == 2, name
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1, (name, err)
        assert phrase in err, (name, err)


def test_a_fifo_is_refused_without_blocking_even_with_a_writer(tmp_path):
    fifo = tmp_path / "limits.json"
    os.mkfifo(fifo)
    done = threading.Event()

    def refuse():
        with pytest.raises(InputFileError, match="is a FIFO"):
            read_input_bytes(fifo, "limits file", 100)
        done.set()

    t = threading.Thread(target=refuse, daemon=True)
    t.start()
    t.join(2)
    assert done.is_set()


def test_a_file_over_the_size_cap_is_refused_before_reading(tmp_path, monkeypatch):
    big = tmp_path / "big.json"
    with open(big, "wb") as fh:  # sparse: no disk used
        fh.truncate(10 << 30)
    with pytest.raises(InputFileError, match=r"is larger than 1048576 bytes \(10737418240 bytes\)"):
        read_limits(big)
    monkeypatch.setattr("fault_tolerant_design.engine.limits.MAX_LIMITS_BYTES", 10)
    small = tmp_path / "small.json"
    small.write_text('{"joint1": [-1, 1]}')
    with pytest.raises(InputFileError, match="is larger than 10 bytes"):
        read_limits(small)


def test_read_input_json_accepts_what_it_did_and_bounds_integers(tmp_path):
    p = tmp_path / "ok.json"
    p.write_text(json.dumps({"a": [1, -2.5, 10**MAX_JSON_DIGITS - 1], "b": None}))
    assert read_input_json(p, "file") == {"a": [1, -2.5, 10**MAX_JSON_DIGITS - 1], "b": None}
    p.write_text("[" + "9" * (MAX_JSON_DIGITS + 1) + "]")
    with pytest.raises(InputFileError, match=f"an integer with {MAX_JSON_DIGITS + 1} digits"):
        read_input_json(p, "file")
    p.write_text("{")
    with pytest.raises(InputFileError, match=r"is not JSON: .* \(line 1, column 2\)"):
        read_input_json(p, "file")


@pytest.mark.parametrize(
    ("content", "phrase"),
    [
        ('{"design_q_rad": [' + "9" * 400 + ", 0, 0]}", "an integer with 400 digits"),
        ('{"design_q_rad": [' + "9" * 50 + ", 0, 0]}", "design_q_rad must be a list of finite"),
        ('{"design_q_rad": [1e300, 0, 0]}', "within +-1e+06 rad"),
        ('{"x": ' + "[" * 100_000 + "]" * 100_000 + "}", "is nested too deeply"),
    ],
)
def test_sidecar_numbers_are_refused_with_one_line(tmp_path, capsys, content, phrase):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(GOOD)
    (tmp_path / "arm.json").write_text(content)
    with pytest.raises(InputFileError, match=phrase.replace("+", r"\+")):
        read_sidecar(urdf)
    assert main(["analyze", str(urdf), "--samples", "10"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and phrase in err, err


def test_a_sidecar_that_is_a_fifo_is_refused_not_ignored(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(GOOD)
    os.mkfifo(tmp_path / "arm.json")
    with pytest.raises(InputFileError, match=r"sidecar .* is a FIFO; give a regular file"):
        read_sidecar(urdf)


def test_generated_hostile_json_files_give_one_line_exit_2_fast(tmp_path, capsys):
    """Fresh hostile limits files: huge integers, deep nesting, bad encodings, big magnitudes."""
    rng = random.Random(1224)
    for k in range(25):
        kind = rng.choice(["digits", "nest", "latin", "magnitude", "utf16", "nul"])
        if kind == "digits":
            data = (
                '{"joint1": [' + "-" * rng.randint(0, 1) + "7" * rng.randint(101, 20_000) + ", 1]}"
            ).encode()
        elif kind == "nest":
            d = rng.randint(5_000, 200_000)
            data = ('{"joint1": ' + rng.choice("[{") * 1 + "[" * d + "]" * d + "}").encode()
        elif kind == "latin":
            data = '{"joint1": [-1, 1], "n": "\xe9\xff"}'.encode("latin-1")
        elif kind == "utf16":
            data = '{"joint1": [-1, 1]}'.encode("utf-16")
        elif kind == "nul":
            data = b'{"joint1": [-1, 1]}\x00'
        else:
            data = json.dumps({"joint1": [-(10.0 ** rng.randint(4, 308)), 1]}).encode()
        path = tmp_path / f"limits{k}.json"
        path.write_bytes(data)
        t0 = time.perf_counter()
        status = main(["analyze", "planar3r_1", "--samples", "10", "--limits", str(path)])
        elapsed = time.perf_counter() - t0
        out, err = capsys.readouterr()
        assert status == 2 and out == "" and err.count("\n") == 1, (kind, err)
        assert err.startswith("ftd analyze: error: limits file"), (kind, err)
        assert elapsed < 1.0, (kind, elapsed)


@pytest.mark.parametrize("suffix", ["", ".urdf"])
def test_a_robot_path_too_long_for_the_file_system_is_one_line(tmp_path, capsys, suffix):
    name = str(tmp_path / ("a" * 5000)) + suffix
    assert main(["analyze", name, "--samples", "10"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "File name too long" in err, err
    assert "(5" in err and len(err) < 400  # the path is shortened, its length named
    limits = str(tmp_path / ("b" * 5000)) + ".json"
    assert main(["analyze", "planar3r_1", "--samples", "10", "--limits", limits]) == 2
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and "File name too long" in err and len(err) < 400, err
