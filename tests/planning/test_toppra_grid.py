"""TOPP-RA on a straight line with the whole grid's constraints precomputed (toppra_grid).

The precomputed torque coefficients are RNEA's (checked against ``M ddq + C dq + g`` from the
mass matrix and the nonlinear effects); the precomputed constraint gives toppra's own
``JointTorqueConstraint`` result on the same grid; the length-chosen grid times no motion
longer than the former fixed 101-point grid; and the timed motions, resampled at the 1 kHz
control rate, keep every joint's velocity, acceleration and RNEA torque (payload included) within
the bounds of the ``toppra`` law, the continuous ratings, with the torque binding somewhere.
"""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.limits import JointLimits, LimitKind
from yori.planning.timing_law import Timer
from yori.planning.toppra_grid import MAX_POINTS, MIN_POINTS, gridpoints, line_dynamics
from yori.planning.toppra_line import LinePath, toppra_segment
from yori.planning.toppra_param import velocity_profile
from yori.robot.model import RobotModel

KINDS = (LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.JERK, LimitKind.TORQUE)
TOL = 1e-6
"""Relative overshoot allowed at 1 kHz (the law is fitted at 2 ms with 0.5 % to spare)."""


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.load()


@pytest.fixture(scope="module")
def timer(robot: RobotModel) -> Timer:
    return Timer(robot, JointLimits.from_description(), 0.5)


def _lines(robot: RobotModel, count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Seeded random lines of the waist and the left arm (up to ~1.6 rad per joint)."""
    rng = np.random.default_rng(seed)
    lim = JointLimits.from_description()
    moving = list(range(6))
    out = []
    for _ in range(count):
        q0 = np.zeros(robot.nq)
        q1 = np.zeros(robot.nq)
        lo, hi = 0.5 * lim.lower[moving], 0.5 * lim.upper[moving]
        q0[moving] = rng.uniform(lo, hi)
        q1[moving] = np.clip(q0[moving] + rng.uniform(-1.6, 1.6, 6), lo, hi)
        out.append((q0, q1))
    return out


def test_line_coefficients_are_rnea(robot: RobotModel) -> None:
    loaded = robot.with_payload("left", 2.0)
    q0, q1 = _lines(robot, 1, 3)[0]
    path = LinePath(q0, q1, robot.joint_names)
    s = np.linspace(0.0, 1.0, 7)
    a, b, c = line_dynamics(path, loaded, s)
    rng = np.random.default_rng(5)
    d = q1 - q0
    for i, si in enumerate(s):
        u, sd = rng.uniform(-3.0, 3.0), rng.uniform(0.0, 2.0)
        q = q0 + si * d
        tau = loaded.mass_matrix(q) @ (u * d) + loaded.nonlinear(q, sd * d)
        np.testing.assert_allclose(a[i] * u + b[i] * sd**2 + c[i], tau, rtol=1e-9, atol=1e-9)


def test_precomputed_constraint_matches_toppra_torque_constraint(
    robot: RobotModel, timer: Timer
) -> None:
    from yori.planning.toppra_grid import line_profile

    loaded = robot.with_payload("left", 2.5)
    bounds = timer.bounds()
    for q0, q1 in _lines(robot, 4, 11):
        path = LinePath(q0, q1, robot.joint_names)
        ss_ref, sd_ref, _ = velocity_profile(path, bounds, loaded, 101)
        ss, sd, _ = line_profile(path, bounds, loaded, 101)
        assert ss is not None and sd is not None and sd_ref is not None
        np.testing.assert_allclose(ss, ss_ref)
        np.testing.assert_allclose(sd, sd_ref, rtol=1e-6, atol=1e-6)


def test_grid_grows_with_the_line() -> None:
    assert gridpoints(np.array([0.01, 0.0])) == MIN_POINTS
    assert gridpoints(np.array([0.0, -0.9])) == 61  # one point every 0.015 rad
    assert gridpoints(np.array([3.0, 0.0])) == MAX_POINTS


def test_length_grid_is_no_slower_than_the_fixed_grid(robot: RobotModel, timer: Timer) -> None:
    loaded = robot.with_payload("left", 2.0)
    names = robot.joint_names
    for q0, q1 in _lines(robot, 6, 17):
        kw = {"peak_torque": timer.limits.torque, "label": "toppra"}
        short = toppra_segment(q0, q1, names, timer.bounds(), loaded, **kw)
        fixed = toppra_segment(q0, q1, names, timer.bounds(), loaded, points=101, **kw)
        # 2e-3: the relative tolerance of the final duration fit (its bisection)
        assert short.duration <= fixed.duration * (1.0 + 2e-3), (short.duration, fixed.duration)


def test_timed_lines_within_the_bounds_at_1khz(robot: RobotModel, timer: Timer) -> None:
    """Torque at the continuous ratings binds on the heavy load (ratio > 0.9 somewhere)."""
    bounds = timer.bounds()
    worst = 0.0
    for mass, seed in ((0.0, 23), (1.5, 29), (2.5, 31)):
        model = robot if mass == 0.0 else robot.with_payload("left", mass)
        for q0, q1 in _lines(robot, 4, seed):
            tr = Timer(robot, timer.limits, timer.speed).motion("toppra", q0, q1, None, model)
            assert tr.label == "toppra"
            np.testing.assert_allclose(tr.q[[0, -1]], [q0, q1], atol=1e-12)
            fine = tr.resample(0.001)
            rep = fine.check_limits(bounds, model, kinds=KINDS, tol=TOL)
            assert rep.ok, str(rep)
            tau = fine.torques(model)
            worst = max(worst, float(np.max(np.abs(tau) / bounds.torque)))
    assert worst > 0.9, worst


def test_loose_rows_are_the_point_acceleration_along_each_direction(robot: RobotModel) -> None:
    """``a u + b x`` of a point fixed at the tool: its acceleration (finite differences of
    forward kinematics along ``s(t) = s_i + s' t + u t^2 / 2``) along the 13 directions."""
    from yori.planning.toppra_grid import DIRECTIONS, LooseLoad, loose_rows

    q0, q1 = _lines(robot, 1, 3)[0]
    path = LinePath(q0, q1, robot.joint_names)
    point = np.array([0.05, -0.02, 0.1])
    loose = LooseLoad(("left_tcp",), point[None], np.array([2.5]))
    s = np.linspace(0.0, 1.0, 101)
    a, b, bound = loose_rows(path, robot, loose)(s)
    assert a.shape == b.shape == (101, 13) and np.all(bound == 2.5)
    h = 1e-4
    for i, u, sd in ((20, 1.7, 0.9), (60, -2.0, 1.4)):
        at = s[i] + sd * np.array([-h, 0.0, h]) + 0.5 * u * np.array([h, 0.0, h]) ** 2
        P = [(robot.fk(q0 + x * (q1 - q0), "left_tcp") @ np.append(point, 1.0))[:3] for x in at]
        acc = (P[0] - 2.0 * P[1] + P[2]) / h**2
        np.testing.assert_allclose(a[i] * u + b[i] * sd**2, DIRECTIONS @ acc, atol=2e-3)
