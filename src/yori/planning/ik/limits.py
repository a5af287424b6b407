"""Joint names, joint limits and the chain index maps the IK code shares.

Limits are in the *model* convention (zero = the Table 2.2 home pose, see :mod:`yori.robot.dh`).
The defaults come from :func:`yori.robot.description.load_description` when it is available and
otherwise from the fallback table below (the same numbers: assumed, none are published).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, UnknownNameError

__all__ = [
    "ARMS",
    "JOINT_NAMES",
    "TCP_OFFSET",
    "JointLimits",
    "chain_indices",
    "check_arm",
    "default_limits",
]

ARMS: tuple[str, str] = ("left", "right")

#: The 11 joints, in the order used everywhere (BEAR ids 1..11).
JOINT_NAMES: tuple[str, ...] = (
    "waist",
    "left_shoulder_yaw",
    "left_shoulder_pitch",
    "left_elbow",
    "left_wrist_pitch",
    "left_wrist_roll",
    "right_shoulder_yaw",
    "right_shoulder_pitch",
    "right_elbow",
    "right_wrist_pitch",
    "right_wrist_roll",
)

#: Wrist centre ("ee") -> tool point ("tcp") along the tool axis z, m (seed eq. 2.1, HG = 150 mm).
TCP_OFFSET = 0.15

# Fallback limits (model convention, rad) (assumed: none are published); the waist is shared by both chains.
_ARM_LOWER = (-1.57, -2.9, -1.0, -1.9, -3.0)
_ARM_UPPER = (1.57, 0.8, 1.65, 1.9, 3.0)
_FALLBACK_LOWER = np.array([-2.62, *_ARM_LOWER, *_ARM_LOWER])
_FALLBACK_UPPER = np.array([2.62, *_ARM_UPPER, *_ARM_UPPER])


def check_arm(arm: str) -> str:
    """``arm`` if it is 'left' or 'right', else :class:`UnknownNameError`."""
    if arm not in ARMS:
        raise UnknownNameError("arm", arm, ARMS)
    return arm


def chain_indices(arm: str) -> tuple[int, ...]:
    """Indices of ``arm``'s 6-joint chain (waist + 5 arm joints) in the 11-joint vector."""
    return (0, 1, 2, 3, 4, 5) if check_arm(arm) == "left" else (0, 6, 7, 8, 9, 10)


@dataclass(frozen=True)
class JointLimits:
    """Lower/upper position limits of the 11 joints, model convention, rad."""

    lower: NDArray[np.float64]
    upper: NDArray[np.float64]

    def __post_init__(self) -> None:
        lo = np.asarray(self.lower, dtype=float).reshape(-1)
        hi = np.asarray(self.upper, dtype=float).reshape(-1)
        if lo.shape != (len(JOINT_NAMES),) or hi.shape != lo.shape:
            raise InvalidInputError(
                f"joint limits need {len(JOINT_NAMES)} lower and upper values, "
                f"got {lo.size} and {hi.size}"
            )
        if np.any(lo > hi):
            bad = [JOINT_NAMES[i] for i in np.flatnonzero(lo > hi)]
            raise InvalidInputError(f"joint limits with lower > upper: {', '.join(bad)}")
        lo.setflags(write=False)
        hi.setflags(write=False)
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    def chain(self, arm: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(lower, upper) of ``arm``'s 6-joint chain."""
        idx = list(chain_indices(arm))
        return self.lower[idx], self.upper[idx]

    def contains(self, q: ArrayLike, tol: float = 0.0) -> bool:
        """Whether all 11 joints of ``q`` are within the limits (with ``tol`` slack)."""
        qq = np.asarray(q, dtype=float)
        return bool(np.all(qq >= self.lower - tol) and np.all(qq <= self.upper + tol))

    def violations(self, q: ArrayLike, tol: float = 1e-9) -> tuple[str, ...]:
        """Names of the joints of ``q`` outside the limits."""
        qq = np.asarray(q, dtype=float)
        bad = (qq < self.lower - tol) | (qq > self.upper + tol)
        return tuple(JOINT_NAMES[i] for i in np.flatnonzero(bad))

    def at_limit(self, q: ArrayLike, tol: float = 1e-6) -> tuple[str, ...]:
        """Names of the joints of ``q`` on (within ``tol`` of) a limit."""
        qq = np.asarray(q, dtype=float)
        hit = (qq <= self.lower + tol) | (qq >= self.upper - tol)
        return tuple(JOINT_NAMES[i] for i in np.flatnonzero(hit))

    def clip(self, q: ArrayLike) -> NDArray[np.float64]:
        return np.clip(np.asarray(q, dtype=float), self.lower, self.upper)

    def sample(self, rng: np.random.Generator, margin: float = 0.0) -> NDArray[np.float64]:
        """A uniform random configuration ``margin`` rad inside the limits."""
        return rng.uniform(self.lower + margin, self.upper - margin)


@cache
def default_limits() -> JointLimits:
    """The robot description's limits (fallback: the assumed limits above)."""
    try:
        from yori.robot.description import load_description
    except ImportError:
        return JointLimits(_FALLBACK_LOWER.copy(), _FALLBACK_UPPER.copy())
    desc = load_description()
    if tuple(desc.joint_names) != JOINT_NAMES:
        raise InvalidInputError(
            f"robot description joints {desc.joint_names} differ from {JOINT_NAMES}"
        )
    return JointLimits(desc.lower, desc.upper)
