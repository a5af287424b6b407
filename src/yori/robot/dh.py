"""The seed's kinematics: modified DH table (Tables 2.3/2.4) and the closed form of eq. 2.8.

This is the ground truth every model (pinocchio, MuJoCo, the analytic IK) is tested against.

Chain (left arm, base = body/torso frame: x forward, y left, z up; modified DH, eq. 2.6,
``T_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)``)::

    i  a_{i-1}  alpha_{i-1}  d_i   theta_i
    1  0        0            0     t1 + offset      waist yaw
    2  a1       0            0     t2 - offset      shoulder yaw
    3  0        -pi/2        d3    t3               shoulder pitch
    4  a3       0            0     t4               elbow pitch
    5  a4       0            d5    t5 - pi/2        wrist pitch
    6  0        -pi/2        0     t6               wrist roll

Table 2.4 prints ``-pi/2`` in the last theta cell; eq. 2.8 only holds with the variable t6 there
(a typo, see REFERENCE.md). Frame 6 ("ee") is the wrist centre with z along the tool axis; at
theta = 0 it is at (0.8436, 0.2980, 0.0) m with z along +x.

Two joint conventions exist (documented map, :data:`MODEL_TO_DH`):

* ``dh``: the seed's theta (arm stretched forward, horizontal, at zero);
* ``model``: the robot model's joint values, zero = the Table 2.2 home pose (upper arm hanging
  down, forearm forward). ``theta_dh = q_model + MODEL_TO_DH``.

The right arm is the mirror image in the body's xz-plane (S = diag(1, -1, 1)): its joint axes are
mirrored so that equal joint values give mirrored poses, and the shared waist, being one physical
joint with axis +z, enters with the opposite sign::

    T_right(q_w, q_arm) = S' T_left(-q_w, q_arm) S'   with S' = diag(1, -1, 1, 1).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "A1",
    "A3",
    "A4",
    "D3",
    "D5",
    "DH_ROWS",
    "MIRROR",
    "MODEL_TO_DH",
    "THETA_OFFSET",
    "dh_to_model",
    "fk_chain",
    "fk_closed_form",
    "fk_dh",
    "link_transform",
    "mirror_pose",
    "model_to_dh",
]

A1 = 0.2886
A3 = 0.3988
A4 = 0.3748
D3 = 0.1020
D5 = -0.0840
THETA_OFFSET = math.radians(75.96)

#: (a_{i-1}, alpha_{i-1}, d_i, theta constant added to the variable), rows 1..6.
DH_ROWS: tuple[tuple[float, float, float, float], ...] = (
    (0.0, 0.0, 0.0, THETA_OFFSET),
    (A1, 0.0, 0.0, -THETA_OFFSET),
    (0.0, -math.pi / 2, D3, 0.0),
    (A3, 0.0, 0.0, 0.0),
    (A4, 0.0, D5, -math.pi / 2),
    (0.0, -math.pi / 2, 0.0, 0.0),
)

#: theta_dh = q_model + MODEL_TO_DH (shoulder pitch +90 deg: upper arm down; elbow -90 deg).
MODEL_TO_DH = np.array([0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0, 0.0])

#: Mirror of the body xz-plane as a 4x4 homogeneous matrix.
MIRROR = np.diag([1.0, -1.0, 1.0, 1.0])


def model_to_dh(q_model: ArrayLike) -> NDArray[np.float64]:
    """Model joint values (waist + 5 arm joints) -> the seed's DH theta."""
    return np.asarray(q_model, dtype=float) + MODEL_TO_DH


def dh_to_model(theta: ArrayLike) -> NDArray[np.float64]:
    """The seed's DH theta -> model joint values."""
    return np.asarray(theta, dtype=float) - MODEL_TO_DH


def link_transform(a: float, alpha: float, d: float, theta: float) -> NDArray[np.float64]:
    """Modified-DH link transform, eq. 2.6."""
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st, 0.0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def fk_chain(theta: ArrayLike, upto: int = 6) -> NDArray[np.float64]:
    """Left-arm ``0T_upto`` by multiplying the DH link transforms (eq. 2.7)."""
    th = np.asarray(theta, dtype=float)
    T = np.eye(4)
    for i in range(upto):
        a, alpha, d, const = DH_ROWS[i]
        T = T @ link_transform(a, alpha, d, th[i] + const)
    return T


def fk_closed_form(theta: ArrayLike) -> NDArray[np.float64]:
    """Left-arm ``0T_6`` from the printed closed form, eq. 2.8 (theta in the DH convention)."""
    t1, t2, t3, t4, t5, t6 = np.asarray(theta, dtype=float)
    tt1 = t1 + THETA_OFFSET
    t12 = t1 + t2
    t34 = t3 + t4
    t345 = t3 + t4 + t5
    c1, s1 = math.cos(tt1), math.sin(tt1)
    c12, s12 = math.cos(t12), math.sin(t12)
    c3, s3 = math.cos(t3), math.sin(t3)
    c34, s34 = math.cos(t34), math.sin(t34)
    c345, s345 = math.cos(t345), math.sin(t345)
    c6, s6 = math.cos(t6), math.sin(t6)
    T = np.eye(4)
    T[0, :3] = [s12 * s6 + c12 * s345 * c6, s12 * c6 - c12 * s345 * s6, c12 * c345]
    T[1, :3] = [s12 * s345 * c6 - c12 * s6, -s12 * s345 * s6 - c12 * c6, s12 * c345]
    T[2, :3] = [c345 * c6, -c345 * s6, -s345]
    T[0, 3] = A1 * c1 + A3 * c12 * c3 + A4 * c12 * c34 - D3 * s12 - D5 * s12
    T[1, 3] = A1 * s1 + A3 * s12 * c3 + A4 * s12 * c34 + D3 * c12 + D5 * c12
    T[2, 3] = -A3 * s3 - A4 * s34
    return T


def mirror_pose(T: NDArray[np.float64]) -> NDArray[np.float64]:
    """The mirror image ``S' T S'`` of a pose in the body xz-plane (a proper rigid transform)."""
    return MIRROR @ T @ MIRROR


def fk_dh(arm: str, theta: ArrayLike) -> NDArray[np.float64]:
    """``0T_6`` (wrist centre, tool axis z) of ``arm`` ('left' or 'right'), DH convention."""
    th = np.asarray(theta, dtype=float)
    if arm == "left":
        return fk_closed_form(th)
    if arm == "right":
        mirrored = th.copy()
        mirrored[0] = -mirrored[0]
        return mirror_pose(fk_closed_form(mirrored))
    from yori.exceptions import UnknownNameError

    raise UnknownNameError("arm", arm, ("left", "right"))
