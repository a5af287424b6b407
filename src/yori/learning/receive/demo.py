"""One demonstration, from keypoints to robot torques (seed 5.2.2), and its robot-side values.

:func:`process` runs the seed's chain on one :class:`~yori.learning.receive.keypoints.KeypointStream`:
confidence gating and zero-lag low-pass (:func:`~yori.learning.receive.keypoints.clean`), the
simplified skeleton (:func:`~yori.learning.receive.skeleton.simplify`), Froude-scaled
retargeting onto the robot arm's plane (:func:`~yori.learning.receive.retarget.retarget`), a
uniform resampling at :data:`RATE` (cubic spline of the angles), velocities and accelerations
by second-order central differences, and inverse dynamics (RNEA of the packaged robot model,
eq. 5.1 with f_ext taken as the box's weight and inertia: from the contact frame on, the box is a
point mass at the tool point, ``RobotModel.with_payload``). Contact is the first frame the box
centre comes within :data:`CONTACT_DISTANCE` (robot scale) of the hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import InvalidInputError
from yori.learning.receive.keypoints import KeypointStream, clean
from yori.learning.receive.retarget import ArmPlane, retarget
from yori.learning.receive.skeleton import simplify
from yori.robot.model import RobotModel

__all__ = ["CONTACT_DISTANCE", "RATE", "Demonstration", "inverse_dynamics", "process"]

FloatArray = NDArray[np.float64]
RATE = 100.0
"""Sample rate of a processed demonstration (robot time), Hz."""
CONTACT_DISTANCE = 0.05
"""Box centre to hand distance that counts as contact (robot scale; the latch distance), m."""


@dataclass(frozen=True)
class Demonstration:
    """A demonstration on the robot: pitch joints of one arm, the box in its plane."""

    times: FloatArray
    q: FloatArray
    """Pitch angles (shoulder pitch, elbow, wrist pitch), (T, 3), rad."""
    dq: FloatArray
    ddq: FloatArray
    tau: FloatArray
    """Inverse-dynamics torques of the pitch joints, (T, 3), N m."""
    box: FloatArray
    """Box centre in the arm's plane, (T, 2), m."""
    box_velocity: FloatArray
    contact: int
    """Index of the first frame in contact."""
    box_mass: float
    scale: float
    clipped: int
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def peak_torque(self) -> float:
        return float(np.abs(self.tau).max())


def inverse_dynamics(
    robot: RobotModel,
    plane: ArmPlane,
    q: FloatArray,
    dq: FloatArray,
    ddq: FloatArray,
    contact: int,
    box_mass: float,
) -> FloatArray:
    """Pitch-joint torques by RNEA; the box is a point mass at the tool point from ``contact``."""
    loaded = robot.with_payload(plane.arm, box_mass) if box_mass > 0.0 else robot
    full_q = plane.full(q)
    idx = list(plane.index)
    tau = np.empty_like(q)
    for k in range(q.shape[0]):
        v = np.zeros(robot.nq)
        a = np.zeros(robot.nq)
        v[idx], a[idx] = dq[k], ddq[k]
        model = loaded if k >= contact else robot
        tau[k] = model.rnea(full_q[k], v, a)[idx]
    return tau


def _contact(hand: FloatArray, box: FloatArray, distance: float) -> int:
    near = np.flatnonzero(np.linalg.norm(box - hand, axis=1) < distance)
    if near.size == 0:
        gap = float(np.linalg.norm(box - hand, axis=1).min())
        raise InvalidInputError(
            f"the box never reaches the hand in this demonstration (closest {gap:.3f} m at "
            f"robot scale, contact needs {distance} m)"
        )
    return int(near[0])


def process(
    stream: KeypointStream,
    robot: RobotModel,
    plane: ArmPlane,
    box_mass: float,
    *,
    threshold: float = 0.3,
    cutoff: float = 8.0,
    meta: dict[str, Any] | None = None,
) -> Demonstration:
    """The seed's processing chain (module docstring) for one keypoint stream."""
    from scipy.interpolate import CubicSpline

    skel = simplify(clean(stream, threshold=threshold, cutoff=cutoff))
    rt = retarget(skel, plane)
    t = np.arange(0.0, rt.times[-1] + 1e-9, 1.0 / RATE)
    q = np.asarray(CubicSpline(rt.times, rt.q, axis=0)(t), dtype=float)
    box = np.asarray(CubicSpline(rt.times, rt.box, axis=0)(t), dtype=float)
    dq = np.gradient(q, t, axis=0, edge_order=2)
    ddq = np.gradient(dq, t, axis=0, edge_order=2)
    box_v = np.gradient(box, t, axis=0, edge_order=2)
    hand = plane.fk(q)[2]
    contact = _contact(hand, box, CONTACT_DISTANCE)
    tau = inverse_dynamics(robot, plane, q, dq, ddq, contact, box_mass)
    return Demonstration(
        t,
        q,
        dq,
        ddq,
        tau,
        box,
        box_v,
        contact,
        float(box_mass),
        rt.scale,
        rt.clipped,
        dict(meta or {}),
    )
