"""Helpers of the viewer tests: processes (/proc, no psutil) and headless Chromium (Debian's
``chromium``) driven by Playwright.

Never ``playwright install``: ``executable_path`` is ``shutil.which("chromium")``. Each browser
gets a fresh ``--user-data-dir`` (Playwright's persistent context) and flags that keep it off the
network and let SwiftShader render WebGL without a GPU.
"""

from __future__ import annotations

import io
import shutil
import socket
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).parents[1]
ARM = ROOT / "tests" / "data" / "planar3r_test.urdf"  # unit links, design q in its .json sidecar


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def pid_alive(pid: int) -> bool:
    """Whether ``pid`` exists and is not a zombie (/proc, no psutil)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def wait_gone(pid: int, timeout: float = 20.0) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if not pid_alive(pid):
            return True
        time.sleep(0.05)
    return not pid_alive(pid)


def read_line(proc: Any, timeout: float = 60.0) -> str:
    """One line of ``proc``'s text stdout, or fail after ``timeout`` seconds (never hang)."""
    import selectors

    with selectors.DefaultSelector() as sel:
        sel.register(proc.stdout, selectors.EVENT_READ)
        if not sel.select(timeout):
            proc.kill()
            raise AssertionError(f"no output from {proc.args!r} within {timeout:g} s")
    return str(proc.stdout.readline())


CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
VIEWPORT = {"width": 800, "height": 600}

# Every mesh of the MeshCat scene: its path below the scene root and its material colour.
_MESHES_JS = """() => {
    const out = [];
    viewer.scene.traverse(o => {
        if (!o.isMesh) return;
        const names = [];
        for (let p = o; p && p !== viewer.scene; p = p.parent) names.unshift(p.name);
        const visible = (() => { for (let p = o; p; p = p.parent) if (!p.visible) return false; return true; })();
        out.push({path: names.join("/"), color: o.material && o.material.color ? o.material.color.getHex() : null, visible});
    });
    return out;
}"""


def chromium_path() -> str:
    """Debian's chromium; fails the test (never skips) when it is missing."""
    path = shutil.which("chromium")
    if path is None:
        raise AssertionError("Debian chromium is not installed (scripts/test.sh installs it)")
    return path


@contextmanager
def browser_context() -> Iterator[Any]:
    """A Playwright browser context in headless Debian chromium with a fresh profile."""
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="ftd-chromium-")
    try:
        with sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                profile,
                executable_path=chromium_path(),
                args=CHROMIUM_FLAGS,
                headless=True,
                viewport=VIEWPORT,
                offline=False,
            )
            ctx.set_default_timeout(90_000)  # a loaded 2-core CI machine is slow, not broken
            try:
                yield ctx
            finally:
                ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def open_page(ctx: Any, url: str, allowed_prefixes: tuple[str, ...]) -> tuple[Any, list[str]]:
    """Open ``url``; every request outside ``allowed_prefixes`` (and data: URLs) is aborted and
    recorded in the returned list."""
    page = ctx.new_page()
    blocked: list[str] = []

    def route(r: Any) -> None:
        u = r.request.url
        if u.startswith(("data:", *allowed_prefixes)):
            r.continue_()
        else:
            blocked.append(u)
            r.abort()

    page.route("**/*", route)
    page.goto(url)
    page.wait_for_function("typeof viewer !== 'undefined' && viewer.scene !== undefined")
    return page, blocked


def meshes(page: Any) -> list[dict[str, Any]]:
    """Meshes of the scene (``path``, ``color`` as an int, ``visible``)."""
    return list(page.evaluate(_MESHES_JS))


def wait_for_meshes(
    page: Any, prefix: str, count: int, timeout_ms: float = 90_000
) -> list[dict[str, Any]]:
    """Wait until at least ``count`` meshes below ``prefix`` are in the scene, then let it render."""
    js = (
        "([prefix, count]) => { let n = 0; viewer.scene.traverse(o => { if (o.isMesh) {"
        " let s = ''; for (let p = o; p && p !== viewer.scene; p = p.parent) s = p.name + '/' + s;"
        " if (s.startsWith(prefix)) n++; } }); return n >= count; }"
    )
    page.wait_for_function(js, arg=[prefix, count], timeout=timeout_ms)
    # two animation frames so the last commands are drawn
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
    return meshes(page)


_HIDE_ARMS_JS = """() => new Promise(r => {
    viewer.scene_tree.find(["meshcat", "arms"]).object.visible = false;
    viewer.set_dirty();
    requestAnimationFrame(() => requestAnimationFrame(r));
})"""


def screenshot_without_arms(page: Any) -> np.ndarray:
    """Hide every arm (same camera, grid, lights) and take the screenshot again."""
    page.evaluate(_HIDE_ARMS_JS)
    return screenshot(page)


def screenshot(page: Any) -> np.ndarray:
    """The page as an RGB array (H, W, 3) of uint8."""
    from PIL import Image

    png = page.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def fraction_changed(a: np.ndarray, b: np.ndarray, threshold: int = 40) -> float:
    """Fraction of pixels whose colour differs by more than ``threshold`` (max over channels)."""
    d = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2)
    return float(np.mean(d > threshold))


def pixels_changed(a: np.ndarray, b: np.ndarray, threshold: int = 40) -> int:
    """Number of pixels whose colour differs by more than ``threshold``."""
    d = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2)
    return int(np.sum(d > threshold))


def highlight_pixels(img: np.ndarray) -> int:
    """Pixels of magenta hue (the viewer's highlight colour under Phong shading)."""
    r, g, b = (img[..., k].astype(np.int16) for k in range(3))
    # a red/blue antialiasing blend is about (128, 48, 128): too dark to count
    return int(np.sum((r > 150) & (b > 150) & (g < 70) & (np.abs(r - b) < 60)))
