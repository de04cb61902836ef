"""Design families of the search: finite pools of real arms, each with its DH table.

A family turns a Jacobian into a pool of candidate arms and evaluates objectives on any subset
of the pool (vectorised over the subset where the underlying analysis is):

* ``planar`` -- the physically distinct planar arms of the signed column permutations of a
  ``2 x n`` Jacobian (Sections 4.3, 5.3; :func:`~fault_tolerant_design.design.planar_designs.planar_designs`:
  the 4 arms of Table 2 for eq (32), the 14 of Table 3 for eq (41)); ``ft`` is the
  fault-tolerant share of the workspace of Table 4
  (:func:`~fault_tolerant_design.analysis.planar.global_analysis.analyze_planar`).
* ``positioning`` -- the beta family of Chapter 6 (:mod:`.beta_family`).
* ``column-orders`` -- the ``n!`` column orders of a ``6 x n`` revolute Jacobian, each solved to
  a DH arm (Chapter 3) and ranked by maximum reach (Section 7.4.1, Figure 32;
  :mod:`~fault_tolerant_design.design.column_orders`). A sign change of a column reverses a
  joint axis of the same arm, so signs are not searched.

Every candidate is an index into the pool. :meth:`Family.features` gives the one-hot
description the search's surrogate regresses on (link-length lists for planar arms; adjacent
pairs and triples of columns for column orders, which set the DH link parameters).
"""

from __future__ import annotations

import hashlib
import math
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
import optuna
from numpy.typing import ArrayLike, NDArray

from fault_tolerant_design.analysis.planar.global_analysis import analyze_planar
from fault_tolerant_design.analysis.selfmotion.task import EngineTask
from fault_tolerant_design.analysis.volumes.estimate import iter_volumes
from fault_tolerant_design.analysis.volumes.setup import prepare_volumes
from fault_tolerant_design.arrays import FloatArray
from fault_tolerant_design.core.jacobians import load_jacobian
from fault_tolerant_design.core.measures import fault_tolerance_index
from fault_tolerant_design.core.signed_permutations import apply_signed_permutation
from fault_tolerant_design.design.column_orders import column_orders
from fault_tolerant_design.design.dh import DHTable
from fault_tolerant_design.design.dh_from_jacobian import (
    dh_from_jacobian,
    nearest_revolute_jacobian,
)
from fault_tolerant_design.design.planar_designs import PlanarDesign, planar_designs
from fault_tolerant_design.design.reach import max_reach_chunk, reach_cloud
from fault_tolerant_design.design.reference_designs import planar_dh_from_jacobian
from fault_tolerant_design.engine.kinematics import Kinematics
from fault_tolerant_design.engine.model import RobotModel

__all__ = [
    "FAMILY_NAMES",
    "ColumnOrderFamily",
    "Family",
    "PlanarFamily",
    "PoolFamily",
]

_Z95 = 1.959963984540054  # 95 % half-width / standard error

#: The families :func:`~.registry.make_family` builds, with their default Jacobian.
FAMILY_NAMES: dict[str, str] = {"planar": "eq41", "column-orders": "eq98", "positioning": "eq46"}


class Family(ABC):
    """A set of candidate arms and the objectives evaluated on them.

    A candidate is a dict of the family's parameters (:meth:`space`: their optuna
    distributions); a finite family (:class:`PoolFamily`) has one parameter, ``index``.

    Attributes:
        name: Family name (one of :data:`FAMILY_NAMES`).
        objective_names: The objectives the family evaluates.
        rungs: Fidelity levels ``0 .. rungs - 1`` (more samples per level).
        default_rung: The level of a search's final figures unless told.
        chunk: Candidates per chunk of the execution layer.
        task: Rows of the candidates' Jacobian (``"planar"``, ``"position"`` or ``"full"``), for
            the sidecar.
        halving_objectives: Objectives that start at fidelity level 0 by default (successive
            halving): the Monte Carlo ones, whose standard errors set the promotion slack.
    """

    name: ClassVar[str]
    objective_names: ClassVar[tuple[str, ...]]
    rungs: ClassVar[int]
    default_rung: ClassVar[int]
    chunk: ClassVar[int]
    task: ClassVar[str]
    halving_objectives: ClassVar[tuple[str, ...]] = ()

    #: The task region the objectives refer to (``None``: the whole workspace; a
    #: :class:`~.task.TaskRegion` for the positioning family).
    region: Any = None

    def __init__(self, jacobian: str | ArrayLike | None = None) -> None:
        spec = FAMILY_NAMES[self.name] if jacobian is None else jacobian
        self.source = spec if isinstance(spec, str) else "array"
        self.J = load_jacobian(spec) if isinstance(spec, str) else np.asarray(spec, dtype=float)

    @property
    def fingerprint(self) -> dict[str, Any]:
        """What a stored study must match to be continued: family, Jacobian (SHA-256), size,
        task region."""
        digest = hashlib.sha256(np.ascontiguousarray(self.J, dtype=np.float64).tobytes())
        task = None if self.region is None else self.region.to_dict()
        return {
            "family": self.name,
            "jacobian_sha256": digest.hexdigest(),
            "pool": self.pool_size,
            "task": task,
        }

    @property
    def pool_size(self) -> int | None:
        """Number of candidates of a finite family (``None``: continuous parameters)."""
        return None

    @abstractmethod
    def space(self) -> dict[str, optuna.distributions.BaseDistribution]:
        """The parameters and their ranges."""

    @abstractmethod
    def design(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """The family's description of a candidate (JSON-ready)."""

    @abstractmethod
    def dh(self, params: Mapping[str, Any]) -> DHTable:
        """The DH table of a candidate (``theta``: its design configuration)."""

    @abstractmethod
    def evaluate(
        self, params: Sequence[Mapping[str, Any]], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        """Objectives ``names`` of candidates at fidelity ``rung``.

        Returns:
            ``(values, se)``, each ``(len(params), len(names))``; ``se`` is NaN where a figure
            has no sampling error to report.
        """


class PoolFamily(Family):
    """A finite family: candidates are indices ``0 .. pool_size - 1`` of a pool."""

    @property
    @abstractmethod
    def pool_size(self) -> int:
        """Number of candidates."""

    def space(self) -> dict[str, optuna.distributions.BaseDistribution]:
        return {"index": optuna.distributions.IntDistribution(0, max(self.pool_size - 1, 0))}

    @abstractmethod
    def features(self, idx: NDArray[np.intp]) -> FloatArray:
        """Surrogate features of candidates ``idx``, shape ``(len(idx), F)``."""

    @abstractmethod
    def design_of(self, i: int) -> dict[str, Any]:
        """The family's parameters of candidate ``i`` (JSON-ready)."""

    @abstractmethod
    def dh_of(self, i: int) -> DHTable:
        """The DH table of candidate ``i``."""

    @abstractmethod
    def evaluate_index(
        self, idx: NDArray[np.intp], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`Family.evaluate` of candidates ``idx``."""

    def design(self, params: Mapping[str, Any]) -> dict[str, Any]:
        return self.design_of(int(params["index"]))

    def dh(self, params: Mapping[str, Any]) -> DHTable:
        return self.dh_of(int(params["index"]))

    def evaluate(
        self, params: Sequence[Mapping[str, Any]], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        idx = np.array([int(p["index"]) for p in params], dtype=np.intp)
        return self.evaluate_index(idx, names, seed, rung)


def _one_hot(codes: NDArray[np.intp], size: int) -> FloatArray:
    out = np.zeros((codes.shape[0], size))
    np.add.at(out, (np.repeat(np.arange(codes.shape[0]), codes.shape[1]), codes.ravel()), 1.0)
    return out


class PlanarFamily(PoolFamily):
    """The distinct planar arms of a ``2 x n`` Jacobian's signed column permutations.

    Objectives: ``ft`` the fault-tolerant share of the workspace area [%] (Table 4), ``motion``
    the joint motion along it [deg/m] (NaN without a region), ``reach`` and ``size`` the sum
    of the link lengths [m], ``k-design`` ``K`` for ``n - 2`` locked joints at the design
    configuration. Fidelity levels set the max-K curve's distances, starts and cloud.
    """

    name = "planar"
    objective_names = ("ft", "reach", "motion", "size", "k-design")
    #: ``(distances, starts, cloud_size, bisection_rounds)`` of each fidelity level.
    RUNG_SETTINGS: ClassVar[tuple[tuple[int, int, int, int], ...]] = (
        (12, 1, 400, 2),
        (24, 2, 1000, 4),
        (60, 4, 4000, 6),
        (200, 8, 10000, 10),
    )
    rungs = len(RUNG_SETTINGS)
    default_rung = 1
    chunk = 1
    task = "planar"

    def __init__(self, jacobian: str | ArrayLike | None = None) -> None:
        super().__init__(jacobian)
        self.designs: tuple[PlanarDesign, ...] = planar_designs(self.J)

    @property
    def pool_size(self) -> int:
        return len(self.designs)

    def features(self, idx: NDArray[np.intp]) -> FloatArray:
        a = np.stack([self.designs[int(i)].link_lengths for i in idx])
        return np.concatenate([a, np.sort(a, axis=1)], axis=1) / max(float(np.abs(a).max()), 1e-300)

    def design_of(self, i: int) -> dict[str, Any]:
        d = self.designs[i]
        return {
            "number": d.number,
            "label": d.label,
            "columns": list(d.representative),
            "link_lengths": d.link_lengths.tolist(),
            "theta_deg": d.theta_deg.tolist(),
        }

    def _jacobian(self, i: int) -> NDArray[np.float64]:
        return apply_signed_permutation(self.J, self.designs[i].representative)

    def dh_of(self, i: int) -> DHTable:
        return planar_dh_from_jacobian(self._jacobian(i))

    def _analysis(self, i: int, seed: int, rung: int) -> tuple[float, float]:
        n_d, starts, cloud, rounds = self.RUNG_SETTINGS[rung]
        dh = self.dh_of(i)
        task = EngineTask(Kinematics(RobotModel.from_dh(dh, name=f"planar_{i}"), task="planar"))
        res = analyze_planar(
            task, dh.theta, distances=n_d, starts=starts, cloud_size=cloud,
            bisection_rounds=rounds, seed=seed,
        )  # fmt: skip
        motion = res.joint_motion_deg_per_m
        return res.ft_workspace_pct, math.nan if motion is None else motion

    def evaluate_index(
        self, idx: NDArray[np.intp], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        vals = np.full((len(idx), len(names)), np.nan)
        se = np.full_like(vals, np.nan)
        for r, i in enumerate(int(x) for x in idx):
            d = self.designs[i]
            ft = motion = math.nan
            if "ft" in names or "motion" in names:
                ft, motion = self._analysis(i, seed, rung)
            k = max(d.link_lengths.shape[0] - 2, 1)
            K = float(fault_tolerance_index(self._jacobian(i), k))
            table = {"ft": ft, "motion": motion, "reach": d.reach, "size": d.reach, "k-design": K}
            vals[r] = [table[nm] for nm in names]
            se[r] = [math.nan if nm in ("ft", "motion") else 0.0 for nm in names]
        return vals, se


class ColumnOrderFamily(PoolFamily):
    """The ``n!`` column orders of a ``6 x n`` revolute Jacobian as DH arms (Section 7.4.1).

    Objectives: ``reach`` the maximum reach ``R_max`` [m] (the sweep's cloud search, converged
    to 1e-9 at the default level), ``size`` the total link length ``sum(|a_i| + |d_i|)`` [m],
    ``k-design`` ``K`` of the Jacobian (equal for every order: a column order keeps every local
    property), and for 7 joints ``ft`` the fault-tolerant six-dimensional volume ``V_FT`` and
    ``ft3d`` the three-dimensional ``V_FT3d`` [% of their maxima] with their standard errors
    (Section 7.3.4, Algorithm B of ``ftd volumes``, ``K >= 0.2``). Fidelity levels set the reach
    search's cloud and candidates and the volumes' positions, orientations and clouds.
    """

    name = "column-orders"
    objective_names = ("reach", "size", "k-design", "ft", "ft3d")
    #: ``(cloud, candidates)`` of the reach search at each fidelity level.
    RUNG_SETTINGS: ClassVar[tuple[tuple[int, int], ...]] = ((512, 2), (2048, 6), (8192, 12))
    #: ``(points, n_orientations, n_cloud, fiber_starts, fiber_cloud)`` of the volumes.
    VOLUME_SETTINGS: ClassVar[tuple[tuple[int, int, int, int, int], ...]] = (
        (32, 4, 5000, 8, 5000),
        (128, 8, 20000, 32, 20000),
        (512, 8, 100000, 128, 200000),
    )
    rungs = len(RUNG_SETTINGS)
    default_rung = 1
    chunk = 16
    task = "full"
    halving_objectives = ("ft", "ft3d")

    def __init__(self, jacobian: str | ArrayLike | None = None) -> None:
        super().__init__(jacobian)
        self.Jrev, self.residual = nearest_revolute_jacobian(self.J)
        self.n = int(self.Jrev.shape[1])
        self.orders = np.array(list(column_orders(self.n)), dtype=np.intp)
        self.K = float(fault_tolerance_index(self.Jrev, 1))

    @property
    def pool_size(self) -> int:
        return len(self.orders)

    def features(self, idx: NDArray[np.intp]) -> FloatArray:
        P = self.orders[np.asarray(idx, dtype=np.intp)] - 1
        n = self.n
        parts = [
            _one_hot(P[:, :-1] * n + P[:, 1:], n * n),
            _one_hot(P[:, :1], n),
            _one_hot(P[:, -1:], n),
            _one_hot(P[:, :1] * n + P[:, 1:2], n * n),
            _one_hot(P[:, -2:-1] * n + P[:, -1:], n * n),
        ]
        if n <= 7:  # triples (the DH offsets d_i depend on three consecutive axes)
            parts.append(_one_hot((P[:, :-2] * n + P[:, 1:-1]) * n + P[:, 2:], n**3))
        return np.concatenate(parts, axis=1)

    def design_of(self, i: int) -> dict[str, Any]:
        return {"order": [int(c) for c in self.orders[i]]}

    def dh_of(self, i: int) -> DHTable:
        return dh_from_jacobian(self.Jrev, columns=[int(c) for c in self.orders[i]], exact=True).dh

    def evaluate_index(
        self, idx: NDArray[np.intp], names: tuple[str, ...], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        tables = [self.dh_of(int(i)) for i in idx]
        params = np.stack([np.stack([t.alpha, t.a, t.d]) for t in tables])
        table: dict[str, FloatArray | float] = {
            "size": np.abs(params[:, 1]).sum(-1) + np.abs(params[:, 2]).sum(-1),
            "k-design": np.full(len(tables), self.K),
        }
        if "reach" in names:
            cloud, candidates = self.RUNG_SETTINGS[rung]
            R, _q = max_reach_chunk(params, reach_cloud(self.n, cloud, seed), candidates=candidates)
            table["reach"] = np.asarray(R, dtype=np.float64)
        vals = np.zeros((len(tables), len(names)))
        se = np.zeros_like(vals)
        if "ft" in names or "ft3d" in names:
            pct, hw = self._volumes(tables, seed, rung)
            for key, col in (("ft", 0), ("ft3d", 1)):
                table[key], table[key + "_se"] = pct[:, col], hw[:, col] / _Z95
        for j, nm in enumerate(names):
            vals[:, j] = table[nm]
            se[:, j] = table.get(nm + "_se", 0.0)
        return vals, se

    def _volumes(
        self, tables: list[DHTable], seed: int, rung: int
    ) -> tuple[FloatArray, FloatArray]:
        """``V_FT`` and ``V_FT3d`` [%] and their 95 % half-widths, ``(len(tables), 2)`` each."""
        points, n_o, cloud, f_starts, f_cloud = self.VOLUME_SETTINGS[rung]
        pct, hw = np.zeros((len(tables), 2)), np.zeros((len(tables), 2))
        for r, t in enumerate(tables):
            ctx = prepare_volumes(
                RobotModel.from_dh(t, name="column_order"), n_orientations=n_o, n_cloud=cloud,
                fiber_starts=f_starts, fiber_cloud=f_cloud, chunk_points=32, seed=seed,
            )  # fmt: skip
            res = deque(iter_volumes(ctx, points=points), maxlen=1)[0]
            pct[r] = res.pct["V_FT"], res.pct["V_FT3d"]
            hw[r] = res.ci95_pct["V_FT"], res.ci95_pct["V_FT3d"]
        return pct, hw
