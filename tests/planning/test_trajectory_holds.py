"""Holds (rest-to-rest motions that do not move) are built and loaded without per-sample work,
with the very numbers the general path gives."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.min_jerk import min_jerk
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.load().with_payload("left", 2.0)


def _per_sample(traj: Trajectory, model: RobotModel) -> np.ndarray:
    full, idx = traj.full_q(model)
    dq = np.zeros_like(full)
    ddq = np.zeros_like(full)
    dq[:, idx] = traj.dq
    ddq[:, idx] = traj.ddq
    return np.array([model.rnea(full[i], dq[i], ddq[i]) for i in range(len(full))])[:, idx]


def test_hold_is_the_general_quintic_bit_for_bit() -> None:
    names = [f"j{i}" for i in range(4)]
    q = np.array([0.4, -0.0, 0.0, -1.3])
    hold = min_jerk(q, q, names, 2.5, dt=0.01)
    # the general formula q0 + (q1 - q0) s(tau), evaluated by hand (it turns -0.0 into 0.0)
    t = hold.times
    s = t / t[-1]
    general = q + (q - q)[None, :] * (10 * s**3 - 15 * s**4 + 6 * s**5)[:, None]
    np.testing.assert_array_equal(hold.q, general)
    assert hold.q.tobytes() == np.tile(q + 0.0, (t.size, 1)).tobytes()
    assert not hold.dq.any() and not hold.ddq.any() and not hold.jerk.any()
    assert t[0] == 0.0 and t[-1] == 2.5 and t.size == 251


def test_hold_torques_are_one_rnea_repeated(robot: RobotModel) -> None:
    q = np.linspace(-0.4, 0.5, robot.nq)
    hold = min_jerk(q, q, robot.joint_names, 30.0, dt=0.01)
    tau = hold.torques(robot)
    assert tau.shape == (3001, robot.nq)
    assert tau.tobytes() == _per_sample(hold, robot).tobytes()
    assert np.abs(tau).max() > 1.0  # gravity with 2 kg in the hand: not a zero answer


def test_moving_trajectory_torques_per_sample(robot: RobotModel) -> None:
    q0 = np.zeros(robot.nq)
    q1 = np.linspace(-0.3, 0.3, robot.nq)
    move = min_jerk(q0, q1, robot.joint_names, 1.2, dt=0.01)
    tau = move.torques(robot)
    assert tau.tobytes() == _per_sample(move, robot).tobytes()
    assert not np.allclose(tau, tau[0])  # it moves: the torque changes along the way
