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
    EXIT_TERMINATED,
    HardwareError,
    InternalError,
    InvalidInputError,
    Terminated,
    YoriError,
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
    p.add_argument(
        "--live",
        action="store_true",
        help="serve the log's channels over Foxglove's WebSocket protocol on localhost",
    )
    p.add_argument("--port", type=int, default=8765, help="--live: port (default 8765, 0: any)")
    p.add_argument("--skip-check", action="store_true", help="do not plan every step before moving")
    p.add_argument("--quiet", action="store_true", help="no progress display, only the summary")
    p.add_argument(
        "--json", action="store_true", help="events and the summary as JSON lines (for scripts)"
    )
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


LOG_QUEUE = 8192
"""On real hardware the log is written by a thread that may fall behind by this many messages
(about 3 s at 1 kHz) before it drops samples (the report's ``log_dropped_samples``), so a slow
disk never stalls a control tick. Simulated and emulated runs write synchronously: with the GIL
the thread only adds switching (docs/performance.md)."""


def shown(text: object) -> str:
    from yori.telemetry.text import shown as escape  # lazy: start-up stays fast

    return escape(text)


def _check_options(args: argparse.Namespace) -> list[Any]:
    """Every option that can be checked before anything is planned or any file is touched."""
    from yori.commands._execute_backends import check_backend_options
    from yori.telemetry.ownership import check_log_path

    if not args.file.is_file():  # a folder, a FIFO or a device is never a recipe
        what = "does not exist" if not args.file.exists() else "is not a regular file"
        raise InvalidInputError(f"{args.file}: {what}; give a recipe file (kind: recipe)")
    drills = check_backend_options(args)
    if args.record is not None:
        check_log_path(args.record, [args.file])
    if args.video is not None and args.backend != "sim":
        raise InvalidInputError("--video renders the MuJoCo kitchen: use it with --backend sim")
    return drills


def _static_checks(plan: Any) -> None:
    """The ``static`` level's plan checks (resources, tool state, waits): exit 2 on an error."""
    from yori.engine.validation.static_checks import static_checks
    from yori.schemas.diagnostics import DiagnosticsError, Severity

    errors = [d for d in static_checks(plan) if d.severity is Severity.ERROR]
    if errors:
        raise DiagnosticsError(tuple(errors))


def _run(args: argparse.Namespace) -> int:
    from yori.telemetry.ownership import LogClaim, check_log_path

    drills = _check_options(args)
    if args.video:  # offscreen rendering needs its GL platform chosen before MuJoCo loads
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from yori.engine.cell import Cell

    cell = Cell.from_recipe(args.file)
    if cell.plan.kind != "recipe":
        raise InvalidInputError(
            f"{args.file} is a {cell.plan.kind} file, not a recipe: execute runs a recipe "
            "(kind: recipe); a motion runs from a recipe step's use:"
        )
    _static_checks(cell.plan)
    log_path = args.record or Path("runs") / f"{cell.plan.name}.mcap"
    check_log_path(log_path, [Path(f) for f in cell.plan.files])
    claim = LogClaim(log_path).acquire()  # a second run on this path is refused now
    try:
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
        if not (args.quiet or args.json) and estimate is not None:
            steps = sum(1 for _ in cell.plan.skill_calls())
            print(f"{shown(cell.plan.name)}: {steps} steps, about {estimate:.0f} s planned")
        return _execute(args, cell, claim, drills, estimate, predicted)
    finally:
        claim.release()


def _execute(
    args: argparse.Namespace,
    cell: Any,
    claim: Any,
    drills: list[Any],
    estimate: float | None,
    predicted: Any,
) -> int:
    """Run with the log open; the report beside the log is written on every end.

    Long because every way a run can end (completed, interrupted, terminated, a start-up
    fault) writes its report in the same place, around one log."""
    from yori.commands._execute_backends import (
        bus_report,
        drill_report,
        make_backend,
        stop_after_startup_fault,
    )
    from yori.robot.description import load_description
    from yori.telemetry.ownership import write_text_atomic
    from yori.telemetry.scene import cell_scene
    from yori.telemetry.video import VideoRecorder
    from yori.telemetry.writer import RunLog

    log_path = claim.path
    report_path = log_path.with_suffix(".report.json")
    report: dict[str, Any] = {}

    from yori.commands._progress import EventTee, Progress, choose_mode

    steps = sum(1 for _ in cell.plan.skill_calls())
    display = Progress(choose_mode(args.quiet, args.json), estimate, steps)
    import contextlib

    stack = contextlib.ExitStack()
    try:
        hardware = args.backend == "bear" and not args.emulate  # paced by the clock
        queue = LOG_QUEUE if hardware else 0
        scene = cell_scene(cell.layout, load_description())
        live = _live(args)
        stack.callback(lambda: live.close() if live is not None else None)
        with RunLog(
            log_path, cell.robot.joint_names, claim=claim, queue_size=queue, scene=scene, live=live
        ) as log:
            log.metadata(recipe=str(args.file), backend=args.backend)
            backend = make_backend(args, cell, drills)
            video = VideoRecorder(args.video) if args.video else None
            try:
                result = cell.execute(
                    backend,
                    observers=(video,) if video else (),
                    log=EventTee(log, display),
                    realtime=args.realtime or (args.backend == "bear" and not args.emulate),
                    fast_forward=not args.no_fast_forward,
                    estimate=estimate,
                    progress=display.lines,
                    predicted=predicted,
                )
            except KeyboardInterrupt as exc:  # SIGINT; SIGTERM/SIGHUP (Terminated)
                status = "terminated" if isinstance(exc, Terminated) else "interrupted"
                report = _abort_report(cell, log, status, str(exc) or "interrupted by SIGINT")
                report.update(buses=bus_report(backend), drills=drill_report(drills, log.t))
                log.report(report)
                print(f"{status}: robot in damping, log {log_path}", file=sys.stderr)
                return EXIT_TERMINATED if status == "terminated" else EXIT_INTERRUPTED
            except YoriError as exc:  # a start-up fault (bus missing, enable refused), ...
                if getattr(backend, "drivers", None):
                    log.event("safe_stop", message=f"start-up fault: {exc}")
                    stop_after_startup_fault(backend, str(exc))
                report = _error_report(cell, log, exc)
                report.update(buses=bus_report(backend), drills=drill_report(drills, log.t))
                log.report(report)
                raise
            finally:
                display.close()
                if video is not None:
                    video.close()
            report = _report(cell, result, log_path)
            report.update(buses=bus_report(backend), drills=drill_report(drills, result.duration))
            log.report(report)
    finally:
        stack.close()
        if report:
            write_text_atomic(report_path, json.dumps(report, indent=2))
    if display.mode == "json":
        display.summary(
            {
                "status": result.status,
                "reason": result.reason,
                "simulated_s": result.duration,
                "wall_s": result.wall_time,
                "log": str(log_path),
                "report": str(report_path),
            }
        )
        return _exit_code(result, report)
    return _summary(cell, result, report, log_path, report_path)


def _live(args: argparse.Namespace) -> Any:
    """The Foxglove WebSocket server of ``--live`` (None without it)."""
    if not args.live:
        return None
    from yori.telemetry.live import LiveView

    try:
        live = LiveView(port=args.port)
    except Exception as exc:  # the SDK's server error (port in use, ...): say what to change
        raise InvalidInputError(f"--live: cannot serve on port {args.port}: {exc}") from exc
    print(
        f"live: ws://127.0.0.1:{live.port} (Foxglove: Open connection > Foxglove WebSocket)",
        file=sys.stderr,
        flush=True,
    )
    return live


def _exit_code(result: Any, report: dict[str, Any]) -> int:
    silent = [d for d in report.get("drills", ()) if not d["fired"]]
    code = {"completed": EXIT_OK, "failed": EXIT_RUNTIME, "faulted": EXIT_FAULT}.get(
        result.status, EXIT_RUNTIME
    )
    return EXIT_RUNTIME if silent and code == EXIT_OK else code


def _summary(cell: Any, result: Any, report: dict[str, Any], log: Path, path: Path) -> int:
    print(
        f"{shown(cell.plan.name)}: {result.status} after {result.duration:.2f} s simulated "
        f"({result.wall_time:.1f} s wall, {result.duration / max(result.wall_time, 1e-9):.2f}x real time)"
    )
    if result.reason:
        print(f"reason: {shown(result.reason)}")
    print(f"log: {log}\nreport: {path}")
    silent = [d for d in report.get("drills", ()) if not d["fired"]]
    for d in silent:
        print(f"drill {d['drill']} did not fire: {d['reason']}", file=sys.stderr)
    return _exit_code(result, report)


def _abort_report(cell: Any, log: Any, status: str, reason: str) -> dict[str, Any]:
    """The report of a run that ended early (interrupt, start-up fault, error)."""
    return {
        "recipe": cell.plan.name,
        "status": status,
        "reason": reason,
        "simulated_s": log.t,
        "wall_s": None,
        "max_tracking_error_rad": None,
        "log": str(log.path),
        "steps": [],
    }


def _error_report(cell: Any, log: Any, exc: YoriError) -> dict[str, Any]:
    """A start-up fault gets a ``/faults`` record and a faulted ``run_finished`` in the log."""
    from yori.hardware.backend import BackendFault

    faulted = isinstance(exc, HardwareError)
    status = "faulted" if faulted else "error"
    reason = str(exc)
    if faulted:
        log.fault(log.t, BackendFault(None, reason, "startup"))
    if not log.finished_run:
        log.event(
            "run_finished",
            message=f"{status}: {reason}",
            details={"status": status, "reason": reason},
        )
    return _abort_report(cell, log, status, reason)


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
