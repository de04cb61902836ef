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

The per-configuration methods (:meth:`RobotModel.configuration`, :meth:`RobotModel.jacobian`,
...) call Pinocchio through :mod:`fault_tolerant_design.engine.configuration`: the reference every
batched kernel of :mod:`fault_tolerant_design.engine.kinematics` is checked against.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.design import catalog
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.sidecar import Sidecar, read_sidecar
from fault_tolerant_design.engine.chain import (
    PRISMATIC_JOINTS,
    angle_array,
    angle_limits,
    convert_configurations,
    default_tool_frame,
    frame_id,
    reduced_angles,
    reduced_visual_model,
    serial_chain,
    vector,
)
from fault_tolerant_design.engine.configuration import PinocchioReference
from fault_tolerant_design.engine.dh_model import dh_model
from fault_tolerant_design.engine.example_robots import example_robot
from fault_tolerant_design.engine.urdf_input import (
    build_model,
    check_mesh_files,
    check_urdf,
    mimic_joints,
    read_urdf_text,
)
from fault_tolerant_design.errors import (
    InputFileError,
    ModelError,
    UnknownNameError,
    URDFError,
)
from fault_tolerant_design.seeds import make_rng
from fault_tolerant_design.validation import check_work, integer

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = ["RobotModel"]

#: Peak memory of an analysis per sampled joint angle, in units of the angle's 8 bytes (the
#: angles, their Jacobians and the post-failure singular values of a sample).
_BYTES_PER_ANGLE_FACTOR = 16


@dataclass(frozen=True, eq=False)
class RobotModel(PinocchioReference):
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
            ``"planar"``, the :data:`~fault_tolerant_design.engine.forward.Task` of its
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
        import pinocchio as pin

        if not isinstance(model, pin.Model):
            raise ModelError(f"expected a pinocchio.Model; got {type(model).__name__}", model)
        tool = frame if frame is not None else default_tool_frame(model)
        reduced = serial_chain(model, tool)
        nv = reduced.nv
        lo, hi = angle_limits(reduced)
        if limits is not None:
            lo = vector(limits[0], nv, "lower limits")
            hi = vector(limits[1], nv, "upper limits")
        dq = None if design_q is None else vector(design_q, nv, "design_q")
        rq = None if reference_q is None else vector(reference_q, nv, "reference_q")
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
                :func:`fault_tolerant_design.engine.urdf_input.check_urdf` (not UTF-8, not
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
        built = dh_model(dh, name)
        n = built.model.nv
        dq = built.design_q if design_q is None else vector(design_q, n, "design_q")
        return cls.from_pinocchio(
            built.model, "tool", name=name, design_q=dq, source="dh", limits=built.limits
        )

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
        if not isinstance(name, str) or name not in catalog.catalog_names():
            raise UnknownNameError(
                f"no catalog arm {name!r}; catalog: {', '.join(catalog.catalog_names()) or '(empty)'}",
                name,
            )
        return cls.from_urdf_file(
            catalog.catalog_path(name), tool_frame, name=name, source="catalog"
        )

    @classmethod
    def from_urdf_file(
        cls,
        path: str | os.PathLike[str],
        tool_frame: str | None = None,
        *,
        name: str | None = None,
        source: str = "urdf",
    ) -> RobotModel:
        """Build from a URDF file and its sidecar ``NAME.json`` (tool frame, design angles, task).

        Args:
            path: The ``.urdf`` file.
            tool_frame: Override the sidecar's ``tool_frame``.
            name: Display name (default: the URDF robot name).
            source: Label stored in :attr:`source`.

        Returns:
            The robot model, with the sidecar's design angles and task (``"full"`` without one).

        Raises:
            InputFileError: If the URDF or the sidecar cannot be read, or the sidecar's design
                angles do not match the joints.
            URDFError: As in :meth:`from_urdf`.
            ModelError: If the arm is not a serial revolute chain.
        """
        path = Path(path)
        try:
            is_file = path.is_file()
        except OSError:  # ENAMETOOLONG: read_urdf_text (from_urdf) refuses it on one line
            is_file = False
        meta = read_sidecar(path) if is_file else Sidecar()
        robot = cls.from_urdf(path, tool_frame or meta.tool_frame, name=name)
        design = robot.design_q
        if meta.design_q_rad is not None:
            if len(meta.design_q_rad) != robot.nv:
                raise InputFileError(
                    f"sidecar {str(meta.path)!r}: design_q_rad has {len(meta.design_q_rad)} "
                    f"angles; the arm has {robot.nv} joints ({', '.join(robot.joint_names)})",
                    str(meta.path),
                )
            design = np.array(meta.design_q_rad)
        return replace(robot, design_q=design, source=source, task=meta.task or "full")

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
        arm = example_robot(name, tool_frame)
        robot = cls.from_pinocchio(
            arm.model, arm.tool_frame, name=name, source="example-robot-data"
        )
        ref = None
        if arm.reference_q is not None:
            ref = reduced_angles(arm.model, robot.model, arm.reference_q)
        return replace(robot, reference_q=ref, urdf=arm.urdf, package_dirs=arm.package_dirs)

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
            [
                self.model.joints[j].shortname() in PRISMATIC_JOINTS
                for j in range(1, self.model.njoints)
            ],
            dtype=bool,
        )

    @property
    def tool_frame_id(self) -> int:
        """Pinocchio frame id of :attr:`tool_frame`."""
        return frame_id(self.model, self.tool_frame)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base to tool."""
        return tuple(str(self.model.names[j]) for j in range(1, self.model.njoints))

    def visual_model(self, allow_external_meshes: bool = False) -> pin.GeometryModel | None:
        """The visual geometry of :attr:`urdf`, reduced to :attr:`model`'s joints.

        The full URDF model is reduced exactly as the kinematics were (every joint not
        supporting the tool frame locked at the neutral configuration). A viewer page embeds
        the mesh files, so by default every mesh (and Collada texture) must lie in the URDF's
        folder or one of :attr:`package_dirs`, or below
        (:func:`~fault_tolerant_design.engine.urdf_input.check_mesh_files`).

        Args:
            allow_external_meshes: Accept mesh files from anywhere (for a URDF you trust).

        Returns:
            The geometry, or ``None`` when the robot has no URDF or its meshes cannot be loaded
            (a viewer then draws a skeleton).

        Raises:
            URDFError: If a mesh file lies outside those folders and ``allow_external_meshes``
                is false.
        """
        if self.urdf is None:
            return None
        visual = reduced_visual_model(self.urdf, self.package_dirs, self.tool_frame, self.model)
        if visual is not None and not allow_external_meshes:
            check_mesh_files(
                [(str(g.name), str(g.meshPath)) for g in visual.geometryObjects],
                (str(Path(self.urdf).parent), *self.package_dirs),
                str(self.urdf),
            )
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
        return convert_configurations(self.model, angle_array(angles, self.nv), "integrate")

    def q_to_angles(self, q: ArrayLike) -> NDArray[np.float64]:
        """Joint angles in ``(-pi, pi]`` for unbounded joints from Pinocchio configurations.

        Args:
            q: Shape ``(..., nq)``.

        Returns:
            Shape ``(..., nv)`` [rad].

        Raises:
            InvalidArgumentError: If the last dimension is not ``nq``.
        """
        return convert_configurations(self.model, angle_array(q, self.nq), "difference")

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

    def __repr__(self) -> str:
        return (
            f"RobotModel(name={self.name!r}, dof={self.nv}, nq={self.nq}, "
            f"tool_frame={self.tool_frame!r}, source={self.source!r})"
        )
