"""What a path query returns: the waypoints, or why there are none and what blocked them."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound

__all__ = ["Blocker", "FailureReason", "PathFailure", "PathNotFound", "PathResult"]

FloatArray = NDArray[np.float64]


class FailureReason(StrEnum):
    """Why a path query has no path."""

    INVALID_START = "the start configuration is in contact"
    INVALID_GOAL = "the goal configuration is in contact"
    OUT_OF_LIMITS = "a configuration is outside the joint limits"
    TIMEOUT = "no collision-free path within the time budget"
    DENSE_CHECK = "the simplified path fails the dense re-check and could not be repaired"


@dataclass(frozen=True)
class Blocker:
    """The contact that blocked a query: the most frequent invalid pair where it was looked for
    (``where``: 'start', 'goal' or 'line' -- the straight joint motion -- or 'path', the dense
    re-check), seen in ``count`` of ``samples`` states, ``depth`` the deepest penetration (m)."""

    robot_geom: str
    other_geom: str
    where: str
    count: int
    samples: int
    depth: float

    def __str__(self) -> str:
        return (
            f"{self.robot_geom} against {self.other_geom} ({self.where}: {self.count} of "
            f"{self.samples} states, up to {self.depth * 1000:.0f} mm)"
        )


@dataclass(frozen=True)
class PathFailure:
    reason: FailureReason
    blocker: Blocker | None
    detail: str = ""

    def __str__(self) -> str:
        text = self.reason.value + (f" ({self.detail})" if self.detail else "")
        return text + (f"; blocked by {self.blocker}" if self.blocker is not None else "")


class PathNotFound(NoSolutionFound):
    """A motion could not be planned (exit 3); ``failure`` says why and what blocked it."""

    def __init__(self, message: str, failure: PathFailure) -> None:
        super().__init__(message)
        self.failure = failure


@dataclass(frozen=True)
class PathResult:
    """A collision-free joint path (``waypoints`` (K, 11): every joint, in the robot's order;
    only ``joint_names`` move), or the failure.

    ``planning_time`` (s) covers the search, simplification and dense re-check;
    ``raw_states`` is the number of states of the planner's path before simplification;
    ``repaired`` the number of segments the dense re-check re-planned; ``dense_step`` the
    largest joint step (rad) between the states the dense re-check tested."""

    waypoints: FloatArray
    joint_names: tuple[str, ...]
    indices: tuple[int, ...]
    planning_time: float
    failure: PathFailure | None = None
    raw_states: int = 0
    repaired: int = 0
    dense_step: float = 0.0
    seed: int = 0

    @property
    def ok(self) -> bool:
        return self.failure is None

    @property
    def length(self) -> float:
        """Joint-space length (rad, Euclidean over the planned joints)."""
        if len(self.waypoints) < 2:
            return 0.0
        q = self.waypoints[:, list(self.indices)]
        return float(np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1)))

    @property
    def straight_length(self) -> float:
        q = self.waypoints[:, list(self.indices)]
        return float(np.linalg.norm(q[-1] - q[0])) if len(q) else 0.0

    def error(self, step: str, arm: str) -> PathNotFound:
        """The error to raise for a failed query of ``step`` moving ``arm``."""
        if self.failure is None:
            raise ValueError("the path query succeeded")
        return PathNotFound(f"step {step!r}: {arm} arm: {self.failure}", self.failure)
