"""``yori-cli execute``: run a dish in the MuJoCo kitchen, write the MCAP log and a report.

Usage::

    yori-cli execute recipes/steak_frites.yaml [--record runs/steak.mcap] [--realtime]

Before anything moves, every step is planned (IK and trajectories, the ``kinematic`` level of
``yori-cli validate``); an infeasible step stops the run with exit code 3 and a report naming
step, arm and residual -- never a half-executed motion. During the run a progress line is
printed per step. Exit codes: 0 completed, 1 a step failed (the robot holds, safe), 3
infeasible plan, 4 fault (damping stop), 130 interrupted (damping stop, log closed).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from yori.exceptions import (
    EXIT_FAULT,
    EXIT_INFEASIBLE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_RUNTIME,
    InternalError,
)

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("execute", help="run a recipe (default: MuJoCo simulation) with an MCAP log")
    p.add_argument("file", type=Path, help="recipe file")
    p.add_argument(
        "--backend",
        choices=("sim", "bear"),
        default="sim",
        help="sim: MuJoCo kitchen; bear: BEAR actuators on CAN-FD",
    )
    p.add_argument(
        "--emulate",
        action="store_true",
        help="bear: emulated actuators with the MuJoCo kitchen behind them",
    )
    p.add_argument(
        "--interface", default="socketcan", help="bear: python-can interface (socketcan, pcan, ...)"
    )
    p.add_argument(
        "--channel", default="can0,can1,can2", help="bear: waist,left,right bus channels"
    )
    p.add_argument(
        "--inject",
        action="append",
        metavar="FAULT",
        help="bear --emulate: fault drill (silent:ID@T, drop:P, busoff@N)",
    )
    p.add_argument(
        "--no-fast-forward", action="store_true", help="sim: step the physics through waits too"
    )
    p.add_argument("--record", type=Path, help="MCAP log path (default runs/<recipe>.mcap)")
    p.add_argument(
        "--video", type=Path, help="sim: render an MP4 of the run offscreen (MUJOCO_GL=egl)"
    )
    p.add_argument("--realtime", action="store_true", help="pace the simulation to wall time")
    p.add_argument("--skip-check", action="store_true", help="do not plan every step before moving")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_run)


def _print_infeasible(problems: list[Any]) -> None:
    from yori.engine.cell import SkippedStep

    failed = 0
    for step in problems:
        skipped = isinstance(step.error, SkippedStep)
        failed += not skipped
        tag = "note[K002]" if skipped else "error[K001]"
        print(
            f"{step.call.pos}: {tag}: {step.call.skill} ({'/'.join(step.call.arms) or '-'}): {step.error}",
            file=sys.stderr,
        )
    print(f"refusing to execute: {failed} infeasible step(s); nothing moved", file=sys.stderr)


def _run(args: argparse.Namespace) -> int:
    if args.video:  # offscreen rendering needs its GL platform chosen before MuJoCo loads
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from yori.commands._execute_backends import make_backend
    from yori.engine.cell import Cell
    from yori.telemetry.video import VideoRecorder
    from yori.telemetry.writer import RunLog

    cell = Cell.from_recipe(args.file)
    estimate = None
    predicted = None
    if not args.skip_check:
        predicted = cell.predict()
        bad = [s for s in predicted if s.error is not None]
        bug = next((s.error for s in bad if isinstance(s.error, InternalError)), None)
        if bug is not None:
            raise bug
        if bad:
            _print_infeasible(bad)
            return EXIT_INFEASIBLE
        # sequential sum: an upper bound (parallel branches overlap), fine for "remaining"
        estimate = sum(s.plan.duration for s in predicted if s.plan is not None)
    log_path = args.record or Path("runs") / f"{cell.plan.name}.mcap"
    log_path.parent.mkdir(parents=True, exist_ok=True)

    def progress(line: str) -> None:
        print(line, flush=True)

    if not args.quiet and estimate is not None:
        print(
            f"{cell.plan.name}: {sum(1 for _ in cell.plan.skill_calls())} steps, about {estimate:.0f} s planned"
        )
    with RunLog(log_path, cell.robot.joint_names) as log:
        log.metadata(recipe=str(args.file), backend=args.backend)
        video = VideoRecorder(args.video) if args.video else None
        try:
            result = cell.execute(
                make_backend(args, cell),
                observers=(video,) if video else (),
                log=log,
                realtime=args.realtime or (args.backend == "bear" and not args.emulate),
                fast_forward=not args.no_fast_forward,
                estimate=estimate,
                progress=None if args.quiet else progress,
                predicted=predicted,
            )
        except KeyboardInterrupt:
            print(f"interrupted: robot in damping, log {log_path}", file=sys.stderr)
            return EXIT_INTERRUPTED
        finally:
            if video is not None:
                video.close()
        report = _report(cell, result, log_path)
        log.report(report)
    report_path = log_path.with_suffix(".report.json")
    report_path.write_text(json.dumps(report, indent=2), encoding="utf-8")
    print(
        f"{cell.plan.name}: {result.status} after {result.duration:.2f} s simulated "
        f"({result.wall_time:.1f} s wall, {result.duration / max(result.wall_time, 1e-9):.2f}x real time)"
    )
    if result.reason:
        print(f"reason: {result.reason}")
    print(f"log: {log_path}\nreport: {report_path}")
    return {"completed": EXIT_OK, "failed": EXIT_RUNTIME, "faulted": EXIT_FAULT}.get(
        result.status, EXIT_RUNTIME
    )


def _report(cell: Any, result: Any, log_path: Path) -> dict[str, Any]:
    steps = []
    for step_id, node, outcome in result.outcomes:
        steps.append(
            {
                "step": step_id,
                "name": node.label,
                "where": str(node.pos),
                "status": str(outcome.status),
                "reason": outcome.reason,
                "started": outcome.started,
                "finished": outcome.finished,
                "margins": dict(outcome.margins),
            }
        )
    return {
        "recipe": cell.plan.name,
        "status": result.status,
        "reason": result.reason,
        "simulated_s": result.duration,
        "wall_s": result.wall_time,
        "max_tracking_error_rad": result.max_tracking_error,
        "log": str(log_path),
        "steps": steps,
    }
