"""SE(3) quintic spline and joint paths through IK with branch continuity."""

from __future__ import annotations

import numpy as np
import pytest

from yori.planning.joint_path import BranchSwitchError, JointPath, joint_path_from_poses
from yori.planning.scenario import SeedScenario, key_pose
from yori.planning.spline_se3 import SE3QuinticSpline
from yori.robot.model import RobotModel


def test_se3_spline_interpolates_waypoints_at_rest() -> None:
    sc = SeedScenario()
    sp = SE3QuinticSpline.through(sc.poses, duration=2.0)
    for k, T in enumerate(sc.poses):
        np.testing.assert_allclose(sp.pose(sp.knots[k]), T, atol=1e-12)
    np.testing.assert_allclose(sp.coordinates(np.array([0.0, 2.0]), 1), 0.0, atol=1e-12)
    R = sp.poses(np.linspace(0, 2, 11))[:, :3, :3]
    np.testing.assert_allclose(
        R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-12
    )
    # C2 across the via: velocity and acceleration continuous
    t = sp.knots[1]
    for order in (1, 2):
        a, b = sp.coordinates(t - 1e-7, order), sp.coordinates(t + 1e-7, order)
        np.testing.assert_allclose(a, b, atol=1e-4)


def test_joint_path_follows_the_cartesian_path(robot: RobotModel) -> None:
    sc = SeedScenario()
    path = sc.reference_path()
    sp = sc.spline()
    for s in (0.0, 0.37, sc.via_parameter(), 1.0):
        q = np.zeros(11)
        q[:6] = path(s)
        T = robot.fk(q, "left_ee")
        np.testing.assert_allclose(T, sp.pose(s * sp.duration), atol=2e-3)
    # branch continuity: small steps between IK samples
    assert np.max(np.abs(np.diff(path.q, axis=0))) < 0.1


def test_branch_jump_is_reported() -> None:
    names = SeedScenario().joint_names
    flip = iter([np.zeros(6), np.full(6, 1.0)])
    poses = np.stack([key_pose((0.45, 0.3, -0.35))] * 2)
    with pytest.raises(BranchSwitchError) as err:
        joint_path_from_poses(poses, np.zeros(6), names, ik=lambda T, q: next(flip))
    assert err.value.index == 1


def test_joint_space_spline_through_waypoints_and_timing() -> None:
    names = SeedScenario().joint_names
    wp = np.array([[0.0] * 6, [0.2, 0.1, -0.3, 0.4, 0.0, 0.1], [0.5, 0.0, -0.2, 0.6, 0.2, 0.0]])
    path = JointPath.through(wp, names)
    np.testing.assert_allclose(path(path.ss), wp, atol=1e-12)
    tr = path.as_trajectory(2.0, profile="min_jerk", dt=0.01)
    np.testing.assert_allclose(tr.q[[0, -1]], wp[[0, -1]], atol=1e-12)
    assert np.allclose(tr.dq[[0, -1]], 0.0) and np.allclose(tr.ddq[[0, -1]], 0.0)
    # chain rule: dq equals the finite difference of q
    fd = np.gradient(tr.q, tr.times, axis=0)
    assert np.max(np.abs(fd[1:-1] - tr.dq[1:-1])) < 5e-3
