"""The chunked execution layer (issue 16): seeded chunks, checkpoints, resume, corruption.

Library-level tests on a small summable job and on the workspace estimate; the cluster and
SIGKILL tests of the CLI are in tests/test_execution_cli.py.
"""

from __future__ import annotations

import json
import pickle
from dataclasses import replace

import numpy as np
import pytest

import fault_tolerant_design.execution as E
from fault_tolerant_design.analysis.workspace import chunks as WCh
from fault_tolerant_design.analysis.workspace import estimate as W
from fault_tolerant_design.design import positioning as P
from fault_tolerant_design.errors import InputFileError, InvalidArgumentError
from fault_tolerant_design.execution.checkpoint import CheckpointStore, code_version

TABLE8_DH = P.positioning_design(np.deg2rad(P.TABLE8_BETA_DEG)).dh


def _sum_chunk(ctx: dict, index: int, rng: np.random.Generator) -> E.Partial:
    x = rng.random(ctx["units"][index]) * ctx["scale"]
    return {"sum": np.array([x.sum()]), "hits": np.array([(x < ctx["scale"] / 2).sum()])}


def _sum_job(units=(5, 5, 3), seed=7, scale=2.0) -> E.ChunkedJob:
    return E.ChunkedJob(
        name="toy-sum",
        seed=seed,
        units=tuple(units),
        params={"scale": scale},
        context={"units": tuple(units), "scale": scale},
        chunk=_sum_chunk,
        estimate=lambda parts: E.RunningEstimate(
            "hits", float(sum(int(p["hits"][0]) for p in parts)), 0.0, 0.0
        ),
    )


def test_chunk_rng_is_the_spawned_child():
    kids = np.random.SeedSequence(123).spawn(5)
    for i in (0, 3, 4):
        a = E.chunk_rng(123, i).random(4)
        b = np.random.default_rng(kids[i]).random(4)
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(E.chunk_rng(123, 0).random(4), E.chunk_rng(124, 0).random(4))
    for bad in (-1, 1.5, True):
        with pytest.raises(InvalidArgumentError):
            E.chunk_rng(bad, 0)  # type: ignore[arg-type]
        with pytest.raises(InvalidArgumentError):
            E.chunk_rng(1, bad)  # type: ignore[arg-type]


def test_run_is_a_function_of_seed_and_chunk_index_only():
    """Each chunk equals its chunk function on chunk_rng(seed, i), whatever ran before it."""
    job = _sum_job()
    parts, timings = E.run_chunked(job)
    for i, p in enumerate(parts):
        alone = _sum_chunk(job.context, i, E.chunk_rng(job.seed, i))
        np.testing.assert_array_equal(p["sum"], alone["sum"])
    assert timings.backend == "in-process" and timings.chunks_computed == 3
    updates: list[E.ProgressUpdate] = []
    E.run_chunked(job, progress=updates.append)
    assert [u.units_done for u in updates] == [5, 10, 13]
    assert [u.units_new for u in updates] == [5, 5, 3]
    assert updates[-1].chunks_done == 3 and updates[-1].units_total == 13
    total_hits = sum(int(p["hits"][0]) for p in parts)
    assert updates[-1].estimate is not None and updates[-1].estimate.value == total_hits


def test_bad_configs_and_jobs():
    with pytest.raises(InvalidArgumentError):
        E.ExecutionConfig(workers=0)
    with pytest.raises(InvalidArgumentError):
        E.ExecutionConfig(workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(InvalidArgumentError):
        E.ExecutionConfig(checkpoint="a", resume="a")
    with pytest.raises(InvalidArgumentError):
        E.run_chunked(_sum_job(units=()))
    with pytest.raises(InvalidArgumentError):
        E.run_chunked(_sum_job(units=(3, 0)))


def test_checkpoint_resume_and_refusal(tmp_path):
    ck = tmp_path / "ck"
    job = _sum_job()
    full, _ = E.run_chunked(job, E.ExecutionConfig(checkpoint=ck))
    assert sorted(p.name for p in ck.iterdir()) == [
        "chunk-000000.bin", "chunk-000001.bin", "chunk-000002.bin", "run.json",
    ]  # fmt: skip
    with pytest.raises(InvalidArgumentError, match="already holds a run"):
        E.run_chunked(job, E.ExecutionConfig(checkpoint=ck))
    # a killed run: one chunk missing -> only that one is computed, the result is the same
    (ck / "chunk-000001.bin").unlink()
    again, t = E.run_chunked(job, E.ExecutionConfig(resume=ck))
    assert (t.chunks_loaded, t.chunks_computed, t.chunks_corrupt) == (2, 1, ())
    for a, b in zip(full, again, strict=True):
        np.testing.assert_array_equal(a["sum"], b["sum"])
    # changed parameters: refused, naming the parameter and both values, in one line
    with pytest.raises(InvalidArgumentError) as exc:
        E.run_chunked(_sum_job(scale=3.0), E.ExecutionConfig(resume=ck))
    msg = str(exc.value)
    assert "scale (checkpoint 2.0, this run 3.0)" in msg and "\n" not in msg
    with pytest.raises(InvalidArgumentError, match=r"seed \(checkpoint 7, this run 8\)"):
        E.run_chunked(_sum_job(seed=8), E.ExecutionConfig(resume=ck))
    with pytest.raises(InputFileError, match="no checkpoint"):
        E.run_chunked(job, E.ExecutionConfig(resume=tmp_path / "none"))


@pytest.mark.parametrize("damage", ["flip", "truncate", "rename", "garbage"])
def test_corrupt_chunk_is_detected_and_recomputed(tmp_path, damage):
    ck = tmp_path / "ck"
    job = _sum_job()
    full, _ = E.run_chunked(job, E.ExecutionConfig(checkpoint=ck))
    p1, p2 = ck / "chunk-000001.bin", ck / "chunk-000002.bin"
    data = bytearray(p1.read_bytes())
    if damage == "flip":
        data[-20] ^= 0x01
        p1.write_bytes(bytes(data))
    elif damage == "truncate":
        p1.write_bytes(bytes(data[: len(data) // 2]))
    elif damage == "rename":  # a valid file of another chunk under this chunk's name
        p1.write_bytes(p2.read_bytes())
    else:
        p1.write_bytes(b"not a chunk")
    store = CheckpointStore(ck, json.loads((ck / "run.json").read_text()))
    assert store.load(1) is None and store.load(0) is not None
    again, t = E.run_chunked(job, E.ExecutionConfig(resume=ck))
    assert t.chunks_corrupt == (1,) and t.chunks_computed == 1 and t.chunks_loaded == 2
    for a, b in zip(full, again, strict=True):
        np.testing.assert_array_equal(a["sum"], b["sum"])
    assert store.load(1) is not None  # rewritten
    _, t = E.run_chunked(job, E.ExecutionConfig(resume=ck))
    assert t.chunks_corrupt == () and t.chunks_computed == 0


def test_code_version_is_recorded_and_stable():
    v = code_version()
    assert v.startswith("0.") and "+" in v and v == code_version()


@pytest.mark.slow
def test_workspace_chunks_independent_of_chunk_completion(tmp_path):
    """The workspace estimate from chunks computed out of order (a resume after chunks 0 and 3
    only) equals the straight run: the points and max K arrays bit for bit."""
    kw = {"n_points": 40, "n_cloud": 2000, "seed": 5, "chunk_size": 10}
    a = W.estimate_workspace(TABLE8_DH, **kw)
    ck = tmp_path / "ck"
    W.estimate_workspace(TABLE8_DH, execution=E.ExecutionConfig(checkpoint=ck), **kw)
    for i in (1, 2):
        (ck / f"chunk-{i:06d}.bin").unlink()
    b = W.estimate_workspace(TABLE8_DH, execution=E.ExecutionConfig(resume=ck), **kw)
    assert b.timings["chunks_loaded"] == 2 and b.timings["chunks_computed"] == 2
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.max_K, b.max_K)
    np.testing.assert_array_equal(a.reachable, b.reachable)
    assert {k: v for k, v in a.to_dict().items() if k != "timings"} == {
        k: v for k, v in b.to_dict().items() if k != "timings"
    }
    with pytest.raises(InvalidArgumentError, match=r"effort \(checkpoint 1, this run 2\)"):
        W.estimate_workspace(TABLE8_DH, execution=E.ExecutionConfig(resume=ck), effort=2, **kw)


def test_workspace_context_ships_by_value():
    """The chunk context (cloud, arm model, k-d tree, points) survives pickling: a worker that
    unpickles it computes the same chunk bit for bit, without reading any file."""
    setup = WCh.workspace_setup(
        "positioning_table8", n_points=40, n_cloud=2000, seed=1, chunk_size=20
    )
    job = W.workspace_job(setup)
    clone = pickle.loads(pickle.dumps(job.context))
    a = job.chunk(setup, 1, E.chunk_rng(9, 1))
    b = job.chunk(clone, 1, E.chunk_rng(9, 1))
    assert set(a) == {"index", "reachable", "max_K", "manifolds", "capped"}
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    robot = clone.cloud.task.kinematics.robot
    assert robot.name == setup.cloud.task.kinematics.robot.name and robot.tool_frame


def test_volumes_run_on_the_execution_layer(tmp_path):
    """ftd volumes' chunks through a checkpoint, one chunk lost and one corrupt, resumed: the
    same result as the straight run (timings aside); a changed parameter is refused."""
    from fault_tolerant_design.analysis.volumes import estimate as V
    from fault_tolerant_design.analysis.volumes import setup as VS

    ctx = VS.prepare_volumes(  # pseudoinverse: the cheap technique; the wiring is under test
        "modified_arm",
        algorithm="A",
        technique="pseudoinverse",
        n_cloud=3000,
        fiber_starts=2,
        chunk_points=4,
        seed=3,
    )

    def strip(r):
        d = r.to_dict()
        d.pop("timings")
        return d

    a = list(V.iter_volumes(ctx, points=12))[-1]
    ck = tmp_path / "ck"
    list(V.iter_volumes(ctx, points=12, execution=E.ExecutionConfig(checkpoint=ck)))
    (ck / "chunk-000000.bin").unlink()
    (ck / "chunk-000002.bin").write_bytes(b"FTDCHUNK1 0\n")
    b = list(V.iter_volumes(ctx, points=12, execution=E.ExecutionConfig(resume=ck)))[-1]
    assert strip(a) == strip(b) and b.complete
    assert b.timings["chunks_loaded"] == 1 and b.timings["chunks_corrupt"] == [2]
    np.testing.assert_array_equal(a.values, b.values)
    with pytest.raises(InvalidArgumentError, match=r"k_threshold \(checkpoint 0.2, this run 0.3\)"):
        list(
            V.iter_volumes(
                replace(ctx, k_threshold=0.3), points=12, execution=E.ExecutionConfig(resume=ck)
            )
        )
