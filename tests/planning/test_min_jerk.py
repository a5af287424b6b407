"""Minimum jerk: the closed-form quintic, limits, both via-point variants."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.limits import JointLimits, LimitKind
from yori.planning.min_jerk import (
    min_jerk,
    min_jerk_stop_at_vias,
    min_jerk_through_vias,
    through_vias_coefficients,
)
from yori.robot.model import RobotModel

ARM = JointLimits.from_description(arm="left").joint_names
Q0 = np.array([0.0, -0.3, 0.4, 0.0, 0.0])
Q1 = np.array([0.5, -1.0, 1.2, -0.4, 0.6])
QV = np.array([0.3, -0.8, 0.6, 0.2, 0.3])


def test_point_to_point_equals_closed_form_quintic() -> None:
    T = 1.7
    tr = min_jerk(Q0, Q1, ARM, T, dt=0.01)
    tau = tr.times / T
    D = Q1 - Q0
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / T
    dds = (60 * tau - 180 * tau**2 + 120 * tau**3) / T**2
    ddds = (60 - 360 * tau + 360 * tau**2) / T**3
    np.testing.assert_allclose(tr.q, Q0 + np.outer(s, D), atol=1e-12)
    np.testing.assert_allclose(tr.dq, np.outer(ds, D), atol=1e-11)
    np.testing.assert_allclose(tr.ddq, np.outer(dds, D), atol=1e-10)
    np.testing.assert_allclose(tr.jerk, np.outer(ddds, D), atol=1e-9)
    # squared-jerk integral of the closed form is 720 |D|^2 / T^5
    assert tr.resample(1e-3).jerk_integral() == pytest.approx(720 * D @ D / T**5, rel=1e-4)


def test_shortest_duration_within_all_limits(robot: RobotModel) -> None:
    lim = JointLimits.from_description(ARM).scaled(velocity=0.3, torque=0.5)
    model = robot.with_payload("left", 2.0)
    tr = min_jerk(Q0, Q1, ARM, limits=lim, model=model)
    rep = tr.check_limits(lim, model)
    assert rep.ok, str(rep)
    # shortest: 1 % faster violates something
    faster = min_jerk(Q0, Q1, ARM, tr.duration * 0.99)
    assert not faster.check_limits(lim, model).ok
    # independent torque recomputation
    i = len(tr.times) // 3
    qf = np.zeros(11)
    vf, af = np.zeros(11), np.zeros(11)
    qf[1:6], vf[1:6], af[1:6] = tr.q[i], tr.dq[i], tr.ddq[i]
    tau = model.mass_matrix(qf) @ af + model.nonlinear(qf, vf)
    assert np.all(np.abs(tau[1:6]) <= lim.torque * (1 + 1e-6))
    assert np.allclose(tr.q[0], Q0) and np.allclose(tr.q[-1], Q1)
    assert np.allclose(tr.dq[[0, -1]], 0.0) and np.allclose(tr.ddq[[0, -1]], 0.0)


def test_stop_at_via_is_at_rest_there() -> None:
    lim = JointLimits.from_description(ARM)
    tr = min_jerk_stop_at_vias([Q0, QV, Q1], ARM, limits=lim)
    k = int(np.argmin(np.linalg.norm(tr.q - QV, axis=1)))
    assert np.allclose(tr.q[k], QV, atol=1e-12)
    assert np.allclose(tr.dq[k], 0.0, atol=1e-12)
    assert tr.check_limits(lim, kinds=[LimitKind.VELOCITY, LimitKind.ACCELERATION]).ok


def test_through_via_passes_without_stopping_and_is_smoother() -> None:
    lim = JointLimits.from_description(ARM)
    stop = min_jerk_stop_at_vias([Q0, QV, Q1], ARM, durations=[1.0, 1.0], dt=1e-3)
    thru = min_jerk_through_vias([Q0, QV, Q1], ARM, fractions=[0.5, 0.5], duration=2.0, dt=1e-3)
    k = int(np.argmin(np.abs(thru.times - 1.0)))
    assert np.allclose(thru.q[k], QV, atol=1e-12)
    assert np.linalg.norm(thru.dq[k]) > 0.1
    assert thru.jerk_integral() < stop.jerk_integral()
    # C2 at the via: velocity and acceleration continuous
    assert np.allclose(thru.ddq[k - 1], thru.ddq[k + 1], atol=0.05)
    # the optimised split is no worse than any other split at the same total time
    wp = np.array([Q0, QV, Q1])
    opt = min_jerk_through_vias(wp, ARM, limits=lim)
    assert opt.check_limits(lim).ok
    f_opt = opt.times[int(np.argmin(np.linalg.norm(opt.q - QV, axis=1)))] / opt.duration
    j_opt = through_vias_coefficients(wp, np.array([f_opt, 1 - f_opt]))[1]
    for f in (0.3, 0.4, 0.5, 0.6, 0.7):
        assert j_opt <= through_vias_coefficients(wp, np.array([f, 1 - f]))[1] * (1 + 1e-3)


def test_via_velocity_is_least_squares_optimal() -> None:
    """Perturbing the solved via velocity/acceleration only increases the jerk integral."""
    wp = np.array([Q0, QV, Q1])
    h = np.array([0.8, 1.2])
    c, J = through_vias_coefficients(wp, h)
    from yori.planning.trajectory import quintic_hermite_coefficients

    v = c[1, :, 1] / h[1]
    a = 2 * c[1, :, 2] / h[1] ** 2
    G = np.array([[36.0, 72, 120], [72, 192, 360], [120, 360, 720]])
    rng = np.random.default_rng(3)
    z = np.zeros(5)
    for _ in range(5):
        dv, da = rng.normal(0, 0.1, 5), rng.normal(0, 0.5, 5)
        c0 = quintic_hermite_coefficients(Q0, z, z, QV, v + dv, a + da, h[0])
        c1 = quintic_hermite_coefficients(QV, v + dv, a + da, Q1, z, z, h[1])
        Jp = sum(
            np.einsum("nk,kl,nl->", cc[:, 3:], G, cc[:, 3:]) / hh**5
            for cc, hh in ((c0, h[0]), (c1, h[1]))
        )
        assert Jp > J
