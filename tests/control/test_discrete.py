"""The impedance law's damping against a 1 kHz loop with one tick of delay (the BEAR buses).

The cause of the wrist-pitch torque faults on the BEAR backend: a task-space damping sized for
a 2 kg arm reflects onto the 0.0015 kg m^2 Koala wrist as ``lambda dt ~ 1.3`` -- stable on the
direct MuJoCo backend (bound 2), unstable one tick late (bound 1).
"""

from __future__ import annotations

import numpy as np
import pytest
from tests.control.helpers import start_q

from yori.control.discrete import DAMPING_STEP_LIMIT, damping_excess, damping_steps
from yori.control.impedance import ArmImpedance, ImpedanceController
from yori.control.loop import ControlLoop, LoopStatus
from yori.control.reference import Reference
from yori.control.safety import SafetyGuard
from yori.hardware.bear.backend import BearBackend
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

DT = 0.001


def test_excess_clips_only_the_fast_modes() -> None:
    rng = np.random.default_rng(3)
    a = rng.normal(size=(6, 6))
    mass = a @ a.T + 0.01 * np.eye(6)
    b = rng.normal(size=(6, 6))
    damping = b @ b.T * 5.0
    before = damping_steps(mass, damping, DT)
    assert before[-1] > DAMPING_STEP_LIMIT  # the case under test
    cut = damping_excess(mass, damping, DT)
    assert cut is not None
    after = damping_steps(mass, damping - cut, DT)
    slow = before < DAMPING_STEP_LIMIT
    np.testing.assert_allclose(after[: slow.sum()], before[slow], rtol=1e-9)
    np.testing.assert_allclose(after[slow.sum() :], DAMPING_STEP_LIMIT, rtol=1e-9)
    assert damping_excess(mass, damping - cut, DT, DAMPING_STEP_LIMIT * 1.001) is None


def _compliant(model: RobotModel, dt: float | None) -> ImpedanceController:
    """The executor's compliant arm (stiffness 600 N/m, 5 N m/rad, wrist apparent inertia)."""
    arm = ArmImpedance.make(600.0, 5.0, apparent_inertia=0.002)
    return ImpedanceController(model, {"left": arm}, null_damping=0.05, dt=dt)


def test_reflected_damping_exceeds_the_delay_bound_at_the_wrist() -> None:
    model = RobotModel.load()
    q = start_q()
    ctrl = _compliant(model, None)
    ref = Reference.hold(q, 0.0)
    ctrl.compute(_state(q), ref)
    jac = model.jacobian(q, "left_tcp")
    arm = ctrl.arms["left"]
    steps = damping_steps(
        model.mass_matrix(q), ctrl.joint_damping({"left": (jac, arm.damping)}), DT
    )
    assert steps[-1] > 1.0  # over the bound of a loop one tick late


def _state(q: np.ndarray):  # type: ignore[no-untyped-def]
    from yori.hardware.backend import JointState

    return JointState(0.0, q, np.zeros(q.size), np.zeros(q.size))


@pytest.mark.parametrize(("dt", "completes"), [(None, False), (DT, True)])
def test_compliant_hold_over_the_bear_buses(dt: float | None, completes: bool) -> None:
    """Over the emulated buses (one tick late) the unbounded law oscillates into the torque
    limit within 0.4 s; the bounded one holds with the wrist torque at its gravity load."""
    model = RobotModel.load()
    q0 = start_q()
    q_start = q0.copy()
    q_start[4] += 0.02  # left_wrist_pitch off its reference: excites the wrist mode
    plant = MujocoBackend(SimOptions(dt=DT), q0=q_start)
    with BearBackend(emulate=True, plant=plant) as robot:
        loop = ControlLoop(robot, SafetyGuard.for_robot(tracking_error=0.35), record=True)
        result = loop.run(_compliant(model, dt), lambda t: Reference.hold(q0, t), 0.4)
    if not completes:
        assert result.status is LoopStatus.FAULTED
        assert result.fault is not None and "torque" in result.fault.reason
        return
    assert result.status is LoopStatus.COMPLETED
    assert result.recording is not None
    tau = result.recording.tau[100:, 4]  # after the first 0.1 s
    assert float(np.abs(tau).max()) < 1.0
    assert float(np.ptp(tau[-100:])) < 0.05  # settled: no tick-to-tick ringing
