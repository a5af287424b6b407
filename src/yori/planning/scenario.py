"""The seed's 2.4.2 experiment: three Cartesian key points in front of the robot, left arm.

Our choice of points (the seed does not publish them): wrist-centre ("ee") poses in the body
frame, tool axis forward, the left arm reaching forward and inward past a raised via point:

=========  ========================  =======================================
point      position (m)              orientation (tool z forward, then ...)
=========  ========================  =======================================
start      (0.45, 0.30, -0.35)       as at the home pose
via        (0.60, 0.20, -0.20)       yaw -0.15 rad about body z, pitch 0.2 rad
end        (0.50, 0.15, -0.30)       yaw -0.30 rad about body z, pitch 0.2 rad
=========  ========================  =======================================

The planned joints are the left arm's 6-joint chain **with the waist included** (the analytic
IK needs all six for a full SE(3) target); the right arm is held at its home pose. The payload
is the seed's standard 2 kg at the left tool point.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from yori.planning.joint_path import JointPath, joint_path_from_poses
from yori.planning.spline_se3 import SE3QuinticSpline, exp3

__all__ = ["SeedScenario", "key_pose"]

FloatArray = NDArray[np.float64]

#: Tool orientation at the home pose: tool z along body x.
_R_HOME = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])


def key_pose(
    position: tuple[float, float, float], yaw: float = 0.0, pitch: float = 0.0
) -> FloatArray:
    """A 4x4 pose: home orientation pitched (about body y) then yawed (about body z)."""
    T = np.eye(4)
    T[:3, :3] = exp3(np.array([0.0, 0.0, yaw])) @ exp3(np.array([0.0, pitch, 0.0])) @ _R_HOME
    T[:3, 3] = position
    return T


def _default_poses() -> tuple[FloatArray, ...]:
    return (
        key_pose((0.45, 0.30, -0.35)),
        key_pose((0.60, 0.20, -0.20), yaw=-0.15, pitch=0.2),
        key_pose((0.50, 0.15, -0.30), yaw=-0.30, pitch=0.2),
    )


@dataclass(frozen=True)
class SeedScenario:
    """Start / via / end poses, the planned joints and the held configuration."""

    poses: tuple[FloatArray, ...] = field(default_factory=_default_poses)
    arm: str = "left"
    payload_kg: float = 2.0

    @property
    def joint_names(self) -> tuple[str, ...]:
        from yori.robot.description import load_description

        return load_description().chain_joint_names(self.arm)

    @property
    def held_q(self) -> FloatArray:
        return np.zeros(11)

    def spline(self) -> SE3QuinticSpline:
        return SE3QuinticSpline.through(self.poses)

    def reference_path(self, samples: int = 61) -> JointPath:
        """The SE(3) spline's joint path by IK (branch nearest the home pose at the start)."""
        sp = self.spline()
        ss = np.linspace(0.0, 1.0, samples)
        return joint_path_from_poses(
            sp.poses(ss * sp.duration),
            np.zeros(6),
            self.joint_names,
            arm=self.arm,
            ss=ss,
            held_q=self.held_q,
        )

    def via_parameter(self) -> float:
        """The path parameter s of the via point."""
        sp = self.spline()
        return float(sp.knots[1] / sp.duration)

    def key_configurations(self) -> FloatArray:
        """(3, 6) joint configurations at start, via and end along the reference path."""
        path = self.reference_path()
        return path(np.array([0.0, self.via_parameter(), 1.0]))
