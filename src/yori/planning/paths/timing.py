"""A planned path as a :class:`~yori.planning.trajectory.Trajectory` the rest of YORI runs.

The path is timed by the recipe's or step's timing law (:mod:`yori.planning.timing_law`; by
default) the point-to-point minimum-jerk law per segment, at rest at each waypoint
(:func:`~yori.planning.min_jerk.min_jerk_stop_at_vias`, each segment the shortest within the
joint limits). Each segment then moves along the very straight joint segment the planner and
its dense re-check proved clear (only the speed along it changes), so the trajectory inherits
the path's collision check exactly. A spline through the waypoints (TOPP-RA on a
:class:`~yori.planning.joint_path.JointPath`, minimum jerk through vias) would cut the
corners off the checked path and need a check of its own; the simplified paths have few
waypoints (2-6), so stopping at them costs little.
"""

from __future__ import annotations

import numpy as np

from yori.exceptions import InvalidInputError
from yori.planning.limits import JointLimits
from yori.planning.min_jerk import min_jerk, min_jerk_stop_at_vias
from yori.planning.paths.result import PathResult
from yori.planning.trajectory import Trajectory, concatenate
from yori.robot.model import RobotModel

__all__ = ["path_trajectory"]


def path_trajectory(
    result: PathResult,
    limits: JointLimits,
    model: RobotModel | None = None,
    *,
    dt: float = 0.005,
    label: str = "planned path",
    law: str = "min_jerk",
) -> Trajectory:
    """The trajectory of ``result``'s moving joints (the others held at the start values), each
    segment the shortest minimum-jerk motion within ``limits`` (torque too with ``model``).

    ``law`` ``toppra`` or ``jerk_time`` (:mod:`yori.planning.timing_law`, ``model`` required:
    its payload counts): each segment timed by that law within ``limits`` (their velocity,
    acceleration and jerk; torque at the continuous ratings), still at rest at each waypoint,
    as a trajectory of every joint with knots every 0.01 s."""
    if not result.ok:
        raise InvalidInputError(f"path_trajectory: the path query failed: {result.failure}")
    if law != "min_jerk":
        return _by_law(result, limits, model, law, label)
    cols = list(result.indices)
    wp = result.waypoints[:, cols]
    keep = [0] + [k for k in range(1, len(wp)) if np.max(np.abs(wp[k] - wp[k - 1])) > 1e-9]
    wp = wp[keep]
    lim = limits.subset(result.joint_names)
    held = result.waypoints[0]
    if len(wp) < 2:
        return min_jerk(wp[0], wp[0], result.joint_names, 0.02, held_q=held, dt=dt, label=label)
    return min_jerk_stop_at_vias(
        wp, result.joint_names, limits=lim, model=model, held_q=held, dt=dt, label=label
    )


def _by_law(
    result: PathResult, limits: JointLimits, model: RobotModel | None, law: str, label: str
) -> Trajectory:
    """Each straight segment of the path timed by ``law``, at rest at each waypoint."""
    from yori.planning.timing_law import Timer, check_law

    check_law(law)
    if model is None:
        raise InvalidInputError(f"path_trajectory: the {law} timing needs the robot model")
    full = np.asarray(result.waypoints, dtype=float)  # every joint, the others held
    keep = [0] + [k for k in range(1, len(full)) if np.max(np.abs(full[k] - full[k - 1])) > 1e-9]
    full = full[keep]
    timer = Timer(model, limits, 1.0)  # the limits are the path's own (already paced)
    if len(full) < 2:
        return timer.motion(law, full[0], full[0], 0.02, model).relabel(label)
    parts = [timer.motion(law, a, b, None, model) for a, b in zip(full[:-1], full[1:], strict=True)]
    return concatenate(parts, label=label)
