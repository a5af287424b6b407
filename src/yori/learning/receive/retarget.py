"""Human arm -> robot arm: Froude-scaled tool-point targets, planar IK, joint limits.

**The robot's plane.** With the waist, shoulder yaw and wrist roll fixed, the catching arm's
three pitch joints (shoulder pitch, elbow, wrist pitch: all axes parallel) move the tool point
in one vertical plane, the seed's simplification of box receiving. :class:`ArmPlane` is that
plane for a given configuration of the other joints, in body-frame coordinates (u: horizontal,
along the arm when its pitch joints are zero; w: up), with the origin at the shoulder pitch
joint; its planar forward kinematics is exact (tests compare it with the full model).

**Scaling** (seed 5.1.2, 5.2.2). The seed compares the human's and the robot's arm lengths and
scales the box's position and size by the ratio ``s``. A flight scaled in space only would fall
at ``s g``; YORI also stretches time by ``sqrt(s)`` (Froude similarity), so a scaled throw is a
throw under the real gravity and velocities scale by ``sqrt(s)``.

**Retargeting.** The robot's tool point goes where the scaled human finger is relative to the
scaled box (both relative to the shoulder); the hand keeps the human hand's absolute angle;
shoulder and elbow follow by planar two-link IK on the branch the human elbow bends to; angles
are clipped to the joint limits (the count of clipped frames is reported).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.robot.model import RobotModel

__all__ = ["PITCH_JOINTS", "ArmPlane", "Retargeted", "retarget"]

FloatArray = NDArray[np.float64]

PITCH_JOINTS = ("shoulder_pitch", "elbow", "wrist_pitch")
"""The catching arm's joints a receive policy moves (prefixed by the arm's name)."""


@dataclass(frozen=True)
class ArmPlane:
    """The plane of one arm's pitch joints (module docstring), body frame."""

    arm: str
    q_rest: FloatArray
    """The full configuration; its pitch entries are ignored."""
    index: tuple[int, int, int]
    origin: FloatArray
    """Shoulder pitch joint, body frame (3,)."""
    u_axis: FloatArray
    lengths: tuple[float, float, float]
    offsets: tuple[float, float, float]
    """Absolute planar angle of each segment at zero pitch angles."""
    sign: float
    """Planar angle change per radian of joint angle (the axes point along -n or +n)."""
    lower: FloatArray
    upper: FloatArray
    lateral: float
    """Offset of the tool point's plane from the origin along the plane's normal, m."""

    @classmethod
    def of(cls, robot: RobotModel, arm: str, q: FloatArray) -> ArmPlane:
        names = robot.joint_names
        idx = tuple(names.index(f"{arm}_{j}") for j in PITCH_JOINTS)
        q0 = np.asarray(q, dtype=float).copy()
        q0[list(idx)] = 0.0
        pts = [robot.fk(q0, f"{arm}_{f}")[:3, 3] for f in ("link3", "link4", "link5", "tcp")]
        origin = pts[0]
        n = robot.fk(q0, f"{arm}_link3")[:3, 2]  # the pitch axes (parallel, horizontal)
        u = np.cross(n, np.array([0.0, 0.0, 1.0]))
        u /= float(np.linalg.norm(u))
        if float((pts[3] - origin) @ u) < 0.0:
            u = -u
        plane = [np.array([float((p - origin) @ u), float(p[2] - origin[2])]) for p in pts]
        segs = [plane[i + 1] - plane[i] for i in range(3)]
        lengths = tuple(float(np.linalg.norm(s)) for s in segs)
        offsets = tuple(float(np.arctan2(s[1], s[0])) for s in segs)
        q1 = q0.copy()
        q1[idx[0]] = 1e-3
        p1 = robot.fk(q1, f"{arm}_link4")[:3, 3] - origin
        moved = np.arctan2(p1[2], float(p1 @ u)) - offsets[0]
        lo = np.array([robot.model.lowerPositionLimit[i] for i in idx])
        hi = np.array([robot.model.upperPositionLimit[i] for i in idx])
        lateral = float((pts[3] - origin) @ np.cross(np.array([0.0, 0.0, 1.0]), u))
        return cls(
            arm,
            q0,
            (idx[0], idx[1], idx[2]),
            origin,
            u,
            (lengths[0], lengths[1], lengths[2]),
            (offsets[0], offsets[1], offsets[2]),
            float(np.sign(moved)),
            lo,
            hi,
            lateral,
        )

    @property
    def reach(self) -> float:
        return float(sum(self.lengths))

    def to_plane(self, p_body: FloatArray) -> FloatArray:
        """Body-frame points (..., 3) -> plane coordinates (..., 2) (u, w)."""
        d = np.asarray(p_body, dtype=float) - self.origin
        return np.stack([d @ self.u_axis, d[..., 2]], axis=-1)

    def off_plane(self, p_body: FloatArray) -> FloatArray:
        """Distance of body-frame points (..., 3) from the plane the tool point moves in, m."""
        d = np.asarray(p_body, dtype=float) - self.origin
        n = np.cross(np.array([0.0, 0.0, 1.0]), self.u_axis)
        return np.asarray(np.abs(d @ n - self.lateral), dtype=float)

    def absolute(self, q3: FloatArray) -> FloatArray:
        """Absolute planar segment angles (..., 3) of pitch angles ``q3`` (..., 3)."""
        return np.asarray(self.offsets) + self.sign * np.cumsum(q3, axis=-1)

    def fk(self, q3: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Elbow, wrist and tool point (plane coordinates, (..., 2)) of pitch angles ``q3``."""
        a = self.absolute(np.asarray(q3, dtype=float))
        steps = [
            self.lengths[i] * np.stack([np.cos(a[..., i]), np.sin(a[..., i])], axis=-1)
            for i in range(3)
        ]
        elbow = steps[0]
        wrist = elbow + steps[1]
        return elbow, wrist, wrist + steps[2]

    def full(self, q3: FloatArray) -> FloatArray:
        """Full configurations (..., nq) with the pitch joints at ``q3``."""
        q3 = np.asarray(q3, dtype=float)
        out = np.broadcast_to(self.q_rest, (*q3.shape[:-1], self.q_rest.size)).copy()
        out[..., list(self.index)] = q3
        return out

    def ik(
        self, tcp: FloatArray, hand_angle: FloatArray, bend: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Pitch angles putting the tool point at ``tcp`` (..., 2) with the hand at
        ``hand_angle`` (absolute, rad), the elbow bending to the side of ``sign(bend)``;
        returns (q3 clipped to the limits, whether the target was out of reach or clipped)."""
        l1, l2, l3 = self.lengths
        h = np.asarray(hand_angle, dtype=float)
        wrist = tcp - l3 * np.stack([np.cos(h), np.sin(h)], axis=-1)
        r = np.linalg.norm(wrist, axis=-1)
        r_ok = np.clip(r, abs(l1 - l2) + 1e-6, (l1 + l2) * (1.0 - 1e-6))
        cos_e = (r_ok**2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        flex = np.where(np.asarray(bend) >= 0.0, 1.0, -1.0) * np.arccos(np.clip(cos_e, -1, 1))
        base = np.arctan2(wrist[..., 1], wrist[..., 0])
        a1 = base - np.arctan2(l2 * np.sin(flex), l1 + l2 * np.cos(flex))
        a = np.stack([a1, a1 + flex, h], axis=-1)
        q3 = self.sign * (a - np.asarray(self.offsets))
        q3 = np.concatenate([q3[..., :1], np.diff(q3, axis=-1)], axis=-1)
        q3 = _nearest(q3, self.lower, self.upper)
        clipped = np.any((q3 < self.lower) | (q3 > self.upper), axis=-1) | (r != r_ok)
        return np.clip(q3, self.lower, self.upper), clipped


def _nearest(q: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    """Shift each angle by a multiple of 2 pi into (or nearest to) its limit interval."""
    mid = (lo + hi) / 2.0
    return np.asarray(q - 2.0 * np.pi * np.round((q - mid) / (2.0 * np.pi)), dtype=float)


@dataclass(frozen=True)
class Retargeted:
    """A human demonstration on the robot: robot time, pitch angles, the scaled box."""

    times: FloatArray
    q: FloatArray
    box: FloatArray
    """Box centre in the robot's plane, (T, 2), m."""
    scale: float
    clipped: int
    """Frames whose target was out of reach or whose angles were clipped to the limits."""


def retarget(skel: object, plane: ArmPlane) -> Retargeted:
    """Map an :class:`~yori.learning.receive.skeleton.ArmSkeleton` onto ``plane``."""
    from yori.learning.receive.skeleton import ArmSkeleton

    assert isinstance(skel, ArmSkeleton)
    s = plane.reach / skel.arm_length
    hand_angle = skel.absolute[:, 2]
    q3, clipped = plane.ik(s * skel.hand, hand_angle, skel.elbow)
    times = (skel.times - skel.times[0]) * np.sqrt(s)
    return Retargeted(times, q3, s * skel.box, float(s), int(np.count_nonzero(clipped)))
