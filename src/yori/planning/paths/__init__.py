"""Collision-free joint paths: OMPL RRTConnect over the kitchen's MuJoCo collision check.

Use::

    planner = PathPlanner(cell.collisions(), cell.limits)
    result = planner.plan(q0, q1, "left", carried=..., holders=..., poses=..., seed=1)
    if not result.ok:
        raise result.error(step_label, "left")
    trajectory = path_trajectory(result, cell.limits)

See docs/planning.md ("Collision-free paths").
"""

from yori.planning.paths.planner import DENSE_STEP, GROUPS, MOTION_STEP, PathPlanner
from yori.planning.paths.result import (
    Blocker,
    FailureReason,
    PathFailure,
    PathNotFound,
    PathResult,
)
from yori.planning.paths.timing import path_trajectory

__all__ = [
    "DENSE_STEP",
    "GROUPS",
    "MOTION_STEP",
    "Blocker",
    "FailureReason",
    "PathFailure",
    "PathNotFound",
    "PathPlanner",
    "PathResult",
    "path_trajectory",
]
