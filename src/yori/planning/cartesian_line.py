"""Straight-line Cartesian motions of a tool point (a "Cartesian path", as MoveIt plans the
approach and retreat of a pick or place): the tool point moves along a line segment with the
tool's orientation held, as a joint trajectory.

:func:`line_path` samples the segment densely (:data:`LINE_STEP` apart) and solves IK for each
sample from the one before (a WDLS start seeded by the previous answer: the branch carries on,
and a jump of more than :data:`MAX_JOINT_STEP` in a joint between samples fails the line as a
singularity or a branch switch would). It walks from a configuration already solved at one end
(the goal inside a slot, where the goal's own checks apply) to the other end. The orientation
held is the known end's own, exactly (6 constraints: with the waist, or without it when the
line lies in the plane the arm moves in) or, where the arm cannot hold it, the tool axis as
close as the arm allows with the position exact (``LineMode.AXIS``).

:func:`line_trajectory` fits a quintic spline through the samples
(:class:`~yori.planning.joint_path.JointPath`) and times it rest to rest with the
minimum-jerk profile, as long as the joint limits (``speed`` x velocity, acceleration; jerk),
the tool point's pace (:data:`LINE_SPEED`) and the caller's bound on the tool point's
acceleration (loose food on a held tray) need. :func:`line_deviation` is how far the tool point
strays from the segment along the trajectory, evaluated at the control rate.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.joint_path import JointPath
from yori.planning.joint_planner import JointPlanner
from yori.planning.min_jerk import PEAK_ACCELERATION, PEAK_JERK, PEAK_VELOCITY
from yori.planning.reach_solve import ToolTarget
from yori.planning.timing_law import PLAN_DT
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

__all__ = [
    "LINE_SPEED",
    "LINE_STEP",
    "MAX_JOINT_STEP",
    "LineBroken",
    "LineMode",
    "LinePath",
    "line_deviation",
    "line_path",
    "line_trajectory",
]

FloatArray = NDArray[np.float64]

LINE_STEP = 0.005
"""Distance (m) between the IK samples of a line."""
MAX_JOINT_STEP = 0.08
"""Largest joint motion (rad) between two samples: beyond it the IK switched branches."""
LINE_SPEED = 0.15
"""Peak tool-point speed (m/s) along a line (a tray slid into an oven, not a race)."""
POSITION_TOLERANCE = 2e-4
"""How far (m) an IK sample may miss its point on the line."""
MIN_DURATION = 0.5
"""Shortest line motion, s."""


class LineMode(enum.StrEnum):
    """What a line holds besides the tool point's position."""

    POSE = "pose"  # the full orientation of the known end
    AXIS = "axis"  # the tool axis as close as the arm allows (the position exact)


class LineBroken(NoSolutionFound):
    """The IK along a line failed or jumped; ``at`` is how far along (m) from the known end."""

    def __init__(self, message: str, at: float) -> None:
        super().__init__(message)
        self.at = at


@dataclass(frozen=True)
class LinePath:
    """A tool-point line as joint samples, from ``start`` to ``end`` (body-frame points)."""

    arm: str
    start: FloatArray
    end: FloatArray
    samples: FloatArray
    """(K, n): every joint at each sample, the first at ``start``, the last at ``end``."""
    mode: LineMode
    joint_names: tuple[str, ...]
    label: str = "line"

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    def reversed(self) -> LinePath:
        """The same line walked the other way."""
        back = self.samples[::-1].copy()
        return LinePath(
            self.arm, self.end, self.start, back, self.mode, self.joint_names, self.label
        )

    def joint_path(self) -> JointPath:
        """The quintic spline through the samples (by distance along the line)."""
        ss = np.linspace(0.0, 1.0, len(self.samples))
        return JointPath(ss, self.samples, self.joint_names)


def line_path(
    planner: JointPlanner,
    arm: str,
    q_known: FloatArray,
    other: FloatArray,
    with_waist: bool,
    label: str = "line",
) -> LinePath:
    """The joint samples of ``arm``'s tool point moving on a straight line from where it is at
    ``q_known`` to the body-frame point ``other``, orientation held (module docstring)."""
    T = planner.robot.fk(q_known, f"{arm}_tcp")
    start, end = T[:3, 3].copy(), np.asarray(other, dtype=float)
    count = max(2, int(np.ceil(float(np.linalg.norm(end - start)) / LINE_STEP)) + 1)
    points = start + np.linspace(0.0, 1.0, count)[:, None] * (end - start)
    names = tuple(planner.limits.joint_names)
    error: LineBroken | None = None
    for mode in (LineMode.POSE, LineMode.AXIS):
        try:
            qs = _walk(planner, arm, q_known, points, T[:3, :3], mode, with_waist, label)
        except LineBroken as exc:
            error = exc  # the last mode's: the most the arm could give
            continue
        return LinePath(arm, start, end, qs, mode, names, label)
    assert error is not None
    raise error


def _walk(
    planner: JointPlanner,
    arm: str,
    q_known: FloatArray,
    points: FloatArray,
    rotation: FloatArray,
    mode: LineMode,
    with_waist: bool,
    label: str,
) -> FloatArray:
    """IK at each of ``points`` seeded by the previous answer (raises :class:`LineBroken`)."""
    idx = planner.owned(arm, with_waist)
    out = [np.asarray(q_known, dtype=float).copy()]
    axis = rotation[:, 2]
    full = rotation if mode == LineMode.POSE else None
    weight = 1.0 if mode == LineMode.POSE else 0.5
    for point in points[1:]:
        prev = out[-1]
        target = ToolTarget(point, axis, f"{label} ({mode})", full, weight)
        solve, _seeds = planner.solver(arm, target, prev, idx, POSITION_TOLERANCE)
        found = solve.run([prev[idx]])
        along = float(np.linalg.norm(point - points[0]))
        if found is None:
            raise LineBroken(f"{arm} arm: {label}: no IK {along * 1000:.0f} mm along", along)
        jump = float(np.max(np.abs(found.q - prev)))
        if jump > MAX_JOINT_STEP:
            raise LineBroken(
                f"{arm} arm: {label}: the IK jumps {jump:.2f} rad {along * 1000:.0f} mm along "
                "(a singularity or a joint limit on the line)",
                along,
            )
        out.append(found.q)
    return np.array(out)


def line_trajectory(
    planner: JointPlanner,
    line: LinePath,
    speed: float,
    max_accel: float | None = None,
    label: str | None = None,
) -> Trajectory:
    """``line`` timed rest to rest by the minimum-jerk profile along its spline, as short as
    ``speed`` x the velocity and acceleration limits, the jerk limit, :data:`LINE_SPEED` and
    ``max_accel`` (m/s^2, the tool point's peak acceleration; None: no bound) allow."""
    path = line.joint_path()
    s = np.linspace(0.0, 1.0, 8 * len(line.samples))
    d1, d2, d3 = (np.max(np.abs(path(s, order)), axis=0) for order in (1, 2, 3))
    lim = planner.limits
    v, a, j = speed * lim.velocity, speed * lim.acceleration, lim.jerk
    length = line.length
    T = max(
        MIN_DURATION,
        PEAK_VELOCITY * length / LINE_SPEED,
        float(np.max(PEAK_VELOCITY * d1 / v)),
        float(np.max(np.sqrt((PEAK_ACCELERATION * d1 + PEAK_VELOCITY**2 * d2) / a))),
        float(
            np.max(
                np.cbrt(
                    (
                        PEAK_JERK * d1
                        + 3 * PEAK_VELOCITY * PEAK_ACCELERATION * d2
                        + PEAK_VELOCITY**3 * d3
                    )
                    / j
                )
            )
        ),
    )
    if max_accel is not None and max_accel > 0.0:
        T = max(T, float(np.sqrt(PEAK_ACCELERATION * length / max_accel)))
    T = float(np.ceil(T / PLAN_DT) * PLAN_DT)
    name = line.label if label is None else label
    return path.as_trajectory(T, profile="min_jerk", dt=PLAN_DT, label=name)


def line_deviation(
    robot: RobotModel, traj: Trajectory, arm: str, start: FloatArray, end: FloatArray, rate: float
) -> float:
    """Largest distance (m) of ``arm``'s tool point from the segment ``start``-``end`` (body
    frame) along ``traj`` sampled at ``rate`` Hz (the control loop's interpolation)."""
    t = np.arange(0.0, traj.duration, 1.0 / rate)
    q = traj.sample(np.append(t, traj.duration))[0]
    d = end - start
    length = float(np.linalg.norm(d))
    u = d / length if length > 0 else d
    worst = 0.0
    for row in q:
        p = robot.fk(row, f"{arm}_tcp")[:3, 3] - start
        along = float(np.clip(p @ u, 0.0, length))
        worst = max(worst, float(np.linalg.norm(p - along * u)))
    return worst
