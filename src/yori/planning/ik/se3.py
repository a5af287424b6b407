"""Small SE(3) helpers for IK: log maps and pose errors (numpy only, no allocation-heavy types).

Twists are ordered ``[linear; angular]`` like pinocchio's ``Motion.vector`` and the robot
model's Jacobians.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "log3",
    "log6",
    "pose_error_world",
    "rotation_angle",
    "skew",
    "translation",
]


def skew(w: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def translation(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> NDArray[np.float64]:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def rotation_angle(R: NDArray[np.float64]) -> float:
    """Angle of the rotation ``R`` in [0, pi] (robust near 0 and pi)."""
    return float(np.linalg.norm(log3(R)))


def log3(R: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation vector ``w`` with ``exp([w]) = R``, ``|w|`` in [0, pi]."""
    cos_t = max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1.0)))
    vee = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin_t = float(np.linalg.norm(vee))
    theta = math.atan2(sin_t, cos_t)
    if theta < 1e-6:
        return vee * (1.0 + theta * theta / 6.0)
    if cos_t > -0.5:
        return vee * (theta / sin_t)
    # Near pi: axis from the symmetric part, sign from the antisymmetric part.
    B = 0.5 * (R + R.T) - cos_t * np.eye(3)  # = (1 - cos) a a^T
    i = int(np.argmax(np.diag(B)))
    axis = B[:, i] / math.sqrt(max(B[i, i], 1e-300))
    axis /= np.linalg.norm(axis)
    if float(axis @ vee) < 0.0:
        axis = -axis
    return axis * theta


def log6(T: NDArray[np.float64]) -> NDArray[np.float64]:
    """Twist ``[v; w]`` with ``exp(twist) = T`` (the SE(3) logarithm, as ``pin.log6``)."""
    w = log3(T[:3, :3])
    p = T[:3, 3]
    theta = float(np.linalg.norm(w))
    W = skew(w)
    if theta < 1e-5:
        coeff = 1.0 / 12.0 + theta * theta / 720.0
    else:
        half = 0.5 * theta
        coeff = (1.0 - half * math.cos(half) / math.sin(half)) / (theta * theta)
    V_inv = np.eye(3) - 0.5 * W + coeff * (W @ W)
    return np.concatenate([V_inv @ p, w])


def pose_error_world(T: NDArray[np.float64], T_target: NDArray[np.float64]) -> NDArray[np.float64]:
    """``log6(T^-1 T_target)`` rotated into the body axes (at the frame's origin).

    This is the error that a Jacobian with body-frame axes at the frame origin
    (pinocchio's LOCAL_WORLD_ALIGNED, the robot model's convention) drives to zero.
    """
    Tinv = np.eye(4)
    R = T[:3, :3]
    Tinv[:3, :3] = R.T
    Tinv[:3, 3] = -R.T @ T[:3, 3]
    xi = log6(Tinv @ T_target)
    return np.concatenate([R @ xi[:3], R @ xi[3:]])
