"""The seed's control experiments (2.3) as reusable pieces: sequences, references, metrics.

The seed does not publish the nine positions of Fig. 2.15 nor the four ISO 9283 points of
Fig. 2.14; ours (joint space, model convention: waist + left arm, the right arm at home) are
spread over the left arm's front workspace with moves of 0.7-1.4 rad on the fastest joint (shoulder yaw or wrist roll) and at most
0.5 rad on the shoulder pitch and elbow, so a segment reaches the
commanded peak joint speed. The waist stays at zero in the tracking sequence (a 3 rad/s quintic
of the waist with the arm stretched out needs more than the Panda Plus' 67 N m peak). Each segment is a rest-to-rest quintic whose fastest joint peaks
at ``speed`` (rad/s): duration ``1.875 * max|dq| / speed``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.control.loop import Recording
from yori.planning.min_jerk import PEAK_VELOCITY
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = [
    "CHAIN",
    "REPEATABILITY_POINTS",
    "TRACKING_SEQUENCE",
    "TrackingErrors",
    "sequence_trajectory",
    "tracking_errors",
]

FloatArray = NDArray[np.float64]

#: Joints the sequences move (the left chain); the right arm holds its home pose.
CHAIN: tuple[str, ...] = (
    "waist",
    "left_shoulder_yaw",
    "left_shoulder_pitch",
    "left_elbow",
    "left_wrist_pitch",
    "left_wrist_roll",
)

#: Nine positions of the tracking experiment (seed Fig. 2.15; ours), rad, CHAIN order.
TRACKING_SEQUENCE: tuple[tuple[float, ...], ...] = (
    (0.0, 0.0, -0.5, 0.7, 0.0, 0.0),
    (0.0, 0.8, -0.8, 1.0, 0.4, 1.0),
    (0.0, -0.4, -0.6, 0.6, -0.4, -0.2),
    (0.0, 0.6, -1.0, 1.1, 0.5, 1.0),
    (0.0, -0.5, -0.5, 0.8, -0.5, -0.4),
    (0.0, 0.5, -0.9, 0.5, 0.4, 0.8),
    (0.0, -0.6, -0.7, 1.2, -0.3, -0.6),
    (0.0, 0.7, -1.0, 0.9, 0.5, 0.6),
    (0.0, 0.0, -0.5, 0.7, 0.0, 0.0),
)

#: Four points of the repeatability test (ISO 9283 cube corners in the seed; ours), rad.
REPEATABILITY_POINTS: tuple[tuple[float, ...], ...] = (
    (0.2, 0.2, -0.9, 0.9, 0.0, 0.0),
    (-0.2, 0.1, -0.6, 1.1, 0.2, 0.0),
    (0.1, -0.2, -1.1, 0.6, -0.2, 0.0),
    (-0.1, 0.3, -0.8, 0.7, 0.3, 0.0),
)


def sequence_trajectory(
    points: Sequence[Sequence[float]],
    speed: float,
    dwell: float = 0.2,
    joints: tuple[str, ...] = CHAIN,
    start: Sequence[float] | None = None,
) -> Trajectory:
    """Rest-to-rest quintics through ``points`` (peak joint speed ``speed``), ``dwell`` s each.

    ``start`` (default: the first point) is where the motion begins.
    """
    pts = [np.asarray(p, dtype=float) for p in points]
    if start is not None:
        pts.insert(0, np.asarray(start, dtype=float))
    times, qs = [0.0], [pts[0]]
    if dwell > 0.0:
        times.append(dwell)
        qs.append(pts[0])
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        move = max(float(np.max(np.abs(b - a))), 1e-3)
        times.append(times[-1] + PEAK_VELOCITY * move / speed)
        qs.append(b)
        if dwell > 0.0:
            times.append(times[-1] + dwell)
            qs.append(b)
    q = np.array(qs)
    zeros = np.zeros_like(q)
    return Trajectory.from_samples(
        times, q, joints, dq=zeros, ddq=zeros, jerk=zeros, label=f"sequence@{speed}rad/s"
    )


@dataclass(frozen=True)
class TrackingErrors:
    """End-effector error of a run, per axis (x, y, z), metres; joint error, rad."""

    rms: FloatArray
    max: FloatArray
    rms_norm: float
    """RMS of the 3D error norm."""
    joint_rms: float
    joint_max: float
    ee: FloatArray
    """(T, 3) measured tool point."""
    ee_ref: FloatArray


def tracking_errors(model: RobotModel, rec: Recording, frame: str = "left_tcp") -> TrackingErrors:
    """Tool-point error of a recorded run (FK of measured vs reference joints)."""
    ee = np.array([model.fk(q, frame)[:3, 3] for q in rec.q])
    ee_ref = np.array([model.fk(q, frame)[:3, 3] for q in rec.q_ref])
    err = ee - ee_ref
    jerr = rec.q - rec.q_ref
    return TrackingErrors(
        rms=np.sqrt(np.mean(err**2, axis=0)),
        max=np.max(np.abs(err), axis=0),
        rms_norm=float(np.sqrt(np.mean(np.sum(err**2, axis=1)))),
        joint_rms=float(np.sqrt(np.mean(jerr**2))),
        joint_max=float(np.max(np.abs(jerr))),
        ee=ee,
        ee_ref=ee_ref,
    )
