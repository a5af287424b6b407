"""Every documented fault drill and stop signal on the emulated buses ends as it must.

Each run is audited (:func:`yori.telemetry.audit.audit_run`): the exit code, damping then
torque off on every bus (status trail and the emulated nodes' torque_enable), a log that reads
back with its status and reason, and the report beside it matching the log.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_FAULT, EXIT_INTERRUPTED, EXIT_TERMINATED
from yori.telemetry.audit import audit_run

ROOT = Path(__file__).resolve().parents[2]
WARMUP = ROOT / "recipes" / "warmup.yaml"
BEAR = ["--backend", "bear", "--emulate", "--quiet", "--skip-check"]


def _execute(log: Path, *extra: str) -> int:
    return main(["execute", str(WARMUP), *BEAR, "--record", str(log), *extra])


@pytest.mark.slow
@pytest.mark.parametrize(
    ("drills", "reason"),
    [
        (["silent:4@0.3", "silent:8@0.3"], "left_elbow: no reply for 3 ticks"),
        (["drop:0.3"], "no reply"),
        (["busoff@5"], "bus-off"),
    ],
)
def test_every_drill_faults_and_stops_every_bus(
    tmp_path: Path, drills: list[str], reason: str
) -> None:
    from yori.telemetry.reader import read_log

    log = tmp_path / "drill.mcap"
    log.write_bytes(b"the previous run's log")
    stale = log.with_suffix(".report.json")
    stale.write_text(json.dumps({"status": "completed", "reason": ""}))
    assert _execute(log, *(a for d in drills for a in ("--inject", d))) == EXIT_FAULT
    audit = audit_run(log)  # the report beside the log is this run's, not the stale one
    assert audit.ok, audit.problems
    assert audit.status == "faulted" and reason in audit.reason
    assert sorted(audit.buses) == ["left", "right", "waist"]
    assert all(b["trail"][-2:] == ["damping", "disabled"] for b in audit.buses.values())
    assert (tmp_path / "drill.mcap.1").read_bytes() == b"the previous run's log"
    assert json.loads((tmp_path / "drill.report.json.1").read_text())["status"] == "completed"
    faults = read_log(log).faults
    assert len(faults) >= 1  # a start-up fault has its /faults record too
    if len(drills) == 2:  # both arm buses fault: one record each
        joints = {f.joint for f in faults}
        assert {"left_elbow", "right_shoulder_pitch"} <= joints


def _signal_when_running(part: Path, sig: int) -> threading.Thread:
    """Send ``sig`` to this process once the run's log shows a started step."""
    from yori.telemetry.reader import read_log

    def watch() -> None:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            try:
                if part.exists() and any(
                    e.kind.value == "step_started" for e in read_log(part).events
                ):
                    break
            except Exception:  # the prefix may end mid-record; try again
                pass
            time.sleep(0.05)
        os.kill(os.getpid(), sig)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sig", "code", "status"),
    [
        (signal.SIGINT, EXIT_INTERRUPTED, "interrupted"),
        (signal.SIGTERM, EXIT_TERMINATED, "terminated"),
        (signal.SIGHUP, EXIT_TERMINATED, "terminated"),
    ],
)
def test_stop_signals_take_the_safe_stop(tmp_path: Path, sig: int, code: int, status: str) -> None:
    log = tmp_path / "signal.mcap"
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        watcher = _signal_when_running(log.with_name(log.name + ".part"), sig)
        assert _execute(log) == code
        watcher.join(5)
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
    audit = audit_run(log)
    assert audit.ok, audit.problems
    assert audit.status == status
    assert audit.reason == (
        "interrupted by SIGINT" if sig == signal.SIGINT else f"terminated by {sig.name}"
    )
    assert all(b["trail"][-2:] == ["damping", "disabled"] for b in audit.buses.values())
