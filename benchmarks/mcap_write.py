"""Throughput of the MCAP run log: write and read back 1 kHz joint states (+ commands, poses).

Usage::

    python benchmarks/mcap_write.py [--seconds 60] [--compression zstd lz4 none]

Simulates ``--seconds`` of a run on the 11-joint robot: every 1 ms tick a joint state and a
joint command, and both tool poses at 100 Hz, then reads the file back with
:func:`yori.telemetry.read_log`. Prints one row per compression: messages, write time,
messages/s, the write cost per 1 ms control tick, file size, and read-back time.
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


def _run(path: Path, seconds: float, compression: str) -> tuple[int, float]:
    names = load_description().joint_names
    n = len(names)
    phase = np.arange(n, dtype=float)
    kp = np.full(n, 50.0)
    kd = np.full(n, 2.0)
    T = np.eye(4)
    ticks = round(seconds * 1000)
    start = time.perf_counter()
    with RunLog(path, names, start_ns=0, compression=compression) as log:
        log.metadata(backend="benchmark", git_sha="")
        log.event("run_started", 0.0)
        for k in range(ticks):
            t = k * 1e-3
            q = 0.5 * np.sin(t + phase)
            dq = 0.5 * np.cos(t + phase)
            tau = 3.0 * np.sin(2.0 * t + phase)
            log.joint_state(JointState(t, q, dq, tau))
            cmd = JointCommand(tau_ff=tau, q=q, dq=dq, kp=kp, kd=kd)
            log.joint_command(t, cmd, applied=tau)
            T[:3, 3] = q[:3]
            log.tool_pose("left", t, T)
            log.tool_pose("right", t, T)
        log.event("run_finished", ticks * 1e-3, details={"status": "succeeded"})
        count = sum(log.counts.values())
    return count, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds at 1 kHz")
    parser.add_argument("--compression", nargs="+", default=["zstd", "lz4", "none"])
    args = parser.parse_args()
    print(
        f"simulated {args.seconds:g} s at 1 kHz (11 joints): state + command per tick, poses 100 Hz"
    )
    header = (
        f"{'compression':>11s} {'messages':>9s} {'write s':>8s} {'msg/s':>9s} "
        f"{'us/tick':>8s} {'x realtime':>10s} {'MB':>7s} {'B/msg':>6s} {'read s':>7s}"
    )
    print(header)
    with tempfile.TemporaryDirectory() as tmp:
        for compression in args.compression:
            path = Path(tmp) / f"bench_{compression}.mcap"
            count, wall = _run(path, args.seconds, compression)
            size = path.stat().st_size
            t0 = time.perf_counter()
            data = read_log(path)
            read_s = time.perf_counter() - t0
            if not data.complete or len(data.joints) != round(args.seconds * 1000):
                raise SystemExit(f"read back failed: {len(data.joints)} joint states")
            print(
                f"{compression:>11s} {count:9d} {wall:8.2f} {count / wall:9.0f} "
                f"{wall / (args.seconds * 1000) * 1e6:8.1f} {args.seconds / wall:10.1f} "
                f"{size / 1e6:7.2f} {size / count:6.0f} {read_s:7.2f}"
            )


if __name__ == "__main__":
    main()
