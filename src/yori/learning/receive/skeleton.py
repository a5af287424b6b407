"""The simplified skeleton of seed 5.2.2: hip, shoulder, elbow, wrist and finger in the plane.

From the cleaned keypoints (:func:`yori.learning.receive.keypoints.clean`) the arm is three
segments -- upper arm, forearm, hand -- in the image plane, the plane of the throw. Angles are
in that plane, anticlockwise positive, with u towards the thrower and w up (the image's y axis
flipped): ``trunk`` is the absolute angle of hip -> shoulder, the joint angles are relative --
``shoulder`` (upper arm against the trunk), ``elbow`` (forearm against the upper arm, 0 when
straight, flexion positive) and ``wrist`` (hand against the forearm). Segment lengths are the
medians over the stream (a 2-D detector's per-frame lengths wobble with the depth of the limb).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.learning.receive.keypoints import KeypointStream

__all__ = ["ArmSkeleton", "angle_of", "simplify"]

FloatArray = NDArray[np.float64]


def angle_of(v: FloatArray) -> FloatArray:
    """Absolute angle of planar vectors ``v`` (..., 2), unwrapped along axis 0."""
    return np.asarray(np.unwrap(np.arctan2(v[..., 1], v[..., 0]), axis=0), dtype=float)


@dataclass(frozen=True)
class ArmSkeleton:
    """The planar arm of one stream, metres and radians (module docstring)."""

    times: FloatArray
    shoulder_pos: FloatArray
    """Shoulder position, (T, 2), m (image origin, u right, w up)."""
    trunk: FloatArray
    shoulder: FloatArray
    elbow: FloatArray
    wrist: FloatArray
    lengths: tuple[float, float, float]
    """Upper arm, forearm, hand (wrist -> finger), m."""
    hand: FloatArray
    """Finger position relative to the shoulder, (T, 2), m."""
    box: FloatArray
    """Box centre relative to the shoulder, (T, 2), m."""

    @property
    def absolute(self) -> FloatArray:
        """Absolute angles of upper arm, forearm and hand, (T, 3)."""
        a1 = self.trunk + self.shoulder
        a2 = a1 + self.elbow
        return np.column_stack([a1, a2, a2 + self.wrist])

    @property
    def arm_length(self) -> float:
        return float(sum(self.lengths))


def simplify(stream: KeypointStream) -> ArmSkeleton:
    """The planar arm of a (cleaned) keypoint stream."""
    hip, sh, el, wr, fi, box = (
        stream.metres(n) for n in ("hip", "shoulder", "elbow", "wrist", "finger", "box")
    )
    trunk = angle_of(sh - hip)
    a1, a2, a3 = angle_of(el - sh), angle_of(wr - el), angle_of(fi - wr)
    lengths = tuple(
        float(np.median(np.linalg.norm(b - a, axis=1))) for a, b in ((sh, el), (el, wr), (wr, fi))
    )
    return ArmSkeleton(
        times=stream.times.copy(),
        shoulder_pos=sh,
        trunk=trunk,
        shoulder=_wrap(a1 - trunk),
        elbow=_wrap(a2 - a1),
        wrist=_wrap(a3 - a2),
        lengths=(lengths[0], lengths[1], lengths[2]),
        hand=fi - sh,
        box=box - sh,
    )


def _wrap(a: FloatArray) -> FloatArray:
    """Relative angles into (-pi, pi] at the first frame, continuous afterwards."""
    shift = 2.0 * np.pi * np.round(a[0] / (2.0 * np.pi))
    return np.asarray(a - shift, dtype=float)
