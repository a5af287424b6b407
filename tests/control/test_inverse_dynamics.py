"""Inverse dynamics: RNEA equality, the torso split, F_ext feed-forward, task-space variant."""

from __future__ import annotations

import numpy as np
import pytest
from tests.control.helpers import errors, run

from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory
from yori.control.inverse_dynamics import InverseDynamicsController, TorsoSplit
from yori.control.reference import Reference, TaskTarget
from yori.control.task_inverse_dynamics import TaskSpaceInverseDynamicsController
from yori.exceptions import InvalidInputError
from yori.hardware.backend import JointState
from yori.robot.model import RobotModel

N = 11
RNG = np.random.default_rng(5)


def _state(q: np.ndarray, dq: np.ndarray) -> JointState:
    return JointState(t=0.0, q=q, dq=dq, tau=np.zeros(N))


@pytest.mark.parametrize("armature", [False, True])
def test_torques_equal_rnea_of_the_commanded_acceleration(armature: bool) -> None:
    model = RobotModel.load(payloads={"left": 1.0}, armature=armature)
    q, dq = RNG.uniform(-0.5, 0.5, N), RNG.uniform(-1, 1, N)
    ref = Reference(0.0, q + 0.01, dq - 0.1, RNG.uniform(-2, 2, N))
    ctrl = InverseDynamicsController(model, kp=100.0, kd=20.0)
    tau = ctrl.compute(_state(q, dq), ref).tau_ff
    ddq = ref.ddq + 100.0 * (ref.q - q) + 20.0 * (ref.dq - dq)
    np.testing.assert_allclose(tau, model.rnea(q, dq, ddq), atol=1e-9)


def test_torso_shares_accumulate_to_the_waist_torque() -> None:
    model = RobotModel.load()
    q, dq = RNG.uniform(-0.5, 0.5, N), RNG.uniform(-1, 1, N)
    ddq = RNG.uniform(-3, 3, N)
    for alpha in ({"left": 0.5, "right": 0.5}, {"left": 3.0, "right": 1.0}):
        ctrl = InverseDynamicsController(model, alpha=alpha)
        ref = Reference(0.0, q, dq, ddq)
        tau = ctrl.compute(_state(q, dq), ref).tau_ff
        assert sum(ctrl.last_shares.values()) == pytest.approx(model.rnea(q, dq, ddq)[0])
        assert tau[0] == pytest.approx(model.rnea(q, dq, ddq)[0])
    # moving only the left arm loads the waist through the left share
    ddq_left = np.zeros(N)
    ddq_left[1] = 5.0
    ctrl = InverseDynamicsController(model)
    ctrl.compute(
        _state(np.zeros(N), np.zeros(N)), Reference(0.0, np.zeros(N), np.zeros(N), ddq_left)
    )
    assert abs(ctrl.last_shares["left"]) > 10 * abs(ctrl.last_shares["right"])


def test_alpha_must_be_positive() -> None:
    with pytest.raises(InvalidInputError, match="alpha"):
        TorsoSplit(RobotModel.load(), {"left": 0.0, "right": 0.0})


def test_external_wrench_feed_forward_is_jt_f() -> None:
    model = RobotModel.load()
    q = RNG.uniform(-0.5, 0.5, N)
    force = np.array([5.0, -3.0, 10.0, 0.1, 0.2, -0.3])
    base = Reference.hold(q)
    loaded = Reference(
        0.0, q, np.zeros(N), np.zeros(N), {"left": TaskTarget.make((0, 0, 0), force=force)}
    )
    ctrl = InverseDynamicsController(model)
    diff = (
        ctrl.compute(_state(q, np.zeros(N)), loaded).tau_ff
        - ctrl.compute(_state(q, np.zeros(N)), base).tau_ff
    )
    np.testing.assert_allclose(diff, model.jacobian(q, "left_tcp").T @ force, atol=1e-9)


def test_task_space_variant_tracks_the_tool_point() -> None:
    model = RobotModel.load()
    ctrl = TaskSpaceInverseDynamicsController(model)
    result = run(ctrl, sequence_trajectory(TRACKING_SEQUENCE[:2], 1.0))
    assert result.fault is None
    assert errors(model, result).max.max() < 2e-4
