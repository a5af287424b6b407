"""Impedance: F = K dx + D dv, J^T F, the synchronisation force, and the push in simulation."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from tests.control.helpers import start_q

from yori.control.impedance import ArmImpedance, ImpedanceController
from yori.control.loop import ControlLoop, LoopStatus
from yori.control.reference import Reference, TaskTarget
from yori.hardware.backend import JointState
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

N = 11
RNG = np.random.default_rng(11)


def _state(q: np.ndarray, dq: np.ndarray) -> JointState:
    return JointState(t=0.0, q=q, dq=dq, tau=np.zeros(N))


def test_wrench_is_k_dx_plus_d_dv_and_torque_is_jt_f() -> None:
    model = RobotModel.load()
    imp = ArmImpedance.make(800.0, 30.0)
    ctrl = ImpedanceController(model, {"left": imp}, feedforward=False, null_damping=0.0, dt=None)
    q, dq = start_q(), RNG.uniform(-0.3, 0.3, N)
    pose = model.fk(q, "left_tcp")
    dx = np.array([0.01, -0.02, 0.015])
    rot = pin.exp3(np.array([0.02, 0.0, -0.01])) @ pose[:3, :3]
    vd = np.array([0.1, 0.0, -0.05, 0.0, 0.2, 0.0])
    target = TaskTarget.make(pose[:3, 3] + dx, rot, vd[:3], vd[3:])
    ref = Reference(0.0, q, np.zeros(N), np.zeros(N), {"left": target})
    tau = ctrl.compute(_state(q, dq), ref).tau_ff
    jac = model.jacobian(q, "left_tcp")
    v = jac @ dq
    expected_f = np.concatenate([dx, pin.log3(rot @ pose[:3, :3].T)]) * imp.stiffness
    expected_f += imp.damping * (vd - v)
    np.testing.assert_allclose(ctrl.last_wrenches["left"], expected_f, rtol=1e-9)
    # joints outside the left chain hold the joint reference with their PD; others J^T F + h
    free = ~np.isin(np.arange(N), model.description.chain_indices("left"))
    jt_f = jac.T @ expected_f
    rest = tau - model.nonlinear(q, dq) - jt_f
    np.testing.assert_allclose(rest[~free], 0.0, atol=1e-9)
    np.testing.assert_allclose(rest[free], -ctrl.joint_kd[free] * dq[free], atol=1e-9)


def test_sync_force_restores_the_commanded_offset() -> None:
    model = RobotModel.load()
    q = start_q()
    arms = {"left": ArmImpedance.make(0.0, 0.0), "right": ArmImpedance.make(0.0, 0.0)}
    ctrl = ImpedanceController(model, arms, sync_stiffness=500.0, feedforward=False)
    pl, pr = model.fk(q, "left_tcp")[:3, 3], model.fk(q, "right_tcp")[:3, 3]
    shift = np.array([0.0, 0.02, 0.0])  # commanded: the left further out by 2 cm
    tasks = {"left": TaskTarget.make(pl + shift), "right": TaskTarget.make(pr)}
    ctrl.compute(_state(q, np.zeros(N)), Reference(0.0, q, np.zeros(N), np.zeros(N), tasks))
    np.testing.assert_allclose(ctrl.last_wrenches["left"][:3], 500.0 * shift, atol=1e-9)
    np.testing.assert_allclose(ctrl.last_wrenches["right"][:3], -500.0 * shift, atol=1e-9)


def _push(
    imp: ArmImpedance, force: np.ndarray, push_s: float, total_s: float
) -> tuple[float, float]:
    """Displacement of the left tcp at the end of a constant push, and after release."""
    model = RobotModel.load(armature=True)
    q0 = start_q()
    ctrl = ImpedanceController(model, {"left": imp})
    with MujocoBackend(SimOptions(rotor_inertia=True), q0=q0) as sim:
        sim.apply_wrench("left_tcp", force, duration=push_s)
        home = sim.site_pose("left_tcp")[:3, 3]
        loop = ControlLoop(sim)
        assert (
            loop.run(ctrl, lambda t: Reference.hold(q0, t), push_s).status is LoopStatus.COMPLETED
        )
        pushed = sim.site_pose("left_tcp")[:3, 3] - home
        result = loop.run(ctrl, lambda t: Reference.hold(q0, t), total_s - push_s)
        assert result.status is LoopStatus.COMPLETED
        after = sim.site_pose("left_tcp")[:3, 3] - home
    return float(pushed @ force / np.linalg.norm(force)), float(np.linalg.norm(after))


def test_compliant_arm_yields_by_f_over_k_and_returns() -> None:
    force = np.array([0.0, 0.0, 10.0])
    imp = ArmImpedance.make(200.0, 5.0)
    pushed, after = _push(imp, force, 1.5, 3.0)
    assert pushed == pytest.approx(10.0 / 200.0, rel=0.1)  # 5 cm: K dx = F at rest
    assert after < 2e-3


def test_stiff_arm_does_not_yield() -> None:
    force = np.array([0.0, 0.0, 10.0])
    pushed, _ = _push(ArmImpedance.stiff(), force, 0.8, 1.0)
    assert pushed == pytest.approx(10.0 / 3000.0, rel=0.25)
    assert pushed < 5e-3
