"""Jerk-optimised MPC: every bound holds, the initial state is imposed, it tracks and recovers."""

from __future__ import annotations

import numpy as np
import pytest
from tests.control.helpers import run, start_q

from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory
from yori.control.loop import LoopStatus
from yori.control.mpc import JerkMPCController, MPCBounds
from yori.control.reference import Reference, full_sampler
from yori.robot.model import RobotModel

N = 11
MODEL = RobotModel.load()


def _tight_bounds() -> MPCBounds:
    d = MODEL.description
    lower, upper = d.lower.copy(), d.upper.copy()
    upper[2] = -0.45  # shoulder pitch may not reach the reference's -0.3
    return MPCBounds(
        q_min=lower,
        q_max=upper,
        dq_max=np.full(N, 0.8),
        ddq_max=np.full(N, 4.0),
        tau_max=np.where(d.effort_limit > 20.0, 25.0, 4.0),
    )


def test_every_bound_holds_on_a_demanding_reference() -> None:
    q_far = start_q((0.0, 0.6, -0.3, 1.3, 0.6, 1.0))  # far away: the plan wants to rush
    bounds = _tight_bounds()
    mpc = JerkMPCController(MODEL, lambda t: Reference.hold(q_far, t), horizon=20, bounds=bounds)
    q0, dq0 = start_q(), np.zeros(N)
    dq0[1] = 0.5
    plan = mpc.solve(0.0, q0, dq0)
    assert plan is not None, mpc.last_status
    tol = 1e-3
    np.testing.assert_allclose(plan.q[0], q0, atol=tol)  # initial-state constraint
    np.testing.assert_allclose(plan.dq[0], dq0, atol=tol)
    assert np.all(plan.q[1:] >= bounds.q_min - tol) and np.all(plan.q[1:] <= bounds.q_max + tol)
    assert np.all(np.abs(plan.dq[1:]) <= bounds.dq_max + tol)
    assert np.all(np.abs(plan.a) <= bounds.ddq_max + tol)
    assert np.all(np.abs(plan.tau) <= bounds.tau_max + tol * 10)
    # the bounds are active: the plan runs into them rather than staying far inside
    assert np.max(np.abs(plan.dq)) > 0.95 * 0.8
    assert np.max(plan.q[:, 2]) > -0.45 - tol or np.max(np.abs(plan.a)) > 0.95 * 4.0
    # dynamics hold between steps
    dt = mpc.layout.dt
    np.testing.assert_allclose(
        plan.q[1:], plan.q[:-1] + dt * plan.dq[:-1] + 0.5 * dt**2 * plan.a, atol=tol
    )


def test_torque_bound_is_respected_under_gravity() -> None:
    d = MODEL.description
    tau_max = np.where(d.effort_limit > 20.0, 14.0, 3.0)
    bounds = MPCBounds(d.lower, d.upper, d.velocity_limit, np.full(N, 50.0), tau_max)
    q_up = start_q((0.0, 0.0, -1.4, 0.3, 0.0, 0.0))  # raised arm: large holding torque
    mpc = JerkMPCController(MODEL, lambda t: Reference.hold(q_up, t), bounds=bounds)
    plan = mpc.solve(0.0, start_q(), np.zeros(N))
    assert plan is not None, mpc.last_status
    assert np.all(np.abs(plan.tau) <= tau_max + 1e-2)
    assert np.max(np.abs(plan.tau[:, 2])) > 0.95 * 14.0  # the shoulder pitch bound is active


@pytest.mark.slow
def test_mpc_tracks_the_quintic_reference() -> None:
    traj = sequence_trajectory(TRACKING_SEQUENCE[:2], 1.0)
    result = run(JerkMPCController(MODEL, traj), traj)
    assert result.status is LoopStatus.COMPLETED
    assert result.recording is not None
    err = np.abs(result.recording.q - result.recording.q_ref)
    assert err.max() < 5e-3


def test_condensed_minimiser_equals_the_bounded_qp_when_no_bound_is_active() -> None:
    """Same linearisation, two solvers: the condensed CG minimiser and OSQP on the sparse QP."""
    model = RobotModel.load(payloads={"left": 2.0})
    traj = sequence_trajectory(TRACKING_SEQUENCE[:2], 1.0)
    rng = np.random.default_rng(3)
    fast = JerkMPCController(model, traj)
    exact = JerkMPCController(model, traj, eps=1e-7, max_iter=20000)
    sample = full_sampler(traj, model.joint_names)
    for t0 in (0.3, 0.31, 0.32, 1.1):
        q0 = sample(t0).q + rng.normal(0.0, 2e-3, N)
        dq0 = sample(t0).dq + rng.normal(0.0, 2e-2, N)
        a = fast.solve(t0, q0, dq0)
        assert fast.last_status == "solved (no bound active)"
        assert 0 < fast.last_iterations < 30  # preconditioned CG: a handful of steps
        b = exact.solve(t0, q0, dq0, condensed=False)
        assert a is not None and b is not None, exact.last_status
        assert exact.last_status.startswith("solved")
        np.testing.assert_allclose(a.a, b.a, atol=2e-3 * max(1.0, np.abs(b.a).max()))
        np.testing.assert_allclose(a.q, b.q, atol=2e-5)
        np.testing.assert_allclose(a.tau, b.tau, atol=1e-2)
        np.testing.assert_allclose(a.q[0], q0, atol=1e-12)  # the initial state, exactly
