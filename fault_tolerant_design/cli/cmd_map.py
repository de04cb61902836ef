"""``ftd map ROBOT``: where in the workspace an arm stays fault tolerant, voxel by voxel.

``ftd map ROBOT [--task position|full] [--resolution M] [--orientations N] [--failures K]
[--k-threshold G] [--out FILE.h5|FILE.npz ...] [--plot FILE.png] [--seed S] [--json]
[--workers N | --scheduler ADDRESS] [--checkpoint DIR | --resume DIR]``. Every output path is
checked before any work; the grid's size is checked before any cloud is drawn.

``--json`` prints one object with ``robot``, ``task``, ``resolution``, ``n_voxels``,
``n_reachable``, ``fault_tolerant_fraction`` (``value``, ``se``, ``discretisation_bound``),
``worst_joint_counts`` (joint name -> voxels), ``seed``, ``files`` (paths written), then the
totals and the metadata. Ctrl-C prints the map of the chunks finished so far, labelled partial
(no files are written for a partial map).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from fault_tolerant_design.errors import InvalidArgumentError

from .common import add_seed_option, nonnegative_float, positive_float, positive_int
from .execution_options import (
    add_execution_options,
    execution_config,
    execution_progress,
    finish_estimate,
    last_until_interrupt,
)
from .limit_options import add_limit_options, apply_limit_options

if TYPE_CHECKING:
    from fault_tolerant_design.analysis.maps.result import FaultToleranceMap

_FORMATS = {".h5": "hdf5", ".hdf5": "hdf5", ".npz": "npz"}


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "map",
        help="fault-tolerance map of an arm's workspace on a voxel grid (HDF5 / .npz)",
        description="Per voxel of the reachable workspace: reachable or not, the best K over "
        "the configurations at its centre (full task: over the self-motion manifolds of N "
        "sampled orientations, and the reachability index D), the worst joint and a witness "
        "configuration. Writes HDF5 in reuleaux's layout and .npz. Seeded.",
    )
    p.add_argument(
        "robot", metavar="ROBOT", help="catalog name, URDF file or example-robot-data name"
    )
    p.add_argument("--task", choices=("position", "full"), default="position",
                   help="position (3 rows) or full pose (6 rows, 6- and 7-joint arms; default position)")  # fmt: skip
    p.add_argument("--resolution", type=positive_float, default=0.05, metavar="M",
                   help="voxel edge [m] (default 0.05)")  # fmt: skip
    p.add_argument("--orientations", type=positive_int, default=8, metavar="N",
                   help="orientations sampled per voxel, full task (default 8)")  # fmt: skip
    p.add_argument("--failures", type=positive_int, default=1, metavar="K",
                   help="simultaneously locked joints (default 1; at most the redundancy)")  # fmt: skip
    p.add_argument("--k-threshold", type=nonnegative_float, default=None, metavar="G",
                   help="a voxel is fault tolerant when its best K >= G (default 0.45 for the "
                   "position task as `ftd workspace`, 0.2 for the full task as `ftd volumes`)")  # fmt: skip
    p.add_argument("--out", action="append", default=[], metavar="FILE",
                   help="write the map: FILE.h5 (HDF5, reuleaux's layout) or FILE.npz; repeatable")  # fmt: skip
    p.add_argument("--plot", default=None, metavar="FILE.png",
                   help="draw the slices through the origin (matplotlib)")  # fmt: skip
    _add_search_options(p)
    add_seed_option(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    add_limit_options(p)
    add_execution_options(p)
    p.set_defaults(func=run)


def _add_search_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--effort", type=positive_int, default=1, metavar="E",
                   help="effort multiplier of the searches (default 1)")  # fmt: skip
    p.add_argument("--cloud", type=positive_int, default=200_000, metavar="M",
                   help="random configurations for seeds and R_max (default 200000)")  # fmt: skip
    p.add_argument("--fiber-cloud", type=positive_int, default=1_000_000, metavar="F",
                   help="configurations of the fiber search (full task; position task of 5+ joints; default 1000000)")  # fmt: skip
    p.add_argument("--fiber-starts", type=positive_int, default=128, metavar="S",
                   help="fiber-search seeds per voxel (default 128)")  # fmt: skip
    p.add_argument("--chunk-size", type=positive_int, default=None, metavar="V",
                   help="voxels per chunk (default 256; 32 for the full task of 7 joints, 128 for the fiber search)")  # fmt: skip


def _check_outputs(args: argparse.Namespace) -> list[tuple[str, str]]:
    """``(path, format)`` of every ``--out`` and the ``--plot`` path, checked before any work.

    Raises:
        InvalidArgumentError: On an unknown extension or the same path twice.
        InputFileError: If a path cannot be written.
    """
    from pathlib import Path

    from fault_tolerant_design.io import check_output_file

    outs = []
    for path in args.out:
        fmt = _FORMATS.get(Path(path).suffix.lower())
        if fmt is None:
            raise InvalidArgumentError(
                f"--out {path!r}: unknown format; valid extensions: {', '.join(_FORMATS)}", path
            )
        check_output_file(path, "--out")
        outs.append((path, fmt))
    if args.plot is not None:
        check_output_file(args.plot, "--plot")
    paths = [p for p, _ in outs] + ([args.plot] if args.plot else [])
    if len(set(paths)) != len(paths):
        raise InvalidArgumentError(f"the same output path is given twice: {paths}", paths)
    return outs


def summary(m: FaultToleranceMap, files: list[str]) -> str:
    """Human-readable lines for a map."""
    t = m.totals()
    state = "" if m.complete else "  (PARTIAL: interrupted)"
    lines = [
        f"fault-tolerance map of {m.robot}, {m.task} task{state}",
        f"  grid {'x'.join(map(str, m.grid.shape))} of {m.resolution:g} m voxels "
        f"(R_max = {m.R_max:.3f} m); K >= {m.k_threshold:g}, {m.failures} locked joint(s)",
        f"  reachable {t.n_reachable} voxels, V_r = {t.V_r:.4g} m^3; fault tolerant "
        f"{100 * t.fault_tolerant_fraction:.1f} +- {100 * t.se:.1f} % (discretisation; "
        f"worst case {100 * t.discretisation_bound:.1f} %)",
    ]
    if m.task == "full":
        lines.append(
            f"  V_6d = {t.V_6d:.4g} +- {t.V_6d_se:.2g}, V_FT = {t.V_FT:.4g} +- {t.V_FT_se:.2g} "
            f"m^3 rad^3 ({m.n_orientations} orientations per voxel)"
        )
    counts = m.worst_joint_counts()
    if counts:
        lines.append("  worst joint: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    lines.append(
        f"  seed {m.seed}, {m.seconds:.1f} s" + (f"; wrote {', '.join(files)}" if files else "")
    )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.analysis.maps.run import iter_map, prepare_map
    from fault_tolerant_design.engine.loading import load_robot

    outs = _check_outputs(args)
    config = execution_config(args)
    robot = apply_limit_options(load_robot(args.robot), args)  # bad robots fail here, first
    ctx = prepare_map(
        robot, task=args.task, resolution=args.resolution, n_orientations=args.orientations,
        failures=args.failures, k_threshold=args.k_threshold, effort=args.effort,
        n_cloud=args.cloud, fiber_cloud=args.fiber_cloud, fiber_starts=args.fiber_starts,
        chunk_size=args.chunk_size, seed=args.seed,
    )  # fmt: skip
    with execution_progress(len(ctx.candidates), "map voxels") as monitor:
        drained = last_until_interrupt(iter_map(ctx, execution=config, monitor=monitor))

    def show(m: FaultToleranceMap) -> dict[str, object] | str:
        files: list[str] = []
        if m.complete:
            for path, fmt in outs:
                files.append(m.to_hdf5(path) if fmt == "hdf5" else m.to_npz(path))
            if args.plot is not None:
                from fault_tolerant_design.report.figures_maps import plot_map_slices

                files.append(str(plot_map_slices(m, args.plot, title=args.robot)))
        return m.to_dict(files) if args.json else summary(m, files)

    return finish_estimate(
        "map",
        drained,
        show,
        done=lambda m: f"{int(m.evaluated.sum())} of {len(ctx.candidates)} voxels",
    )
