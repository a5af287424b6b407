"""Comparable figures of a trajectory (seed Figs. 2.41-2.44): duration, torque and jerk.

Every trajectory is resampled on the same grid (``dt``) through its quintic Hermite
interpolant and its jerk taken by finite differences of the sampled accelerations, so planners
with different knot spacings are measured alike (a TOPP-RA acceleration step shows as a jerk
spike of size ~ step / dt).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = ["TrajectoryMetrics", "measure"]


@dataclass(frozen=True)
class TrajectoryMetrics:
    label: str
    duration: float
    peak_torque: NDArray[np.float64]  # per joint, N m
    jerk_integral: float  # integral of |jerk|^2 dt, rad^2/s^5
    max_jerk: float  # rad/s^3


def measure(traj: Trajectory, model: RobotModel, dt: float = 0.005) -> TrajectoryMetrics:
    k = max(2, int(np.ceil(traj.duration / dt - 1e-9)))
    t = traj.times[0] + np.linspace(0.0, traj.duration, k + 1)
    q, dq, ddq = traj.sample(t)
    jerk = np.gradient(ddq, t, axis=0)
    fine = Trajectory(t, q, dq, ddq, jerk, traj.joint_names, traj.held_q, traj.label)
    tau = fine.torques(model)
    return TrajectoryMetrics(
        label=traj.label,
        duration=traj.duration,
        peak_torque=np.max(np.abs(tau), axis=0),
        jerk_integral=fine.jerk_integral(),
        max_jerk=float(np.max(np.abs(jerk))),
    )
