"""``yori-cli log``: summarise and plot a run's MCAP log.

Usage::

    yori-cli log info runs/steak_frites.mcap [--json]
    yori-cli log plot runs/steak_frites.mcap [--out plots/]
    yori-cli log render runs/steak_frites.mcap [--at 12.5] [--out cell.png]

``info`` prints the duration, every channel with its message count and rate, each step with
its outcome, duration and recipe position, the faults, whether every joint stayed within its
limits (robot description) and the final status. It also reads a log whose writer was killed
(up to its last flushed chunk) and says so. ``plot`` writes ``run.png`` and one PNG per step
(joint positions and torques) into ``--out`` (default: ``<LOG>_plots/`` beside the log).
``render`` draws the cell (robot, modules, tools, objects) at run time ``--at`` from the log's
``/scene`` and ``/tf``, as Foxglove's 3D panel shows them.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

__all__ = ["INFO_TOPICS", "register"]

INFO_TOPICS = frozenset(
    {
        "/run",
        "/events",
        "/faults",
        "/report",
        "/joint_states",
        "/joint_states/block",
        "/joint_commands/block",
    }
)
"""What ``info`` decodes (steps, faults, status, the joint-limit check); every other channel is
only counted from its records' log times, so a whole-dish log is summarised in about a second."""


def register(sub: Any) -> None:
    p = sub.add_parser("log", help="summarise or plot a run log (MCAP)")
    lsub = p.add_subparsers(dest="log_command", metavar="LOG_COMMAND")
    lsub.required = True

    info = lsub.add_parser("info", help="duration, channels, steps, faults, limits, status")
    info.add_argument("log", type=Path, metavar="LOG", help="the .mcap file of a run")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(func=_info)

    plot = lsub.add_parser("plot", help="PNG plots of joint positions and torques per step")
    plot.add_argument("log", type=Path, metavar="LOG", help="the .mcap file of a run")
    plot.add_argument("--out", type=Path, help="output folder (default: <LOG>_plots/)")
    plot.add_argument("--dpi", type=int, default=100, help="resolution (default 100)")
    plot.set_defaults(func=_plot)

    render = lsub.add_parser("render", help="PNG of the cell in 3D from the log's /scene and /tf")
    render.add_argument("log", type=Path, metavar="LOG", help="the .mcap file of a run")
    render.add_argument("--at", type=float, default=0.0, help="run time, s (default 0)")
    render.add_argument("--out", type=Path, help="PNG path (default: <LOG>_cell.png)")
    render.set_defaults(func=_render)


def _render(args: argparse.Namespace) -> int:
    from yori.telemetry.reader import check_regular
    from yori.telemetry.scene_render import render_scene

    check_regular(args.log)
    out = args.out if args.out is not None else args.log.with_name(args.log.stem + "_cell.png")
    print(render_scene(args.log, args.at, out))
    return 0


def _info(args: argparse.Namespace) -> int:
    from yori.robot.description import load_description
    from yori.telemetry.reader import read_log
    from yori.telemetry.summary import format_summary, summarize

    summary = summarize(read_log(args.log, topics=INFO_TOPICS), load_description())
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_summary(summary))
    return 0


def _plot(args: argparse.Namespace) -> int:
    from yori.robot.description import load_description
    from yori.telemetry.plot import plot_log
    from yori.telemetry.reader import read_log

    log = read_log(args.log)
    out = args.out if args.out is not None else args.log.with_name(args.log.stem + "_plots")
    paths = plot_log(log, out, description=load_description(), dpi=args.dpi)
    for path in paths:
        print(path)
    return 0
