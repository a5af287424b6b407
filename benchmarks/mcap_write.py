"""Throughput of the MCAP run log: write and read back 1 kHz joint states (+ commands, poses).

Usage::

    python benchmarks/mcap_write.py [--seconds 60] [--repeat 3]

Simulates ``--seconds`` of a run on the 11-joint robot: every 1 ms tick a joint state and a
joint command (with targets, gains and applied torque), both tool poses at 100 Hz, and (where
the writer has them) the cell's 3D scene and ``/tf`` at 30 Hz, as ``yori-cli execute`` logs,
then reads the file back with :func:`yori.telemetry.read_log` and summarises it as ``yori-cli
log info`` does. One row per writer setting (compression, significant digits), best of
``--repeat`` runs: messages written, write time, the logging cost per 1 ms control tick (the
same loop without logging subtracted; wall time, and CPU time of all the process's threads, the
figure to compare on a loaded machine), file size, MB per minute of run, read-back and info time.
Run it against an older checkout (``PYTHONPATH=old/src``) for a before/after table.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from yori.hardware.backend import JointCommand, JointState
from yori.robot.description import load_description
from yori.telemetry import RunLog, read_log

SETTINGS = (("zstd", 17), ("zstd", 9), ("lz4", 9))


def _loop(log: RunLog | None, ticks: int, n: int) -> None:
    phase = np.arange(n, dtype=float)
    kp, kd = np.full(n, 50.0), np.full(n, 2.0)
    T = np.eye(4)
    for k in range(ticks):
        t = k * 1e-3
        q = 0.5 * np.sin(t + phase)
        dq = 0.5 * np.cos(t + phase)
        tau = 3.0 * np.sin(2.0 * t + phase)
        state = JointState(t, q, dq, tau)
        cmd = JointCommand(tau_ff=tau, q=q, dq=dq, kp=kp, kd=kd)
        T[:3, 3] = q[:3]
        if log is not None:
            log.joint_state(state)
            log.joint_command(t, cmd, applied=tau)
            log.tool_pose("left", t, T)
            log.tool_pose("right", t, T)


def _scene() -> dict[str, object]:
    """``scene=`` of the writers that log the 3D cell; nothing for older ones."""
    try:
        from yori.kitchen.loader import load_default_layout
        from yori.telemetry.scene import cell_scene
    except ImportError:
        return {}
    return {"scene": cell_scene(load_default_layout(), load_description())}


def _write(path: Path, ticks: int, compression: str, digits: int) -> tuple[int, float, float]:
    """Messages written, wall and CPU seconds (every thread of the process)."""
    names = load_description().joint_names
    extra = _scene()
    start, cpu = time.perf_counter(), time.process_time()
    with RunLog(path, names, start_ns=0, compression=compression, digits=digits, **extra) as log:  # type: ignore[arg-type]
        log.metadata(backend="benchmark", git_sha="")
        log.event("run_started", 0.0)
        _loop(log, ticks, len(names))
        log.event("run_finished", ticks * 1e-3, details={"status": "succeeded"})
        count = sum(log.counts.values())
    return count, time.perf_counter() - start, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds at 1 kHz")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = parser.parse_args()
    ticks = round(args.seconds * 1000)
    n = len(load_description().joint_names)
    loops = [_timed_loop(ticks, n) for _ in range(args.repeat)]
    base, base_cpu = min(w for w, _ in loops), min(c for _, c in loops)
    print(
        f"simulated {args.seconds:g} s at 1 kHz, {n} joints: state + command per tick, 2 poses at 100 Hz"
    )
    print(f"data generation alone: {base / ticks * 1e6:.1f} us/tick (subtracted below)")
    print(
        f"{'compression':>11s} {'digits':>6s} {'messages':>9s} {'write s':>8s} {'msg/s':>8s} "
        f"{'log us/tick':>11s} {'cpu us/tick':>11s} {'x realtime':>10s} {'MB':>7s} "
        f"{'MB/min':>7s} {'read s':>7s} {'info s':>7s}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        for compression, digits in SETTINGS:
            path = Path(tmp) / f"bench_{compression}_{digits}.mcap"
            runs = [_write(path, ticks, compression, digits) for _ in range(args.repeat)]
            count, wall, _ = min(runs, key=lambda r: r[1])
            cpu = min(r[2] for r in runs)
            size = path.stat().st_size
            t0 = time.perf_counter()
            data = read_log(path)
            read_s = time.perf_counter() - t0
            info_s = _info(path)
            if not data.complete or len(data.joints) != ticks:
                raise SystemExit(f"read back failed: {len(data.joints)} joint states")
            per_tick = max(wall - base, 1e-9) / ticks
            cpu_tick = max(cpu - base_cpu, 1e-9) / ticks
            print(
                f"{compression:>11s} {digits:6d} {count:9d} {wall:8.2f} {count / wall:8.0f} "
                f"{per_tick * 1e6:11.1f} {cpu_tick * 1e6:11.1f} {1e-3 / per_tick:10.1f} "
                f"{size / 1e6:7.2f} "
                f"{size / 1e6 / (ticks / 60e3):7.2f} {read_s:7.2f} {info_s:7.2f}"
            )


def _info(path: Path) -> float:
    """Seconds of what ``yori-cli log info`` does (read, summarise, check limits)."""
    from yori.telemetry.summary import summarize

    t0 = time.perf_counter()
    try:
        from yori.commands.log import INFO_TOPICS

        data = read_log(path, topics=INFO_TOPICS)  # type: ignore[call-arg]
    except ImportError:
        data = read_log(path)
    summarize(data, load_description())
    return time.perf_counter() - t0


def _timed_loop(ticks: int, n: int) -> tuple[float, float]:
    start, cpu = time.perf_counter(), time.process_time()
    _loop(None, ticks, n)
    return time.perf_counter() - start, time.process_time() - cpu


if __name__ == "__main__":
    main()
