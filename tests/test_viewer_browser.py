"""The viewer in a real browser: headless Debian chromium driven by Playwright (no network).

What is checked, for the static HTML page and for the live server alike:
- the scene (the page's global ``viewer.scene``) holds the expected meshes for every arm: visual
  geometry, one axis per joint, the tool frame, plus a marker per highlighted joint;
- material colours: the highlight colour on exactly the highlighted joints, nowhere otherwise;
- pixels: a screenshot differs from the empty scene's by a clear margin, and has magenta
  (highlight) pixels exactly when a highlight was asked for;
- no request leaves ``file://`` / ``data:`` (static) or the server's ``http://127.0.0.1:PORT``.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from fault_tolerant_design import viewer as v

from .browser_helpers import (
    browser_context,
    fraction_changed,
    highlight_pixels,
    open_page,
    screenshot,
    wait_for_meshes,
)
from .test_viewer import ARM, ROOT, free_port, pid_alive, wait_gone

pytestmark = pytest.mark.browser

# per planar test arm: 4 visual boxes (base, 3 links), 3 joint axes, 3 tool axes
PER_ARM = 4 + 3 + 3
QS = [[0.3, 1.2, 0.9], [1.0, -1.2, 1.4], [0.2, 0.7, 2.1], [-0.5, 1.9, 0.4]]


@pytest.fixture(scope="module")
def ctx():
    with browser_context() as c:
        yield c


@pytest.fixture(scope="module")
def empty_shot(ctx, tmp_path_factory):
    """Screenshot of MeshCat's page with no arm: just its default grid, axes and background."""
    import meshcat

    path = tmp_path_factory.mktemp("empty") / "empty.html"
    path.write_text(meshcat.Visualizer(window=v._RecordingWindow()).static_html())
    page, blocked = open_page(ctx, path.as_uri(), ("file://",))
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    img = screenshot(page)
    page.close()
    assert not blocked
    return img


def by_arm(ms: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for m in ms:
        match = re.match(r"meshcat/arms/([^/]+)/", m["path"])
        if match:
            out.setdefault(match.group(1), []).append(m)
    return out


def check_scene(ms: list[dict], poses: list[v.ArmPose]) -> None:
    arms = by_arm(ms)
    assert len(arms) == len(poses)
    for (node, arm), pose in zip(sorted(arms.items()), poses, strict=True):
        assert node.endswith(pose.robot.name)
        assert len(arm) == PER_ARM + len(pose.highlight), node
        assert all(m["visible"] for m in arm)
        joint_colors = {
            int(re.search(r"joint_(\d+)/", m["path"]).group(1)): m["color"]
            for m in arm
            if re.search(r"/joints/joint_\d+/$", m["path"])
        }
        assert sorted(joint_colors) == [1, 2, 3]
        for j, color in joint_colors.items():
            assert color == (v.HIGHLIGHT_COLOR if j in pose.highlight else v.JOINT_COLOR), (node, j)
        colors = Counter(m["color"] for m in arm)
        assert colors[v.HIGHLIGHT_COLOR] == 2 * len(pose.highlight)  # axis + marker
        assert {colors[c] for c in v.TOOL_COLORS} == {1}


@pytest.mark.parametrize("highlight", ["critical", None])
def test_static_html_renders_four_arms(ctx, empty_shot, tmp_path, highlight):
    rob = v.resolve_robot(str(ARM))
    robots = [
        v.ViewerRobot(f"arm{i + 1}", rob.model, rob.visual_model, "tool", None) for i in range(4)
    ]
    out = tmp_path / "four.html"
    viewer = v.write_html(robots, out, QS, highlight=highlight)
    poses = list(viewer.poses)
    if highlight:
        assert all(p.highlight for p in poses)
    page, blocked = open_page(ctx, out.as_uri(), ("file://",))
    ms = wait_for_meshes(page, "meshcat/arms/", 4 * PER_ARM)
    check_scene(ms, poses)
    img = screenshot(page)
    page.close()
    assert blocked == []
    changed = fraction_changed(img, empty_shot)
    assert changed > 0.01, changed  # four arms in view: well above antialiasing noise (0)
    hp = highlight_pixels(img)
    if highlight:
        assert hp > 50, hp
    else:
        assert hp == 0, hp
        assert v.HIGHLIGHT_COLOR not in {m["color"] for m in ms}


def test_static_html_embeds_meshes(ctx, tmp_path):
    """An example-robot-data arm with Collada meshes: the meshes load from the file itself."""
    out = tmp_path / "ur5.html"
    viewer = v.write_html("ur5", out, [0.0, -1.0, 1.2, -0.5, 1.0, 0.3], highlight=[2])
    n_visual = len(viewer.poses[0].robot.visual_model.geometryObjects)
    page, blocked = open_page(ctx, out.as_uri(), ("file://",))
    ms = wait_for_meshes(page, "meshcat/arms/01_ur5/model/visuals/", n_visual)
    img = screenshot(page)
    page.close()
    assert blocked == []
    visual_nodes = {m["path"].split("/")[5] for m in ms if "/model/visuals/" in m["path"]}
    assert len(visual_nodes) == n_visual
    assert [m["color"] for m in ms if "/joints/joint_2" in m["path"]] == [v.HIGHLIGHT_COLOR] * 2
    assert highlight_pixels(img) > 50


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _start_cli(*args: str) -> tuple[subprocess.Popen, str, str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "fault_tolerant_design", "view", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    m = re.search(r"(http://127\.0\.0\.1:\d+/static/)", line)
    if not m:
        proc.kill()
        raise AssertionError(f"no URL line: {line!r} {proc.stderr.read() if proc.stderr else ''}")
    return proc, m.group(1), line


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_live_server_renders_and_stops(ctx, empty_shot, sig):
    port = free_port()
    busy = None
    if sig == signal.SIGTERM:  # also: a busy port gives the next free one, printed
        import socket

        busy = socket.socket()
        busy.bind(("127.0.0.1", port))
        busy.listen()
    proc, url, _line = _start_cli(
        str(ARM), str(ARM), "--highlight", "critical", "--port", str(port)
    )
    try:
        servers = _children(proc.pid)
        assert len(servers) == 1 and pid_alive(servers[0])
        origin = url.split("/static/")[0]
        assert (origin == f"http://127.0.0.1:{port}") == (busy is None)
        page, blocked = open_page(ctx, url, (origin,))
        ms = wait_for_meshes(page, "meshcat/arms/", 2 * PER_ARM)
        pose = v.pose_arm(str(ARM), highlight="critical")
        check_scene(ms, [pose, pose])
        img = screenshot(page)
        page.close()
        assert blocked == []
        assert fraction_changed(img, empty_shot) > 0.01
        assert highlight_pixels(img) > 50
        time.sleep(0.2)
        proc.send_signal(sig)
        status = proc.wait(timeout=20)
        err = proc.stderr.read() if proc.stderr else ""
        assert status == 128 + sig, err
        assert "MeshCat server stopped" in err
        if busy is not None:
            assert f"port {port} is in use; serving on" in err
        assert wait_gone(servers[0]), "MeshCat server left running"
    finally:
        if proc.poll() is None:
            proc.kill()
        if busy is not None:
            busy.close()
