"""Hostile checkpoints, signals, Dask addresses and the numba cache (execution layer).

Small summable jobs in-process; the CLI cases through ``cli.main`` in-process, a subprocess
only where a real signal is needed.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import fault_tolerant_design.execution as E
from fault_tolerant_design.cli import main
from fault_tolerant_design.core import _numba_cache
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.execution import checkpoint as C

ROOT = Path(__file__).resolve().parents[1]


def _sum_chunk(ctx: dict, index: int, rng: np.random.Generator) -> E.Partial:
    return {"sum": np.array([rng.random(ctx["units"][index]).sum()])}


def _job(seed: int = 7, units: tuple[int, ...] = (5, 5, 3)) -> E.ChunkedJob:
    return E.ChunkedJob(
        name="toy",
        seed=seed,
        units=units,
        params={"scale": 1.0},
        context={"units": units},
        chunk=_sum_chunk,
    )


def test_chunk_of_another_seed_is_refused(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    E.run_chunked(_job(7), E.ExecutionConfig(checkpoint=a))
    E.run_chunked(_job(8), E.ExecutionConfig(checkpoint=b))
    (b / "chunk-000001.bin").write_bytes((a / "chunk-000001.bin").read_bytes())
    with pytest.raises(InvalidArgumentError, match=r"chunk-000001\.bin belong to another run"):
        E.run_chunked(_job(8), E.ExecutionConfig(resume=b))
    # run.json of seed 8 over the chunks of seed 7: every chunk refused
    (a / "run.json").write_bytes((b / "run.json").read_bytes())
    with pytest.raises(InvalidArgumentError, match="belong to another run") as exc:
        E.run_chunked(_job(8), E.ExecutionConfig(resume=a))
    assert "\n" not in str(exc.value)


def test_run_json_of_another_seed_names_both(tmp_path):
    ck = tmp_path / "ck"
    E.run_chunked(_job(7), E.ExecutionConfig(checkpoint=ck))
    with pytest.raises(InvalidArgumentError, match=r"seed \(checkpoint 7, this run 8\)"):
        E.run_chunked(_job(8), E.ExecutionConfig(resume=ck))


@pytest.mark.parametrize("text", ["[]", "{}", "null", '"x"', '{"job": 1}', "{", "[[[[" * 3000])
def test_run_json_of_the_wrong_shape_is_one_line(tmp_path, text):
    ck = tmp_path / "ck"
    E.run_chunked(_job(), E.ExecutionConfig(checkpoint=ck))
    (ck / "run.json").write_text(text)
    with pytest.raises(InputFileError) as exc:
        E.run_chunked(_job(), E.ExecutionConfig(resume=ck))
    assert "\n" not in str(exc.value)


def test_generated_corruptions_never_resume_silently(tmp_path):
    """Random edits of run.json and chunk files: refused (one line) or the exact result."""
    ck = tmp_path / "ck"
    ref, _ = E.run_chunked(_job(), E.ExecutionConfig(checkpoint=ck))
    pristine = {p.name: p.read_bytes() for p in ck.iterdir()}
    rng = random.Random(2312)
    manifest = json.loads(pristine["run.json"])
    for trial in range(60):
        for name, data in pristine.items():
            (ck / name).write_bytes(data)
        kind = rng.choice(["json-key", "json-type", "chunk-byte", "chunk-swap", "json-bytes"])
        if kind == "json-key":
            m = dict(manifest)
            m.pop(rng.choice(sorted(m)))
            (ck / "run.json").write_text(json.dumps(m))
        elif kind == "json-type":
            m = dict(manifest)
            m[rng.choice(sorted(m))] = rng.choice([None, [], {}, "x", 1.5, True, -3])
            (ck / "run.json").write_text(json.dumps(m))
        elif kind == "json-bytes":
            b = bytearray(pristine["run.json"])
            b[rng.randrange(len(b))] = rng.randrange(256)
            (ck / "run.json").write_bytes(bytes(b))
        elif kind == "chunk-byte":
            name = f"chunk-00000{rng.randrange(3)}.bin"
            b = bytearray(pristine[name])
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            (ck / name).write_bytes(bytes(b))
        else:
            i, j = rng.sample(range(3), 2)
            (ck / f"chunk-00000{i}.bin").write_bytes(pristine[f"chunk-00000{j}.bin"])
        try:
            got, _ = E.run_chunked(_job(), E.ExecutionConfig(resume=ck))
        except (InputFileError, InvalidArgumentError) as exc:
            assert "\n" not in str(exc), (trial, kind)
            continue
        for x, y in zip(ref, got, strict=True):  # accepted: exactly the reference
            np.testing.assert_array_equal(x["sum"], y["sum"])


def test_empty_and_unwritable_checkpoints_refused_up_front(tmp_path, capsys):
    for bad in ("", "  "):
        with pytest.raises(InvalidArgumentError, match="empty path"):
            E.ExecutionConfig(checkpoint=bad)
        with pytest.raises(InvalidArgumentError, match="empty path"):
            E.ExecutionConfig(resume=bad)
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputFileError, match="is a file"):
        C.check_checkpoint_dir(tmp_path / "f" / "ck", None)
    with pytest.raises(InputFileError, match="no checkpoint"):
        C.check_checkpoint_dir(None, tmp_path / "none")
    # the CLI refuses before any work: milliseconds, one line, exit 2
    base = ["workspace", "positioning_table8", "--points", "40", "--cloud", "2000", "--json"]
    for opt in (["--checkpoint", ""], ["--checkpoint", "/proc/ck"], ["--resume", str(tmp_path)]):
        t = time.perf_counter()
        assert main([*base, *opt]) == 2
        assert time.perf_counter() - t < 5
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1, err


def test_full_device_mid_run_is_one_error_and_resume_is_not_success(tmp_path, monkeypatch):
    ck = tmp_path / "ck"
    real = C.atomic_write_bytes
    calls = [0]

    def full(path, data):
        calls[0] += 1
        if calls[0] > 1:
            raise InputFileError(f"cannot write {str(path)!r}: No space left on device", path)
        return real(path, data)

    monkeypatch.setattr(C, "atomic_write_bytes", full)
    with pytest.raises(InputFileError, match="No space left"):
        E.run_chunked(_job(), E.ExecutionConfig(checkpoint=ck))
    calls[0] = 1
    with pytest.raises(InputFileError, match="No space left"):
        E.run_chunked(_job(), E.ExecutionConfig(resume=ck))
    monkeypatch.setattr(C, "atomic_write_bytes", real)
    ref, _ = E.run_chunked(_job())
    got, t = E.run_chunked(_job(), E.ExecutionConfig(resume=ck))
    assert t.chunks_loaded >= 1
    for x, y in zip(ref, got, strict=True):
        np.testing.assert_array_equal(x["sum"], y["sum"])


@pytest.mark.parametrize(
    "address", ["tls://127.0.0.1:8786", "ucx://h:1", "ws://h:1", "tcp://", "", "  "]
)
def test_unsupported_scheduler_schemes_are_named(address):
    with pytest.raises(InvalidArgumentError) as exc:
        E.ExecutionConfig(scheduler=address)
    msg = str(exc.value)
    assert "\n" not in msg and ("tcp://HOST:PORT" in msg or "empty" in msg)


def test_bad_timeouts():
    for bad in (0, -1, float("nan"), float("inf"), True, "5"):
        with pytest.raises(InvalidArgumentError, match="timeout"):
            E.ExecutionConfig(timeout=bad)  # type: ignore[arg-type]


def test_silent_and_garbage_schedulers_are_bounded():
    import socket
    import threading

    def serve(reply: bytes) -> int:
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        s.listen(4)
        held: list[socket.socket] = []

        def loop() -> None:
            while True:
                c, _ = s.accept()
                held.append(c)
                if reply:
                    c.sendall(reply)

        threading.Thread(target=loop, daemon=True).start()
        return s.getsockname()[1]

    for reply in (b"", b"\xff" * 4096):
        port = serve(reply)
        cfg = E.ExecutionConfig(scheduler=f"tcp://127.0.0.1:{port}", timeout=1.0)
        t = time.perf_counter()
        with pytest.raises(InvalidArgumentError, match="cannot reach the Dask scheduler"):
            E.check_scheduler(cfg)
        assert time.perf_counter() - t < 4


def test_sigterm_gives_partial_json_143_and_a_resumable_checkpoint(tmp_path):
    ck = tmp_path / "ck"
    args = [sys.executable, "-m", "fault_tolerant_design", "workspace", "positioning_table8"]
    args += ["--points", "400", "--cloud", "2000", "--chunk-size", "10", "--json"]
    proc = subprocess.Popen(
        [*args, "--checkpoint", str(ck)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    try:
        deadline = time.monotonic() + 300
        while len(list(ck.glob("chunk-*.bin"))) < 2 and time.monotonic() < deadline:
            assert proc.poll() is None
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    d = json.loads(out)
    assert d["complete"] is False and "interrupted; partial estimate" in err
    assert err.count("\n") == 1
    store = C.CheckpointStore.resume(ck, json.loads((ck / "run.json").read_text()))
    good, bad = store.load_all(40)
    assert len(good) >= 2 and bad == ()


def test_sigterm_ends_any_command_with_one_line_and_143():
    """A command without a running estimate (the column-order sweep) ends on SIGTERM as on
    Ctrl-C: one line, status 128 + 15, nothing on stdout."""
    args = [sys.executable, "-m", "fault_tolerant_design", "permutations", "eq98", "--json"]
    proc = subprocess.Popen(
        args,
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    try:
        time.sleep(6)  # the full sweep of 5040 orders runs far longer than this
        assert proc.poll() is None
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143 and out == ""
    assert err == "ftd permutations: interrupted by SIGTERM\n"


def test_numba_cache_goes_to_the_user_cache_when_the_package_is_read_only(tmp_path):
    env: dict[str, str] = {"XDG_CACHE_HOME": str(tmp_path / "xdg")}
    got = _numba_cache.use_user_cache_if_needed(env, writable=False)
    assert got == tmp_path / "xdg" / "fault_tolerant_design" / "numba" and got.is_dir()
    assert env["NUMBA_CACHE_DIR"] == str(got)
    assert _numba_cache.use_user_cache_if_needed({}, writable=True) is None  # beside sources
    mine = {"NUMBA_CACHE_DIR": "/mine"}
    assert _numba_cache.use_user_cache_if_needed(mine, writable=False) is None  # user's choice
    # an unusable XDG dir: the private temporary one
    (tmp_path / "file").write_text("x")
    env = {"XDG_CACHE_HOME": str(tmp_path / "file")}
    got = _numba_cache.use_user_cache_if_needed(env, writable=False)
    assert got is not None and got.name.startswith("fault_tolerant_design-numba-")


def test_numba_cache_is_set_before_numba_in_a_fresh_process(tmp_path, monkeypatch):
    code = (
        "import os, fault_tolerant_design.core._numba_cache as m;"
        "m.package_writable = lambda *a: False;"
        "import fault_tolerant_design.core._eigh;"  # a kernel module: numba through load_numba
        "import numba.core.config as c; print(os.environ['NUMBA_CACHE_DIR'], c.CACHE_DIR)"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT), "XDG_CACHE_HOME": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    want = str(tmp_path / "fault_tolerant_design" / "numba")
    assert r.stdout.split() == [want, want], r.stderr


def test_a_result_held_by_a_stopped_worker_is_recomputed_elsewhere():
    """The case behind the stopped-worker hang: a chunk finished on a worker that is then
    stopped before its result was fetched. A plain ``Future.result()`` waits forever (the
    watchdog never runs); ``_fetch`` bounds each try, lets the watchdog drop the worker and gets
    the result the scheduler recomputes on the other worker."""
    import operator
    from concurrent.futures import ThreadPoolExecutor

    from distributed import Client, LocalCluster

    from fault_tolerant_design.execution import dask_backend as B

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        pids = client.run(os.getpid)
        victim = sorted(pids)[0]
        fut = client.submit(
            operator.add, 41, 1, workers=[victim], allow_other_workers=True, pure=False
        )
        while fut.status != "finished":
            time.sleep(0.01)
        os.kill(pids[victim], signal.SIGSTOP)
        pool = ThreadPoolExecutor(1)  # a guard against a hang, not a timing
        try:
            cfg = E.ExecutionConfig(scheduler=cluster.scheduler_address, timeout=1.0)
            got = pool.submit(B._fetch, client, cfg, fut, [time.monotonic()])
            assert got.result(timeout=120) == 42
            assert victim not in client.scheduler_info()["workers"]
        finally:
            os.kill(pids[victim], signal.SIGCONT)
            pool.shutdown(wait=False)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGSTOP, signal.SIGKILL])
def test_a_stopped_or_killed_worker_does_not_change_the_result(tmp_path, sig):
    """One of two workers stopped (or killed) mid-run: same JSON, nothing on stderr."""
    from distributed import Client, LocalCluster

    args = [sys.executable, "-m", "fault_tolerant_design", "workspace", "positioning_table8"]
    args += ["--points", "120", "--cloud", "2000", "--chunk-size", "10", "--json", "--seed", "5"]
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONFAULTHANDLER": "1"}
    ref = subprocess.run(args, capture_output=True, text=True, env=env, cwd=ROOT, timeout=600)
    assert ref.returncode == 0, ref.stderr
    ck = tmp_path / "ck"
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        victim = next(iter(client.run(os.getpid).values()))
        more = ["--scheduler", cluster.scheduler_address, "--timeout", "1", "--checkpoint", str(ck)]
        proc = subprocess.Popen(
            [*args, *more], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
        )
        deadline = time.monotonic() + 300
        while len(list(ck.glob("chunk-*.bin"))) < 2 and proc.poll() is None:
            assert time.monotonic() < deadline
            time.sleep(0.05)
        os.kill(victim, sig)
        try:
            out, err = proc.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGABRT)  # PYTHONFAULTHANDLER: every thread's stack on stderr
            out, err = proc.communicate(timeout=30)
            raise AssertionError(f"no result 120 s after the signal; stacks:\n{err}") from None
        finally:
            if sig == signal.SIGSTOP:
                os.kill(victim, signal.SIGCONT)
    assert proc.returncode == 0 and err == "", err
    a, b = json.loads(ref.stdout), json.loads(out)
    a.pop("timings"), b.pop("timings")
    assert a == b
