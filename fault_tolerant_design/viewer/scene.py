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
import io
import math
import os
import re
import subprocess
import weakref
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design import catalog
from fault_tolerant_design.errors import (
    InputFileError,
    InvalidArgumentError,
    ModelError,
    ViewerError,
)
from fault_tolerant_design.io import atomic_write_text, check_output_file
from fault_tolerant_design.viewer.meshcat_backend import (
    RecordingWindow,
    connect,
    import_meshcat,
    shutdown,
    start_server,
    stop_process,
)

if TYPE_CHECKING:  # pragma: no cover
    import meshcat
    import pinocchio as pin

__all__ = [
    "HIGHLIGHT_COLOR",
    "JOINT_COLOR",
    "LINK_COLOR",
    "TOOL_COLORS",
    "ArmPose",
    "ArmViewer",
    "Task",
    "ViewerRobot",
    "grid_offsets",
    "joint_configuration",
    "parse_highlight",
    "pose_arm",
    "resolve_robot",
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

Task = Literal["auto", "full", "position", "planar"]
"""Task of ``K``: ``"auto"`` or the rows of the Jacobian (see :func:`pose_arm`)."""
_TASKS = ("auto", "full", "position", "planar")
DEFAULT_PORT = 7000


# --------------------------------------------------------------------------------------------
# Robots
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ViewerRobot:
    """What the viewer needs of an arm.

    Attributes:
        name: Display name (also the node name in the MeshCat tree, sanitised).
        model: The Pinocchio kinematic model (fixed base, 1-DoF joints for axes and highlights).
        visual_model: Visual geometry of ``model``, or ``None`` (then a skeleton of links is
            drawn).
        tool_frame: Name of the tool frame in ``model``.
        design_q: The design pose: joint angles ``(nv,)`` or a configuration ``(nq,)`` [rad], or
            ``None`` (neutral).
        task: The arm's task space (``"full"``, ``"position"``, ``"planar"``) when its source
            says (a catalog sidecar), else ``None``.
    """

    name: str
    model: pin.Model
    visual_model: pin.GeometryModel | None
    tool_frame: str
    design_q: NDArray[np.float64] | None = None
    task: str | None = None


def _visual_for(reduced: pin.Model, full: pin.Model, visual: pin.GeometryModel, tool: str) -> Any:
    """Reduce ``visual`` of ``full`` the way ``model.RobotModel`` reduces the kinematics (lock
    every joint not supporting the tool frame, at the neutral configuration)."""
    import pinocchio as pin

    if not full.existFrame(tool):
        return None
    parent = int(full.frames[full.getFrameId(tool)].parentJoint)
    support = {int(j) for j in full.supports[parent]}
    lock = [j for j in range(1, full.njoints) if j not in support]
    if lock:
        _m, visual = pin.buildReducedModel(full, visual, lock, pin.neutral(full))
        model_names = list(_m.names)
    else:
        model_names = list(full.names)
    if model_names != list(reduced.names):  # pragma: no cover - another reduction rule
        return None
    return visual


def _urdf_visual(path: Path, reduced: pin.Model, tool: str, package_dirs: list[str]) -> Any:
    import pinocchio as pin

    try:
        full = pin.buildModelFromUrdf(str(path))
        visual = pin.buildGeomFromUrdf(
            full, str(path), pin.GeometryType.VISUAL, package_dirs=package_dirs
        )
    except (RuntimeError, ValueError):
        return None  # meshes that cannot be found: draw the skeleton instead
    return _visual_for(reduced, full, visual, tool)


def _erd_visual(name: str, reduced: pin.Model, tool: str) -> Any:
    import example_robot_data

    try:
        with contextlib.redirect_stdout(io.StringIO()):
            wrapper = example_robot_data.load(name)
    except Exception:  # pragma: no cover - missing mesh files
        return None
    return _visual_for(reduced, wrapper.model, wrapper.visual_model, tool)


def resolve_robot(spec: str) -> ViewerRobot:
    """Resolve a robot name: a catalog name, a URDF file or an example-robot-data name.

    The kinematics, tool frame and design pose come from
    :func:`fault_tolerant_design.engine.model.load_robot`; the visual geometry from the same URDF,
    reduced to the same joints. Example-robot-data arms use their reference posture as design
    pose. A URDF's sidecar ``NAME.json`` may give ``"tool_frame"``, ``"design_q_rad"`` and
    ``"task"``.

    Args:
        spec: The name or path.

    Returns:
        The robot.

    Raises:
        UnknownNameError: If ``spec`` is none of these.
        InputFileError: If a URDF path does not exist, cannot be parsed, or its sidecar is
            unreadable.
        ModelError: If the arm is not a serial revolute chain or the tool frame is missing.
    """
    from fault_tolerant_design.engine.model import load_robot, read_sidecar

    path: Path | None = None
    if spec in catalog.catalog_names():
        path = Path(catalog.catalog_path(spec))
    elif spec.lower().endswith(".urdf") or Path(spec).is_file():
        path = Path(spec)
        if not path.is_file():
            raise InputFileError(f"URDF file {spec!r} does not exist", spec)
    # one reader and one rule for sidecars (engine.model.read_sidecar), as in `ftd analyze`
    rm = load_robot(spec)  # catalog, URDF (+ sidecar) or example-robot-data
    if path is not None and spec not in catalog.catalog_names():
        rm = replace(rm, name=path.stem)
    if path is not None:
        visual = _urdf_visual(path, rm.model, rm.tool_frame, [str(path.parent)])
    else:
        visual = _erd_visual(spec, rm.model, rm.tool_frame)
    design_q = rm.design_q if rm.design_q is not None else rm.reference_q
    task = read_sidecar(path).task if path is not None else None
    return ViewerRobot(rm.name, rm.model, visual, rm.tool_frame, design_q, task)


def _as_robot(robot: Any) -> ViewerRobot:
    if isinstance(robot, ViewerRobot):
        return robot
    if isinstance(robot, (str, os.PathLike)):
        return resolve_robot(os.fspath(robot))
    model = getattr(robot, "model", None)
    tool = getattr(robot, "tool_frame", None)
    if model is not None and isinstance(tool, str):  # a model.RobotModel
        design = getattr(robot, "design_q", None)
        if design is None:
            design = getattr(robot, "reference_q", None)
        return ViewerRobot(
            str(getattr(robot, "name", "robot")),
            model,
            getattr(robot, "visual_model", None),
            tool,
            design,
        )
    raise InvalidArgumentError(
        f"cannot show {robot!r}: give a ViewerRobot, a RobotModel or a robot name", robot
    )


# --------------------------------------------------------------------------------------------
# Poses, critical joints, layout
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ArmPose:
    """One arm at one configuration, with what the scene draws of it.

    Attributes:
        robot: The robot.
        q: Configuration, shape ``(nq,)`` [rad].
        joint_origins: World positions of the 1-DoF joints (base at the world origin), ``(n, 3)``
            [m].
        joint_axes: Unit joint axes in the world frame, ``(n, 3)``.
        tool_transform: Tool frame to base (world) homogeneous transform, ``(4, 4)`` [m].
        reach: Sum of the distances base -> joint 1 -> ... -> joint n -> tool point [m] (a bound
            on the distance of any point of the chain from the base, at any configuration).
        radius: Largest distance of a joint origin or the tool point from the base at ``q`` [m].
        task: The task of ``K`` (``"full"``: 6 rows, ``"position"``: 3, ``"planar"``: 2).
        K: Fault tolerance for one locked joint at ``q`` (eq 5), ``None`` when the arm is not
            redundant for the task.
        critical: The failure sets attaining ``K`` (1-based joint numbers).
        highlight: The highlighted joints (1-based).
    """

    robot: ViewerRobot
    q: NDArray[np.float64]
    joint_origins: NDArray[np.float64]
    joint_axes: NDArray[np.float64]
    tool_transform: NDArray[np.float64]
    reach: float
    radius: float
    task: str
    K: float | None
    critical: tuple[tuple[int, ...], ...]
    highlight: tuple[int, ...] = field(default=())

    @property
    def n(self) -> int:
        """Number of 1-DoF joints."""
        return int(self.joint_origins.shape[0])


def joint_configuration(robot: ViewerRobot, q: str | ArrayLike = "design") -> NDArray[np.float64]:
    """A configuration of ``robot``: ``"design"``, ``"zero"`` or joint values.

    Args:
        robot: The robot.
        q: ``"design"`` (the design pose; the neutral one when the robot has none), ``"zero"``
            (the neutral configuration, all joint angles 0), or ``nv`` joint values [rad] (for
            continuous joints the angle, converted to Pinocchio's ``(cos, sin)``).

    Returns:
        Configuration, shape ``(nq,)``.

    Raises:
        InvalidArgumentError: If ``q`` is another string, has the wrong length or non-finite values.
    """
    import pinocchio as pin

    model = robot.model
    if isinstance(q, str):
        if q == "design":
            if robot.design_q is None:
                return np.asarray(pin.neutral(model), dtype=float)
            arr = np.asarray(robot.design_q, dtype=float).reshape(-1)
            if arr.shape[0] == model.nq:
                return arr.copy()
            q = arr
        elif q == "zero":
            return np.asarray(pin.neutral(model), dtype=float)
        else:
            raise InvalidArgumentError(
                f"configuration {q!r} is not one of design, zero or a list of joint angles", q
            )
    try:
        v = np.asarray(q, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"configuration {q!r} is not a list of numbers", q) from None
    if v.shape[0] != model.nv or not np.all(np.isfinite(v)):
        raise InvalidArgumentError(
            f"configuration of {robot.name!r} needs {model.nv} finite joint values [rad]; "
            f"got {v.shape[0]}: {v.tolist()}",
            q,
        )
    return np.asarray(pin.integrate(model, pin.neutral(model), v), dtype=float)


def parse_highlight(text: str | None) -> str | tuple[int, ...] | None:
    """Parse a highlight option: ``None``/``""``, ``"critical"`` or ``"1,3"`` (1-based joints).

    Args:
        text: The option text.

    Returns:
        ``None``, ``"critical"`` or a tuple of 1-based joint numbers.

    Raises:
        InvalidArgumentError: If ``text`` is neither ``critical`` nor a list of positive integers.
    """
    if text is None or text.strip() == "":
        return None
    if text.strip() == "critical":
        return "critical"
    try:
        joints = tuple(int(t) for t in text.split(","))
    except ValueError:
        raise InvalidArgumentError(
            f"highlight {text!r} is neither 'critical' nor a comma-separated list of joint "
            "numbers (1-based)",
            text,
        ) from None
    if any(j < 1 for j in joints):
        raise InvalidArgumentError(f"highlight {text!r}: joint numbers start at 1", text)
    return joints


def _one_dof_joints(model: pin.Model) -> list[int]:
    return [j for j in range(1, model.njoints) if model.joints[j].nv == 1]


def _plane_rows(axis: NDArray[np.float64]) -> NDArray[np.float64]:
    """Two orthonormal rows spanning the plane orthogonal to ``axis`` (x, y when axis is z)."""
    a = axis / np.linalg.norm(axis)
    if abs(abs(a[2]) - 1.0) < 1e-9:
        return np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    e1 = np.cross([0.0, 0.0, 1.0], a)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(a, e1)])


def pose_arm(
    robot: Any,
    q: str | ArrayLike = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task = "auto",
) -> ArmPose:
    """Place an arm at ``q`` and find its critical joints.

    The task Jacobian (base-aligned, at the tool point) has rows: ``"full"`` all six,
    ``"position"`` the linear three, ``"planar"`` the two in-plane linear ones (the plane
    orthogonal to the common joint axis). ``"auto"`` picks planar when every joint axis is
    parallel, else full when ``n > 6``, else position when ``n > 3``. ``K`` and the critical sets
    come from :func:`fault_tolerant_design.core.measures.measure` with one locked joint.

    Args:
        robot: A :class:`ViewerRobot`, a ``RobotModel`` or a robot name (see
            :func:`resolve_robot`).
        q: See :func:`joint_configuration`.
        highlight: ``None``, ``"critical"`` (the joints of the critical failure sets) or 1-based
            joint numbers.
        task: The task of ``K``.

    Returns:
        The pose.

    Raises:
        InvalidArgumentError: On a bad ``q``, ``task`` or highlight joint number out of range.
        ModelError: If ``highlight="critical"`` and the arm is not redundant for the task, or the
            tool frame is missing.
    """
    import pinocchio as pin

    from fault_tolerant_design.core.measures import measure

    rob = _as_robot(robot)
    if task not in _TASKS:
        raise InvalidArgumentError(f"task {task!r} is not one of {', '.join(_TASKS)}", task)
    model = rob.model
    qq = joint_configuration(rob, q)
    if not model.existFrame(rob.tool_frame):
        raise ModelError(
            f"tool frame {rob.tool_frame!r} is not a frame of {rob.name!r}", rob.tool_frame
        )
    fid = model.getFrameId(rob.tool_frame)
    data = model.createData()
    pin.computeJointJacobians(model, data, qq)
    pin.updateFramePlacements(model, data)
    joints = _one_dof_joints(model)
    origins = np.array([data.oMi[j].translation for j in joints], dtype=float).reshape(-1, 3)
    axes = np.zeros((len(joints), 3))
    for i, j in enumerate(joints):
        col = pin.getJointJacobian(model, data, j, pin.ReferenceFrame.WORLD)[
            :, model.joints[j].idx_v
        ]
        w = col[3:]
        a = w if np.linalg.norm(w) > 0.5 else col[:3]  # revolute: omega; prismatic: v
        axes[i] = a / max(np.linalg.norm(a), 1e-300)
    T_tool = np.asarray(data.oMf[fid].homogeneous, dtype=float)
    chain = np.vstack([np.zeros((1, 3)), origins, T_tool[None, :3, 3]])
    reach = float(np.sum(np.linalg.norm(np.diff(chain, axis=0), axis=1)))
    radius = float(np.max(np.linalg.norm(chain, axis=1)))

    J6 = np.asarray(pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED))
    n = model.nv
    chosen: str = task
    if task == "auto" and rob.task is not None:
        chosen = rob.task
    elif task == "auto":
        parallel = (
            len(joints) == n
            and n > 0
            and bool(np.all(np.linalg.norm(np.cross(axes, axes[0]), axis=1) < 1e-9))
        )
        chosen = "planar" if parallel else ("full" if n > 6 else "position")
    if chosen == "full":
        Jt = J6
    elif chosen == "position":
        Jt = J6[:3]
    else:
        Jt = _plane_rows(axes[0] if len(axes) else np.array([0.0, 0.0, 1.0])) @ J6[:3]
    K: float | None = None
    critical: tuple[tuple[int, ...], ...] = ()
    if len(joints) == n and n > Jt.shape[0]:
        rep = measure(Jt, 1)
        K, critical = rep.K, rep.critical
    if isinstance(highlight, str):
        if highlight != "critical":
            raise InvalidArgumentError(
                f"highlight {highlight!r} is neither 'critical' nor joint numbers", highlight
            )
        if K is None:
            raise ModelError(
                f"--highlight critical needs a redundant arm: {rob.name!r} has {n} joints for a "
                f"{Jt.shape[0]}-row {chosen} task",
                rob.name,
            )
        hl = tuple(sorted({j for fs in critical for j in fs}))
    elif highlight is None:
        hl = ()
    else:
        hl = tuple(sorted({int(j) for j in highlight}))
        bad = [j for j in hl if not 1 <= j <= len(joints)]
        if bad:
            raise InvalidArgumentError(
                f"highlight joint(s) {bad} out of range: {rob.name!r} has joints 1..{len(joints)}",
                bad,
            )
    return ArmPose(rob, qq, origins, axes, T_tool, reach, radius, chosen, K, critical, hl)


def grid_offsets(radii: ArrayLike, *, margin: float = 1.25) -> NDArray[np.float64]:
    """Base positions of arms laid out side by side on a grid in the world ``x``/``y`` plane.

    Up to four arms stand in one row; more fill a ``ceil(sqrt(N))``-column grid, row by row
    (first row at the top, ``+y``). Cells are ``2 * margin * max(radii)`` wide, so arms whose
    points lie within ``radii`` of their base (:attr:`ArmPose.radius`) never overlap.

    Args:
        radii: Radius of each arm about its base, shape ``(N,)`` [m].
        margin: Spacing factor, > 1.

    Returns:
        Offsets, shape ``(N, 3)`` [m], centred on the origin.

    Raises:
        InvalidArgumentError: If ``radii`` is empty or not finite, or ``margin <= 1``.
    """
    r = np.asarray(radii, dtype=float).reshape(-1)
    if r.size == 0 or not np.all(np.isfinite(r)) or not margin > 1:
        raise InvalidArgumentError(f"need finite radii and margin > 1; got {r}, {margin}", r)
    N = r.size
    cols = N if N <= 4 else math.ceil(math.sqrt(N))
    rows = math.ceil(N / cols)
    cell = 2.0 * margin * max(float(r.max()), 0.05)
    idx = np.arange(N)
    x = (idx % cols - (cols - 1) / 2.0) * cell
    y = ((rows - 1) / 2.0 - idx // cols) * cell
    return np.stack([x, y, np.zeros(N)], axis=1)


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


def _segment(vis: meshcat.Visualizer, p0: Any, p1: Any, radius: float, color: int) -> None:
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


def _draw_arm(vis: meshcat.Visualizer, pose: ArmPose, offset: NDArray[np.float64]) -> None:
    """Draw one arm below ``vis``; marker sizes are fractions of the longest link ``L`` (the
    catalog's URDF joint cylinders have radius 0.06 L: a highlighted joint, 0.1 L thick with a
    0.16 L ball, covers them)."""
    import meshcat.geometry as mg
    from pinocchio.visualize import MeshcatVisualizer

    vis.set_transform(_translation(offset))
    rob = pose.robot
    L = _link_scale(pose)
    if rob.visual_model is not None and len(rob.visual_model.geometryObjects) > 0:
        with warnings_ignored():
            pv = MeshcatVisualizer(rob.model, None, rob.visual_model)
            pv.initViewer(viewer=vis)
            pv.loadViewerModel(rootNodeName="model")
            pv.display(pose.q)
    else:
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


def _translation(p: ArrayLike) -> NDArray[np.float64]:
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T


@contextlib.contextmanager
def warnings_ignored() -> Any:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def _set_camera(
    vis: meshcat.Visualizer, poses: Sequence[ArmPose], offsets: NDArray[np.float64]
) -> None:
    pts = np.vstack(
        [
            off + np.vstack([np.zeros((1, 3)), p.joint_origins, p.tool_transform[None, :3, 3]])
            for p, off in zip(poses, offsets, strict=True)
        ]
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
    robots: Any,
    q: str | ArrayLike | Sequence[Any] = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task = "auto",
    live: bool = True,
    port: int = DEFAULT_PORT,
) -> ArmViewer:
    """Show one or several arms at a configuration in MeshCat.

    Args:
        robots: One robot or a sequence: :class:`ViewerRobot`, ``RobotModel`` or robot names.
        q: ``"design"``, ``"zero"``, joint values for every arm, or a list with one such entry per
            arm (see :func:`joint_configuration`).
        highlight: ``None``, ``"critical"`` or 1-based joint numbers (for every arm).
        task: The task of ``K`` for ``"critical"`` (see :func:`pose_arm`).
        live: Start a MeshCat server (else record offline: use ``static_html()``).
        port: First web port to try (the next free one is taken when it is busy).

    Returns:
        The viewer; ``close()`` it (or use ``with``) to stop a live server.

    Raises:
        InvalidArgumentError: On bad ``q``, ``highlight``, ``task`` or ``port``.
        UnknownNameError: On an unknown robot name.
        ModelError: See :func:`pose_arm`.
        ViewerError: If the MeshCat server cannot be started or does not answer.
    """
    meshcat = import_meshcat()

    items = list(robots) if isinstance(robots, (list, tuple)) else [robots]
    if not items:
        raise InvalidArgumentError("no robot to show", robots)
    if (
        isinstance(q, (list, tuple))
        and len(q) == len(items)
        and len(items) > 1
        and all(isinstance(v, (str, list, tuple, np.ndarray)) for v in q)
    ):
        qs: list[Any] = list(q)
    else:
        qs = [q] * len(items)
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
            _draw_arm(vis[f"arms/{_node_name(i, pose.robot.name)}"], pose, off)
        _set_camera(vis, poses, offsets)
    except BaseException as exc:
        viewer.close()  # never leave a server behind
        import zmq

        if isinstance(exc, zmq.ZMQError):  # e.g. zmq.Again: a request timed out
            raise ViewerError(f"the MeshCat server does not answer: {exc!r}", port) from None
        raise
    return viewer


def write_arms_html(
    robots: Any,
    path: str | os.PathLike[str],
    q: str | ArrayLike | Sequence[Any] = "design",
    *,
    highlight: str | Sequence[int] | None = None,
    task: Task = "auto",
) -> ArmViewer:
    """Write the scene of :func:`show_arms` as one self-contained HTML file, atomically, no server.

    Args:
        robots: See :func:`show_arms`.
        path: Destination file.
        q: See :func:`show_arms`.
        highlight: See :func:`show_arms`.
        task: See :func:`show_arms`.

    Returns:
        The (offline) viewer whose page was written.

    Raises:
        InputFileError: If ``path`` cannot be written (nothing is written then).
        InvalidArgumentError: See :func:`show_arms`.
        UnknownNameError: See :func:`show_arms`.
        ModelError: See :func:`show_arms`.
    """
    dest = check_output_file(path, "HTML file")
    viewer = show_arms(robots, q, highlight=highlight, task=task, live=False)
    viewer.save_html(dest)
    return viewer
