"""Trajectory: Hermite interpolation, torques by RNEA, limit reports, plotting."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.exceptions import InvalidInputError
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.trajectory import Trajectory, concatenate
from yori.robot.model import RobotModel

ARM = (
    "left_shoulder_yaw",
    "left_shoulder_pitch",
    "left_elbow",
    "left_wrist_pitch",
    "left_wrist_roll",
)


def _poly_traj(t: np.ndarray) -> tuple[np.ndarray, ...]:
    """A quintic per joint (exactly representable by quintic Hermite pieces)."""
    c = np.array([[0.1, 0.2, -0.3, 0.05, 0.01, -0.002]] * 5) * np.arange(1, 6)[:, None] / 3
    p = np.polynomial.polynomial
    q = np.stack([p.polyval(t, ci) for ci in c], axis=1)
    d1 = np.stack([p.polyval(t, p.polyder(ci)) for ci in c], axis=1)
    d2 = np.stack([p.polyval(t, p.polyder(ci, 2)) for ci in c], axis=1)
    d3 = np.stack([p.polyval(t, p.polyder(ci, 3)) for ci in c], axis=1)
    return q, d1, d2, d3


def test_quintic_hermite_reproduces_a_quintic_between_knots() -> None:
    t = np.array([0.0, 0.3, 1.0, 1.7, 2.0])
    q, dq, ddq, jerk = _poly_traj(t)
    traj = Trajectory(t, q, dq, ddq, jerk, ARM)
    tt = np.linspace(0.0, 2.0, 97)
    qs, dqs, ddqs = traj.sample(tt)
    eq, edq, eddq, _ejerk = _poly_traj(tt)
    np.testing.assert_allclose(qs, eq, atol=1e-12)
    np.testing.assert_allclose(dqs, edq, atol=1e-11)
    np.testing.assert_allclose(ddqs, eddq, atol=1e-10)
    fine = traj.resample(0.01)
    np.testing.assert_allclose(fine.jerk, _poly_traj(fine.times)[3], atol=1e-9)
    assert traj.duration == pytest.approx(2.0)


def test_sample_clamps_and_matches_knots() -> None:
    t = np.array([0.0, 1.0])
    q = np.array([[0.0] * 5, [1.0] * 5])
    z = np.zeros((2, 5))
    traj = Trajectory(t, q, z, z, z, ARM)
    assert np.allclose(traj.sample(-1.0)[0], 0.0)
    assert np.allclose(traj.sample(5.0)[0], 1.0)
    # zero end velocity/acceleration quintic: the minimum-jerk profile 10s^3-15s^4+6s^5
    assert traj.sample(0.25)[0][0] == pytest.approx(10 * 0.25**3 - 15 * 0.25**4 + 6 * 0.25**5)


def test_invalid_input_is_rejected() -> None:
    z = np.zeros((2, 5))
    with pytest.raises(InvalidInputError):
        Trajectory(np.array([0.0, 0.0]), z, z, z, z, ARM)
    with pytest.raises(InvalidInputError):
        Trajectory(np.array([0.0, 1.0]), np.zeros((2, 4)), z, z, z, ARM)
    with pytest.raises(InvalidInputError):
        Trajectory(np.array([0.0, 1.0]), z + np.nan, z, z, z, ARM)


def test_torques_match_independent_rnea(robot: RobotModel) -> None:
    t = np.linspace(0.0, 1.0, 6)
    q, dq, ddq, jerk = _poly_traj(t)
    held = np.zeros(11)
    held[0] = 0.2
    traj = Trajectory(t, q, dq, ddq, jerk, ARM, held_q=held)
    tau = traj.torques(robot)
    i = 3
    qf, vf, af = held.copy(), np.zeros(11), np.zeros(11)
    qf[1:6], vf[1:6], af[1:6] = q[i], dq[i], ddq[i]
    M = robot.mass_matrix(qf)
    expected = M @ af + robot.nonlinear(qf, vf)
    np.testing.assert_allclose(tau[i], expected[1:6], atol=1e-9)


def test_limit_report_names_worst_joint_time_and_margin() -> None:
    t = np.linspace(0.0, 1.0, 11)
    q = np.zeros((11, 5))
    dq = np.zeros((11, 5))
    dq[7, 2] = 7.5  # elbow over its 6 rad/s limit at t = 0.7
    dq[3, 4] = 9.0  # wrist roll inside its 10 rad/s limit
    traj = Trajectory(t, q, dq, np.zeros((11, 5)), np.zeros((11, 5)), ARM)
    lim = JointLimits.from_description(ARM)
    rep = traj.check_limits(lim)
    assert not rep.ok
    v = rep[LimitKind.VELOCITY]
    assert (v.joint, v.time, v.value, v.limit) == ("left_elbow", pytest.approx(0.7), 7.5, 6.0)
    assert v.margin == pytest.approx(-1.5)
    assert rep.worst.kind is LimitKind.VELOCITY
    assert [m.kind for m in rep.violations()] == [LimitKind.VELOCITY]
    assert "VIOLATED" in str(rep)
    # within limits: margins still reported
    ok = traj.check_limits(lim.scaled(velocity=2.0))
    assert ok.ok
    assert ok[LimitKind.VELOCITY].margin == pytest.approx(4.5)
    assert ok[LimitKind.POSITION].margin == pytest.approx(0.8)  # shoulder pitch upper 0.8
    assert LimitKind.TORQUE not in ok.margins


def test_limits_from_description_defaults() -> None:
    lim = JointLimits.from_description(arm="left")
    assert lim.joint_names == ARM
    np.testing.assert_allclose(lim.acceleration, lim.velocity / 0.3)
    np.testing.assert_allclose(lim.jerk, lim.acceleration / 0.1)
    np.testing.assert_allclose(lim.torque, [67, 67, 67, 10.5, 10.5])
    cont = JointLimits.from_description(arm="left", torque="continuous")
    np.testing.assert_allclose(cont.torque, [33, 33, 33, 4.2, 4.2])
    with pytest.raises(InvalidInputError):
        JointLimits(("a",), [0.0], [1.0], [0.0], [1.0], [1.0], [1.0])


def test_concatenate_and_plot(tmp_path: Path, robot: RobotModel) -> None:
    t = np.array([0.0, 1.0])
    z = np.zeros((2, 5))
    a = Trajectory(t, np.array([[0.0] * 5, [0.5] * 5]), z, z, z, ARM)
    b = Trajectory(t + 3.0, np.array([[0.5] * 5, [0.2] * 5]), z, z, z, ARM)
    ab = concatenate([a, b], label="ab")
    np.testing.assert_allclose(ab.times, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(ab.q[:, 0], [0.0, 0.5, 0.2])
    with pytest.raises(InvalidInputError):
        concatenate([b, b])
    png = ab.plot(tmp_path / "t.png", model=robot)
    assert png.read_bytes()[:4] == b"\x89PNG"
