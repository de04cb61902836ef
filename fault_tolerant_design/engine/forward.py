"""Batched forward kinematics of a robot for one task space: FK, J and dJ/dq over arrays.

:class:`ForwardKinematics` evaluates a :class:`~fault_tolerant_design.engine.model.RobotModel` for
``(N, n)`` joint angles at once with compiled (numba, ``cache=True``, compiled on first use)
kernels. The kernels read the arm from the Pinocchio model -- ``model.jointPlacements``, each
joint's motion axis and the tool frame's placement -- and nothing else; ``tests/test_kernels.py``
checks them against Pinocchio to 1e-10. :class:`~fault_tolerant_design.engine.kinematics.Kinematics`
adds the fault-tolerance measures and their gradients.

Prismatic joints. The compiled FK kernels assume revolute joints, so a model with a prismatic
joint (:attr:`RobotModel.prismatic`) takes FK + J from Pinocchio, one configuration at a time
(``computeJointJacobians`` + ``getFrameJacobian``), and K from
:func:`~fault_tolerant_design.core.measures.sigma_after_failure` on the Jacobian stack; the
closed-form ``dJ/dq`` and the gradient contractions below hold unchanged (a prismatic column
``(z, 0)`` has ``w = 0``, so the formulas give ``dj/dq_i = 0`` for a prismatic ``i <= k`` and
``(z_k x z_i, 0)`` for a prismatic ``i > k``). :meth:`Kinematics.describe` (the compiled
description other kernels read) refuses such a model.

Conventions.
  * Joint angles ``Q``: shape ``(N, n)`` (or ``(n,)`` for one configuration) [rad], ``n = nv``;
    see :mod:`fault_tolerant_design.engine.model` for unbounded joints. An array whose last dimension is
    ``nq != nv`` is read as Pinocchio configurations and converted.
  * ``J``: the geometric Jacobian at the tool point with base-aligned axes (Pinocchio's
    ``LOCAL_WORLD_ALIGNED``), linear rows first; the task selects rows: ``"full"`` (6),
    ``"position"`` (x, y, z) or ``"planar"`` (x, y).
  * ``dJ/dq``: ``D[..., r, c, i] = dJ[r, c] / dq_i``. Closed form (eqs 119-120, with the
    corrected distal case): column ``k`` moves with joint ``i <= k`` as ``(z_i x v_k, z_i x w_k)``
    and with a distal joint ``i > k`` as ``(w_k x v_i, 0)``.

"""

from __future__ import annotations

import os
from collections.abc import Callable
from types import ModuleType
from typing import Any, Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.engine.loading import load_robot
from fault_tolerant_design.engine.model import RobotModel
from fault_tolerant_design.errors import InvalidArgumentError, ModelError

__all__ = ["ForwardKinematics", "Task", "lanes", "run_blocks"]

Task = Literal["planar", "position", "full"]
"""Task space of a :class:`Kinematics`: the rows of the tool Jacobian it keeps -- ``"planar"``
(x, y), ``"position"`` (x, y, z) or ``"full"`` (linear then angular, 6 rows)."""

_TASK_ROWS: dict[Task, tuple[int, ...]] = {
    "planar": (0, 1),
    "position": (0, 1, 2),
    "full": (0, 1, 2, 3, 4, 5),
}


# Batches below this many configurations run on the calling thread: thread dispatch costs
# ~0.1-0.3 ms per call, and on this 2-core machine (loaded) threads only break even between
# 1024 and 4096 configurations (jacobian / fault_tolerance, planar4r_14 and
# positioning_table8); the manifold tracer's batches (tens to hundreds) always run serially.
_PARALLEL_MIN = 2048
_MAX_ANGLE = 1e5  # [rad]; the kernels' argument reduction of cos/sin is exact below 2^19
_POOL: Any = None


def lanes() -> ModuleType:
    """The compiled-kernel module (imports numba on first use; kernels compile lazily)."""
    from fault_tolerant_design.engine import _batched_kinematics as mod

    return mod


def _threads() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def run_blocks(fn: Callable[..., None], N: int, *args: object) -> None:
    """Run a lane kernel ``fn(b0, b1, N, *args)`` over all blocks, split across threads.

    The kernels release the GIL (``nogil=True``), so plain Python threads use every core; this
    avoids compiling separate ``parallel=True`` variants (compile time counts in CI).
    """
    global _POOL
    L = lanes().L
    nblk = (N + L - 1) // L
    T = _threads()
    if N < _PARALLEL_MIN or T == 1:
        fn(0, nblk, N, *args)
        return
    if _POOL is None:
        from concurrent.futures import ThreadPoolExecutor

        _POOL = ThreadPoolExecutor(max_workers=T, thread_name_prefix="ftd-kernels")
    parts = 4 * T
    edges = np.linspace(0, nblk, parts + 1).astype(int)
    futures = [
        _POOL.submit(fn, int(edges[i]), int(edges[i + 1]), N, *args)
        for i in range(parts)
        if edges[i + 1] > edges[i]
    ]
    for fut in futures:
        fut.result()


def _axis_to_z(axis: NDArray[np.float64]) -> NDArray[np.float64]:
    """A rotation ``C`` with ``C @ e_z = axis`` (unit)."""
    a = axis / np.linalg.norm(axis)
    ref = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = ref - a * (ref @ a)
    x /= np.linalg.norm(x)
    y = np.cross(a, x)
    return np.column_stack([x, y, a])


class ForwardKinematics:
    """Batched forward kinematics of a robot for one task space (FK, J, dJ/dq).

    Args:
        robot: A :class:`~fault_tolerant_design.engine.model.RobotModel` or anything
            :func:`~fault_tolerant_design.engine.loading.load_robot` accepts.
        task: ``"full"`` (6 rows), ``"position"`` (3 rows) or ``"planar"`` (rows x, y).

    Raises:
        InvalidArgumentError: If ``task`` is unknown.
        UnknownNameError: If ``robot`` is a name that cannot be resolved.
    """

    def __init__(self, robot: RobotModel | str, task: Task = "full") -> None:
        if not isinstance(task, str) or task not in get_args(Task):
            raise InvalidArgumentError(
                f"unknown task {task!r}; valid: {', '.join(get_args(Task))}", task
            )
        self.robot: RobotModel = robot if isinstance(robot, RobotModel) else load_robot(robot)
        self.task: Task = task
        self.rows = np.array(_TASK_ROWS[task], dtype=np.int64)
        self._compiled = not bool(self.robot.prismatic.any())
        self._describe()

    def _describe(self) -> None:
        """Joint placements (re-expressed so each axis is the local z), axes and tool offset."""
        import pinocchio as pin

        model = self.robot.model
        data = model.createData()
        q0 = pin.neutral(model)
        n = model.nv
        Xr = np.empty((n, 3, 3))
        Xp = np.empty((n, 3))
        C_prev = np.eye(3)
        for j in range(1, model.njoints):
            Jl = pin.computeJointJacobian(model, data, q0, j)
            col = np.reshape(Jl, (6, n))[:, model.joints[j].idx_v]  # (6,) when nv = 1
            axis = col[3:] if np.linalg.norm(col[3:]) > 0.5 else col[:3]  # prismatic: v
            C = _axis_to_z(axis)
            M = model.jointPlacements[j]
            Xr[j - 1] = C_prev.T @ M.rotation @ C
            Xp[j - 1] = C_prev.T @ M.translation
            C_prev = C
        frame = model.frames[self.robot.tool_frame_id]
        #: The arm as the lane kernels read it: joint rotations ``(n, 3, 3)``, joint translations
        #: ``(n, 3)``, tool rotation ``(3, 3)`` and tool translation ``(3,)``.
        self._arm = tuple(
            np.ascontiguousarray(x)
            for x in (
                Xr,
                Xp,
                C_prev.T @ frame.placement.rotation,
                C_prev.T @ frame.placement.translation,
            )
        )

    # ------------------------------------------------------------------ basics
    @property
    def n(self) -> int:
        """Number of joints."""
        return self.robot.nv

    @property
    def m(self) -> int:
        """Number of task rows."""
        return int(self.rows.size)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.robot.name!r}, task={self.task!r}, m={self.m}, n={self.n})"

    def joint_angles(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Validated joint angles as a C-contiguous ``(N, n)`` array [rad].

        Args:
            Q: Joint angles ``(N, n)`` or ``(n,)`` [rad], or Pinocchio configurations
                ``(N, nq)`` / ``(nq,)`` (converted by ``RobotModel.q_to_angles``).

        Returns:
            Shape ``(N, n)`` (``N = 1`` for one configuration); a new array.

        Raises:
            InvalidArgumentError: If ``Q`` is not numeric, has the wrong shape or non-finite
                entries.
        """
        A, _ = self._q(Q)
        return A.copy() if isinstance(Q, np.ndarray) and np.shares_memory(A, Q) else A

    def _q(self, Q: ArrayLike) -> tuple[NDArray[np.float64], bool]:
        try:
            A = np.asarray(Q, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidArgumentError(f"joint angles must be numeric; got {Q!r}", Q) from None
        single = A.ndim == 1
        if A.ndim not in (1, 2):
            raise InvalidArgumentError(
                f"joint angles must have shape (N, {self.n}) or ({self.n},); got {A.shape}",
                A.shape,
            )
        A = A.reshape(-1, A.shape[-1])
        if A.shape[1] != self.n:
            if A.shape[1] == self.robot.nq:
                A = self.robot.q_to_angles(A)
            else:
                raise InvalidArgumentError(
                    f"joint angles must have last dimension {self.n}; got shape {A.shape}",
                    A.shape,
                )
        if not np.all(np.isfinite(A)):
            raise InvalidArgumentError("joint angles must be finite", None)
        if A.size and np.abs(A).max() >= _MAX_ANGLE:
            big = float(np.abs(A).max())
            raise InvalidArgumentError(
                f"joint angles must be below {_MAX_ANGLE:g} rad in magnitude; got {big:g}", big
            )
        return np.ascontiguousarray(A), single

    def _fk_pinocchio(self, A: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """FK + J through Pinocchio, one configuration at a time (models with prismatic joints)."""
        import pinocchio as pin

        model, fid = self.robot.model, self.robot.tool_frame_id
        data = model.createData()
        Qp = self.robot.angles_to_q(A) if A.shape[0] else np.zeros((0, self.robot.nq))
        N = A.shape[0]
        pos = np.empty((N, 3))
        rot = np.empty((N, 3, 3))
        J6 = np.empty((N, 6, self.n))
        for b in range(N):  # not compiled: see the module docstring
            pin.computeJointJacobians(model, data, Qp[b])
            pin.updateFramePlacements(model, data)
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            J6[b] = np.reshape(J, (6, self.n))  # (6,) when nv = 1
            pos[b] = data.oMf[fid].translation
            rot[b] = data.oMf[fid].rotation
        return pos, rot, J6

    def _fk(self, A: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        if not self._compiled:
            return self._fk_pinocchio(A)
        N = A.shape[0]
        pos = np.empty((N, 3))
        rot = np.empty((N, 3, 3))
        J6 = np.empty((N, 6, self.n))
        run_blocks(lanes().fk_range, N, A, *self._arm, pos, rot, J6)
        return pos, rot, J6

    # ------------------------------------------------------------------ kinematics
    def forward(self, Q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Tool position ``(N, 3)`` [m] and orientation ``(N, 3, 3)`` in the base frame.

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        pos, rot, _ = self._fk(A)
        return (pos[0], rot[0]) if single else (pos, rot)

    def tool_position(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Tool-point position in the base frame, ``(N, 3)`` [m] (``(3,)`` for one config).

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        return self.forward(Q)[0]

    def position_and_jacobian(
        self, Q: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Tool position ``(N, 3)`` [m] and task Jacobian ``(N, m, n)`` from one kinematics pass.

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        pos, _, J6 = self._fk(A)
        J = J6[:, self.rows]
        return (pos[0], J[0]) if single else (pos, J)

    def transform_tool_to_base(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Homogeneous tool-to-base transforms ``(N, 4, 4)``.

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        pos, rot, _ = self._fk(A)
        T = np.zeros((A.shape[0], 4, 4))
        T[:, :3, :3] = rot
        T[:, :3, 3] = pos
        T[:, 3, 3] = 1.0
        return T[0] if single else T

    def jacobian_world_aligned(self, Q: ArrayLike) -> NDArray[np.float64]:
        """All six rows of the Jacobian at the tool point, base-aligned: ``(N, 6, n)``.

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        J6 = self._fk(A)[2]
        return J6[0] if single else J6

    def jacobian(self, Q: ArrayLike) -> NDArray[np.float64]:
        """Task Jacobian at the tool point, base-aligned: ``(N, m, n)`` (rows = the task).

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        J = self._fk(A)[2][:, self.rows]
        return J[0] if single else J

    def jacobian_derivative(self, Q: ArrayLike) -> NDArray[np.float64]:
        """``D[., r, c, i] = dJ[r, c] / dq_i`` of the task Jacobian: ``(N, m, n, n)`` [per rad].

        Raises:
            InvalidArgumentError: If ``Q`` has the wrong shape or non-finite entries.
        """
        A, single = self._q(Q)
        J6 = self._fk(A)[2]
        D = np.empty((A.shape[0], 6, self.n, self.n))
        lanes().djdq_batch(J6, D)
        D = D[:, self.rows]
        return D[0] if single else D

    def describe(self) -> dict[str, Any]:
        """The arm description the kernels use (read from the Pinocchio model).

        Raises:
            ModelError: If the arm has a prismatic joint (the compiled kernels that read this
                description assume revolute joints).
        """
        if not self._compiled:
            names = [
                n for n, p in zip(self.robot.joint_names, self.robot.prismatic, strict=True) if p
            ]
            raise ModelError(
                f"robot {self.robot.name!r} has prismatic joint(s) {', '.join(names)}; the "
                "compiled kernels (manifold tracer, lanes) support revolute joints only -- "
                "Kinematics evaluates it through Pinocchio",
                self.robot.name,
            )
        keys = ("joint_rotations", "joint_translations", "tool_rotation", "tool_translation")
        return {k: x.copy() for k, x in zip(keys, self._arm, strict=True)}
