"""check_joint_limits finds injected violations with joint, kind, time and step."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from yori.exceptions import UnknownNameError
from yori.hardware.backend import JointState
from yori.planning.limits import LimitKind
from yori.robot.description import RobotDescription
from yori.robot.model import RobotModel
from yori.telemetry import RunLog, check_joint_limits, read_log

from .synthetic import DT, SyntheticRun, make_motion, write_run


def test_clean_run_has_no_violations(
    synthetic_run: SyntheticRun, description: RobotDescription
) -> None:
    # independent of the checker: the motion is within every limit by construction
    m = make_motion(description)
    assert np.all(m.mid - m.amp > description.lower) and np.all(m.mid + m.amp < description.upper)
    assert np.all(m.amp * m.w < description.velocity_limit)
    tau = np.array([s.tau for s in synthetic_run.states])
    assert np.all(np.abs(tau) < description.effort_limit)
    assert check_joint_limits(read_log(synthetic_run.path), description) == []


def _inject(description: RobotDescription) -> tuple[int, int, int]:
    return (
        description.joint_index("left_elbow"),
        description.joint_index("right_wrist_roll"),
        description.joint_index("waist"),
    )


def test_injected_violations_are_found(
    tmp_path: Path, description: RobotDescription, robot: RobotModel
) -> None:
    elbow, wrist, waist = _inject(description)
    upper = description.upper[elbow]
    peak = description.effort_limit[wrist]
    vmax = description.velocity_limit[waist]

    def perturb(k: int, s: JointState) -> JointState:
        q, dq, tau = s.q.copy(), s.dq.copy(), s.tau.copy()
        if 300 <= k <= 320:  # the elbow over its upper limit for 21 ms, worst at k = 310
            q[elbow] = upper + 0.05 - 1e-4 * abs(k - 310)
        if k == 1200:  # one torque spike on the right wrist, in step s3
            tau[wrist] = -(peak + 2.0)
        if k in (800, 801, 900):  # waist too fast: two samples, then one more later
            dq[waist] = vmax + 0.5
        return dataclasses.replace(s, q=q, dq=dq, tau=tau)

    run = write_run(tmp_path / "bad.mcap", description, robot, perturb=perturb)
    got = check_joint_limits(read_log(run.path), description)
    summary = [(v.joint, v.kind, round(v.t_start / DT), round(v.t_end / DT)) for v in got]
    assert summary == [
        ("left_elbow", LimitKind.POSITION, 300, 320),
        ("waist", LimitKind.VELOCITY, 800, 801),
        ("waist", LimitKind.VELOCITY, 900, 900),
        ("right_wrist_roll", LimitKind.TORQUE, 1200, 1200),
    ]
    pos, vel, _, tq = got
    assert pos.t_peak == pytest.approx(0.310)
    assert pos.value == pytest.approx(upper + 0.05) and pos.limit == upper
    assert pos.excess == pytest.approx(0.05)
    assert pos.step_id == "s1"
    assert vel.step_id == "s2" and vel.limit == vmax
    assert tq.value == pytest.approx(-(peak + 2.0)) and tq.limit == -peak
    assert tq.step_id == "s3"
    assert "right_wrist_roll: torque" in str(tq) and "in step s3" in str(tq)
    # forgiving tolerances per kind
    tol = {"position": 0.06, "velocity": 1.0}
    assert [v.kind for v in check_joint_limits(read_log(run.path), description, tolerance=tol)] == [
        LimitKind.TORQUE
    ]


def test_continuous_torque_is_stricter(
    tmp_path: Path, description: RobotDescription, robot: RobotModel
) -> None:
    j = description.joint_index("left_shoulder_pitch")
    between = (description.continuous_torque[j] + description.effort_limit[j]) / 2

    def perturb(k: int, s: JointState) -> JointState:
        if not 100 <= k <= 105:
            return s
        tau = s.tau.copy()
        tau[j] = between
        return dataclasses.replace(s, tau=tau)

    log = read_log(write_run(tmp_path / "warm.mcap", description, robot, perturb=perturb).path)
    assert check_joint_limits(log, description) == []
    (v,) = check_joint_limits(log, description, torque="continuous")
    assert (v.joint, v.kind, v.value, v.limit) == (
        "left_shoulder_pitch",
        LimitKind.TORQUE,
        between,
        description.continuous_torque[j],
    )
    assert (v.t_start, v.t_end) == pytest.approx((0.100, 0.105))


def test_nan_samples_and_unknown_joints(tmp_path: Path, description: RobotDescription) -> None:
    names = description.joint_names
    n = len(names)
    path = tmp_path / "nan.mcap"
    with RunLog(path, names, start_ns=0) as log:
        for k in range(10):
            q = np.zeros(n)
            q[3] = np.nan if k == 4 else 0.125  # exact in the float32 blocks
            log.joint_state(JointState(k * DT, q, np.zeros(n), np.zeros(n)))
    data = read_log(path)
    assert np.isnan(data.joints.q[4, 3]) and data.joints.q[5, 3] == 0.125
    assert check_joint_limits(data, description) == []

    other = tmp_path / "other_robot.mcap"
    with RunLog(other, ("hip", "knee"), start_ns=0) as log:
        log.joint_state(JointState(0.0, np.zeros(2), np.zeros(2), np.zeros(2)))
    with pytest.raises(UnknownNameError, match="hip"):
        check_joint_limits(read_log(other), description)
