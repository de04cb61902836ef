"""Robot models on Pinocchio: one serial arm, its tool frame, limits and design angles.

A :class:`RobotModel` wraps a ``pinocchio.Model`` reduced to the serial chain of 1-DoF revolute
and prismatic joints that
moves a chosen tool frame (finger and gripper joints, and any joint that does not move the tool,
are locked with ``pin.buildReducedModel``). It is built from a URDF file or string, a DH table, a
catalog name (``urdf/``), an example-robot-data name, or an existing ``pin.Model`` plus a frame.

Joint coordinates. Every arm here is a chain of 1-DoF joints, so the toolkit works with
one joint *angle* per joint: arrays of shape ``(..., nv)`` in [rad]; a prismatic joint's value
is its displacement [m] (:attr:`RobotModel.prismatic` says which joints slide). Pinocchio's configuration
vector ``q`` (shape ``(nq,)``) differs from the angles only for unbounded ("continuous") joints,
which Pinocchio stores as ``(cos, sin)``; :meth:`RobotModel.angles_to_q` and
:meth:`RobotModel.q_to_angles` convert (``pin.integrate`` / ``pin.difference`` from
``pin.neutral``). Angle 0 of a joint is its Pinocchio neutral position.

The per-configuration functions here call Pinocchio directly and are the reference every batched
kernel of :mod:`fault_tolerant_design.engine.kinematics` is checked against.

Pinocchio 4.1 traps handled here (see ``docs/engine.md``): ``getFrameKinematicHessian`` returns a
``(6, nv, nv)`` array whose memory must be read in Fortran order to give ``H[r, c, i] =
dJ[r, c]/dq_i``; ``computeFrameJacobian(..., LOCAL)`` does not refresh ``data.oMf``, so Jacobians
are taken with ``computeJointJacobians`` + ``updateFramePlacements`` + ``getFrameJacobian``.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design import catalog
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.urdf_input import (
    build_model,
    check_urdf,
    mimic_joints,
    read_urdf_text,
)
from fault_tolerant_design.errors import (
    InputFileError,
    InvalidArgumentError,
    ModelError,
    UnknownNameError,
    URDFError,
)
from fault_tolerant_design.seeds import make_rng
from fault_tolerant_design.validation import MAX_JOINT_ANGLE, check_work, finite_array, integer

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = [
    "EXAMPLE_ROBOTS",
    "SIDECAR_TASKS",
    "Configuration",
    "ReferenceFrame",
    "RobotModel",
    "Sidecar",
    "load_robot",
    "read_sidecar",
]

ReferenceFrame = Literal["local_world_aligned", "world", "local"]

#: example-robot-data arms this toolkit knows a default tool frame for (others work too).
EXAMPLE_ROBOTS: dict[str, str] = {
    "kinova": "j2s6s200_end_effector",
    "panda": "panda_hand_tcp",
    "talos_arm": "wrist_left_ft_tool_link",
    "ur10": "tool0",
    "ur3": "tool0",
    "ur5": "tool0",
    "xarm7": "link_eef",
    "z1": "gripperStator",
}

_REVOLUTE = {
    "JointModelRX",
    "JointModelRY",
    "JointModelRZ",
    "JointModelRevoluteUnaligned",
    "JointModelRUBX",
    "JointModelRUBY",
    "JointModelRUBZ",
    "JointModelRevoluteUnboundedUnaligned",
}
_PRISMATIC = {
    "JointModelPX",
    "JointModelPY",
    "JointModelPZ",
    "JointModelPrismaticUnaligned",
}
#: Peak memory of an analysis per sampled joint angle, in units of the angle's 8 bytes (the
#: angles, their Jacobians and the post-failure singular values of a sample).
_BYTES_PER_ANGLE_FACTOR = 16
_HAND_WORDS = ("finger", "gripper", "hand_joint", "thumb", "knuckle")
_TOOL_WORDS = ("tcp", "tool0", "eef", "end_effector", "tool", "ee_link", "hand")


def _pin() -> Any:  # the pinocchio module, imported on first use
    import pinocchio

    return pinocchio


def _reference_frame(name: str) -> pin.ReferenceFrame:
    pin = _pin()
    table = {
        "local_world_aligned": pin.LOCAL_WORLD_ALIGNED,
        "world": pin.WORLD,
        "local": pin.LOCAL,
    }
    if name not in table:
        raise InvalidArgumentError(
            f"unknown reference frame {name!r}; valid: {', '.join(sorted(table))}", name
        )
    return table[name]


@dataclass(frozen=True)
class Configuration:
    """One configuration of a robot with its Pinocchio data already updated (FK + frames).

    Attributes:
        model: The Pinocchio model.
        data: Pinocchio data after ``computeJointJacobians`` + ``updateFramePlacements``.
        q: Pinocchio configuration, shape ``(nq,)`` (read-only).
        angles: Joint angles, shape ``(nv,)`` [rad] (read-only).
    """

    model: pin.Model
    data: pin.Data
    q: NDArray[np.float64]
    angles: NDArray[np.float64]

    def joint_frames(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World positions ``(n, 3)`` [m] and unit world axes ``(n, 3)`` of the ``n`` joints
        (a prismatic joint's axis is its sliding direction)."""
        pin = _pin()
        model, data = self.model, self.data
        joints = range(1, model.njoints)
        origins = np.array([data.oMi[j].translation for j in joints], dtype=float)
        rows = [
            slice(0, 3) if model.joints[j].shortname() in _PRISMATIC else slice(3, 6)
            for j in joints
        ]
        axes = np.array(
            [
                np.reshape(pin.getJointJacobian(model, data, j, pin.ReferenceFrame.WORLD), (6, -1))[
                    r, model.joints[j].idx_v
                ]
                for j, r in zip(joints, rows, strict=True)
            ],
            dtype=float,
        )
        axes /= np.maximum(np.linalg.norm(axes, axis=1, keepdims=True), 1e-300)
        return origins.reshape(-1, 3), axes.reshape(-1, 3)

    def frame_placement(self, frame: str) -> pin.SE3:
        """``pin.SE3`` placement of ``frame`` in the base (world) frame (transform frame -> base)."""
        return self.data.oMf[_frame_id(self.model, frame)].copy()

    def frame_jacobian(self, frame: str, reference_frame: ReferenceFrame) -> NDArray[np.float64]:
        """Geometric Jacobian ``(6, nv)`` (linear rows first) of ``frame`` in ``reference_frame``."""
        pin = _pin()
        return np.array(
            pin.getFrameJacobian(
                self.model,
                self.data,
                _frame_id(self.model, frame),
                _reference_frame(reference_frame),
            )
        )


def _frame_id(model: pin.Model, frame: str) -> int:
    if not model.existFrame(frame):
        names = [f.name for f in model.frames]
        raise UnknownNameError(
            f"no frame {frame!r} in model {model.name!r}; frames: {', '.join(names)}", frame
        )
    return int(model.getFrameId(frame))


def _locked_joints(model: pin.Model, tool_frame: str) -> list[int]:
    """The joints of ``model`` that do not support ``tool_frame`` (locked by the reduction)."""
    parent = int(model.frames[_frame_id(model, tool_frame)].parentJoint)
    support = {int(j) for j in model.supports[parent]}
    return [j for j in range(1, model.njoints) if j not in support]


def _revolute_chain(model: pin.Model, tool_frame: str) -> pin.Model:
    """Reduce ``model`` to the revolute / prismatic joints supporting ``tool_frame``; validate."""
    pin = _pin()
    lock = _locked_joints(model, tool_frame)
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    for j in range(1, model.njoints):
        jm = model.joints[j]
        kind = jm.shortname()
        if kind not in _REVOLUTE | _PRISMATIC or jm.nv != 1:
            raise ModelError(
                f"joint {model.names[j]!r} of type {kind} is not a 1-DoF revolute or prismatic "
                "joint; only serial arms of revolute and prismatic joints are supported",
                model.names[j],
            )
        if int(model.parents[j]) != j - 1:
            raise ModelError(f"joints of {model.name!r} do not form a serial chain", model.name)
    if model.njoints < 2:
        raise ModelError(f"frame {tool_frame!r} is not moved by any joint", tool_frame)
    return model


def _default_tool_frame(model: pin.Model) -> str:
    """Deepest non-hand joint's frame whose name says tool/tcp/eef..., else its last body frame."""
    pin = _pin()
    arm = [
        j
        for j in range(1, model.njoints)
        if not any(w in model.names[j].lower() for w in _HAND_WORDS)
    ]
    if not arm:
        raise ModelError(f"model {model.name!r} has no arm joints", model.name)
    last = max(arm, key=lambda j: len(model.supports[j]))
    frames = [
        f for f in model.frames if int(f.parentJoint) == last and f.type == pin.FrameType.BODY
    ]
    if not frames:  # pragma: no cover - every joint has a child body frame in URDF models
        return str(model.names[last])
    for word in _TOOL_WORDS:
        for f in reversed(frames):
            name = f.name.lower()
            if word in name and not any(w in name for w in ("finger", "thumb")):
                return str(f.name)
    return str(frames[-1].name)


def _angle_limits(model: pin.Model) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Angle limits ``(nv,)`` [rad]; unbounded or unset joints get ``[-pi, pi]``."""
    lo = np.full(model.nv, -math.pi)
    hi = np.full(model.nv, math.pi)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        if jm.nq != 1:
            continue
        a = float(model.lowerPositionLimit[jm.idx_q])
        b = float(model.upperPositionLimit[jm.idx_q])
        if math.isfinite(a) and math.isfinite(b) and b <= a:
            raise ModelError(
                f"joint {model.names[j]!r} has limits lower {a:g} >= upper {b:g}; give "
                "lower < upper",
                model.names[j],
            )
        if math.isfinite(a) and math.isfinite(b) and b - a < 1e3:
            lo[jm.idx_v], hi[jm.idx_v] = a, b
    return lo, hi


@dataclass(frozen=True, eq=False)
class RobotModel:
    """A serial arm of revolute (and prismatic) joints on Pinocchio with a tool frame.

    Attributes:
        model: The reduced ``pin.Model`` (only the joints that move the tool).
        tool_frame: Name of the tool frame (the task point and orientation).
        name: Human-readable name (catalog / example-robot-data name or the URDF robot name).
        design_q: Design joint angles ``(nv,)`` [rad], or ``None`` when the source has none.
        lower: Lower joint-angle limits ``(nv,)`` [rad] (``-pi`` where the source has none).
        upper: Upper joint-angle limits ``(nv,)`` [rad] (``pi`` where the source has none).
        source: Where the model came from (``"urdf"``, ``"dh"``, ``"catalog"``,
            ``"example-robot-data"``, ``"pinocchio"``).
        reference_q: A named reference posture ``(nv,)`` [rad] from the source (e.g. an SRDF
            posture), or ``None``.
        task: The task space the arm was designed for (``"full"``, ``"position"`` or
            ``"planar"``, the :data:`~fault_tolerant_design.engine.kinematics.Task` of its
            Jacobian rows; sidecar ``task``, else ``"full"``).
        urdf: The URDF file the model was built from, or ``None`` (then no visual geometry).
        package_dirs: Where the URDF's ``package://`` mesh paths are looked up.
    """

    model: pin.Model
    tool_frame: str
    name: str
    design_q: NDArray[np.float64] | None = None
    lower: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    upper: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    source: str = "pinocchio"
    reference_q: NDArray[np.float64] | None = None
    task: str = "full"
    urdf: Path | None = None
    package_dirs: tuple[str, ...] = ()

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_pinocchio(
        cls,
        model: pin.Model,
        frame: str | None = None,
        *,
        name: str | None = None,
        design_q: ArrayLike | None = None,
        source: str = "pinocchio",
        limits: tuple[ArrayLike, ArrayLike] | None = None,
        reference_q: ArrayLike | None = None,
    ) -> RobotModel:
        """Wrap an existing ``pin.Model`` and a tool frame (the Pinocchio user's entry point).

        Args:
            model: A ``pinocchio.Model`` of a (possibly branching) arm.
            frame: Tool frame name; default: a tool/tcp/eef frame of the deepest non-hand joint.
            name: Display name (default: ``model.name``).
            design_q: Design joint angles of the *reduced* chain ``(nv,)`` [rad].
            source: Label stored in :attr:`source`.
            limits: ``(lower, upper)`` angle limits of the reduced chain [rad] (default: the
                model's position limits, ``[-pi, pi]`` for unbounded joints).
            reference_q: A reference posture of the reduced chain ``(nv,)`` [rad].

        Returns:
            The robot model.

        Raises:
            ModelError: If the chain to the frame is not serial revolute or ``model`` is not a
                ``pin.Model``.
            UnknownNameError: If ``frame`` is not a frame of ``model``.
            InvalidArgumentError: If ``design_q`` / ``limits`` have the wrong shape.
        """
        pin = _pin()
        if not isinstance(model, pin.Model):
            raise ModelError(f"expected a pinocchio.Model; got {type(model).__name__}", model)
        tool = frame if frame is not None else _default_tool_frame(model)
        reduced = _revolute_chain(model, tool)
        nv = reduced.nv
        lo, hi = _angle_limits(reduced)
        if limits is not None:
            lo = _vector(limits[0], nv, "lower limits")
            hi = _vector(limits[1], nv, "upper limits")
        dq = None if design_q is None else _vector(design_q, nv, "design_q")
        rq = None if reference_q is None else _vector(reference_q, nv, "reference_q")
        return cls(
            model=reduced,
            tool_frame=tool,
            name=name or str(model.name) or "robot",
            design_q=dq,
            lower=lo,
            upper=hi,
            source=source,
            reference_q=rq,
        )

    @classmethod
    def from_urdf(
        cls,
        path_or_string: str | os.PathLike[str],
        tool_frame: str | None = None,
        *,
        name: str | None = None,
        design_q: ArrayLike | None = None,
    ) -> RobotModel:
        """Build from a URDF file path or a URDF XML string.

        Args:
            path_or_string: Path to a ``.urdf`` file, or the XML text itself.
            tool_frame: Tool frame (a link or fixed-joint name); default as in
                :meth:`from_pinocchio`.
            name: Display name (default: the URDF robot name).
            design_q: Design angles of the reduced chain ``(nv,)`` [rad].

        Returns:
            The robot model.

        Raises:
            InputFileError: If the file does not exist or cannot be read.
            URDFError: If the URDF fails the checks of
                :func:`fault_tolerant_design.design.urdf_input.check_urdf` (not UTF-8, not
                well-formed, entities, no movable joint, zero axis, huge origins, mimic joints,
                lower >= upper limits, ...) or Pinocchio rejects it.
            ModelError: If the arm is not a serial revolute chain.
            UnknownNameError: If ``tool_frame`` is not a frame of the URDF.
        """
        text, where = read_urdf_text(path_or_string)
        root = check_urdf(text, where)
        model = build_model(text, where)
        robot = cls.from_pinocchio(model, tool_frame, name=name, design_q=design_q, source="urdf")
        mimic = [j for j in robot.joint_names if j in mimic_joints(root)]
        if mimic:
            raise URDFError(
                f"URDF {where}: joint {mimic[0]!r} moves the tool frame {robot.tool_frame!r} but "
                f"is a mimic joint (of {mimic_joints(root)[mimic[0]]!r}); only independent joints "
                "are supported",
                mimic[0],
            )
        if where == "<string>":
            return robot
        path = Path(where)
        return replace(robot, urdf=path.resolve(), package_dirs=(str(path.resolve().parent),))

    @classmethod
    def from_dh(
        cls,
        dh: DHTable,
        *,
        name: str = "dh_arm",
        design_q: ArrayLike | None = None,
    ) -> RobotModel:
        """Build from a standard DH table (``T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``; a
        prismatic joint of ``dh.joint_types`` slides: ``Rz(theta_i) Tz(q_i) Tx(a_i) Rx(alpha_i)``).

        The joint angle of joint ``i`` is the DH joint angle ``q_i`` of
        :mod:`fault_tolerant_design.design.dh` (one meaning: also the URDF joint value); the
        design configuration is ``dh.design_q`` (``dh.theta``, with ``d_i`` for a prismatic
        joint; stored as :attr:`design_q`), as in the catalog URDFs; a prismatic joint's limits
        are ``+-design.urdf.default_prismatic_stroke(dh)`` [m]. The tool frame ``"tool"`` is DH frame ``n`` (after ``d_n``, ``a_n``, ``alpha_n``).

        Args:
            dh: A ``DHTable`` (or any object with ``alpha``, ``a``, ``d``, ``theta`` arrays of
                shape ``(n,)`` in [rad] and [m]).
            name: Display name.
            design_q: Override the design angles ``(n,)`` [rad] (default ``dh.theta``).

        Returns:
            The robot model.

        Raises:
            ModelError: If the table's arrays are missing, of unequal length or not finite.
        """
        pin = _pin()
        try:
            alpha, a, d, theta = (
                np.asarray(getattr(dh, k), dtype=np.float64).reshape(-1)
                for k in ("alpha", "a", "d", "theta")
            )
        except (AttributeError, TypeError, ValueError) as exc:
            raise ModelError(f"not a DH table: {exc}", dh) from None
        n = alpha.size
        if not (n == a.size == d.size == theta.size) or n == 0:
            raise ModelError("DH arrays alpha, a, d, theta must have the same length >= 1", dh)
        if not all(np.all(np.isfinite(x)) for x in (alpha, a, d, theta)):
            raise ModelError("DH table has non-finite entries", dh)
        prism = np.array([t == "prismatic" for t in getattr(dh, "joint_types", ())] or [False] * n)
        if prism.shape != (n,):
            raise ModelError(f"DH joint_types must have {n} entries", dh)
        model = pin.Model()
        model.name = name
        parent = 0
        placement = pin.SE3.Identity()
        for i in range(n):
            joint = pin.JointModelPZ() if prism[i] else pin.JointModelRZ()
            jid = model.addJoint(parent, joint, placement, f"joint{i + 1}")
            model.appendBodyToJoint(jid, pin.Inertia.Zero(), pin.SE3.Identity())
            model.addJointFrame(jid)
            model.addFrame(pin.Frame(f"link{i + 1}", jid, pin.SE3.Identity(), pin.FrameType.BODY))
            if prism[i]:  # Tz(q) then Rz(theta) Tx(a) Rx(alpha)
                placement = _dh_link(alpha[i], a[i], 0.0, theta[i])
            else:
                placement = _dh_link(alpha[i], a[i], d[i])
            parent = jid
        model.addFrame(pin.Frame("tool", parent, placement, pin.FrameType.OP_FRAME))
        design = np.where(prism, d, theta)
        dq = design if design_q is None else _vector(design_q, n, "design_q")
        limits = None
        if prism.any():
            from fault_tolerant_design.design.urdf import default_prismatic_stroke

            stroke = default_prismatic_stroke(DHTable(alpha, a, d, theta, tuple(dh.joint_types)))
            hi = np.where(prism, stroke, math.pi)
            limits = (-hi, hi)
        return cls.from_pinocchio(model, "tool", name=name, design_q=dq, source="dh", limits=limits)

    @classmethod
    def from_catalog(cls, name: str, tool_frame: str | None = None) -> RobotModel:
        """Load a catalog arm (``urdf/NAME.urdf`` + ``NAME.json`` sidecar with ``design_q_rad``).

        Args:
            name: Catalog name (see ``fault_tolerant_design.design.catalog.catalog_names()``).
            tool_frame: Override the sidecar's ``tool_frame``.

        Returns:
            The robot model, with :attr:`design_q` from the sidecar.

        Raises:
            UnknownNameError: If ``name`` is not in the catalog (or the catalog is unavailable).
            InputFileError: If the URDF or sidecar cannot be read.
        """
        path = _catalog_urdf(name)
        if path is None:
            raise UnknownNameError(
                f"no catalog arm {name!r}; catalog: {', '.join(_catalog_names()) or '(empty)'}",
                name,
            )
        return _from_urdf_file(path, tool_frame, name=name, source="catalog")

    @classmethod
    def from_example_robot_data(cls, name: str, tool_frame: str | None = None) -> RobotModel:
        """Load an example-robot-data arm (kinematics only; no meshes are loaded).

        Args:
            name: Loader name, e.g. ``"panda"``, ``"xarm7"``, ``"kinova"``, ``"ur5"``,
                ``"talos_arm"``.
            tool_frame: Tool frame (default: see :data:`EXAMPLE_ROBOTS`, else a heuristic).

        Returns:
            The robot model; :attr:`reference_q` holds the SRDF reference posture if any.

        Raises:
            UnknownNameError: If example-robot-data has no robot ``name``.
            ModelError: If the robot is not a fixed-base serial revolute arm to the tool frame.
        """
        pin = _pin()
        from example_robot_data.robots_loader import ROBOTS
        from example_robot_data.utils import getModelPath

        if name not in ROBOTS:
            raise UnknownNameError(
                f"no example-robot-data robot {name!r}; known arms: {', '.join(EXAMPLE_ROBOTS)}",
                name,
            )
        loader = ROBOTS[name]
        if getattr(loader, "free_flyer", False) or not getattr(loader, "urdf_filename", ""):
            raise ModelError(f"example-robot-data {name!r} is not a fixed-base URDF arm", name)
        sub = os.path.join(loader.path, loader.urdf_subpath, loader.urdf_filename)
        try:
            root = getModelPath(sub)
        except OSError:
            raise ModelError(f"example-robot-data files for {name!r} are missing", name) from None
        urdf = Path(root, sub).resolve()
        model = pin.buildModelFromUrdf(str(urdf))
        model.name = name
        ref_full = None
        srdf = getattr(loader, "srdf_filename", "")
        posture = getattr(loader, "ref_posture", None)
        if srdf and posture:
            srdf_path = os.path.join(root, loader.path, loader.srdf_subpath, srdf)
            try:
                pin.loadReferenceConfigurations(model, srdf_path, False)
                ref_full = np.array(model.referenceConfigurations[posture])
            except (RuntimeError, KeyError, IndexError):
                ref_full = None
        tool = tool_frame or EXAMPLE_ROBOTS.get(name)
        if tool is not None and not model.existFrame(tool):
            tool = None if tool_frame is None else tool
        robot = cls.from_pinocchio(model, tool, name=name, source="example-robot-data")
        ref = None
        if ref_full is not None:
            ref = _project_reference(model, robot.model, ref_full)
        # example-robot-data resolves package:// paths from two levels above its model path
        packages = (str(Path(root, "..", "..").resolve()),)
        return replace(robot, reference_q=ref, urdf=urdf, package_dirs=packages)

    # ------------------------------------------------------------------ properties
    @property
    def nq(self) -> int:
        """Size of Pinocchio's configuration vector."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Number of joints (= joint angles)."""
        return int(self.model.nv)

    @property
    def dof(self) -> int:
        """Number of joints (alias of :attr:`nv`)."""
        return int(self.model.nv)

    @property
    def prismatic(self) -> NDArray[np.bool_]:
        """Which joints are prismatic (value in [m]), shape ``(nv,)``, base to tool."""
        return np.array(
            [self.model.joints[j].shortname() in _PRISMATIC for j in range(1, self.model.njoints)],
            dtype=bool,
        )

    @property
    def tool_frame_id(self) -> int:
        """Pinocchio frame id of :attr:`tool_frame`."""
        return _frame_id(self.model, self.tool_frame)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base to tool."""
        return tuple(str(self.model.names[j]) for j in range(1, self.model.njoints))

    def visual_model(self) -> pin.GeometryModel | None:
        """The visual geometry of :attr:`urdf`, reduced to :attr:`model`'s joints.

        The full URDF model is reduced exactly as the kinematics were (every joint not
        supporting the tool frame locked at the neutral configuration).

        Returns:
            The geometry, or ``None`` when the robot has no URDF or its meshes cannot be loaded
            (a viewer then draws a skeleton).
        """
        if self.urdf is None:
            return None
        pin = _pin()
        try:
            full = pin.buildModelFromUrdf(str(self.urdf))
            visual = pin.buildGeomFromUrdf(
                full, str(self.urdf), pin.GeometryType.VISUAL, package_dirs=list(self.package_dirs)
            )
        except (RuntimeError, ValueError):
            return None  # mesh files that cannot be found
        if not full.existFrame(self.tool_frame):
            return None
        lock = _locked_joints(full, self.tool_frame)
        if lock:
            full, visual = pin.buildReducedModel(full, visual, lock, pin.neutral(full))
        if list(full.names) != list(self.model.names):  # pragma: no cover - another reduction
            return None
        return visual

    # ------------------------------------------------------------------ conversions
    def angles_to_q(self, angles: ArrayLike) -> NDArray[np.float64]:
        """Pinocchio configurations from joint angles.

        Args:
            angles: Shape ``(..., nv)`` [rad].

        Returns:
            Shape ``(..., nq)``.

        Raises:
            InvalidArgumentError: If the last dimension is not ``nv``.
        """
        A = _angles(angles, self.nv)
        if self.nq == self.nv:
            return A.copy()
        pin = _pin()
        q0 = pin.neutral(self.model)
        flat = A.reshape(-1, self.nv)
        out = np.array([pin.integrate(self.model, q0, a) for a in flat])
        return out.reshape(*A.shape[:-1], self.nq)

    def q_to_angles(self, q: ArrayLike) -> NDArray[np.float64]:
        """Joint angles in ``(-pi, pi]`` for unbounded joints from Pinocchio configurations.

        Args:
            q: Shape ``(..., nq)``.

        Returns:
            Shape ``(..., nv)`` [rad].

        Raises:
            InvalidArgumentError: If the last dimension is not ``nq``.
        """
        Q = _angles(q, self.nq)
        if self.nq == self.nv:
            return Q.copy()
        pin = _pin()
        q0 = pin.neutral(self.model)
        flat = Q.reshape(-1, self.nq)
        out = np.array([pin.difference(self.model, q0, x) for x in flat])
        return out.reshape(*Q.shape[:-1], self.nv)

    def random_angles(self, n: int, seed: int | None = None) -> NDArray[np.float64]:
        """Uniform random joint angles within the limits.

        Args:
            n: Number of configurations.
            seed: Random seed (``None`` -> the default seed).

        Returns:
            Shape ``(n, nv)`` [rad].

        Raises:
            InvalidArgumentError: If ``n`` is not a non-negative integer, the request cannot fit in
                memory (see :func:`fault_tolerant_design.validation.check_work`), or ``seed``
                is invalid.
        """
        n = integer(n, "number of configurations", minimum=0)
        check_work(
            f"{n} random configurations of a {self.nv}-joint arm",
            n,
            n * self.nv * 8 * _BYTES_PER_ANGLE_FACTOR,
        )
        rng = make_rng(seed)
        return self.lower + (self.upper - self.lower) * rng.random((int(n), self.nv))

    # ------------------------------------------------------------------ Pinocchio reference
    def configuration(self, angles: ArrayLike) -> Configuration:
        """Pinocchio data for one configuration (joint Jacobians and frame placements computed).

        Args:
            angles: Shape ``(nv,)`` [rad].

        Returns:
            The configuration.

        Raises:
            InvalidArgumentError: If ``angles`` is not of shape ``(nv,)``.
        """
        pin = _pin()
        a = _angles(angles, self.nv)
        if a.ndim != 1:
            raise InvalidArgumentError(
                f"expected one configuration ({self.nv},); got {a.shape}", a.shape
            )
        q = self.angles_to_q(a)
        data = self.model.createData()
        pin.computeJointJacobians(self.model, data, q)
        pin.updateFramePlacements(self.model, data)
        q.setflags(write=False)
        a = a.copy()
        a.setflags(write=False)
        return Configuration(model=self.model, data=data, q=q, angles=a)

    def transform_tool_to_base(self, angles: ArrayLike) -> NDArray[np.float64]:
        """Homogeneous transform ``(4, 4)`` of the tool frame in the base frame (Pinocchio)."""
        return np.array(self.configuration(angles).frame_placement(self.tool_frame).homogeneous)

    def jacobian(
        self,
        angles: ArrayLike,
        reference_frame: ReferenceFrame = "local_world_aligned",
        frame: str | None = None,
    ) -> NDArray[np.float64]:
        """Geometric Jacobian ``(6, nv)`` (linear rows first) through Pinocchio.

        Args:
            angles: Shape ``(nv,)`` [rad].
            reference_frame: ``"local_world_aligned"`` (at the frame origin, base-aligned axes;
                the default and the toolkit's convention), ``"world"`` or ``"local"``.
            frame: Frame name (default: the tool frame).

        Returns:
            Shape ``(6, nv)``.

        Raises:
            InvalidArgumentError: If ``angles`` or ``reference_frame`` is invalid.
            UnknownNameError: If ``frame`` is unknown.
        """
        cfg = self.configuration(angles)
        return cfg.frame_jacobian(frame or self.tool_frame, reference_frame)

    def jacobian_derivative(
        self,
        angles: ArrayLike,
        reference_frame: ReferenceFrame = "local_world_aligned",
        frame: str | None = None,
    ) -> NDArray[np.float64]:
        """``dJ/dq`` through Pinocchio's kinematic Hessian: ``H[r, c, i] = dJ[r, c] / dq_i``.

        Pinocchio 4.1's ``getFrameKinematicHessian`` returns the tensor with a memory order that
        numpy misreads; its buffer is reinterpreted in Fortran order (verified against finite
        differences in ``tests/test_model.py``).

        Args:
            angles: Shape ``(nv,)`` [rad].
            reference_frame: As in :meth:`jacobian`.
            frame: Frame name (default: the tool frame).

        Returns:
            Shape ``(6, nv, nv)``.

        Raises:
            InvalidArgumentError: If ``angles`` or ``reference_frame`` is invalid.
            UnknownNameError: If ``frame`` is unknown.
        """
        pin = _pin()
        cfg = self.configuration(angles)
        rf = _reference_frame(reference_frame)
        pin.computeJointKinematicHessians(self.model, cfg.data, cfg.q)
        H = pin.getFrameKinematicHessian(
            self.model, cfg.data, _frame_id(self.model, frame or self.tool_frame), rf
        )
        raw = np.ascontiguousarray(np.asarray(H)).ravel(order="C")
        return np.array(raw.reshape((6, self.nv, self.nv), order="F"))

    def __repr__(self) -> str:
        return (
            f"RobotModel(name={self.name!r}, dof={self.nv}, nq={self.nq}, "
            f"tool_frame={self.tool_frame!r}, source={self.source!r})"
        )


def _dh_link(alpha: float, a: float, d: float, theta: float = 0.0) -> pin.SE3:
    """``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as a ``pin.SE3``."""
    pin = _pin()
    ca, sa = math.cos(alpha), math.sin(alpha)
    R = np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    if theta == 0.0:
        return pin.SE3(R, np.array([a, 0.0, d]))
    ct, st = math.cos(theta), math.sin(theta)
    Rz = np.array([[ct, -st, 0.0], [st, ct, 0.0], [0.0, 0.0, 1.0]])
    return pin.SE3(Rz @ R, Rz @ np.array([a, 0.0, d]))


def _vector(x: ArrayLike, n: int, what: str) -> NDArray[np.float64]:
    v = finite_array(x, what).reshape(-1)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise InvalidArgumentError(f"{what} must be {n} finite numbers; got shape {v.shape}", x)
    return v


def _angles(x: ArrayLike, n: int) -> NDArray[np.float64]:
    if isinstance(x, np.ndarray) and x.dtype == np.float64:
        A = x
    else:
        A = finite_array(x, "joint angles")
    if A.ndim == 0 or A.shape[-1] != n:
        raise InvalidArgumentError(
            f"expected joint arrays with last dimension {n}; got shape {A.shape}", A.shape
        )
    if A.size and not np.isfinite(A).all():
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(A))[0])
        raise InvalidArgumentError(
            f"joint angles must be finite; entry {bad} is {A[bad]!r}", A[bad]
        )
    if A.size and float(np.max(np.abs(A))) > MAX_JOINT_ANGLE:
        raise InvalidArgumentError(
            f"joint angles must lie within +-{MAX_JOINT_ANGLE:g} rad; got {float(np.max(np.abs(A))):g}",
            float(np.max(np.abs(A))),
        )
    return A


def _project_reference(
    full: pin.Model, reduced: pin.Model, q_full: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Angles of the reduced chain's joints taken from a configuration of the full model."""
    pin = _pin()
    out = np.zeros(reduced.nv)
    for j in range(1, reduced.njoints):
        jname = reduced.names[j]
        jf = full.getJointId(jname)
        jm = full.joints[jf]
        qj = q_full[jm.idx_q : jm.idx_q + jm.nq]
        if jm.nq == 1:
            out[reduced.joints[j].idx_v] = float(qj[0])
        else:
            out[reduced.joints[j].idx_v] = math.atan2(float(qj[1]), float(qj[0]))
    del pin
    return out


def _catalog_names() -> list[str]:
    return list(catalog.catalog_names())


def _catalog_urdf(name: str) -> Path | None:
    if not isinstance(name, str) or name not in catalog.catalog_names():
        return None
    return Path(catalog.catalog_path(name))


@dataclass(frozen=True)
class Sidecar:
    """The sidecar ``NAME.json`` beside a URDF ``NAME.urdf`` (catalog format), validated.

    Attributes:
        path: The sidecar file, or ``None`` when there is none.
        tool_frame: ``"tool_frame"``: the tool frame name, or ``None``.
        design_q_rad: ``"design_q_rad"``: design joint angles [rad], or ``None``.
        task: ``"task"``: ``"full"``, ``"position"`` or ``"planar"``, or ``None``.
    """

    path: Path | None = None
    tool_frame: str | None = None
    design_q_rad: tuple[float, ...] | None = None
    task: str | None = None


SIDECAR_TASKS = ("full", "position", "planar")


def read_sidecar(urdf_path: str | os.PathLike[str]) -> Sidecar:
    """Read and validate the sidecar ``NAME.json`` beside ``NAME.urdf`` (the only sidecar reader).

    One rule for every command: a sidecar that exists must be a JSON object whose
    ``tool_frame`` (if present and not null) is a non-empty string, ``design_q_rad`` a list of
    finite numbers and ``task`` one of :data:`SIDECAR_TASKS`; anything else is an error, never
    silently ignored. Other keys (``dh``, ``source``, ...) are free.

    Args:
        urdf_path: The URDF file.

    Returns:
        The sidecar (all fields ``None`` when there is no sidecar file).

    Raises:
        InputFileError: If the sidecar cannot be read, is not a JSON object, or has a malformed
            ``tool_frame``, ``design_q_rad`` or ``task``.
    """
    side = Path(urdf_path).with_suffix(".json")
    try:
        if not side.is_file():
            return Sidecar()
        meta = json.loads(side.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError) as exc:
        msg = " ".join(str(exc).split())[:200]
        raise InputFileError(f"cannot read sidecar {str(side)!r}: {msg}", str(side)) from None
    where = f"sidecar {str(side)!r}"
    if not isinstance(meta, dict):
        raise InputFileError(
            f"{where} must hold a JSON object; got a {type(meta).__name__}", str(side)
        )
    frame = meta.get("tool_frame")
    if frame is not None and not (isinstance(frame, str) and frame):
        raise InputFileError(
            f"{where}: tool_frame must be a frame name (string); got {frame!r}", str(side)
        )
    dq = meta.get("design_q_rad")
    design = None
    if dq is not None:
        ok = isinstance(dq, list) and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in dq
        )
        if not ok or not dq:
            raise InputFileError(
                f"{where}: design_q_rad must be a list of finite joint angles [rad]; got "
                f"{str(dq)[:80]}",
                str(side),
            )
        design = tuple(float(x) for x in dq)
    task = meta.get("task")
    if task is not None and task not in SIDECAR_TASKS:
        raise InputFileError(
            f"{where}: task must be one of {', '.join(SIDECAR_TASKS)}; got {task!r}", str(side)
        )
    return Sidecar(path=side, tool_frame=frame, design_q_rad=design, task=task)


def _from_urdf_file(
    path: Path, tool_frame: str | None, *, name: str | None, source: str
) -> RobotModel:
    """A URDF file with its sidecar's tool frame, design angles and task (when present; the
    design angles must match the joints)."""
    meta = read_sidecar(path) if path.is_file() else Sidecar()
    robot = RobotModel.from_urdf(path, tool_frame or meta.tool_frame, name=name)
    design = robot.design_q
    if meta.design_q_rad is not None:
        if len(meta.design_q_rad) != robot.nv:
            raise InputFileError(
                f"sidecar {str(meta.path)!r}: design_q_rad has {len(meta.design_q_rad)} angles; "
                f"the arm has {robot.nv} joints ({', '.join(robot.joint_names)})",
                str(meta.path),
            )
        design = np.array(meta.design_q_rad)
    return replace(robot, design_q=design, source=source, task=meta.task or "full")


def load_robot(
    spec: str | os.PathLike[str] | RobotModel, tool_frame: str | None = None
) -> RobotModel:
    """A robot from a catalog name, a URDF path (or XML string) or an example-robot-data name.

    Args:
        spec: Catalog name, path to a ``.urdf``, URDF XML text, example-robot-data name, or an
            existing :class:`RobotModel` (returned as is when ``tool_frame`` is ``None``).
        tool_frame: Tool frame override.

    Returns:
        The robot model.

    Raises:
        UnknownNameError: If ``spec`` is none of the above.
        InputFileError: If a URDF file cannot be read.
        ModelError: If the arm is not a serial revolute chain.
    """
    if isinstance(spec, RobotModel):
        if tool_frame is None:
            return spec
        return RobotModel.from_pinocchio(spec.model, tool_frame, name=spec.name, source=spec.source)
    text = str(spec)
    if text.lstrip().startswith("<"):
        return RobotModel.from_urdf(text, tool_frame)
    if text in _catalog_names():
        return RobotModel.from_catalog(text, tool_frame)
    p = Path(text)
    if p.suffix.lower() == ".urdf" or p.is_file():
        return _from_urdf_file(p, tool_frame, name=None, source="urdf")
    from example_robot_data.robots_loader import ROBOTS

    if text in ROBOTS:
        return RobotModel.from_example_robot_data(text, tool_frame)
    known = sorted(set(_catalog_names()) | set(EXAMPLE_ROBOTS))
    raise UnknownNameError(
        f"unknown robot {text!r}: not a catalog name, URDF file or example-robot-data name; "
        f"known: {', '.join(known)}",
        text,
    )
