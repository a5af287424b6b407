"""yori.planning: joint trajectories, limits, paths, time parameterisation and optimisation.

The shared types are :class:`~yori.planning.trajectory.Trajectory` (what every planner returns)
and :class:`~yori.planning.limits.JointLimits` / :class:`~yori.planning.limits.LimitReport`.
IK lives in :mod:`yori.planning.ik`.
"""

from __future__ import annotations

from yori.planning.limits import JointLimits, LimitKind, LimitMargin, LimitReport
from yori.planning.trajectory import Trajectory, concatenate

__all__ = [
    "JointLimits",
    "LimitKind",
    "LimitMargin",
    "LimitReport",
    "Trajectory",
    "concatenate",
]
