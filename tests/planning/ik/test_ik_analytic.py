"""Analytic IK: every branch reproduces the pose, the source configuration is among them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from yori.exceptions import NoSolutionFound
from yori.planning.ik.analytic import solve_analytic, to_convention
from yori.planning.ik.limits import default_limits
from yori.robot.dh import A3, A4, fk_closed_form, fk_dh, mirror_pose


def _angle_dist(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs((a - b + math.pi) % (2 * math.pi) - math.pi)))


@pytest.mark.parametrize("arm", ["left", "right"])
def test_1000_random_poses_all_branches_and_source(arm: str) -> None:
    rng = np.random.default_rng(20240 + (arm == "right"))
    n_branches = []
    for _ in range(1000):
        theta = rng.uniform(-math.pi, math.pi, 6)
        T = fk_dh(arm, theta)
        sol = solve_analytic(arm, T, convention="dh")
        assert sol.reachable, sol.reason
        for b in sol:
            np.testing.assert_allclose(fk_dh(arm, b.q), T, atol=1e-9, rtol=0)
        assert min(_angle_dist(b.q, theta) for b in sol) < 1e-8
        n_branches.append(len(sol))
    assert max(n_branches) == 8
    assert min(n_branches) >= 1


@pytest.mark.parametrize("arm", ["left", "right"])
def test_model_convention_and_limit_flags(arm: str) -> None:
    rng = np.random.default_rng(7)
    lim = default_limits()
    lo, hi = lim.chain(arm)
    for _ in range(300):
        q = rng.uniform(lo, hi)
        T = fk_dh(arm, to_convention(q, "model", "dh"))
        sol = solve_analytic(arm, T, convention="model")
        src = [b for b in sol if np.max(np.abs(b.q - q)) < 1e-8]
        assert len(src) == 1  # returned as the in-limit representative, not just mod 2 pi
        assert src[0].within_limits and not src[0].violations
        for b in sol:
            inside = bool(np.all(b.q >= lo - 1e-12) and np.all(b.q <= hi + 1e-12))
            assert b.within_limits == inside
            np.testing.assert_allclose(
                fk_dh(arm, to_convention(b.q, "model", "dh")), T, atol=1e-9, rtol=0
            )


def test_custom_limits_change_the_flags() -> None:
    theta = np.array([0.3, -0.2, 0.9, 0.4, -0.5, 1.0])
    T = fk_closed_form(theta)
    q = to_convention(theta, "dh", "model")
    tight_lo, tight_hi = q - 1e-3, q + 1e-3
    sol = solve_analytic("left", T, lower=tight_lo, upper=tight_hi)
    assert len(sol.feasible) == 1
    np.testing.assert_allclose(sol.feasible[0].q, q, atol=1e-9)


def test_wrist_singularity_picks_t6_by_convention() -> None:
    rng = np.random.default_rng(3)
    at_zero = 0
    for _ in range(200):
        theta = rng.uniform(-math.pi, math.pi, 6)
        theta[4] = math.pi / 2 - theta[2] - theta[3]  # t3 + t4 + t5 = pi/2: tool axis vertical
        T = fk_closed_form(theta)
        sol = solve_analytic("left", T, convention="dh")
        assert 1 <= len(sol) <= 4
        assert all(b.singular for b in sol)
        for b in sol:
            np.testing.assert_allclose(fk_closed_form(b.q), T, atol=1e-9, rtol=0)
        t6 = {round(float(b.q[5]), 12) for b in sol}
        assert len(t6) == 1  # one t6 per pose, by convention 0 where the position allows it
        at_zero += abs(t6.pop()) < 1e-12
        # With the current roll as the convention, the source configuration is recovered.
        sol = solve_analytic("left", T, convention="dh", singular_t6=theta[5])
        assert min(_angle_dist(b.q, theta) for b in sol) < 1e-8
    assert at_zero >= 100


def test_elbow_stretched_boundary_returns_coinciding_branches_once() -> None:
    theta = np.array([0.2, 0.1, 0.3, 0.0, 0.4, -0.3])  # t4 = 0: arm fully stretched
    T = fk_closed_form(theta)
    sol = solve_analytic("left", T, convention="dh")
    for b in sol:
        np.testing.assert_allclose(fk_closed_form(b.q), T, atol=1e-7, rtol=0)
    assert min(_angle_dist(b.q, theta) for b in sol) < 1e-6
    qs = [b.q for b in sol]
    for i in range(len(qs)):
        for j in range(i):
            assert _angle_dist(qs[i], qs[j]) > 1e-9


def test_right_arm_is_the_mirror_with_negated_waist() -> None:
    theta = np.array([0.4, 0.2, 0.7, 0.5, -0.3, 0.8])
    T_left = fk_closed_form(theta)
    mirrored = theta.copy()
    mirrored[0] = -mirrored[0]
    sol = solve_analytic("right", mirror_pose(T_left), convention="dh")
    assert min(_angle_dist(b.q, mirrored) for b in sol) < 1e-9


@pytest.mark.parametrize("arm", ["left", "right"])
def test_unreachable_pose_is_a_failure_value(arm: str) -> None:
    T = np.eye(4)
    T[:3, 3] = [1.5, 0.3 if arm == "left" else -0.3, 0.0]  # beyond a1 + a3 + a4
    sol = solve_analytic(arm, T)
    assert not sol.reachable and len(sol) == 0
    assert "outside" in sol.reason and f"{A3 + A4:.4f}" in sol.reason
    assert sol.nearest(np.zeros(6)) is None
    with pytest.raises(NoSolutionFound, match="no analytic IK solution"):
        sol.raise_if_empty()


def test_nearest_prefers_seed() -> None:
    q = np.array([0.1, 0.3, -0.5, 0.9, -0.2, 0.4])  # within the limits
    theta = to_convention(q, "model", "dh")
    sol = solve_analytic("left", fk_closed_form(theta))
    best = sol.nearest(q + 0.01)
    assert best is not None
    np.testing.assert_allclose(best.q, q, atol=1e-9)
