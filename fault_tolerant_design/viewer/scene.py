"""MeshCat viewer for arms at their design pose: live in a browser, offline as one HTML file.

The scene of each arm holds its visual geometry (Pinocchio's ``MeshcatVisualizer`` converts the
model's visual ``GeometryModel``: primitives and mesh files, all embedded as data), its joint axes
(one cylinder per 1-DoF joint, along the joint axis), a skeleton of links between successive joint
origins when the model has no visual geometry, and the tool frame (red/green/blue cylinders for
x/y/z). With a highlight, the chosen joints -- by default the critical ones, i.e. the joints of the
failure set(s) attaining ``K`` (eq 5) of the task Jacobian at that pose -- are drawn in
:data:`HIGHLIGHT_COLOR`; every other joint axis is :data:`JOINT_COLOR`.

Several arms are laid out on a grid in the world ``x``/``y`` plane whose spacing comes from the
largest arm radius at its pose; the camera looks at the whole grid (from above when every arm is planar).

Two back ends draw the same commands:

* live: :func:`show_arms` starts a MeshCat server in a subprocess (web port ``port`` or the next free
  one) and returns an :class:`ArmViewer` whose ``url`` a browser opens; ``close()`` (or leaving the
  ``with`` block, or interpreter exit) terminates the server. The server also dies with the
  process that started it (``PR_SET_PDEATHSIG`` on Linux), even after ``SIGKILL``.
* offline: :func:`show_arms` with ``live=False`` (or :func:`write_arms_html`) records the commands without
  any server and produces the same self-contained page as MeshCat's ``static_html()`` (three.js
  inlined, geometry as ``data:`` URLs): it renders with no network.

In a notebook, an :class:`ArmViewer` displays inline (``_repr_html_``: an iframe on the live
server, or the static page as ``srcdoc`` when offline).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import subprocess
import warnings
import weakref
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.engine.forward import Task
from fault_tolerant_design.engine.loading import RobotLike
from fault_tolerant_design.errors import InvalidArgumentError, ViewerError
from fault_tolerant_design.io import atomic_write_text, captured_stderr, check_output_file
from fault_tolerant_design.viewer.meshcat_backend import (
    RecordingWindow,
    connect,
    import_meshcat,
    shutdown,
    start_server,
    stop_process,
)
from fault_tolerant_design.viewer.pose import ArmPose, grid_offsets, pose_arm

if TYPE_CHECKING:  # pragma: no cover
    import meshcat

__all__ = [
    "HIGHLIGHT_COLOR",
    "JOINT_COLOR",
    "LINK_COLOR",
    "TOOL_COLORS",
    "ArmViewer",
    "show_arms",
    "write_arms_html",
]

HIGHLIGHT_COLOR = 0xFF00FF
"""Colour (``0xRRGGBB``) of highlighted (critical) joint axes: magenta."""
JOINT_COLOR = 0x1F5FBF
"""Colour of the other joint axes: blue."""
LINK_COLOR = 0x8C8C8C
"""Colour of the skeleton links drawn when a model has no visual geometry: grey."""
TOOL_COLORS = (0xE02020, 0x20B020, 0x2040E0)
"""Colours of the tool frame's x, y and z axes."""

DEFAULT_PORT = 7000


# --------------------------------------------------------------------------------------------
# Drawing
# --------------------------------------------------------------------------------------------


def _node_name(i: int, name: str) -> str:
    return f"{i + 1:02d}_" + re.sub(r"[^A-Za-z0-9_.-]", "_", name)


def _y_to(direction: NDArray[np.float64], origin: NDArray[np.float64]) -> NDArray[np.float64]:
    """Transform whose rotation maps y (MeshCat cylinders) onto ``direction``, at ``origin``."""
    d = direction / np.linalg.norm(direction)
    helper = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    x = np.cross(d, helper)
    x /= np.linalg.norm(x)
    z = np.cross(x, d)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, d, z, origin
    return T


def _segment(
    vis: meshcat.Visualizer, p0: ArrayLike, p1: ArrayLike, radius: float, color: int
) -> None:
    import meshcat.geometry as mg

    a, b = np.asarray(p0, float), np.asarray(p1, float)
    length = float(np.linalg.norm(b - a))
    if length < 1e-9:
        return
    vis.set_object(mg.Cylinder(length, radius), mg.MeshPhongMaterial(color=color))
    vis.set_transform(_y_to(b - a, (a + b) / 2.0))


def _link_scale(pose: ArmPose) -> float:
    """The longest link (distance between successive chain points) [m]: sizes of the markers."""
    chain = np.vstack([np.zeros((1, 3)), pose.joint_origins, pose.tool_transform[None, :3, 3]])
    return max(float(np.max(np.linalg.norm(np.diff(chain, axis=0), axis=1))), 0.02)


def _draw_arm(
    vis: meshcat.Visualizer,
    pose: ArmPose,
    offset: NDArray[np.float64],
    allow_external_meshes: bool = False,
) -> None:
    """Draw one arm below ``vis``; marker sizes are fractions of the longest link ``L`` (the
    catalog's URDF joint cylinders have radius 0.06 L: a highlighted joint, 0.1 L thick with a
    0.16 L ball, covers them)."""
    import meshcat.geometry as mg
    from pinocchio.visualize import MeshcatVisualizer

    vis.set_transform(_translation(offset))
    rob = pose.robot
    L = _link_scale(pose)
    # the visual path parses the URDF and its meshes again (urdfdom, Pinocchio, the mesh
    # loaders): their own lines on file descriptor 2 are captured, as the input gate's are, and
    # reported as one warning
    with captured_stderr() as native:
        visual = rob.visual_model(allow_external_meshes)
        if visual is not None and len(visual.geometryObjects) > 0:
            with warnings_ignored():
                pv = MeshcatVisualizer(rob.model, None, visual)
                pv.initViewer(viewer=vis)
                pv.loadViewerModel(rootNodeName="model")
                pv.display(pose.q)
    _warn_native(rob.name, native[0])
    if visual is None or len(visual.geometryObjects) == 0:
        chain = np.vstack([np.zeros((1, 3)), pose.joint_origins, pose.tool_transform[None, :3, 3]])
        for i in range(chain.shape[0] - 1):
            _segment(vis[f"links/link_{i}"], chain[i], chain[i + 1], 0.03 * L, LINK_COLOR)
    hl = set(pose.highlight)
    for i in range(pose.n):
        on = i + 1 in hl
        o, a = pose.joint_origins[i], pose.joint_axes[i]
        half = 0.3 * L
        radius = 0.1 * L if on else 0.025 * L
        color = HIGHLIGHT_COLOR if on else JOINT_COLOR
        _segment(vis[f"joints/joint_{i + 1}"], o - half * a, o + half * a, radius, color)
        if on:
            marker = vis[f"joints/joint_{i + 1}_marker"]
            marker.set_object(mg.Sphere(0.16 * L), mg.MeshPhongMaterial(color=HIGHLIGHT_COLOR))
            marker.set_transform(_translation(o))
    T = pose.tool_transform
    for k, (label, color) in enumerate(zip("xyz", TOOL_COLORS, strict=True)):
        _segment(vis[f"tool/{label}"], T[:3, 3], T[:3, 3] + 0.4 * L * T[:3, k], 0.02 * L, color)


def _warn_native(name: str, text: str) -> None:
    """One warning for what native code printed while loading ``name``'s visual geometry."""
    lines = [ln.strip() for ln in text.splitlines()]
    lines = [ln for ln in lines if ln and not ln.startswith("at line ")]
    if lines:
        first = " ".join(dict.fromkeys(ln.removeprefix("Error:").strip() for ln in lines))
        warnings.warn(
            f"the visual geometry of {name} is incomplete (urdfdom: {first[:200]})",
            stacklevel=3,
        )


def _translation(p: ArrayLike) -> NDArray[np.float64]:
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T


@contextlib.contextmanager
def warnings_ignored() -> Iterator[None]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def _set_camera(
    vis: meshcat.Visualizer,
    poses: Sequence[ArmPose],
    offsets: NDArray[np.float64],
    extra: NDArray[np.float64] | None = None,
) -> None:
    """Centre the arms (and ``extra`` world points ``(E, 3)`` [m], e.g. a map) and fit the camera."""
    pts = np.vstack(
        [
            off + np.vstack([np.zeros((1, 3)), p.joint_origins, p.tool_transform[None, :3, 3]])
            for p, off in zip(poses, offsets, strict=True)
        ]
        + ([] if extra is None else [np.asarray(extra, dtype=np.float64).reshape(-1, 3)])
    )
    pad = 0.2 * max(_link_scale(p) for p in poses)
    lo, hi = pts.min(axis=0) - pad, pts.max(axis=0) + pad
    center = (lo + hi) / 2.0
    width, depth, height = (float(v) for v in hi - lo)
    planar = all(
        p.task == "planar" and p.n and abs(abs(p.joint_axes[0, 2]) - 1) < 1e-9 for p in poses
    )
    # MeshCat's camera: vertical field of view 75 deg; fit the box for a 4:3 page
    if planar:  # seen from above: fit the (flat) box
        dist = 1.3 * max(0.55 * width, 0.7 * depth, 0.1)
    else:  # fit the box's bounding sphere (near parts look larger in perspective)
        dist = (
            1.05 * max(0.5 * math.hypot(width, depth, height), 0.05) / math.sin(math.radians(37.5))
        )
    u = np.array([0.0, -0.15, 1.0]) if planar else np.array([0.25, -1.0, 0.5])
    world = dist * u / np.linalg.norm(u)
    # MeshCat's orbit controls always look at the world origin: move the arms (and the axes with
    # them) so that the centre of their box is there; the floor grid goes just below them
    vis["arms"].set_transform(_translation(-center))
    vis["/Grid"].set_transform(_translation([0.0, 0.0, lo[2] - center[2]]))
    vis["/Axes"].set_transform(_translation(-center))
    # the camera node is y-up: its coordinates are (x, z, -y) of the world's
    cam = vis["/Cameras/default/rotated/<object>"]
    cam.set_property("position", [float(world[0]), float(world[2]), float(-world[1])])
    cam.set_property("far", float(50.0 * dist))


class ArmViewer:
    """Arms shown in MeshCat; returned by :func:`show_arms`.

    Attributes:
        poses: The arms drawn, in layout order.
        offsets: Base position of each arm, shape ``(N, 3)`` [m].
        visualizer: The ``meshcat.Visualizer`` (draw more into it if you like).
        url: The live viewer's address, ``None`` when offline.
        server_pid: Process id of the live MeshCat server, ``None`` when offline.
    """

    def __init__(
        self,
        poses: tuple[ArmPose, ...],
        offsets: NDArray[np.float64],
        visualizer: meshcat.Visualizer,
        server_proc: subprocess.Popen[bytes] | None,
    ) -> None:
        self.poses = poses
        self.offsets = offsets
        self.visualizer = visualizer
        self._proc = server_proc
        self.url: str | None = visualizer.window.web_url if server_proc is not None else None
        self.server_pid: int | None = server_proc.pid if server_proc is not None else None
        self._finalizer = weakref.finalize(self, shutdown, server_proc, visualizer.window)

    @property
    def live(self) -> bool:
        """Whether a live server is running."""
        return self._proc is not None and self._proc.poll() is None

    @property
    def port(self) -> int | None:
        """The live viewer's web port, ``None`` when offline."""
        m = re.search(r":(\d+)/", self.url or "")
        return int(m.group(1)) if m else None

    def static_html(self) -> str:
        """The scene as one self-contained HTML page (three.js inlined, renders offline).

        Raises:
            ViewerError: If the live server does not answer.
        """
        window = self.visualizer.window
        if isinstance(window, RecordingWindow):
            return window.get_scene(title=self._title())
        try:
            html = str(self.visualizer.static_html())
        except Exception as exc:  # zmq.Again on a time-out, zmq.ZMQError once closed
            raise ViewerError(f"the MeshCat server does not answer: {exc!r}", self.url) from None
        return html.replace("<title>MeshCat</title>", f"<title>{self._title()}</title>", 1)

    def save_html(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`static_html` to ``path`` atomically.

        Raises:
            InputFileError: If ``path`` cannot be written.
            ViewerError: If the live server does not answer.
        """
        return atomic_write_text(path, self.static_html())

    def close(self) -> None:
        """Shut the live server down (terminate, wait); idempotent."""
        self._finalizer()

    def _title(self) -> str:
        return "MeshCat: " + ", ".join(p.robot.name for p in self.poses)

    def __enter__(self) -> ArmViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _repr_html_(self) -> str:
        if self.live and self.url:
            src = f'src="{self.url}"'
        else:
            doc = self.static_html().replace("&", "&amp;").replace('"', "&quot;")
            src = f'srcdoc="{doc}"'
        return (
            '<div style="height: 420px; width: 100%; overflow: hidden; resize: both">'
            f'<iframe {src} style="width: 100%; height: 100%; border: none"></iframe></div>'
        )

    def __repr__(self) -> str:
        where = self.url if self.live else "offline"
        return f"<ArmViewer {', '.join(p.robot.name for p in self.poses)} ({where})>"


def show_arms(
    robots: RobotLike | Sequence[RobotLike],
    q: str | ArrayLike | Sequence[str | ArrayLike] = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task | None = None,
    live: bool = True,
    port: int = DEFAULT_PORT,
    allow_external_meshes: bool = False,
) -> ArmViewer:
    """Show one or several arms at a configuration in MeshCat.

    Args:
        robots: One robot or a sequence: ``RobotModel`` objects, robot names or URDF paths.
        q: ``"design"``, ``"zero"``, joint values for every arm, or a list with one such entry per
            arm (see :func:`~fault_tolerant_design.viewer.pose.joint_configuration`).
        highlight: ``None``, ``"critical"`` or 1-based joint numbers (for every arm).
        task: The task of ``K`` for ``"critical"`` (default: each robot's own; see
            :func:`~fault_tolerant_design.viewer.pose.pose_arm`).
        live: Start a MeshCat server (else record offline: use ``static_html()``).
        port: First web port to try (the next free one is taken when it is busy).
        allow_external_meshes: Embed mesh files from outside each URDF's folder and package
            folders (default: refuse them; see
            :meth:`~fault_tolerant_design.engine.model.RobotModel.visual_model`).

    Returns:
        The viewer; ``close()`` it (or use ``with``) to stop a live server.

    Raises:
        InvalidArgumentError: On bad ``q``, ``highlight``, ``task`` or ``port``.
        UnknownNameError: On an unknown robot name.
        ModelError: See :func:`~fault_tolerant_design.viewer.pose.pose_arm`.
        InputFileError: See :func:`~fault_tolerant_design.viewer.pose.pose_arm`.
        ViewerError: If the MeshCat server cannot be started or does not answer.
        URDFError: If a mesh file lies outside its URDF's folder and package folders and
            ``allow_external_meshes`` is false.
    """
    meshcat = import_meshcat()

    items: list[RobotLike] = list(robots) if isinstance(robots, (list, tuple)) else [robots]  # type: ignore[list-item]
    if not items:
        raise InvalidArgumentError("no robot to show", robots)
    per_arm = (
        isinstance(q, (list, tuple))
        and len(q) == len(items)
        and len(items) > 1
        and all(isinstance(v, (str, list, tuple, np.ndarray)) for v in q)
    )
    qs: list[str | ArrayLike] = list(q) if per_arm else [q] * len(items)  # type: ignore[arg-type, list-item]
    if not (isinstance(port, int) and 1 <= port <= 65535):
        raise InvalidArgumentError(f"port {port!r} is not in 1..65535", port)
    poses = tuple(
        pose_arm(r, qi, highlight=highlight, task=task) for r, qi in zip(items, qs, strict=True)
    )
    offsets = grid_offsets([p.radius for p in poses])
    proc = None
    if live:
        proc, zmq_url, _web_url = start_server(port)
        try:
            vis = connect(zmq_url)
            vis.window.server_proc = proc
        except BaseException:
            stop_process(proc)
            raise
    else:
        vis = meshcat.Visualizer(window=RecordingWindow())
    viewer = ArmViewer(poses, offsets, vis, proc)
    try:
        for i, (pose, off) in enumerate(zip(poses, offsets, strict=True)):
            _draw_arm(
                vis[f"arms/{_node_name(i, pose.robot.name)}"], pose, off, allow_external_meshes
            )
        _set_camera(vis, poses, offsets)
    except BaseException as exc:
        viewer.close()  # never leave a server behind
        import zmq

        if isinstance(exc, zmq.ZMQError):  # e.g. zmq.Again: a request timed out
            raise ViewerError(f"the MeshCat server does not answer: {exc!r}", port) from None
        raise
    return viewer


def write_arms_html(
    robots: RobotLike | Sequence[RobotLike],
    path: str | os.PathLike[str],
    q: str | ArrayLike | Sequence[str | ArrayLike] = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task | None = None,
    allow_external_meshes: bool = False,
) -> ArmViewer:
    """Write the scene of :func:`show_arms` as one self-contained HTML file, atomically, no server.

    Args:
        robots: See :func:`show_arms`.
        path: Destination file.
        q: See :func:`show_arms`.
        highlight: See :func:`show_arms`.
        task: See :func:`show_arms`.
        allow_external_meshes: See :func:`show_arms`.

    Returns:
        The (offline) viewer whose page was written.

    Raises:
        InputFileError: If ``path`` cannot be written (nothing is written then).
        InvalidArgumentError: See :func:`show_arms`.
        UnknownNameError: See :func:`show_arms`.
        ModelError: See :func:`show_arms`.
        URDFError: See :func:`show_arms`.
    """
    dest = check_output_file(path, "HTML file")
    viewer = show_arms(
        robots,
        q,
        highlight=highlight,
        task=task,
        live=False,
        allow_external_meshes=allow_external_meshes,
    )
    viewer.save_html(dest)
    return viewer
