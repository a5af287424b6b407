"""PD vs inverse dynamics on the seed's tracking sequence (issue 5 acceptance)."""

from __future__ import annotations

import numpy as np
import pytest
from tests.control.helpers import errors, run

from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory
from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.loop import LoopStatus
from yori.control.pd import PDController
from yori.hardware.sim import SimOptions
from yori.robot.model import RobotModel

SHORT = TRACKING_SEQUENCE[:3]


def test_sequence_peaks_at_the_commanded_speed() -> None:
    traj = sequence_trajectory(SHORT, 3.0)
    t = np.linspace(0.0, traj.duration, 4001)
    _, dq, _ = traj.sample(t)
    assert np.max(np.abs(dq)) == pytest.approx(3.0, rel=1e-3)


def test_computed_torque_with_a_perfect_model_tracks_to_1e4_rad() -> None:
    model = RobotModel.load()
    result = run(InverseDynamicsController(model), sequence_trajectory(SHORT, 1.0))
    assert result.status is LoopStatus.COMPLETED
    e = errors(model, result)
    assert e.joint_max < 1e-4


@pytest.mark.slow
def test_pd_degrades_with_speed_and_payload_inverse_dynamics_does_not() -> None:
    """The seed's finding (2.3.1): numbers, not a plot."""
    nominal = RobotModel.load(armature=True)
    rms: dict[tuple[str, float, float], float] = {}
    for speed, mass in ((1.0, 0.0), (3.0, 2.0)):
        opts = SimOptions(payloads={"left": mass}, rotor_inertia=True)
        loaded = RobotModel.load(payloads={"left": mass}, armature=True)
        traj = sequence_trajectory(SHORT, speed)
        for name, ctrl in (
            ("pd", PDController(nominal)),
            ("id", InverseDynamicsController(loaded)),
        ):
            result = run(ctrl, traj, opts)
            assert result.status is LoopStatus.COMPLETED, result.fault
            rms[(name, speed, mass)] = errors(loaded, result).rms_norm
    pd_easy, pd_hard = rms[("pd", 1.0, 0.0)], rms[("pd", 3.0, 2.0)]
    id_easy, id_hard = rms[("id", 1.0, 0.0)], rms[("id", 3.0, 2.0)]
    assert pd_hard > 10.0 * pd_easy  # PD: > 10x worse
    assert pd_hard > 0.02  # > 2 cm RMS
    assert id_hard < 1e-3  # ID: still under 1 mm RMS
    assert id_hard < 20.0 * id_easy  # and never near PD's error
    assert id_hard < pd_hard / 50.0


@pytest.mark.slow
def test_inverse_dynamics_full_sequence_3rad_s_2kg_under_2mm() -> None:
    opts = SimOptions(payloads={"left": 2.0}, rotor_inertia=True)
    model = RobotModel.load(payloads={"left": 2.0}, armature=True)
    result = run(
        InverseDynamicsController(model), sequence_trajectory(TRACKING_SEQUENCE, 3.0), opts
    )
    assert result.status is LoopStatus.COMPLETED, result.fault
    assert errors(model, result).rms_norm < 2e-3
