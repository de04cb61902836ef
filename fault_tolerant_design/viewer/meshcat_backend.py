"""MeshCat back ends for :mod:`fault_tolerant_design.viewer.scene`: a live server subprocess and an
offline recorder.

* :func:`start_server` runs MeshCat's own ZMQ/web server (``meshcat.servers.zmqserver``) in a
  subprocess whose web port is ``port`` or the next free one. The subprocess asks the kernel to
  end it when its parent dies (``PR_SET_PDEATHSIG``; strictly: when the parent *thread* that
  started it exits, so start servers from the main thread), so not even a ``SIGKILL`` of the
  parent orphans it; :func:`stop_process` terminates and reaps it.
* :class:`RecordingWindow` stands in for ``meshcat.visualizer.ViewerWindow``: it keeps the scene
  tree the server would keep and renders it as the server's ``static_html()`` page (three.js
  inlined, every command a ``data:`` URL), with no server at all.
"""

from __future__ import annotations

import base64
import contextlib
import io
import os
import selectors
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fault_tolerant_design.errors import ViewerError

if TYPE_CHECKING:  # pragma: no cover
    import meshcat

__all__ = [
    "RecordingWindow",
    "connect",
    "import_meshcat",
    "shutdown",
    "start_server",
    "stop_process",
]

STARTUP_TIMEOUT = 30.0  # [s] for the server subprocess to print its URLs
REQUEST_TIMEOUT_MS = 30_000  # for one command to the live server


def import_meshcat() -> Any:
    """``import meshcat`` without its pyzmq deprecation warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import meshcat
        import meshcat.geometry
    return meshcat


_HTML = """<!DOCTYPE html>
<html>
    <head> <meta charset=utf-8> <title>{title}</title> </head>
    <body>
        <div id="meshcat-pane">
        </div>
        <script>
            {mainminjs}
        </script>
        <script>
            var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
            {commands}
        </script>
        <style>
            body {{margin: 0; }}
            #meshcat-pane {{
                width: 100vw;
                height: 100vh;
                overflow: hidden;
            }}
        </style>
        <script id="embedded-json"></script>
    </body>
</html>
"""


class RecordingWindow:
    """Stands in for ``meshcat.visualizer.ViewerWindow``: keeps the scene tree that MeshCat's
    server would keep, and renders it as the server's static HTML, without any server."""

    def __init__(self) -> None:
        from meshcat.servers.tree import SceneTree

        self.tree = SceneTree()
        self.server_proc = None
        self.web_url = None

    def send(self, command: Any) -> None:
        import umsgpack
        from meshcat.servers.tree import SceneTree, find_node

        data = command.lower()
        packed = umsgpack.packb(data)
        path = [p for p in str(data.get("path", "")).split("/") if p]
        kind = data["type"]
        if kind == "set_transform":
            find_node(self.tree, path).transform = packed
        elif kind == "set_object":
            node = find_node(self.tree, path)
            node.object = packed
            node.properties = []
        elif kind == "set_property":
            find_node(self.tree, path).properties.append(packed)
        elif kind == "set_animation":
            find_node(self.tree, path).animation = packed
        elif kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()

    def get_scene(self, title: str = "MeshCat") -> str:
        from meshcat.servers.tree import walk

        def command(blob: bytes) -> str:
            b64 = base64.b64encode(blob).decode("ascii")
            return (
                f'\nfetch("data:application/octet-binary;base64,{b64}")\n'
                "    .then(res => res.arrayBuffer())\n"
                "    .then(buffer => viewer.handle_command_bytearray(new Uint8Array(buffer)));\n"
            )

        parts: list[str] = []
        for node in walk(self.tree):
            blobs = [node.object, *node.properties, node.transform, node.animation]
            parts.extend(command(b) for b in blobs if b is not None)
        return _HTML.format(title=title, mainminjs=_main_min_js(), commands="".join(parts))


def _main_min_js() -> str:
    meshcat = import_meshcat()
    return (Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js").read_text("utf-8")


_SERVER_SCRIPT = r"""
import ctypes, os, signal, sys
parent = int(sys.argv[2])
try:  # die with the process that started us, even after its SIGKILL (Linux)
    ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))
except Exception:
    pass
if os.getppid() != parent:
    sys.exit(0)
from meshcat.servers import zmqserver
zmqserver.DEFAULT_FILESERVER_PORT = int(sys.argv[1])
bridge = zmqserver.ZMQWebSocketBridge()
print("zmq_url=" + bridge.zmq_url)
print("web_url=" + bridge.web_url, flush=True)
devnull = os.open(os.devnull, os.O_WRONLY)
os.dup2(devnull, 1)
os.dup2(devnull, 2)
try:
    bridge.run()
except KeyboardInterrupt:
    pass
"""


def start_server(port: int) -> tuple[subprocess.Popen[bytes], str, str]:
    """Start a MeshCat server serving on ``port`` or the next free port; (proc, zmq, web url)."""
    proc = subprocess.Popen(
        [sys.executable, "-u", "-c", _SERVER_SCRIPT, str(port), str(os.getpid())],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    assert proc.stdout is not None and proc.stderr is not None
    urls: dict[str, str] = {}
    buf = b""
    deadline = time.monotonic() + STARTUP_TIMEOUT
    try:
        with selectors.DefaultSelector() as sel:
            sel.register(proc.stdout, selectors.EVENT_READ)
            while len(urls) < 2:
                left = deadline - time.monotonic()
                if left <= 0 or not sel.select(left):
                    raise ViewerError(
                        f"the MeshCat server did not start within {STARTUP_TIMEOUT:g} s", port
                    )
                chunk = os.read(proc.stdout.fileno(), 4096)
                if not chunk:
                    err = proc.stderr.read().decode("utf-8", "replace").strip().splitlines()
                    raise ViewerError(
                        "the MeshCat server exited at start-up: "
                        + (err[-1] if err else f"status {proc.wait()}"),
                        port,
                    )
                buf += chunk
                *lines, buf = buf.split(b"\n")
                for line in lines:
                    key, _, value = line.decode("utf-8", "replace").strip().partition("=")
                    if key in ("zmq_url", "web_url"):
                        urls[key] = value
    except BaseException:
        stop_process(proc)
        raise
    finally:
        proc.stdout.close()
        proc.stderr.close()
    return proc, urls["zmq_url"], urls["web_url"]


def stop_process(proc: subprocess.Popen[bytes] | None) -> None:
    if proc is None or proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def shutdown(
    proc: subprocess.Popen[bytes] | None, window: RecordingWindow | meshcat.visualizer.ViewerWindow
) -> None:
    sock = getattr(window, "zmq_socket", None)
    if sock is not None:
        with contextlib.suppress(Exception):
            sock.close(linger=0)
    stop_process(proc)


def connect(zmq_url: str) -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` on the server at ``zmq_url`` (quiet, with request time-outs)."""
    import zmq

    meshcat = import_meshcat()

    with contextlib.redirect_stdout(io.StringIO()):
        vis = meshcat.Visualizer(zmq_url=zmq_url)
    vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, REQUEST_TIMEOUT_MS)
    vis.window.zmq_socket.setsockopt(zmq.SNDTIMEO, REQUEST_TIMEOUT_MS)
    return vis
