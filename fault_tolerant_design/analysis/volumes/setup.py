"""The seeded set-up of the 6-D volume estimate: :func:`prepare_volumes` (Section 7.3.4).

Checks the settings and the arm (7 joints, :func:`volume_robot`), draws the seed cloud and the
fiber cloud and finds ``R_max``
(:func:`~fault_tolerant_design.analysis.workspace.setup.task_max_reach`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from fault_tolerant_design.analysis.volumes.chunks import TECHNIQUES, VolumeContext, max_k_search
from fault_tolerant_design.analysis.volumes.fiber import FiberCloud
from fault_tolerant_design.core.local_measures import LocalMeasure, MeasureFunction, check_measure
from fault_tolerant_design.errors import InvalidArgumentError, ModelError
from fault_tolerant_design.seeds import resolve_seed
from fault_tolerant_design.validation import check_work, finite_float, integer

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.analysis.volumes.chunks import VolumeSearch
    from fault_tolerant_design.engine.loading import RobotLike
    from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "MAX_ADAPTIVE_POINTS",
    "adaptive_floor_pct",
    "check_target_ci",
    "check_volume_work",
    "prepare_volumes",
    "volume_robot",
]


#: Absolute cap on the positions of an adaptive (``target_ci``) run: it stops there, reached or
#: not, and says so (:attr:`~fault_tolerant_design.analysis.volumes.result.VolumeResult.target_reached`).
MAX_ADAPTIVE_POINTS = 200_000

#: Bytes per cloud or fiber-cloud configuration and per seed of a pose in flight, for
#: :func:`check_volume_work`.
_CLOUD_BYTES = 256
_SEED_BYTES = 1024
_Z95 = 1.959963984540054


def adaptive_floor_pct(max_points: int = MAX_ADAPTIVE_POINTS) -> float:
    """Smallest non-zero 95 % half-width of ``V_r`` [percentage points] ``max_points`` positions
    can give.

    ``V_r`` is a mean of 0/1 indicators over positions drawn in the ball of radius
    ``1.1 R_max``, reported as a percentage of ``4/3 pi R_max^3``; with ``N`` positions its
    half-width ``1.96 sqrt(p (1 - p) / (N - 1))`` is smallest at ``p = 1/N``: ``1.96 / N``,
    times ``100 x 1.1^3``. A target below it is never reached (unless no position is reached at
    all), so it is refused up front.
    """
    return 100.0 * 1.1**3 * _Z95 / max(int(max_points), 1)


def check_target_ci(target_ci: object, max_points: int = MAX_ADAPTIVE_POINTS) -> float:
    """``target_ci`` [percentage points] as a float the cap of ``max_points`` positions can reach.

    Raises:
        InvalidArgumentError: If ``target_ci`` is not a finite number ``> 0`` or lies below
            :func:`adaptive_floor_pct` of ``max_points``, naming the cap.
    """
    t = finite_float(target_ci, "target_ci", minimum=0.0, open_minimum=True)
    floor = adaptive_floor_pct(max_points)
    if t < floor:
        raise InvalidArgumentError(
            f"target_ci {t:g} percentage points cannot be reached: an adaptive run stops at "
            f"{max_points} positions (the sample cap), where a 95 % half-width of V_r is at "
            f"least {floor:.3g} points; ask for a target >= {floor:.3g} or run a fixed number of "
            "points",
            t,
        )
    return t


def check_volume_work(
    points: int,
    *,
    n_orientations: int = 8,
    n_cloud: int = 200_000,
    n_starts: int = 8,
    effort: int = 1,
    fiber_starts: int = 128,
    fiber_cloud: int = 1_000_000,
    chunk_points: int = 256,
    algorithm: str = "B",
    technique: str = "manifolds",
) -> None:
    """Refuse, before any cloud is drawn, a volume estimate too large to run (every option).

    The work is ``points x N_o`` poses with ``n_starts x effort`` seeds each, ``points x
    fiber_starts x effort`` fiber seeds, the cloud and the fiber cloud (``fiber_cloud x
    effort``, manifolds technique); the peak memory is both clouds and one chunk of poses with
    their seeds.

    Raises:
        InvalidArgumentError: If the work exceeds
            :data:`~fault_tolerant_design.validation.MAX_ITEMS` or cannot fit in memory
            (:func:`~fault_tolerant_design.validation.check_work`), naming the options.
    """
    n_o = 1 if algorithm == "A" else int(n_orientations)
    fiber = int(fiber_cloud) * int(effort) if technique == "manifolds" else 2
    seeds = int(n_starts) * int(effort)
    poses = int(points) * n_o
    chunk_poses = min(int(chunk_points), int(points)) * n_o
    check_work(
        f"{points} positions x {n_o} orientations x {seeds} seeds (starts x effort {effort}) "
        f"+ {int(points) * int(fiber_starts) * int(effort)} fiber seeds + clouds of {n_cloud} "
        f"and {fiber}",
        poses * seeds + int(points) * int(fiber_starts) * int(effort) + int(n_cloud) + fiber,
        (int(n_cloud) + fiber) * float(_CLOUD_BYTES)
        + chunk_poses * (seeds + 1) * float(_SEED_BYTES),
    )


def volume_robot(robot: RobotLike) -> RobotModel:
    """Load ``robot`` and check it is a spatial arm with 7 joints (raises otherwise)."""
    from fault_tolerant_design.engine.loading import load_robot
    from fault_tolerant_design.engine.model import RobotModel

    model = robot if isinstance(robot, RobotModel) else load_robot(robot)
    n = model.nv
    name = getattr(model, "name", str(robot))
    if n < 6:
        raise ModelError(
            f"{name} has {n} joints: 6-D volumes need a spatial arm with 7 joints; use "
            "'ftd workspace' for 4-joint positioning arms and 'ftd planar-analysis' for planar arms",
            n,
        )
    if n == 6:
        raise ModelError(
            f"{name} has 6 joints: K is 0 by structure for the full 6-D task (a locked joint "
            "leaves a 6 x 5 Jacobian), so every fault-tolerant volume is 0; use 'ftd analyze' "
            "for its local measures",
            n,
        )
    if n > 7:
        raise ModelError(f"{name} has {n} joints; 6-D volumes support 7-joint arms", n)
    return model


def prepare_volumes(
    robot: RobotLike,
    *,
    algorithm: str = "B",
    n_orientations: int = 8,
    k_threshold: float = 0.2,
    technique: str = "manifolds",
    n_cloud: int = 200_000,
    n_starts: int = 8,
    effort: int = 1,
    fiber_starts: int = 128,
    fiber_cloud: int = 1_000_000,
    chunk_points: int = 64,
    measure: LocalMeasure | MeasureFunction = "k",
    seed: int | None = None,
    search: VolumeSearch | None = None,
) -> VolumeContext:
    """Build the shared context: load the arm, draw the cloud, find ``R_max``.

    Args:
        robot: Catalog name, URDF path, example-robot-data name or ``RobotModel`` (7 joints).
        algorithm: ``"A"`` (direct 6-D sampling) or ``"B"`` (positions x orientations).
        n_orientations: ``N_o`` per position for Algorithm B (ignored by A).
        k_threshold: Threshold on ``K`` (``0``: ``K > 0``).
        technique: ``"manifolds"``, ``"gradient"`` or ``"pseudoinverse"`` (Table 12).
        n_cloud: Cloud size (seeds and ``R_max``).
        n_starts: Seeds per pose of the local techniques' IK (unused by the manifold search).
        effort: Effort multiplier of the manifold search, the fiber seeds and the fiber cloud
            (doubling it must not move a result).
        fiber_starts: Seeds per position for the 4-D fiber search (times ``effort``); ``0``
            counts a position in ``V_FT3d`` only through its sampled orientations, as the
            reference's Algorithm B does (eq 111; a lower bound that rises with ``N_o``).
        fiber_cloud: Size of the fiber cloud (times ``effort``), drawn with ``seed``; only the
            manifolds technique uses it.
        chunk_points: Positions per chunk.
        measure: The local measure in place of ``K`` (``k_threshold`` then thresholds it): ``"k"``,
            ``"relative-manipulability"`` or a callable ``(B, 6, 7) -> (B,)`` (no gradient: the
            fiber search and the gradient technique evaluate it without ascent).
        seed: Seed (``None``: :data:`~fault_tolerant_design.seeds.DEFAULT_SEED`); the cloud
            uses it, chunk ``i`` uses ``execution.job.chunk_rng(seed, i)``.
        search: Replacement for :func:`max_k_search` (same signature).

    Returns:
        The :class:`VolumeContext`.

    Raises:
        InvalidArgumentError: If a setting is out of range.
        ModelError: If the arm does not have 7 joints.
        UnknownNameError: If ``robot`` cannot be resolved.
    """
    _check_choices(algorithm, technique)
    c = _checked_counts(
        n_orientations=n_orientations,
        n_cloud=n_cloud,
        n_starts=n_starts,
        effort=effort,
        fiber_starts=fiber_starts,
        fiber_cloud=fiber_cloud,
        chunk_points=chunk_points,
    )
    check_volume_work(
        c["chunk_points"], **{k: v for k, v in c.items() if k != "chunk_points"},
        chunk_points=c["chunk_points"], algorithm=algorithm, technique=technique,
    )  # fmt: skip
    measure = check_measure(measure)
    if not (isinstance(k_threshold, (int, float)) and 0.0 <= k_threshold < 1e3):
        raise InvalidArgumentError(f"k_threshold must be >= 0; got {k_threshold!r}", k_threshold)
    model = volume_robot(robot)
    seed_used = resolve_seed(seed)
    return _build_context(
        model, str(getattr(model, "name", robot)), algorithm, technique, float(k_threshold),
        measure, c, seed_used, max_k_search if search is None else search,
    )  # fmt: skip


def _check_choices(algorithm: str, technique: str) -> None:
    """Raise :class:`InvalidArgumentError` on an unknown algorithm or technique."""
    if algorithm not in ("A", "B"):
        raise InvalidArgumentError(f"unknown algorithm {algorithm!r}; valid: A, B", algorithm)
    if technique not in TECHNIQUES:
        raise InvalidArgumentError(
            f"unknown technique {technique!r}; valid: {', '.join(TECHNIQUES)}", technique
        )


def _checked_counts(**counts: int) -> dict[str, int]:
    """The integer settings checked in order (``fiber_starts >= 0``, the others ``>= 1``).

    Raises:
        InvalidArgumentError: On the first count that is not an integer in range.
    """
    label = {"n_orientations": "the number of orientations"}
    return {
        k: integer(v, label.get(k, k), minimum=0 if k == "fiber_starts" else 1)
        for k, v in counts.items()
    }


def _build_context(
    model: RobotModel,
    robot_name: str,
    algorithm: str,
    technique: str,
    k_threshold: float,
    measure: LocalMeasure | MeasureFunction,
    c: dict[str, int],
    seed: int,
    search: VolumeSearch,
) -> VolumeContext:
    """Draw the seed cloud and the fiber cloud, find ``R_max`` and assemble the context."""
    from fault_tolerant_design.analysis.selfmotion.search_seeds import seed_cloud
    from fault_tolerant_design.analysis.selfmotion.task import as_task
    from fault_tolerant_design.analysis.workspace.setup import task_max_reach
    from fault_tolerant_design.engine.kinematics import Kinematics

    kin = Kinematics(model, task="full")
    kin_p = Kinematics(model, task="position")
    task = as_task(kin)
    cloud = seed_cloud(task, max(c["n_cloud"], 2), seed=seed)
    cq = np.asarray(cloud.configurations)
    cx = np.asarray(cloud.points)[:, :3]
    R_max, _ = task_max_reach(as_task(kin_p), cq, cx)
    # only the manifolds technique's search uses the fiber cloud
    n_fiber = c["fiber_cloud"] * c["effort"] if technique == "manifolds" else 2
    design = model.design_q if model.design_q is not None else np.zeros(model.nv)
    return VolumeContext(
        robot_name=robot_name,
        kinematics=kin,
        position_kinematics=kin_p,
        task=task,
        cloud=cloud,
        fiber=FiberCloud.draw(kin, kin_p, n_fiber, seed, measure),
        effort=c["effort"],
        R_max=float(R_max),
        radius=1.1 * float(R_max),
        k_threshold=k_threshold,
        algorithm=algorithm,
        n_orientations=1 if algorithm == "A" else c["n_orientations"],
        chunk_points=c["chunk_points"],
        n_starts=c["n_starts"],
        fiber_starts=c["fiber_starts"],
        technique=technique,
        design_q=np.asarray(design, dtype=np.float64),
        seed=seed,
        search=search,
    )
