"""The viewer without a browser: poses, critical joints, layout, offline HTML, the live server's
life cycle and the bad-input behaviour of ``ftd view``."""

from __future__ import annotations

import base64
import os
import re
import signal
import socket
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.core.measure_report import measure
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import (
    InputFileError,
    InvalidArgumentError,
    ModelError,
    UnknownNameError,
)
from fault_tolerant_design.viewer import pose as vp
from fault_tolerant_design.viewer import scene as v
from tests.viewer_helpers import ARM, ROOT, free_port, pid_alive, read_line, wait_gone


def planar_fk(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint origins (3, 2) and tool point (2,) of the unit-link planar 3R arm, by hand."""
    c = np.cumsum(q)
    pts = np.vstack([[0.0, 0.0], np.cumsum(np.stack([np.cos(c), np.sin(c)], axis=1), axis=0)])
    return pts[:3], pts[3]


def planar_jacobian(q: np.ndarray) -> np.ndarray:
    joints, tool = planar_fk(q)
    d = tool - joints
    return np.stack([-d[:, 1], d[:, 0]])  # (2, 3): z x (tool - joint)


def decoded_commands(html: str) -> list[bytes]:
    return [base64.b64decode(b) for b in re.findall(r"base64,([A-Za-z0-9+/=]+)\"\)", html)]


# ---------------------------------------------------------------------------------------------


def test_urdf_robot_reads_sidecar_and_visual_geometry():
    rob = load_robot(str(ARM))
    assert rob.name == "planar3r_test" and rob.tool_frame == "tool" and rob.task == "planar"
    np.testing.assert_allclose(rob.design_q, [0.3, 1.2, 0.9])
    visual = rob.visual_model()
    assert visual is not None and len(visual.geometryObjects) == 4


def test_pose_matches_hand_kinematics_and_measures():
    q = np.array([0.3, 1.2, 0.9])
    pose = vp.pose_arm(str(ARM), "design", highlight="critical")
    joints, tool = planar_fk(q)
    # Pinocchio's placements against the hand-written planar FK (exact up to rounding)
    np.testing.assert_allclose(pose.joint_origins[:, :2], joints, atol=1e-12)
    np.testing.assert_allclose(pose.joint_origins[:, 2], 0.0, atol=1e-12)
    np.testing.assert_allclose(pose.tool_transform[:2, 3], tool, atol=1e-12)
    np.testing.assert_allclose(pose.joint_axes, np.tile([0.0, 0.0, 1.0], (3, 1)), atol=1e-12)
    assert pose.task == "planar" and pose.reach == pytest.approx(3.0)
    rep = measure(planar_jacobian(q), 1)
    assert pose.K == pytest.approx(rep.K, abs=1e-12)
    assert pose.critical == rep.critical
    assert pose.highlight == tuple(sorted({j for fs in rep.critical for j in fs}))
    # the critical joint is the one whose column, removed, leaves the smallest sigma_2
    saf = [
        np.linalg.svd(np.delete(planar_jacobian(q), j, axis=1), compute_uv=False)[-1]
        for j in range(3)
    ]
    assert pose.highlight == (int(np.argmin(saf)) + 1,)


def test_pose_at_other_configurations():
    zero = vp.pose_arm(str(ARM), "zero")
    np.testing.assert_allclose(zero.q, 0.0)
    assert zero.K == pytest.approx(0.0, abs=1e-12)  # stretched out: singular
    q = [0.5, -0.4, 1.1]
    pose = vp.pose_arm(str(ARM), q, highlight=[3, 1])
    np.testing.assert_allclose(pose.tool_transform[:2, 3], planar_fk(np.array(q))[1], atol=1e-12)
    assert pose.highlight == (1, 3)


@pytest.mark.parametrize(
    ("q", "match"),
    [
        ([0.1, 0.2], "needs 3"),
        ([0.1, 0.2, 0.3, 0.4], "needs 3"),
        ([0.1, float("nan"), 0.3], "finite"),
        ("upright", "design, zero"),
    ],
)
def test_bad_configuration(q, match):
    with pytest.raises(InvalidArgumentError, match=match):
        vp.pose_arm(str(ARM), q)


def test_highlight_parsing_and_range():
    assert vp.parse_highlight("critical") == "critical"
    assert vp.parse_highlight("1,3") == (1, 3)
    assert vp.parse_highlight(None) is None
    for bad in ("a", "1,b", "0", "-1"):
        with pytest.raises(InvalidArgumentError):
            vp.parse_highlight(bad)
    with pytest.raises(InvalidArgumentError, match=r"out of range.*1\.\.3"):
        vp.pose_arm(str(ARM), highlight=[4])
    # a 6-row task leaves the 3R arm non-redundant: no K, so no critical joint
    with pytest.raises(ModelError, match="redundant"):
        vp.pose_arm(str(ARM), highlight="critical", task="full")
    assert vp.pose_arm(str(ARM), task="full").K is None


def test_unknown_robot():
    with pytest.raises(UnknownNameError, match="no_such_robot"):
        vp.pose_arm("no_such_robot")
    with pytest.raises(InputFileError):
        vp.pose_arm("missing.urdf")


def test_pinocchio_model_without_urdf():
    rob = load_robot(str(ARM))
    rm = RobotModel.from_pinocchio(rob.model, "tool", name="rm")
    pose = vp.pose_arm(rm, [0.3, 1.2, 0.9], highlight="critical", task="planar")
    assert pose.robot.name == "rm" and pose.robot.visual_model() is None  # skeleton drawn
    assert pose.highlight == vp.pose_arm(rob, highlight="critical").highlight


@pytest.mark.parametrize("n", [1, 4, 14])
def test_grid_layout(n):
    radii = np.linspace(1.0, 2.0, n)
    off = vp.grid_offsets(radii)
    assert off.shape == (n, 3)
    np.testing.assert_allclose(off.mean(axis=0)[2], 0.0)
    cols = len(np.unique(off[:, 0].round(9)))
    rows = len(np.unique(off[:, 1].round(9)))
    assert (cols, rows) == {1: (1, 1), 4: (4, 1), 14: (4, 4)}[n]  # Fig 6: a row; Fig 12: a grid
    if n > 1:
        d = np.linalg.norm(off[:, None] - off[None], axis=2) + np.eye(n) * 1e9
        assert d.min() >= 2 * radii.max()  # discs of the arms never overlap
    with pytest.raises(InvalidArgumentError):
        vp.grid_offsets([])


def test_offline_html_is_self_contained(tmp_path):
    out = tmp_path / "arms.html"
    viewer = v.write_arms_html([str(ARM), str(ARM)], out, highlight="critical")
    html = out.read_text()
    assert not viewer.live and viewer.url is None
    assert "<script src" not in html and "MeshCat.Viewer" in html
    cmds = decoded_commands(html)
    # per arm: 4 visuals + 3 joint axes + 1 critical marker + 3 tool axes (set_object each)
    objects = [c for c in cmds if b"set_object" in c]
    assert len(objects) == 2 * (4 + 3 + 1 + 3)
    assert sum(b"joint_1_marker" in c for c in objects) == 2
    assert not list(tmp_path.glob(".*.tmp"))


def test_offline_html_no_half_written_file(tmp_path):
    out = tmp_path / "x.html"
    with pytest.raises(InvalidArgumentError):
        v.write_arms_html(str(ARM), out, highlight=[7])
    with pytest.raises(InputFileError):
        v.write_arms_html(str(ARM), tmp_path / "nodir" / "x.html")
    assert list(tmp_path.iterdir()) == []


def test_live_server_matches_offline_scene_and_stops():
    with v.show_arms(str(ARM), highlight=[2], port=free_port()) as viewer:
        assert viewer.live and viewer.url.startswith("http://127.0.0.1:")
        pid = viewer.server_pid
        assert pid_alive(pid)
        live_html = viewer.static_html()
        assert 'iframe src="http://127.0.0.1' in viewer._repr_html_()
    assert wait_gone(pid) and not viewer.live
    offline = v.show_arms(str(ARM), highlight=[2], live=False)
    assert "srcdoc=" in offline._repr_html_()

    def paths(html: str) -> list[str]:
        return sorted(
            re.findall(rb"meshcat/arms/[A-Za-z0-9_/.<>-]+", b"".join(decoded_commands(html)))
        )

    # the recorder keeps the same scene tree as MeshCat's own server
    assert paths(live_html) == paths(offline.static_html())
    assert len(paths(live_html)) > 10


def test_busy_port_takes_next_free_one():
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen()
    port = busy.getsockname()[1]
    try:
        with v.show_arms(str(ARM), port=port) as viewer:
            assert viewer.port is not None and viewer.port > port
    finally:
        busy.close()


def test_server_dies_with_killed_parent(tmp_path):
    script = textwrap.dedent(
        f"""
        import sys, time
        sys.path.insert(0, {str(ROOT)!r})
        from fault_tolerant_design.viewer import scene as viewer
        vw = viewer.show_arms({str(ARM)!r}, port={free_port()})
        print(vw.server_pid, flush=True)
        time.sleep(120)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        server = int(read_line(proc))
        assert pid_alive(server)
        proc.kill()  # SIGKILL: no cleanup code runs in the parent
        proc.wait()
        assert wait_gone(server), "MeshCat server orphaned after SIGKILL of its parent"
    finally:
        if proc.poll() is None:
            proc.kill()


# ---------------------------------------------------------------------------------------------
# ftd view: bad input


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["no_such_robot"], "unknown robot 'no_such_robot'"),
        ([str(ARM), "--q", "1,2"], "needs 3 finite joint values"),
        ([str(ARM), "--q", "1,x,2"], "'x' is not a number"),
        ([str(ARM), "--highlight", "4"], "out of range"),
        ([str(ARM), "--highlight", "first"], "neither 'critical'"),
        ([str(ARM), "--port", "70000"], "not in 1..65535"),
    ],
)
def test_cli_bad_input_one_line(args, message, tmp_path, capsys):
    out = tmp_path / "v.html"
    assert (
        main(["view", *args, "--html", str(out)] if "--port" not in args else ["view", *args]) == 2
    )
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and err.startswith("ftd view: error:")
    assert not out.exists()


def test_cli_unwritable_html(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        dests = [tmp_path / "missing" / "v.html", tmp_path]
        if os.geteuid() != 0:  # root may write anyway
            dests.append(locked / "v.html")
        for dest in dests:
            assert main(["view", str(ARM), "--html", str(dest)]) == 2
            err = capsys.readouterr().err
            assert "cannot write" in err and err.count("\n") == 1
        assert list(locked.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == [
            "locked"
        ]
    finally:
        locked.chmod(0o700)


def test_cli_html_summary(tmp_path, capsys):
    out = tmp_path / "v.html"
    assert (
        main(
            [
                "view",
                str(ARM),
                str(ARM),
                "--q",
                "0.3,1.2,0.9",
                "--highlight",
                "critical",
                "--html",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert f"wrote {out}" in text and text.count("critical 1, highlighted 1") == 2
    assert out.stat().st_size > 100_000  # three.js inlined
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


@pytest.mark.parametrize("name", ["modified_arm", "planar3r_2", "planar4r_3"])
def test_catalog_pose_agrees_with_kernels(name):
    """The viewer's K, tool point and task agree with the engine's batched kernels."""
    from fault_tolerant_design.engine.kinematics import Kinematics
    from fault_tolerant_design.engine.loading import load_robot

    robot = load_robot(name)
    pose = vp.pose_arm(name, highlight="critical")
    assert pose.task == ("full" if name == "modified_arm" else "planar")
    kin = Kinematics(robot, task=pose.task)
    q = robot.design_q[None]
    np.testing.assert_allclose(pose.tool_transform[:3, 3], kin.tool_position(q)[0], atol=1e-12)
    assert pose.K == pytest.approx(float(kin.fault_tolerance(q)[0]), rel=1e-9)
    rep = measure(kin.jacobian(q)[0], 1)
    assert pose.critical == rep.critical


def test_exception_while_drawing_stops_server(monkeypatch):
    started: list[int] = []
    real_start = v.start_server

    def spy(port):
        proc, zmq_url, web_url = real_start(port)
        started.append(proc.pid)
        return proc, zmq_url, web_url

    def boom(*args, **kwargs):
        raise RuntimeError("drawing failed")

    monkeypatch.setattr(v, "start_server", spy)
    monkeypatch.setattr(v, "_draw_arm", boom)
    with pytest.raises(Exception, match="drawing failed"):
        v.show_arms(str(ARM), port=free_port())
    assert len(started) == 1 and wait_gone(started[0])


def test_notebook_display():
    """In Jupyter the viewer displays itself: IPython's formatter finds its HTML."""
    from IPython.core.formatters import format_display_data

    viewer = v.show_arms([str(ARM)], live=False)
    data, _meta = format_display_data(viewer)
    assert "<iframe srcdoc=" in data["text/html"] and "MeshCat.Viewer" in data["text/html"]
    assert "offline" in data["text/plain"]


def test_fig12_grid_of_fourteen_4r_arms():
    from fault_tolerant_design.design.catalog import catalog_names

    names = [n for n in catalog_names() if n.startswith("planar4r_")]
    assert len(names) == 14
    viewer = v.show_arms(names, live=False, highlight="critical")
    xs, ys = np.unique(viewer.offsets[:, 0].round(9)), np.unique(viewer.offsets[:, 1].round(9))
    assert (len(xs), len(ys)) == (4, 4)
    assert all(p.task == "planar" and p.K is not None for p in viewer.poses)
