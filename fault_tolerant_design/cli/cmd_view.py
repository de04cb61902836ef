"""``ftd view ROBOT [ROBOT ...] [--q ...] [--html FILE] [--highlight ...]``: arms in MeshCat.

Without ``--html`` a MeshCat server is started, its URL printed, and it serves until Ctrl-C or
SIGTERM (or SIGHUP); the server is shut down in every case. With ``--html`` one self-contained
HTML file is written atomically (no server).
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from collections.abc import Callable
from types import FrameType
from typing import TYPE_CHECKING, Any

from fault_tolerant_design.errors import InvalidArgumentError, ViewerError
from fault_tolerant_design.validation import MAX_JOINT_ANGLE

from .common import finite_numbers

if TYPE_CHECKING:  # pragma: no cover
    from fault_tolerant_design.viewer.scene import ArmViewer

_STOP_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


class _Stop(BaseException):  # like KeyboardInterrupt: not caught by `except Exception`
    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "view",
        help="show arms at a pose in MeshCat (live server or one offline HTML file)",
        description="Show one or several arms at a configuration in MeshCat: visual geometry, "
        "joint axes, tool frame, and (with --highlight critical) the joint(s) whose locking is "
        "worst at that pose (the critical failure sets of K, eq 5) in magenta. Several arms are "
        "laid out side by side. Without --html a MeshCat server serves until interrupted.",
    )
    p.add_argument(
        "robots",
        nargs="+",
        metavar="ROBOT",
        help="catalog name, URDF file or example-robot-data name",
    )
    p.add_argument(
        "--q",
        default="design",
        metavar="design|zero|LIST",
        help="configuration: design (default), zero, or comma-separated joint angles [rad]",
    )
    p.add_argument("--html", metavar="FILE", help="write one self-contained HTML file instead")
    p.add_argument(
        "--highlight",
        metavar="critical|JOINTS",
        help="highlight the critical joint(s) or the given 1-based joints, e.g. 1,3",
    )
    p.add_argument(
        "--task",
        choices=("full", "position", "planar"),
        default=None,
        help="task rows of the Jacobian for K (default: the robot's own task, from its sidecar; "
        "full when it has none)",
    )
    p.add_argument(
        "--allow-external-meshes",
        action="store_true",
        help="embed mesh files a URDF names outside its own folder and package folders "
        "(default: refuse them, so a URDF cannot copy other files into the page)",
    )
    p.add_argument(
        "--map",
        metavar="FILE",
        default=None,
        help="draw a fault-tolerance map (`ftd map --out FILE.h5|.npz`) around the arm",
    )
    p.add_argument(
        "--map-color",
        choices=("k", "worst"),
        default="k",
        help="colour the map's voxels by fault tolerance (default) or by the worst joint",
    )
    p.add_argument(
        "--port",
        type=int,
        default=7000,
        help="web port of the live viewer; the next free one is used if busy (default 7000)",
    )
    p.set_defaults(func=run)


def _parse_q(text: str) -> Any:
    t = text.strip()
    if t in ("design", "zero"):
        return t
    hint = "; give design, zero or comma-separated joint angles [rad]"
    vals = finite_numbers(t.split(","), f"--q {text!r}", hint)
    bad = [v for v in vals if abs(v) > MAX_JOINT_ANGLE]
    if bad:
        raise InvalidArgumentError(
            f"--q {text!r}: {bad[0]!r} is not a joint angle within +-{MAX_JOINT_ANGLE:g} rad", text
        )
    return vals


def _summary(viewer: Any) -> list[str]:
    lines = []
    for pose, off in zip(viewer.poses, viewer.offsets, strict=True):
        q = ", ".join(f"{v:.4g}" for v in pose.q)
        k = "K undefined (not redundant)" if pose.K is None else f"K = {pose.K:.6g}"
        crit = "; ".join(",".join(map(str, fs)) for fs in pose.critical) or "-"
        hl = ",".join(map(str, pose.highlight)) or "none"
        lines.append(
            f"  {pose.robot.name}: q = [{q}] rad, {pose.task} task, {k}, critical {crit}, "
            f"highlighted {hl}, at ({off[0]:.3g}, {off[1]:.3g}) m"
        )
    return lines


def _raise_stop(signum: int, frame: FrameType | None) -> None:
    raise _Stop(signum)


def _map_summary(m: Any, drawn: int) -> str:
    t = m.totals()
    return (
        f"  map: {drawn} reachable voxels of {m.resolution:g} m ({m.task} task), fault tolerant "
        f"{100 * t.fault_tolerant_fraction:.1f} % (K >= {m.k_threshold:g})"
    )


def _run_map(args: argparse.Namespace) -> int | None:
    """``--map FILE``: one arm with the map's voxels (offline with ``--html``); ``None`` if absent."""
    if args.map is None:
        return None
    from fault_tolerant_design.analysis.maps.result import FaultToleranceMap
    from fault_tolerant_design.viewer.map_layer import show_map, write_map_html

    if len(args.robots) != 1 or args.q != "design" or args.highlight is not None:
        raise InvalidArgumentError(
            "--map draws one arm at its design pose: give one ROBOT and no --q or --highlight",
            args.robots,
        )
    m = FaultToleranceMap.read(args.map)
    if args.html is not None:
        from fault_tolerant_design.io import check_output_file

        check_output_file(args.html, "--html")
        viewer = write_map_html(args.robots[0], m, args.html, color=args.map_color)
        print(f"wrote {args.html} (renders offline)")
        print("\n".join([*_summary(viewer), _map_summary(m, int(m.reachable.sum()))]))
        return 0
    return _serve(args, lambda: show_map(args.robots[0], m, color=args.map_color, port=args.port))


def run(args: argparse.Namespace) -> int:
    from fault_tolerant_design.viewer.pose import parse_highlight
    from fault_tolerant_design.viewer.scene import show_arms, write_arms_html

    status = _run_map(args)
    if status is not None:
        return status
    q = _parse_q(args.q)
    highlight = parse_highlight(args.highlight)
    if args.html is not None:
        from fault_tolerant_design.io import check_output_file

        check_output_file(args.html, "--html")
        written = write_arms_html(
            args.robots,
            args.html,
            q,
            highlight=highlight,
            task=args.task,
            allow_external_meshes=args.allow_external_meshes,
        )
        print(f"wrote {args.html} ({len(written.poses)} arm(s), renders offline)")
        print("\n".join(_summary(written)))
        return 0
    return _serve(
        args,
        lambda: show_arms(
            args.robots,
            q,
            highlight=highlight,
            task=args.task,
            port=args.port,
            allow_external_meshes=args.allow_external_meshes,
        ),
    )


def _serve(args: argparse.Namespace, start: Callable[[], ArmViewer]) -> int:
    """Start the live viewer with ``start()`` and serve until a stop signal; the exit status."""
    if not 1 <= args.port <= 65535:
        raise InvalidArgumentError(f"--port {args.port} is not in 1..65535", args.port)
    old = {s: signal.signal(s, _raise_stop) for s in _STOP_SIGNALS}
    # a shell starts background jobs with SIGINT ignored; serving "until interrupted" needs it
    old[signal.SIGINT] = signal.signal(signal.SIGINT, signal.default_int_handler)
    viewer: ArmViewer | None = None
    try:
        viewer = start()
        if viewer.port != args.port:
            print(
                f"ftd view: port {args.port} is in use; serving on {viewer.port}", file=sys.stderr
            )
        print(f"MeshCat viewer: {viewer.url}  (Ctrl-C to stop)")
        print("\n".join(_summary(viewer)), flush=True)
        while viewer.live:
            time.sleep(0.25)
        raise ViewerError("the MeshCat server exited unexpectedly", viewer.server_pid)
    except KeyboardInterrupt:
        status = 130
    except _Stop as stop:
        status = 128 + stop.signum
    finally:
        if viewer is not None:
            # no second signal may interrupt the shutdown
            blocked = {signal.SIGINT, *_STOP_SIGNALS}
            mask = signal.pthread_sigmask(signal.SIG_BLOCK, blocked)
            try:
                viewer.close()
            finally:
                for s, h in old.items():
                    signal.signal(s, h)
                signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        else:
            for s, h in old.items():
                signal.signal(s, h)
    print("ftd view: MeshCat server stopped", file=sys.stderr)
    return status
