"""The viewer in a real browser: headless Debian chromium driven by Playwright (no network).

What is checked, for the static HTML page and for the live server alike:
- the scene (the page's global ``viewer.scene``) holds the expected meshes for every arm: visual
  geometry, one axis per joint, the tool frame, plus a marker per highlighted joint;
- material colours: the highlight colour on exactly the highlighted joints, nowhere otherwise;
- pixels: a screenshot differs from MeshCat's empty scene by a clear margin, and from the same
  page with the arms hidden (same camera) by > 1000 pixels, and has magenta (highlight) pixels
  exactly when a highlight was asked for;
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

import numpy as np
import pytest

from fault_tolerant_design.cli import main
from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.viewer import pose as vp
from fault_tolerant_design.viewer import scene as v
from tests.viewer_helpers import (
    ARM,
    ROOT,
    browser_context,
    fraction_changed,
    free_port,
    highlight_pixels,
    open_page,
    pid_alive,
    pixels_changed,
    read_line,
    screenshot,
    screenshot_without_arms,
    wait_for_meshes,
    wait_gone,
)

pytestmark = pytest.mark.browser

QS = [[0.3, 1.2, 0.9], [1.0, -1.2, 1.4]]
PLANAR = ["planar3r_1", "planar3r_2", "planar3r_3", "planar3r_4"]


@pytest.fixture(scope="module")
def ctx():
    with browser_context() as c:
        yield c


@pytest.fixture(scope="module")
def empty_shot(ctx, tmp_path_factory):
    """Screenshot of MeshCat's page with no arm: just its default grid, axes and background."""
    from fault_tolerant_design.viewer.meshcat_backend import RecordingWindow, import_meshcat

    path = tmp_path_factory.mktemp("empty") / "empty.html"
    path.write_text(import_meshcat().Visualizer(window=RecordingWindow()).static_html())
    page, blocked = open_page(ctx, path.as_uri(), ("file://",))
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    img = screenshot(page)
    page.close()
    assert not blocked
    return img


def expected_meshes(pose: v.ArmPose) -> int:
    """Visual geometries (or one skeleton link per non-zero segment base -> joints -> tool),
    joint axes, tool axes, highlight markers."""
    vm = pose.robot.visual_model()
    if vm is not None and len(vm.geometryObjects):
        visuals = len(vm.geometryObjects)
    else:
        chain = np.vstack([np.zeros((1, 3)), pose.joint_origins, pose.tool_transform[None, :3, 3]])
        visuals = int(np.sum(np.linalg.norm(np.diff(chain, axis=0), axis=1) > 1e-9))
    return visuals + pose.n + 3 + len(pose.highlight)


def by_arm(ms: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for m in ms:
        match = re.match(r"meshcat/arms/([^/]+)/", m["path"])
        if match:
            out.setdefault(match.group(1), []).append(m)
    return out


def check_scene(ms: list[dict], poses: list[v.ArmPose]) -> None:
    """Every arm's meshes are there, visible, and coloured as asked."""
    arms = by_arm(ms)
    assert len(arms) == len(poses)
    for (node, arm), pose in zip(sorted(arms.items()), poses, strict=True):
        assert node.endswith(pose.robot.name)
        assert len(arm) == expected_meshes(pose), node
        assert all(m["visible"] for m in arm)
        joint_colors = {
            int(re.search(r"joint_(\d+)/", m["path"]).group(1)): m["color"]
            for m in arm
            if re.search(r"/joints/joint_\d+/$", m["path"])
        }
        assert sorted(joint_colors) == list(range(1, pose.n + 1))
        for j, color in joint_colors.items():
            assert color == (v.HIGHLIGHT_COLOR if j in pose.highlight else v.JOINT_COLOR), (node, j)
        colors = Counter(m["color"] for m in arm)
        assert colors[v.HIGHLIGHT_COLOR] == 2 * len(pose.highlight)  # axis + marker
        assert all(colors[c] >= 1 for c in v.TOOL_COLORS)


# Rendering is deterministic (SwiftShader): an unchanged scene gives 0 changed pixels, so 1000
# (0.2 % of 800 x 600) is a clear margin; the thin planar arms change about 2700.
MIN_ARM_PIXELS = 1000


def render(ctx, path: Path, poses: list[v.ArmPose]) -> tuple[list[dict], object]:
    """Open the page, wait for every mesh, take a screenshot; check that the arms themselves
    (not just the camera) change the picture: hiding them changes enough pixels."""
    page, blocked = open_page(ctx, path.as_uri(), ("file://",))
    ms = wait_for_meshes(page, "meshcat/arms/", sum(expected_meshes(p) for p in poses))
    img = screenshot(page)
    hidden = screenshot_without_arms(page)
    page.close()
    assert blocked == []  # nothing but file:// and data: URLs: renders offline
    assert pixels_changed(img, hidden) > MIN_ARM_PIXELS
    assert highlight_pixels(hidden) == 0
    return ms, img


@pytest.mark.parametrize("highlight", [None, "critical"])
def test_cli_html_four_planar_arms(ctx, empty_shot, tmp_path, highlight):
    """Done-when: `ftd view planar3r_1 .. planar3r_4 --html out.html` renders the four arms."""
    out = tmp_path / "out.html"
    extra = ["--highlight", highlight] if highlight else []
    assert main(["view", *PLANAR, "--html", str(out), *extra]) == 0  # in-process `ftd view`
    poses = [vp.pose_arm(name, highlight=highlight) for name in PLANAR]
    ms, img = render(ctx, out, poses)
    check_scene(ms, poses)
    changed = fraction_changed(img, empty_shot)
    assert changed > 0.01, changed  # four arms in view, far above antialiasing noise
    hp = highlight_pixels(img)
    if highlight:  # the optimal 3R designs: every joint is critical (equal sigma after failure)
        assert all(p.highlight == (1, 2, 3) for p in poses)
        assert hp > 50, hp
    else:
        assert hp == 0, hp
        assert v.HIGHLIGHT_COLOR not in {m["color"] for m in ms}


def test_modified_arm_critical_joint(ctx, empty_shot, tmp_path):
    """Done-when: `ftd view modified_arm --highlight critical --html m.html` shows the critical
    joint in the highlight colour, and only that joint."""
    out = tmp_path / "m.html"
    assert main(["view", "modified_arm", "--highlight", "critical", "--html", str(out)]) == 0
    pose = vp.pose_arm("modified_arm", highlight="critical")
    assert pose.highlight and len(pose.highlight) < pose.n
    ms, img = render(ctx, out, [pose])
    check_scene(ms, [pose])
    assert fraction_changed(img, empty_shot) > 0.01
    assert highlight_pixels(img) > 50


def test_skeleton_arms_explicit_highlight(ctx, empty_shot, tmp_path):
    """Arms without visual geometry get a skeleton; explicit joints are highlighted."""
    rob = load_robot(str(ARM))
    robots = [RobotModel(model=rob.model, tool_frame="tool", name=f"arm{i + 1}") for i in range(2)]
    out = tmp_path / "sk.html"
    viewer = v.write_arms_html(robots, out, QS, highlight=[3])
    poses = list(viewer.poses)
    ms, img = render(ctx, out, poses)
    check_scene(ms, poses)
    assert sum("/links/" in m["path"] for m in ms) == 2 * 3  # joint 1 sits on the base
    assert fraction_changed(img, empty_shot) > 0.005
    assert highlight_pixels(img) > 20


def test_static_html_embeds_meshes(ctx, tmp_path):
    """An example-robot-data arm with Collada meshes: the meshes load from the file itself."""
    out = tmp_path / "ur5.html"
    viewer = v.write_arms_html("ur5", out, [0.0, -1.0, 1.2, -0.5, 1.0, 0.3], highlight=[2])
    pose = viewer.poses[0]
    ms, img = render(ctx, out, [pose])
    n_visual = len(pose.robot.visual_model().geometryObjects)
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
    line = read_line(proc)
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
        pose = vp.pose_arm(str(ARM), highlight="critical")
        ms = wait_for_meshes(page, "meshcat/arms/", 2 * expected_meshes(pose))
        check_scene(ms, [pose, pose])
        img = screenshot(page)
        hidden = screenshot_without_arms(page)
        page.close()
        assert blocked == []
        assert fraction_changed(img, empty_shot) > 0.01
        assert pixels_changed(img, hidden) > MIN_ARM_PIXELS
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
