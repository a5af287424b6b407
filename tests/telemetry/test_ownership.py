"""A run owns its log: a lock, a .part file renamed on close, the previous log kept (class 1),
and ``log info`` says how a run ended (class 12) without leaking terminal escapes (class 13)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from yori.hardware.backend import BackendFault, JointState
from yori.telemetry import RunLog, read_log
from yori.telemetry.ownership import LogBusyError, LogClaim, check_log_path
from yori.telemetry.summary import format_summary, summarize

NAMES = ("a", "b")


def _write(path: Path, n: int, **finish: str) -> None:
    with RunLog(path, NAMES, start_ns=0) as log:
        log.event("run_started", 0.0)
        for k in range(n):
            log.joint_state(JointState(k * 1e-3, np.full(2, 0.1), np.zeros(2), np.zeros(2)))
        if finish:
            log.event("run_finished", n * 1e-3, message="x", details=dict(finish))


def test_a_second_run_on_a_held_path_is_refused_and_the_first_log_survives(
    tmp_path: Path,
) -> None:
    path = tmp_path / "run.mcap"
    _write(path, 10, status="completed", reason="")
    good = path.read_bytes()
    with RunLog(path, NAMES, start_ns=0) as first:
        assert path.read_bytes() == good  # nothing truncated while the run is going
        assert first.claim.part_path.exists() and first.claim.lock_path.exists()
        with pytest.raises(LogBusyError, match=f"pid {os.getpid()}"):
            RunLog(path, NAMES).open()
        first.joint_state(JointState(0.0, np.zeros(2), np.zeros(2), np.zeros(2)))
    assert (tmp_path / "run.mcap.1").read_bytes() == good  # the previous log is kept
    assert len(read_log(path).joints) == 1
    assert not (tmp_path / "run.mcap.lock").exists()
    assert not (tmp_path / "run.mcap.part").exists()


def test_the_lock_is_refused_across_processes_and_freed_when_the_holder_dies(
    tmp_path: Path,
) -> None:
    path = tmp_path / "shared.mcap"
    child = textwrap.dedent(
        f"""
        import sys, time
        from yori.telemetry.ownership import LogClaim
        LogClaim({str(path)!r}).acquire()
        print("held", flush=True)
        time.sleep(60)
        """
    )
    with subprocess.Popen([sys.executable, "-c", child], stdout=subprocess.PIPE, text=True) as p:
        try:
            assert p.stdout is not None and p.stdout.readline().strip() == "held"
            with pytest.raises(LogBusyError, match=f"pid {p.pid}"):
                LogClaim(path).acquire()
        finally:
            p.kill()
            p.wait()
    LogClaim(path).acquire().release()  # the OS dropped the dead holder's lock


def test_a_killed_runs_part_file_is_kept_by_the_next_run(tmp_path: Path) -> None:
    path = tmp_path / "r.mcap"
    (tmp_path / "r.mcap.part").write_bytes(b"killed run")
    _write(path, 3)
    assert (tmp_path / "r.mcap.part.1").read_bytes() == b"killed run"


@pytest.mark.parametrize(
    ("name", "problem"),
    [
        ("run.txt", "ending in .mcap"),
        ("folder.mcap", "is a folder"),
        ("recipe.mcap", "input file"),
        ("plain/x.mcap", "is not a folder"),
    ],
)
def test_bad_record_paths_are_refused(tmp_path: Path, name: str, problem: str) -> None:
    (tmp_path / "folder.mcap").mkdir()
    (tmp_path / "recipe.mcap").write_text("yori: 1\n")
    (tmp_path / "plain").write_text("a file, not a folder")
    with pytest.raises(Exception, match=problem):
        check_log_path(tmp_path / name, [tmp_path / "recipe.mcap"])


@pytest.mark.parametrize(
    ("status", "reason"),
    [
        ("completed", ""),
        ("faulted", "backend: left_elbow: no reply for 3 ticks"),
        ("interrupted", "interrupted by SIGINT"),
        ("terminated", "terminated by SIGTERM"),
    ],
)
def test_log_info_says_how_the_run_ended(tmp_path: Path, status: str, reason: str) -> None:
    path = tmp_path / f"{status}.mcap"
    _write(path, 20, status=status, reason=reason)
    data = read_log(path)
    assert (data.status, data.reason) == (status, reason)
    text = format_summary(summarize(data))
    assert text.splitlines()[0].endswith(f": {status}, 0.020 s")
    assert (f"  reason: {reason}" in text) == bool(reason)


def test_no_samples_no_limits_verdict_and_startup_faults_are_counted(tmp_path: Path) -> None:
    from yori.robot.description import load_description

    path = tmp_path / "startup.mcap"
    with RunLog(path, load_description().joint_names, start_ns=0) as log:
        log.fault(0.0, BackendFault(None, "bus waist start-up: no reply", "startup"))
        log.event("run_finished", 0.0, details={"status": "faulted", "reason": "no reply"})
    text = format_summary(summarize(read_log(path), load_description()))
    assert "faults: 1" in text
    assert "joint limits: not checked (the log holds no joint samples)" in text
    assert "every joint stayed within" not in text


def test_terminal_escapes_in_a_log_are_printed_escaped(tmp_path: Path) -> None:
    path = tmp_path / "esc.mcap"
    with RunLog(path, NAMES, start_ns=0) as log:
        log.event("step_started", 0.0, step_id="1", step_name="\x1b[31mred\u202e")
        log.event("step_failed", 0.1, step_id="1", message="\x07bell")
        log.event("run_finished", 0.1, details={"status": "failed", "reason": "\x1b]0;title\x07"})
    text = format_summary(summarize(read_log(path)))
    assert "\x1b" not in text and "\x07" not in text and "\u202e" not in text
    assert "\\x1b[31mred\\u202e" in text and "\\x1b]0;title\\x07" in text


def test_the_writer_thread_writes_the_same_log_and_counts_what_it_drops(tmp_path: Path) -> None:
    import threading

    def run(path: Path, queue_size: int) -> None:
        with RunLog(path, NAMES, start_ns=0, queue_size=queue_size) as log:
            log.event("run_started", 0.0)
            for k in range(500):
                q = np.array([np.sin(k * 1e-3), np.cos(k * 1e-3)])
                log.joint_state(JointState(k * 1e-3, q, np.zeros(2), np.zeros(2)))
            log.event("run_finished", 0.5, details={"status": "completed", "reason": ""})
            assert log.dropped == 0

    run(tmp_path / "sync.mcap", 0)
    run(tmp_path / "thread.mcap", 1024)  # room for every sample: nothing dropped
    a, b = read_log(tmp_path / "sync.mcap"), read_log(tmp_path / "thread.mcap")
    assert b.complete and b.status == "completed"
    np.testing.assert_array_equal(a.joints.q, b.joints.q)
    assert [e.kind for e in a.events] == [e.kind for e in b.events]

    gate, stuck = threading.Event(), threading.Event()

    def slow_disk() -> None:
        stuck.set()
        gate.wait(30)

    with RunLog(
        tmp_path / "full.mcap", NAMES, start_ns=0, queue_size=2, block_ticks=1, plot_rate=None
    ) as log:
        try:
            log._guarded(slow_disk)  # the writer thread is stuck on a slow disk
            assert stuck.wait(30)
            kept = [
                log.joint_state(JointState(k * 1e-3, np.zeros(2), np.zeros(2), np.zeros(2)))
                for k in range(10)
            ]
        finally:
            gate.set()
        assert kept == [True, True] + [False] * 8 and log.dropped == 8
    assert len(read_log(tmp_path / "full.mcap").joints) == 2
    assert log.dropped == 8
