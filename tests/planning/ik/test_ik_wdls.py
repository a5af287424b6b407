"""WDLS (Pseudocode 1, eq. 2.32): the weighted step, convergence, and never leaving the limits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from yori.planning.ik.analytic import to_convention
from yori.planning.ik.limits import default_limits
from yori.planning.ik.wdls import WDLSParams, _step, joint_limit_weight, wdls_pose, wdls_solve
from yori.robot.dh import fk_dh

LO, HI = default_limits().chain("left")


def _fk(q: np.ndarray) -> np.ndarray:
    return fk_dh("left", to_convention(q, "model", "dh"))


def _jac(q: np.ndarray) -> np.ndarray:
    """Finite-difference Jacobian [linear; angular] from the closed form (independent of the IK)."""
    h = 1e-7
    T0 = _fk(q)
    J = np.zeros((6, 6))
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = h
        T1 = _fk(q + dq)
        S = T1[:3, :3] @ T0[:3, :3].T
        J[:3, j] = (T1[:3, 3] - T0[:3, 3]) / h
        J[3:, j] = 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]]) / h
    return J


def test_weight_is_eq_2_32_and_grows_towards_a_limit() -> None:
    lo, hi, eps = np.array([-1.0]), np.array([2.0]), 1e-3
    for q in (-0.9, 0.5, 1.95):
        expected = 1 / ((q + 1.0) ** 2 + eps) + 1 / ((2.0 - q) ** 2 + eps)
        assert abs(joint_limit_weight([q], lo, hi, eps)[0] - expected) < 1e-12
    qs = np.linspace(0.5, 1.999, 50)
    w = [joint_limit_weight([q], lo, hi, eps)[0] for q in qs]
    assert np.all(np.diff(w) > 0)


def test_step_solves_the_weighted_least_norm_problem() -> None:
    # qdot minimises qdot' W qdot + |J qdot - e|^2 / lambda  <=>  (J'J + lambda W) qdot = J'e
    rng = np.random.default_rng(0)
    for _ in range(20):
        J, e = rng.normal(size=(6, 11)), rng.normal(size=6)
        w, lam = rng.uniform(0.1, 100.0, 11), 10 ** rng.uniform(-6, -1)
        dq = _step(e, J, 1.0 / w, lam)
        np.testing.assert_allclose((J.T @ J + lam * np.diag(w)) @ dq, J.T @ e, atol=1e-8)


def test_a_joint_near_its_limit_moves_less() -> None:
    J = np.eye(2)
    e = np.array([0.1, 0.1])
    lo, hi = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    q = np.array([0.95, 0.0])  # joint 0 near its upper limit
    w = joint_limit_weight(q, lo, hi, 1e-3)
    dq = _step(e, J, 1.0 / w, 1e-1)
    assert abs(dq[0]) < 0.5 * abs(dq[1])


def test_converges_on_reachable_poses() -> None:
    rng = np.random.default_rng(42)
    converged = 0
    n = 200
    for _ in range(n):
        q_src = rng.uniform(LO + 0.1, HI - 0.1)
        T = _fk(q_src)
        q0 = np.clip(q_src + rng.normal(0.0, 0.2, 6), LO, HI)
        res = wdls_pose(_fk, _jac, T, q0, LO, HI, WDLSParams(tolerance=1e-7))
        if res.converged:
            converged += 1
            T_got = _fk(res.q)
            assert np.max(np.abs(T_got[:3, 3] - T[:3, 3])) < 1e-6
            assert np.all(res.q >= LO) and np.all(res.q <= HI)
    assert converged >= 0.95 * n


def test_position_only() -> None:
    q_src = np.array([0.2, 0.3, -0.6, 0.9, 0.4, -0.2])
    T = _fk(q_src)
    res = wdls_pose(
        _fk, _jac, T, np.zeros(6), LO, HI, WDLSParams(tolerance=1e-9), position_only=True
    )
    assert res.converged
    assert np.linalg.norm(_fk(res.q)[:3, 3] - T[:3, 3]) < 1e-8


@settings(max_examples=40, deadline=None)
@given(
    start=st.lists(st.floats(-4.0, 4.0), min_size=6, max_size=6),
    goal=st.lists(st.floats(-1.5, 1.5), min_size=3, max_size=3),
)
def test_never_leaves_the_limits(start: list[float], goal: list[float]) -> None:
    seen: list[np.ndarray] = []
    T_goal = np.eye(4)
    T_goal[:3, 3] = goal  # often out of reach: the iterate must still stay inside

    def residual(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        seen.append(q.copy())
        T = _fk(q)
        return T_goal[:3, 3] - T[:3, 3], _jac(q)[:3]

    res = wdls_solve(residual, np.array(start), LO, HI, WDLSParams(max_iterations=30))
    seen.append(res.q)
    for q in seen:
        assert np.all(q >= LO) and np.all(q <= HI)
