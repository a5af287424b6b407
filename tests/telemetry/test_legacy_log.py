"""A log written by the 0.1.0 writer (JSON joint channels, one message per tick) stays readable.

``tests/data/warmup_v0.1.0.mcap``: the warm-up dish run in simulation and replayed through the
0.1.0 ``RunLog`` at 200 Hz joint rates (so the fixture stays small); the reader must give the
same values as decoding the file's JSON messages with the plain ``mcap`` reader.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from yori.telemetry import StepOutcome, read_log
from yori.telemetry.summary import summarize

LEGACY = Path(__file__).resolve().parents[1] / "data" / "warmup_v0.1.0.mcap"


def _raw(topic: str) -> list[dict[str, object]]:
    from mcap.reader import make_reader

    with LEGACY.open("rb") as f:
        return [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=[topic])]


def test_legacy_joint_states_read_as_written() -> None:
    log = read_log(LEGACY)
    raw = _raw("/joint_states")
    assert log.complete and log.error is None
    assert len(log.joints) == len(raw) > 500
    np.testing.assert_array_equal(log.joints.t, [m["t"] for m in raw])
    np.testing.assert_array_equal(log.joints.q, [m["q"] for m in raw])
    np.testing.assert_array_equal(log.joints.tau, [m["tau"] for m in raw])
    cmds = _raw("/joint_commands")
    np.testing.assert_array_equal(log.commands["tau_ff"], [m["tau_ff"] for m in cmds])
    assert log.joints.names == tuple(log.run["joint_names"])
    assert log.run["yori_version"] == "0.1.0"


def test_legacy_steps_events_and_summary() -> None:
    log = read_log(LEGACY)
    events = _raw("/events")
    assert len(log.events) == len(events)
    started = {m["step_id"] for m in events if m["kind"] == "step_started"}
    assert {s.step_id for s in log.steps} == started
    assert all(s.outcome is StepOutcome.SUCCEEDED for s in log.steps)
    finished = [m for m in events if m["kind"] == "run_finished"]
    summary = summarize(log)
    assert log.status == summary["status"] == finished[0]["details"]["status"] == "completed"
    assert abs(log.duration - finished[0]["t"]) < 1e-9
    poses = _raw("/left/tool_pose")
    np.testing.assert_allclose(
        log.poses["/left/tool_pose"].position[:, 2], [m["pose"]["position"]["z"] for m in poses]
    )
