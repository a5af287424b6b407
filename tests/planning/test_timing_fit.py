"""The duration fit of a time-scaled shape: the torque bound in closed form (timing.py)."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.limits import JointLimits
from yori.planning.min_jerk import min_jerk
from yori.planning.timing import LimitInfeasibleError, fit_duration, torque_scale
from yori.robot.model import RobotModel

ARM = JointLimits.from_description(arm="left").joint_names
Q0 = np.array([0.0, -0.3, 0.4, 0.0, 0.0])
Q1 = np.array([0.9, -1.2, 1.4, -0.6, 0.8])


def _ratio(traj, lim: JointLimits, model: RobotModel) -> float:  # type: ignore[no-untyped-def]
    return float(np.max(np.abs(traj.torques(model)) / lim.subset(traj.joint_names).torque))


def test_torque_scale_puts_the_binding_knot_exactly_on_its_limit(robot: RobotModel) -> None:
    model = robot.with_payload("left", 1.5)
    lim = JointLimits.from_description(ARM).scaled(torque=0.35)
    shape = min_jerk(Q0, Q1, ARM, 0.3, dt=0.01)  # far too fast for these torques
    assert _ratio(shape, lim, model) > 1.5
    k = torque_scale(shape, lim, model)
    assert k > 1.0
    # the retimed shape's worst knot sits on its limit: RNEA recomputed, not the formula
    assert _ratio(shape.retimed(k), lim, model) == pytest.approx(1.0, abs=1e-9)
    assert _ratio(shape.retimed(0.99 * k), lim, model) > 1.0
    assert _ratio(shape.retimed(1.01 * k), lim, model) < 1.0


def test_fit_duration_is_the_shortest_within_torque(robot: RobotModel) -> None:
    model = robot.with_payload("left", 1.5)
    lim = JointLimits.from_description(ARM).scaled(torque=0.35)

    def build(T: float):  # type: ignore[no-untyped-def]
        return min_jerk(Q0, Q1, ARM, T, dt=0.002)

    fitted = fit_duration(build, lim, model, rel_tol=1e-3)
    assert fitted.check_limits(lim, model).ok
    assert not build(fitted.duration * 0.995).check_limits(lim, model).ok


def test_gravity_over_the_limit_has_no_duration(robot: RobotModel) -> None:
    model = robot.with_payload("left", 12.0)
    lim = JointLimits.from_description(ARM).scaled(torque=0.2)
    shape = min_jerk(Q0, Q1, ARM, 1.0, dt=0.01)
    with pytest.raises(LimitInfeasibleError, match="gravity alone") as err:
        torque_scale(shape, lim, model)
    assert err.value.joint in ARM
