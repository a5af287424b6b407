"""A synthetic run written with RunLog reads back channel by channel, exactly."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from yori.exceptions import UnknownNameError
from yori.hardware.backend import JointState
from yori.robot.description import RobotDescription
from yori.robot.model import RobotModel
from yori.telemetry import EventKind, RunLog, StepOutcome, read_log

from .synthetic import DT, START_NS, TICKS, SyntheticRun, write_run


def test_counts_per_channel(synthetic_run: SyntheticRun) -> None:
    log = read_log(synthetic_run.path)
    assert log.complete and log.error is None
    poses = TICKS // 10  # 100 Hz of a 1 kHz loop
    assert log.counts == {
        "/run": 1,
        "/plan": 1,
        "/joint_states": TICKS // 20,  # JSON for plots, 50 Hz
        "/joint_commands": TICKS // 20,
        "/joint_states/block": TICKS,  # every sample, in blocks
        "/joint_commands/block": TICKS,
        "/left/tool_pose": poses,
        "/right/tool_pose": poses,
        "/objects/fry_basket/pose": poses,
        "/appliances": TICKS // 100,
        "/faults": 1,
        # run_started, 4 step_started, fault, step_failed, retry, 3 terminal, safe_stop, finished
        "/events": 13,
        "/report": 1,
    }
    assert log.t_range == (0.0, (TICKS - 1) * DT)


def test_joint_states_and_commands_are_exact(synthetic_run: SyntheticRun) -> None:
    log = read_log(synthetic_run.path)
    states = synthetic_run.states
    assert log.joints.names == tuple(log.run["joint_names"])
    np.testing.assert_array_equal(log.joints.t, [s.t for s in states])
    np.testing.assert_array_equal(log.joints.q, np.array([s.q for s in states]))
    np.testing.assert_array_equal(log.joints.dq, np.array([s.dq for s in states]))
    np.testing.assert_array_equal(log.joints.tau, np.array([s.tau for s in states]))
    applied = np.array(
        [c.effort(s.q, s.dq) for c, s in zip(synthetic_run.commands, states, strict=True)]
    )
    np.testing.assert_array_equal(log.commands["tau_applied"], applied)
    np.testing.assert_array_equal(
        log.commands["tau_ff"], np.array([c.tau_ff for c in synthetic_run.commands])
    )


def test_tool_poses_match_forward_kinematics(
    synthetic_run: SyntheticRun, robot: RobotModel
) -> None:
    log = read_log(synthetic_run.path)
    for arm in ("left", "right"):
        poses = log.poses[f"/{arm}/tool_pose"]
        assert poses.frame_id == "body"
        for i in (0, 37, len(poses.t) - 1):
            k = round(poses.t[i] / DT)
            T = robot.fk(synthetic_run.states[k].q, f"{arm}_tcp")
            np.testing.assert_allclose(poses.position[i], T[:3, 3], atol=1e-15)
            quat = Rotation.from_matrix(T[:3, :3]).as_quat()  # x, y, z, w: independent of ours
            quat *= np.sign(quat[3])
            np.testing.assert_allclose(poses.orientation[i], quat, atol=1e-12)
    basket = log.poses["/objects/fry_basket/pose"]
    assert basket.frame_id == "world"
    np.testing.assert_allclose(basket.position[:, 1], 0.1 * np.sin(basket.t), atol=1e-15)
    np.testing.assert_allclose(basket.orientation, np.tile([0, 0, 0, 1.0], (len(basket.t), 1)))


def test_events_faults_appliances_plan_report_metadata(synthetic_run: SyntheticRun) -> None:
    log = read_log(synthetic_run.path)
    kinds = [e.kind for e in log.events]
    assert kinds[0] is EventKind.RUN_STARTED and kinds[-1] is EventKind.RUN_FINISHED
    assert kinds.count(EventKind.STEP_STARTED) == 4
    fault_event = next(e for e in log.events if e.kind is EventKind.FAULT)
    assert fault_event.t == pytest.approx(0.7)
    assert fault_event.details == {"joint": "right_elbow", "code": "overheat", "temperature": 81.5}
    (fault,) = log.faults
    assert (fault.joint, fault.code, fault.reason) == (
        "right_elbow",
        "overheat",
        "winding over temperature",
    )
    assert fault.details == {"temperature": 81.5}
    assert [a.t for a in log.appliances] == pytest.approx([k * 0.1 for k in range(TICKS // 100)])
    assert log.appliances[3].status == {"temperature": 300.0 + 0.3, "heating": True}
    assert log.plan == synthetic_run.plan
    assert log.report == synthetic_run.report
    assert log.status == "cancelled"
    assert log.start_ns == START_NS
    assert log.run["recipe"] == "recipes/synthetic.yaml"
    assert log.run["git_sha"] == "0" * 40
    assert log.run["backend"] == "sim"


def test_steps_are_segmented_from_events(synthetic_run: SyntheticRun) -> None:
    s1, s2, s3 = read_log(synthetic_run.path).steps
    assert (s1.step_id, s1.outcome, s1.attempts, s1.arms) == (
        "s1",
        StepOutcome.SUCCEEDED,
        1,
        ("left",),
    )
    assert s1.duration == pytest.approx(0.5)
    assert s1.source == "recipes/synthetic.yaml:3:5"
    assert (s2.outcome, s2.attempts, s2.retries) == (StepOutcome.SUCCEEDED, 2, 1)
    assert (s2.start, s2.end) == pytest.approx((0.5, 1.0))
    assert s3.outcome is StepOutcome.CANCELLED and s3.arms == ("left", "right")
    assert s3.message == "cancelled by the user"


def test_step_and_event_lookup(synthetic_run: SyntheticRun) -> None:
    log = read_log(synthetic_run.path)
    assert log.step("s2").attempts == 2
    with pytest.raises(UnknownNameError, match="did you mean 's1'"):
        log.step("s11")
    assert [e.t for e in log.events_of("retry")] == pytest.approx([0.75])
    assert len(log.events_of(EventKind.STEP_STARTED)) == 4


def test_mcap_summary_is_what_foxglove_reads(synthetic_run: SyntheticRun) -> None:
    from mcap.reader import make_reader

    with open(synthetic_run.path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    blocks = {c.topic for c in summary.channels.values() if c.message_encoding != "json"}
    assert blocks == {"/joint_states/block", "/joint_commands/block"}
    assert {s.encoding for s in summary.schemas.values()} == {"jsonschema"}
    names = {summary.schemas[c.schema_id].name for c in summary.channels.values() if c.schema_id}
    assert "foxglove.PoseInFrame" in names and "yori.JointState" in names
    counts = read_log(synthetic_run.path).counts
    stats = summary.statistics.channel_message_counts
    by_topic = {summary.channels[cid].topic: n for cid, n in stats.items()}
    assert {t: n for t, n in by_topic.items() if t not in blocks} == {
        t: n for t, n in counts.items() if t not in blocks
    }
    for topic in blocks:  # blocks of 50 samples, some cut short by events and flushes
        assert counts[topic] / 50 <= by_topic[topic] <= counts[topic] / 50 + 15
    assert summary.statistics.message_start_time == START_NS


def test_downsampling_by_rate(tmp_path, description: RobotDescription, robot: RobotModel) -> None:
    run = write_run(tmp_path / "slow.mcap", description, robot, joint_rate=250.0, pose_rate=20.0)
    log = read_log(run.path)
    assert len(log.joints) == TICKS // 4
    np.testing.assert_allclose(np.diff(log.joints.t), 0.004, atol=1e-12)
    assert log.counts["/joint_commands/block"] == TICKS  # command_rate stays at 1 kHz
    assert log.counts["/left/tool_pose"] == TICKS // 50


def test_downsampling_tolerates_loop_jitter(tmp_path: Path, rng: np.random.Generator) -> None:
    """A jittery 1 kHz loop (ticks 0.4..1.6 ms apart) logged at 1 kHz keeps every tick once the
    loop's interval is known (from the second tick on); at 100 Hz about every tenth."""
    t = np.arange(3000) * 1e-3 + rng.uniform(-0.3e-3, 0.3e-3, 3000)
    z = np.zeros(2)
    T = np.eye(4)
    with RunLog(tmp_path / "jitter.mcap", ("a", "b"), start_ns=0) as log:
        for tk in t:
            log.joint_state(JointState(float(tk), z, z, z))
            log.tool_pose("left", float(tk), T)
    data = read_log(tmp_path / "jitter.mcap")
    logged = data.joints.t
    assert set(t[2:]) <= set(logged) and len(logged) >= len(t) - 1
    gaps = np.diff(data.poses["/left/tool_pose"].t)
    assert len(gaps) + 1 == pytest.approx(300, rel=0.03)
    assert gaps.min() > 8.5e-3 and gaps.mean() == pytest.approx(10e-3, rel=0.03)


def test_default_blocks_are_float32_and_smaller(
    tmp_path, description: RobotDescription, robot: RobotModel, synthetic_run: SyntheticRun
) -> None:
    run = write_run(tmp_path / "short.mcap", description, robot)  # digits=9: float32 blocks
    log = read_log(run.path)
    q = np.array([s.q for s in run.states])
    np.testing.assert_array_equal(log.joints.q, q.astype(np.float32).astype(float))
    assert not np.array_equal(log.joints.q, q)
    tau = np.array([s.tau for s in run.states])
    np.testing.assert_array_equal(log.joints.tau, tau.astype(np.float32).astype(float))
    assert run.path.stat().st_size < 0.7 * synthetic_run.path.stat().st_size  # vs float64


def test_scanner_messages_are_json_objects(synthetic_run: SyntheticRun) -> None:
    from yori.telemetry import LogScanner

    scan = LogScanner(synthetic_run.path, topics={"/report"})
    (m,) = list(scan)
    assert m.log_time == START_NS + round((TICKS - 1) * DT * 1e9)
    assert json.loads(json.dumps(m.data))["report"] == synthetic_run.report
    assert scan.complete


def test_the_indexed_read_of_the_info_topics_matches_a_full_scan(
    synthetic_run: SyntheticRun,
) -> None:
    """``log info``'s read (the message indexes' offsets into each chunk) decodes the same
    events, faults, report and joint samples as the record-by-record scan, and skips the JSON
    plot copies of the joints in a block log."""
    from yori.commands.log import INFO_TOPICS
    from yori.telemetry.indexed import read_indexed

    fast = read_log(synthetic_run.path, topics=INFO_TOPICS)
    full = read_log(synthetic_run.path)
    assert len(fast.joints) == len(full.joints) == TICKS
    for field in ("t", "q", "dq", "tau"):
        np.testing.assert_array_equal(getattr(fast.joints, field), getattr(full.joints, field))
    assert fast.events == full.events and fast.faults == full.faults
    assert fast.report == full.report and fast.counts == full.counts
    assert fast.spans == full.spans and fast.status == full.status
    found = read_indexed(synthetic_run.path, INFO_TOPICS)
    assert found is not None
    stream, scan = found
    with stream:
        topics = [m.topic for m in scan]
    assert "/joint_states/block" in topics and "/joint_states" not in topics
    assert full.counts["/joint_states"] > 0  # the log has the JSON copies
    assert topics.count("/report") == 1
