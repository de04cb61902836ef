"""One configuration of a robot on Pinocchio: joint frames, frame placements and Jacobians.

The per-configuration functions here call Pinocchio directly and are the reference every batched
kernel of :mod:`fault_tolerant_design.engine.kinematics` is checked against.

Pinocchio 4.1 traps handled here (see ``docs/engine.md``): ``getFrameKinematicHessian`` returns a
``(6, nv, nv)`` array whose memory must be read in Fortran order to give ``H[r, c, i] =
dJ[r, c]/dq_i``; ``computeFrameJacobian(..., LOCAL)`` does not refresh ``data.oMf``, so Jacobians
are taken with ``computeJointJacobians`` + ``updateFramePlacements`` + ``getFrameJacobian``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.engine.chain import PRISMATIC_JOINTS, angle_array, frame_id
from fault_tolerant_design.errors import InvalidArgumentError

if TYPE_CHECKING:  # pragma: no cover
    import pinocchio as pin

__all__ = ["Configuration", "PinocchioReference", "ReferenceFrame", "pinocchio_reference_frame"]

ReferenceFrame = Literal["local_world_aligned", "world", "local"]


def pinocchio_reference_frame(name: str) -> pin.ReferenceFrame:
    """The ``pin.ReferenceFrame`` of a :data:`ReferenceFrame` name.

    Raises:
        InvalidArgumentError: If ``name`` is not a :data:`ReferenceFrame`.
    """
    import pinocchio as pin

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

    @classmethod
    def at(
        cls, model: pin.Model, q: NDArray[np.float64], angles: NDArray[np.float64]
    ) -> Configuration:
        """Joint Jacobians and frame placements of ``model`` at ``q`` (``angles`` are copied)."""
        import pinocchio as pin

        data = model.createData()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        q.setflags(write=False)
        a = angles.copy()
        a.setflags(write=False)
        return cls(model=model, data=data, q=q, angles=a)

    def joint_frames(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World positions ``(n, 3)`` [m] and unit world axes ``(n, 3)`` of the ``n`` joints
        (a prismatic joint's axis is its sliding direction)."""
        import pinocchio as pin

        model, data = self.model, self.data
        joints = range(1, model.njoints)
        origins = np.array([data.oMi[j].translation for j in joints], dtype=float)
        rows = [
            slice(0, 3) if model.joints[j].shortname() in PRISMATIC_JOINTS else slice(3, 6)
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
        return self.data.oMf[frame_id(self.model, frame)].copy()

    def frame_jacobian(self, frame: str, reference_frame: ReferenceFrame) -> NDArray[np.float64]:
        """Geometric Jacobian ``(6, nv)`` (linear rows first) of ``frame`` in ``reference_frame``."""
        import pinocchio as pin

        return np.array(
            pin.getFrameJacobian(
                self.model,
                self.data,
                frame_id(self.model, frame),
                pinocchio_reference_frame(reference_frame),
            )
        )

    def frame_jacobian_derivative(
        self, frame: str, reference_frame: ReferenceFrame
    ) -> NDArray[np.float64]:
        """``dJ/dq`` ``(6, nv, nv)`` of ``frame`` in ``reference_frame``: ``H[r, c, i] =
        dJ[r, c] / dq_i`` (Pinocchio's kinematic Hessian read in Fortran order)."""
        import pinocchio as pin

        rf = pinocchio_reference_frame(reference_frame)
        pin.computeJointKinematicHessians(self.model, self.data, self.q)
        H = pin.getFrameKinematicHessian(self.model, self.data, frame_id(self.model, frame), rf)
        raw = np.ascontiguousarray(np.asarray(H)).ravel(order="C")
        nv = self.model.nv
        return np.array(raw.reshape((6, nv, nv), order="F"))


class PinocchioReference:
    """The per-configuration Pinocchio methods of :class:`~fault_tolerant_design.engine.model.RobotModel`
    (one configuration at a time: the reference of every batched kernel).

    Attributes:
        model: The Pinocchio model (provided by the robot).
        tool_frame: The tool frame's name (provided by the robot).
    """

    model: pin.Model
    tool_frame: str

    def angles_to_q(self, angles: ArrayLike) -> NDArray[np.float64]:  # pragma: no cover
        """Pinocchio configurations of joint angles (implemented by the robot)."""
        raise NotImplementedError

    def configuration(self, angles: ArrayLike) -> Configuration:
        """Pinocchio data for one configuration (joint Jacobians and frame placements computed).

        Args:
            angles: Shape ``(nv,)`` [rad].

        Returns:
            The configuration.

        Raises:
            InvalidArgumentError: If ``angles`` is not of shape ``(nv,)``.
        """
        a = angle_array(angles, self.model.nv)
        if a.ndim != 1:
            raise InvalidArgumentError(
                f"expected one configuration ({self.model.nv},); got {a.shape}", a.shape
            )
        return Configuration.at(self.model, self.angles_to_q(a), a)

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
        cfg = self.configuration(angles)
        return cfg.frame_jacobian_derivative(frame or self.tool_frame, reference_frame)
