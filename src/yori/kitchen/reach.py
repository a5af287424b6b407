"""A quick reach envelope of the arms for kitchen frames (a distance check, not IK).

For a frame with approach direction ``a`` the wrist centre must be at ``p - 0.15 a`` (the tool
point is 0.15 m along the tool axis, seed eq. 2.1 HG). The arm reaches it if, for some waist
angle within its limits, the wrist centre lies in the shell around the shoulder centre (on the
shoulder-yaw axis) between
:data:`MIN_REACH` and :data:`MAX_REACH`: the arm plane is offset ``d3`` from that axis and the
wrist ``d5`` from the plane, so the farthest wrist centre is ``hypot(a3 + a4, d3 + d5)`` away
(Table 2.3).
The margin is ``MAX_REACH`` minus the shortest such distance (the waist angle that points the
shoulder at the target); closer than ``MIN_REACH`` counts as negative. The IK check of
the planning package is the stronger test; this one needs no solver and explains failures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.kitchen.frames import Frame, rot_z
from yori.kitchen.layout import KitchenLayout
from yori.robot.dh import A1, A3, A4, D3, D5, THETA_OFFSET

__all__ = ["MAX_REACH", "MIN_REACH", "TCP_OFFSET", "ReachReport", "reach", "shoulder_centre"]

TCP_OFFSET = 0.15
MAX_REACH = math.hypot(A3 + A4, D3 + D5)
MIN_REACH = 0.25  # elbow folded to its limit leaves about this much (assumption, conservative)
WAIST_LIMIT = 2.62
_WAISTS = np.linspace(-WAIST_LIMIT, WAIST_LIMIT, 263)


@dataclass(frozen=True, slots=True)
class ReachReport:
    """Best arm for a frame: margin (m, positive = inside the envelope) and the waist angle."""

    frame: str
    arm: str
    margin: float
    waist: float
    distance: float


def shoulder_centre(arm: str, waist: float) -> NDArray[np.float64]:
    """Shoulder centre of ``arm`` in the body frame at waist angle ``waist`` (rad): the point
    of the shoulder-yaw axis at shoulder height (DH frame 2's origin)."""
    side = 1.0 if arm == "left" else -1.0
    local = np.array([A1 * math.cos(THETA_OFFSET), side * A1 * math.sin(THETA_OFFSET), 0.0])
    return rot_z(waist) @ local


def reach(layout: KitchenLayout, frame: Frame) -> ReachReport:
    """The arm and waist angle that reach ``frame`` with the largest margin."""
    base = np.asarray(layout.robot.position, dtype=float)
    R0 = rot_z(layout.robot.yaw)
    wrist = R0.T @ (np.asarray(frame.position) - TCP_OFFSET * frame.approach - base)
    best = ReachReport(frame.name, "none", -math.inf, 0.0, math.inf)
    for arm in ("left", "right"):
        centres = np.stack([shoulder_centre(arm, w) for w in _WAISTS])
        dist = np.linalg.norm(centres - wrist, axis=1)
        margin = np.where(dist >= MIN_REACH, MAX_REACH - dist, dist - MIN_REACH)
        i = int(np.argmax(margin))
        if margin[i] > best.margin:
            best = ReachReport(frame.name, arm, float(margin[i]), float(_WAISTS[i]), float(dist[i]))
    return best
