"""TOPP-RA: limits respected, time optimal along the path, failures reported."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.joint_path import JointPath
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.scenario import SeedScenario
from yori.planning.toppra_param import ParameterizationError, toppra_parameterize
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

KINDS = (LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.TORQUE)


@pytest.fixture(scope="module")
def loaded() -> RobotModel:
    return RobotModel.load(payloads={"left": 2.0})


@pytest.fixture(scope="module")
def path() -> JointPath:
    return SeedScenario().reference_path().by_arc_length()


@pytest.fixture(scope="module")
def limits() -> JointLimits:
    # torque tightened so that it binds somewhere on the path
    return JointLimits.from_description(SeedScenario().joint_names).scaled(torque=0.5)


@pytest.fixture(scope="module")
def optimal(path: JointPath, limits: JointLimits, loaded: RobotModel) -> Trajectory:
    return toppra_parameterize(path, limits, loaded)


def _independent_torques(tr: Trajectory, model: RobotModel) -> np.ndarray:
    out = []
    for q, dq, ddq in zip(tr.q, tr.dq, tr.ddq, strict=True):
        qf, vf, af = np.zeros(11), np.zeros(11), np.zeros(11)
        qf[:6], vf[:6], af[:6] = q, dq, ddq
        out.append((model.mass_matrix(qf) @ af + model.nonlinear(qf, vf))[:6])
    return np.array(out)


def test_respects_velocity_acceleration_and_torque(
    optimal: Trajectory, limits: JointLimits, loaded: RobotModel, path: JointPath
) -> None:
    rep = optimal.check_limits(limits, loaded, kinds=KINDS)
    assert rep.ok, str(rep)
    tau = _independent_torques(optimal, loaded)
    assert np.all(np.abs(tau) <= limits.torque * (1 + 1e-6))
    assert rep[LimitKind.TORQUE].ratio > 0.95 or rep[LimitKind.ACCELERATION].ratio > 0.95
    # boundary conditions: the path's ends, at rest
    np.testing.assert_allclose(optimal.q[0], path(0.0), atol=1e-6)
    np.testing.assert_allclose(optimal.q[-1], path(1.0), atol=1e-6)
    assert np.allclose(optimal.dq[[0, -1]], 0.0, atol=1e-6)


def _shortest_uniform_scaling(slow: Trajectory, limits: JointLimits, model: RobotModel) -> float:
    """Smallest duration of ``slow`` uniformly time scaled that fits, by bisection."""
    lo, hi = 1e-3, 1.0
    assert slow.check_limits(limits, model, kinds=KINDS).ok
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if slow.retimed(mid).check_limits(limits, model, kinds=KINDS).ok:
            hi = mid
        else:
            lo = mid
    return hi * slow.duration


def test_time_optimal_along_its_path(
    optimal: Trajectory, limits: JointLimits, loaded: RobotModel, path: JointPath
) -> None:
    # slower parameterisations of the same path: min-jerk and linear time profiles, and
    # TOPP-RA with halved limits; none may beat TOPP-RA when uniformly sped up.
    slow = [
        path.as_trajectory(5.0, profile="min_jerk", dt=0.005),
        path.as_trajectory(5.0, profile="linear", dt=0.005),
        toppra_parameterize(
            path, limits.scaled(velocity=0.5, acceleration=0.5, torque=0.9), loaded
        ),
    ]
    for tr in slow:
        assert _shortest_uniform_scaling(tr, limits, loaded) >= optimal.duration * (1 - 1e-3)


def test_not_controllable_is_reported_with_the_constraint(
    path: JointPath, loaded: RobotModel
) -> None:
    weak = JointLimits.from_description(SeedScenario().joint_names).scaled(torque=0.05)
    with pytest.raises(ParameterizationError) as err:
        toppra_parameterize(path, weak, loaded)
    assert err.value.constraint == "torque"
    assert "gravity" in str(err.value)


def test_degenerate_path_ends_are_refitted(limits: JointLimits) -> None:
    raw = SeedScenario().reference_path()  # rest-to-rest in s: q'(0) ~ 0
    tr = toppra_parameterize(raw, limits)
    assert tr.check_limits(limits, kinds=KINDS[:2]).ok
    np.testing.assert_allclose(tr.q[-1], raw(1.0), atol=1e-3)
