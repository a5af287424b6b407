"""A run never loses its log: exceptions, interrupts, signals mid-write, killed writers."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from yori.exceptions import Terminated
from yori.hardware.backend import JointState
from yori.telemetry import EventKind, LogReadError, LogScanner, RunLog, RunLogError, read_log

from .synthetic import SyntheticRun

NAMES = ("a", "b", "c")


def _state(k: int) -> JointState:
    t = k * 1e-3
    return JointState(t, np.full(3, np.sin(t)), np.full(3, np.cos(t)), np.full(3, 0.1 * k))


def _kinds(path: Path) -> list[str]:
    return [e.kind.value for e in read_log(path).events]


def test_exception_inside_with_leaves_a_finished_log(tmp_path: Path) -> None:
    path = tmp_path / "error.mcap"
    with pytest.raises(ZeroDivisionError), RunLog(path, NAMES, start_ns=0) as log:
        log.event("run_started", 0.0)
        log.event("step_started", 0.0, step_id="s1", step_name="grasp", arms=["left"])
        for k in range(250):
            log.joint_state(_state(k))
        _ = 1 / 0
    data = read_log(path)
    assert data.complete and data.error is None
    assert len(data.joints) == 250
    assert _kinds(path) == ["run_started", "step_started", "run_finished"]
    finished = data.events[-1]
    assert finished.details == {
        "status": "error",
        "reason": "run aborted: ZeroDivisionError: division by zero",
    }
    assert "ZeroDivisionError" in finished.message
    assert finished.t == pytest.approx(0.249)  # the latest time the log saw
    assert data.status == "error"
    assert data.steps[0].outcome.value == "unfinished"


@pytest.mark.parametrize(
    ("exc", "status"),
    [
        (KeyboardInterrupt(), "interrupted"),
        (SystemExit(143), "terminated"),
        (Terminated(signal.SIGTERM), "terminated"),
        (Terminated(signal.SIGHUP), "terminated"),
    ],
)
def test_interrupt_inside_with_records_interrupted(
    tmp_path: Path, exc: BaseException, status: str
) -> None:
    path = tmp_path / "interrupt.mcap"
    with pytest.raises(type(exc)), RunLog(path, NAMES, start_ns=0) as log:
        for k in range(10):
            log.joint_state(_state(k))
        raise exc
    assert read_log(path).complete
    assert _kinds(path) == ["interrupted", "run_finished"]
    assert read_log(path).status == status


def test_run_finished_is_not_duplicated(tmp_path: Path) -> None:
    path = tmp_path / "finished.mcap"
    with pytest.raises(KeyboardInterrupt), RunLog(path, NAMES, start_ns=0) as log:
        log.event("interrupted", 0.0, message="SIGINT")
        log.event("safe_stop", 0.0)
        log.event("run_finished", 0.0, details={"status": "interrupted"})
        raise KeyboardInterrupt
    assert _kinds(path) == ["interrupted", "safe_stop", "run_finished"]


def test_sigint_during_a_write_is_held_until_the_write_is_done(tmp_path: Path) -> None:
    """The signal lands inside the writer's add_message; the message still lands whole."""
    path = tmp_path / "sigint.mcap"
    with pytest.raises(KeyboardInterrupt), RunLog(path, NAMES, start_ns=0, block_ticks=1) as log:
        for k in range(5):
            log.joint_state(_state(k))
        writer = log._writer
        original = writer.add_message

        def add_message_with_signal(*args: object, **kwargs: object) -> None:
            os.kill(os.getpid(), signal.SIGINT)  # the Python handler runs at the next bytecode
            original(*args, **kwargs)

        writer.add_message = add_message_with_signal
        log.joint_state(_state(5))
        pytest.fail("the held SIGINT was not delivered after the write")
    data = read_log(path)
    assert data.complete
    assert len(data.joints) == 6
    assert _kinds(path) == ["interrupted", "run_finished"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_closed_log_refuses_writes(tmp_path: Path) -> None:
    log = RunLog(tmp_path / "x.mcap", NAMES)
    assert not (tmp_path / "x.mcap").exists()  # construction does no I/O
    with pytest.raises(RunLogError, match="not open"):
        log.joint_state(_state(0))
    with log:
        log.joint_state(_state(0))
    with pytest.raises(RunLogError, match="not open"):
        log.event("run_started", 1.0)


def test_every_prefix_of_a_log_is_readable(synthetic_run: SyntheticRun) -> None:
    """A killed writer leaves a prefix of what a finished one writes; read it to the last chunk."""
    full = read_log(synthetic_run.path)
    data = synthetic_run.path.read_bytes()
    previous = -1
    cut_dir = synthetic_run.path.parent / "cuts"
    cut_dir.mkdir(exist_ok=True)
    for i, cut in enumerate(np.linspace(200, len(data) - 1, 12).astype(int)):
        path = cut_dir / f"cut_{i}.mcap"
        path.write_bytes(data[:cut])
        part = read_log(path)
        assert not part.complete
        n = len(part.joints)
        assert previous <= n <= len(full.joints)
        if n:
            np.testing.assert_array_equal(part.joints.q, full.joints.q[:n])
        assert part.events == full.events[: len(part.events)]
        previous = n
    assert previous > 0.8 * len(full.joints)


def test_mcap_library_streams_a_killed_writers_file(synthetic_run: SyntheticRun) -> None:
    """Without yori: mcap's own non-seeking reader yields the same prefix, then EndOfFile."""
    import io

    from mcap.exceptions import EndOfFile
    from mcap.reader import NonSeekingReader

    data = synthetic_run.path.read_bytes()
    cut = synthetic_run.path.parent / "half.mcap"
    cut.write_bytes(data[: len(data) // 2])
    ours = sum(1 for _ in LogScanner(cut))  # messages (a joint block is one)
    theirs = 0
    with pytest.raises(EndOfFile):
        reader = NonSeekingReader(io.BytesIO(data[: len(data) // 2]))
        for _ in reader.iter_messages(log_time_order=False):
            theirs += 1
    assert theirs == ours > 0


def test_not_an_mcap_file(tmp_path: Path) -> None:
    for name, content in (("empty.mcap", b""), ("text.mcap", b"steak frites\n" * 10)):
        (tmp_path / name).write_bytes(content)
        with pytest.raises(LogReadError, match="MCAP"):
            read_log(tmp_path / name)
    with pytest.raises(LogReadError, match="cannot read"):
        read_log(tmp_path / "missing.mcap")


_CHILD = textwrap.dedent(
    """
    import signal, sys, time
    import numpy as np
    from yori.hardware.backend import JointState
    from yori.telemetry import RunLog

    if sys.argv[2] == "cli":  # what yori-cli installs: SIGTERM -> SystemExit(143)
        def _terminated(signum, frame):
            raise SystemExit(143)
        signal.signal(signal.SIGTERM, _terminated)

    with RunLog(sys.argv[1], ["a", "b"], start_ns=0, flush_interval=0.02) as log:
        log.event("run_started", 0.0)
        k = 0
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            t = k * 1e-3
            log.joint_state(JointState(t, np.full(2, t), np.zeros(2), np.zeros(2)))
            k += 1
            if k == 300:
                log.flush()
                print("ready", flush=True)
    """
)


@pytest.mark.parametrize("how", ["SIGKILL", "SIGINT", "SIGTERM", "SIGTERM-cli"])
def test_signalled_writer_process(tmp_path: Path, how: str) -> None:
    path = tmp_path / f"{how}.mcap"
    sig, _, mode = how.partition("-")
    with subprocess.Popen(
        [sys.executable, "-c", _CHILD, str(path), mode or "plain"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    ) as child:
        try:
            assert child.stdout is not None
            assert child.stdout.readline().strip() == "ready"
            child.send_signal(getattr(signal, sig))
            _, stderr = child.communicate(timeout=30)
        finally:
            if child.poll() is None:
                child.kill()
                child.communicate()
    if how in ("SIGKILL", "SIGTERM"):  # died without closing: the log is its .part file
        assert not path.exists()
        path = path.with_name(path.name + ".part")
    data = read_log(path)
    assert len(data.joints) >= 300
    np.testing.assert_allclose(data.joints.t, np.arange(len(data.joints)) * 1e-3, atol=1e-12)
    if how == "SIGKILL":
        assert not data.complete and data.status == "incomplete"
        assert [e.kind for e in data.events] == [EventKind.RUN_STARTED]
    elif how in ("SIGINT", "SIGTERM-cli"):
        assert data.complete, stderr
        assert [e.kind.value for e in data.events] == ["run_started", "interrupted", "run_finished"]
        assert data.status == ("terminated" if how == "SIGTERM-cli" else "interrupted")
        if how == "SIGTERM-cli":
            assert child.returncode == 143
    else:  # default SIGTERM disposition: the process dies, the log keeps its flushed prefix
        assert child.returncode == -signal.SIGTERM
        assert not data.complete
