"""The one IK interface: targets, registry, restarts, both arms, failure reports, per backend."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import InvalidInputError, NoSolutionFound, UnknownNameError
from yori.planning.ik import IKOptions, IKStatus, IKTarget, JointLimits, backend_names, make_solver
from yori.planning.ik.limits import default_limits
from yori.robot.dh import MODEL_TO_DH, fk_dh

_CHAIN = {"left": [0, 1, 2, 3, 4, 5], "right": [0, 6, 7, 8, 9, 10]}


def tcp_pose(arm: str, q: np.ndarray, frame: str = "tcp") -> np.ndarray:
    T = fk_dh(arm, np.asarray(q)[_CHAIN[arm]] + MODEL_TO_DH)
    if frame == "tcp":
        T = T.copy()
        T[:3, 3] += 0.15 * T[:3, 2]
    return T


def pose_errors(T: np.ndarray, T_goal: np.ndarray) -> tuple[float, float]:
    pe = float(np.linalg.norm(T[:3, 3] - T_goal[:3, 3]))
    c = (np.trace(T[:3, :3].T @ T_goal[:3, :3]) - 1.0) / 2.0
    return pe, float(np.arccos(np.clip(c, -1.0, 1.0)))


BACKENDS = ("analytic", "wdls", "mink", "placo")
Q_SRC = np.array([0.15, 0.2, -0.6, 0.8, 0.3, -0.4, -0.1, -0.5, 0.7, -0.2, 0.5])


def test_registry_names_and_unknown_backend() -> None:
    assert set(BACKENDS) <= set(backend_names())
    with pytest.raises(UnknownNameError, match="did you mean 'mink'"):
        make_solver("minc")


def test_target_validation() -> None:
    with pytest.raises(InvalidInputError, match="exactly one"):
        IKTarget(arm="left")
    with pytest.raises(InvalidInputError, match="4x4"):
        IKTarget.at_pose("left", np.eye(3))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(InvalidInputError, match="rotation"):
        IKTarget.at_pose("left", bad)
    with pytest.raises(UnknownNameError):
        IKTarget.at_position("middle", [0.5, 0.0, 0.0])
    with pytest.raises(UnknownNameError):
        IKTarget.at_position("left", [0.5, 0.0, 0.0], frame="elbow")
    t = IKTarget.at_position("right", [0.5, -0.2, -0.3])
    assert t.position_only and t.frame_name == "right_tcp"
    solver = make_solver("wdls")
    with pytest.raises(InvalidInputError, match="frame twice"):
        solver.solve([t, t])


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("arm", ["left", "right"])
def test_full_pose_single_arm(backend: str, arm: str) -> None:
    T = tcp_pose(arm, Q_SRC)
    res = make_solver(backend).solve(IKTarget.at_pose(arm, T), seed_q=np.zeros(11))
    assert res.success, res.reason
    pe, re = pose_errors(tcp_pose(arm, res.q), T)
    assert pe < 1e-4 and re < 1e-3
    assert abs(pe - res.position_residual) < 1e-9 and res.backend == backend
    assert default_limits().contains(res.q)
    other = [6, 7, 8, 9, 10] if arm == "left" else [1, 2, 3, 4, 5]
    np.testing.assert_allclose(res.q[other], 0.0, atol=1e-9)  # the other arm stays at the seed


@pytest.mark.parametrize("backend", BACKENDS)
def test_position_only_both_arms_share_the_waist(backend: str) -> None:
    targets = [
        IKTarget.at_position("left", tcp_pose("left", Q_SRC)[:3, 3]),
        IKTarget.at_position("right", tcp_pose("right", Q_SRC)[:3, 3]),
    ]
    res = make_solver(backend).solve(targets, seed_q=np.zeros(11))
    assert res.success, res.reason
    assert all(r.rotation_error is None for r in res.targets)
    for arm, t in zip(("left", "right"), targets, strict=True):
        assert np.linalg.norm(tcp_pose(arm, res.q)[:3, 3] - t.goal_position) < 1e-4


@pytest.mark.parametrize("backend", BACKENDS)
def test_full_pose_both_arms(backend: str) -> None:
    targets = [IKTarget.at_pose(a, tcp_pose(a, Q_SRC)) for a in ("left", "right")]
    res = make_solver(backend).solve(targets, seed_q=np.zeros(11))
    assert res.success, res.reason
    for arm, t in zip(("left", "right"), targets, strict=True):
        pe, re = pose_errors(tcp_pose(arm, res.q), t.pose)
        assert pe < 1e-4 and re < 1e-3


@pytest.mark.parametrize("backend", BACKENDS)
def test_unreachable_reports_the_residual(backend: str) -> None:
    T = np.eye(4)
    T[:3, 3] = [1.6, 0.3, 0.0]  # beyond the arm's reach
    solver = make_solver(backend, options=IKOptions(restarts=2, max_iterations=60))
    res = solver.solve(IKTarget.at_pose("left", T))
    assert not res.success
    assert res.position_residual > 0.3
    assert "left_tcp: position residual" in res.reason
    assert f"{res.position_residual:.3g} m" in res.reason
    with pytest.raises(NoSolutionFound, match="position residual"):
        res.raise_if_failed()
    if backend == "analytic":
        assert res.status is IKStatus.UNREACHABLE and "out of reach" in res.reason


@pytest.mark.parametrize("backend", BACKENDS)
def test_limits_are_respected_and_named(backend: str) -> None:
    T = tcp_pose("left", Q_SRC)
    lim = default_limits()
    upper = lim.upper.copy()
    upper[3] = Q_SRC[3] - 0.3  # the elbow cannot reach the source value
    tight = JointLimits(lim.lower, upper)
    solver = make_solver(backend, options=IKOptions(restarts=3, max_iterations=80))
    res = solver.solve(IKTarget.at_pose("left", T), limits=tight)
    assert tight.contains(res.q, tol=1e-9)
    if not res.success:
        assert "left_tcp" in res.reason
        if res.limits_hit:
            assert "joints at a limit" in res.reason


def test_restarts_are_seeded_and_deterministic() -> None:
    T = tcp_pose("left", Q_SRC)
    opts = IKOptions(seed=5, restarts=4)
    a = make_solver("wdls", options=opts).solve(IKTarget.at_pose("left", T), seed_q=np.zeros(11))
    b = make_solver("wdls", options=opts).solve(IKTarget.at_pose("left", T), seed_q=np.zeros(11))
    np.testing.assert_array_equal(a.q, b.q)
    assert a.starts == b.starts and a.iterations == b.iterations


def test_analytic_picks_the_branch_nearest_the_seed() -> None:
    T = tcp_pose("left", Q_SRC)
    res = make_solver("analytic").solve(IKTarget.at_pose("left", T), seed_q=Q_SRC + 0.02)
    np.testing.assert_allclose(res.q[:6], Q_SRC[:6], atol=1e-9)


def test_wdls_runs_on_the_pinocchio_robot_model(robot) -> None:  # type: ignore[no-untyped-def]
    from yori.planning.ik.wdls_ik import WDLSIK

    targets = [IKTarget.at_pose(a, tcp_pose(a, Q_SRC)) for a in ("left", "right")]
    res = WDLSIK(kinematics=robot).solve(targets, seed_q=np.zeros(11))
    assert res.success, res.reason
    for arm, t in zip(("left", "right"), targets, strict=True):
        pe, re = pose_errors(tcp_pose(arm, res.q), t.pose)
        assert pe < 1e-4 and re < 1e-3
