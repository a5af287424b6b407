"""Issue 4 acceptance: every backend reaches >= 95 % of 200 fixed reachable targets (restarts
allowed), each solution verified by an independent FK (dh.py's closed form) to 1e-4 m / 1e-3 rad."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.ik import make_solver
from yori.planning.ik.limits import default_limits
from yori.planning.ik.targets import reachable_targets
from yori.robot.dh import MODEL_TO_DH, fk_dh

_CHAIN = {"left": [0, 1, 2, 3, 4, 5], "right": [0, 6, 7, 8, 9, 10]}


def _tcp(arm: str, q: np.ndarray) -> np.ndarray:
    T = fk_dh(arm, q[_CHAIN[arm]] + MODEL_TO_DH).copy()
    T[:3, 3] += 0.15 * T[:3, 2]
    return T


def _errors(T: np.ndarray, goal: np.ndarray) -> tuple[float, float]:
    c = (np.trace(T[:3, :3].T @ goal[:3, :3]) - 1.0) / 2.0
    return float(np.linalg.norm(T[:3, 3] - goal[:3, 3])), float(np.arccos(np.clip(c, -1, 1)))


CASES = reachable_targets(200, seed=2024)


def test_target_set_is_reachable_by_construction() -> None:
    lim = default_limits()
    assert len(CASES) == 200
    assert sum(len(c.targets) == 2 for c in CASES) == 40
    for c in CASES:
        assert lim.contains(c.source_q)
        for t in c.targets:
            assert t.pose is not None
            pe, re = _errors(_tcp(t.arm, c.source_q), t.pose)
            assert pe < 1e-12 and re < 1e-6
            assert t.pose[0, 3] > 0.3  # in front of the robot


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["analytic", "wdls", "mink", "placo"])
def test_backend_reaches_95_percent_and_verifies_by_fk(backend: str) -> None:
    solver = make_solver(backend)
    lim = default_limits()
    verified = 0
    for c in CASES:
        res = solver.solve(c.targets, seed_q=np.zeros(11))
        assert lim.contains(res.q, tol=1e-9)
        if not res.success:
            assert "position residual" in res.reason
            continue
        errs = [_errors(_tcp(t.arm, res.q), t.pose) for t in c.targets if t.pose is not None]
        assert all(pe < 1e-4 and re < 1e-3 for pe, re in errs), (backend, errs)
        verified += 1
    assert verified >= 0.95 * len(CASES), f"{backend}: {verified}/{len(CASES)}"
