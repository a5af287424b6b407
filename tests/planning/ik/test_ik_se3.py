"""SE(3) log against pinocchio, near 0 and near pi."""

from __future__ import annotations

import math
import warnings

import numpy as np

with warnings.catch_warnings():  # pinocchio 3.8 imports hppfcl, which warns
    warnings.simplefilter("ignore", DeprecationWarning)
    import pinocchio as pin

from yori.planning.ik.se3 import log3, log6, pose_error_world, rotation_angle


def _random_pose(rng: np.random.Generator, angle: float | None = None) -> np.ndarray:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    theta = rng.uniform(0, math.pi) if angle is None else angle
    T = np.eye(4)
    T[:3, :3] = pin.exp3(axis * theta)
    T[:3, 3] = rng.normal(size=3)
    return T


def test_log6_matches_pinocchio() -> None:
    rng = np.random.default_rng(0)
    angles = [None] * 200 + [0.0, 1e-9, 1e-6, 1e-4, math.pi - 1e-4, math.pi - 1e-8, math.pi]
    for a in angles:
        T = _random_pose(rng, a)
        ref = pin.log6(pin.SE3(T[:3, :3], T[:3, 3])).vector
        ours = log6(T)
        if a is not None and a > math.pi - 1e-3:
            # at pi the rotation vector's sign is ambiguous: compare exp() instead
            back = pin.exp6(pin.Motion(ours[:3], ours[3:])).homogeneous
            np.testing.assert_allclose(back, T, atol=1e-7)
        else:
            np.testing.assert_allclose(ours, ref, atol=1e-9)


def test_log3_exp_roundtrip_and_angle() -> None:
    rng = np.random.default_rng(1)
    for _ in range(200):
        w = rng.normal(size=3)
        w *= rng.uniform(0, math.pi) / np.linalg.norm(w)
        R = pin.exp3(w)
        np.testing.assert_allclose(pin.exp3(log3(R)), R, atol=1e-10)
        assert abs(rotation_angle(R) - np.linalg.norm(w)) < 1e-9


def test_pose_error_world_is_zero_at_target_and_first_order_correct() -> None:
    rng = np.random.default_rng(2)
    T = _random_pose(rng)
    assert np.allclose(pose_error_world(T, T), 0.0)
    v, w = np.array([1e-6, -2e-6, 3e-6]), np.array([-1e-6, 2e-6, 1e-6])
    Tt = T.copy()
    Tt[:3, 3] += v
    Tt[:3, :3] = pin.exp3(w) @ T[:3, :3]
    np.testing.assert_allclose(pose_error_world(T, Tt), np.concatenate([v, w]), atol=1e-11)
