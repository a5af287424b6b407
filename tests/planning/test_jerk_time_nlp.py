"""The jerk/time NLP (eq. 2.38-2.52) on the seed scenario, warm-started from TOPP-RA."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.jerk_time_nlp import JerkTimeResult, optimize_jerk_time
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.metrics import measure
from yori.planning.scenario import SeedScenario
from yori.planning.toppra_param import toppra_parameterize
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

KINDS = (LimitKind.POSITION, LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.TORQUE)


@pytest.fixture(scope="module")
def setup() -> tuple[RobotModel, JointLimits, Trajectory, np.ndarray, float]:
    sc = SeedScenario()
    model = RobotModel.load(payloads={"left": sc.payload_kg})
    lim = JointLimits.from_description(sc.joint_names).scaled(torque=0.5)
    tp = toppra_parameterize(sc.reference_path().by_arc_length(), lim, model)
    qv = sc.key_configurations()[1]
    fv = tp.times[int(np.argmin(np.linalg.norm(tp.q - qv, axis=1)))] / tp.duration
    return model, lim, tp, qv, float(fv)


@pytest.fixture(scope="module")
def result(setup: tuple) -> JerkTimeResult:
    model, lim, tp, qv, fv = setup
    return optimize_jerk_time(tp, lim, model, vias=[(fv, qv)])


def test_within_limits_by_checker_and_independent_rnea(
    setup: tuple, result: JerkTimeResult
) -> None:
    model, lim, *_ = setup
    tr = result.trajectory
    assert tr.check_limits(lim, model, kinds=KINDS).ok
    for q, dq, ddq in zip(tr.q, tr.dq, tr.ddq, strict=True):
        qf, vf, af = np.zeros(11), np.zeros(11), np.zeros(11)
        qf[:6], vf[:6], af[:6] = q, dq, ddq
        tau = (model.mass_matrix(qf) @ af + model.nonlinear(qf, vf))[:6]
        assert np.all(np.abs(tau) <= lim.torque * (1 + 1e-6))


def test_boundary_conditions_and_via(setup: tuple, result: JerkTimeResult) -> None:
    _, _, tp, qv, _ = setup
    tr = result.trajectory
    np.testing.assert_allclose(tr.q[0], tp.q[0], atol=1e-6)
    np.testing.assert_allclose(tr.q[-1], tp.q[-1], atol=1e-6)
    assert np.allclose(tr.dq[[0, -1]], 0.0, atol=1e-6)
    assert np.allclose(tr.ddq[[0, -1]], 0.0, atol=1e-6)
    assert np.min(np.linalg.norm(tr.q - qv, axis=1)) < 1e-6


def test_lower_squared_jerk_than_toppra(setup: tuple, result: JerkTimeResult) -> None:
    model, _, tp, _, _ = setup
    assert measure(result.trajectory, model).jerk_integral < measure(tp, model).jerk_integral
