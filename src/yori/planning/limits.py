"""Joint limits for trajectory planning and the report of a trajectory checked against them.

:class:`JointLimits` holds, for an ordered set of joints, position bounds and symmetric
velocity, acceleration, jerk and torque bounds (SI units: rad, rad/s, rad/s^2, rad/s^3, N m).
:meth:`JointLimits.from_description` builds them from the robot description:

- position, velocity: the description's joint limits (assumed values, see ROBOT_API.md);
- torque: the actuator's peak torque (``torque="peak"``, default: 67 N m Panda BEAR Plus,
  10.5 N m Koala BEAR) or its continuous torque (``torque="continuous"``: 33 / 4.2 N m);
- acceleration (not published; our assumption): the velocity limit reached in
  :data:`DEFAULT_ACCEL_TIME` = 0.3 s, i.e. 20 rad/s^2 (Panda) and 33.3 rad/s^2 (Koala);
- jerk (not published; our assumption): that acceleration reached in :data:`DEFAULT_JERK_TIME`
  = 0.1 s, i.e. 200 rad/s^3 (Panda) and 333 rad/s^3 (Koala).

:class:`LimitReport` is what :meth:`yori.planning.trajectory.Trajectory.check_limits` returns:
for every kind the tightest sample (joint, time, value, limit, margin), also when within limits.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError, UnknownNameError

__all__ = [
    "DEFAULT_ACCEL_TIME",
    "DEFAULT_JERK_TIME",
    "JointLimits",
    "LimitKind",
    "LimitMargin",
    "LimitReport",
]

FloatArray = NDArray[np.float64]

#: Seconds to reach the velocity limit at the default acceleration limit (assumption).
DEFAULT_ACCEL_TIME = 0.3
#: Seconds to reach the acceleration limit at the default jerk limit (assumption).
DEFAULT_JERK_TIME = 0.1


class LimitKind(StrEnum):
    """Which quantity a limit bounds."""

    POSITION = "position"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"
    JERK = "jerk"
    TORQUE = "torque"


_UNITS = {
    LimitKind.POSITION: "rad",
    LimitKind.VELOCITY: "rad/s",
    LimitKind.ACCELERATION: "rad/s^2",
    LimitKind.JERK: "rad/s^3",
    LimitKind.TORQUE: "N m",
}


def _vec(name: str, x: ArrayLike, n: int) -> FloatArray:
    v = np.asarray(x, dtype=float).reshape(-1)
    if v.size == 1 and n != 1:
        v = np.full(n, float(v[0]))
    if v.shape != (n,):
        raise InvalidInputError(f"joint limits: {name} needs {n} values, got {v.size}")
    if np.any(np.isnan(v)):
        raise InvalidInputError(f"joint limits: {name} contains NaN")
    v = v.copy()
    v.setflags(write=False)
    return v


@dataclass(frozen=True)
class JointLimits:
    """Limits of ``joint_names`` (in that order); symmetric bounds are magnitudes (> 0)."""

    joint_names: tuple[str, ...]
    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray
    torque: FloatArray

    def __post_init__(self) -> None:
        names = tuple(self.joint_names)
        n = len(names)
        if n == 0 or len(set(names)) != n:
            raise InvalidInputError(f"joint limits need distinct joint names, got {names}")
        object.__setattr__(self, "joint_names", names)
        for attr in ("lower", "upper", "velocity", "acceleration", "jerk", "torque"):
            object.__setattr__(self, attr, _vec(attr, getattr(self, attr), n))
        if np.any(self.lower > self.upper):
            bad = [names[i] for i in np.flatnonzero(self.lower > self.upper)]
            raise InvalidInputError(f"joint limits with lower > upper: {', '.join(bad)}")
        for attr in ("velocity", "acceleration", "jerk", "torque"):
            if np.any(getattr(self, attr) <= 0.0):
                raise InvalidInputError(f"joint limits: {attr} bounds must be positive")

    @property
    def n(self) -> int:
        return len(self.joint_names)

    @classmethod
    def from_description(
        cls,
        joints: Sequence[str] | None = None,
        *,
        arm: str | None = None,
        torque: Literal["peak", "continuous"] = "peak",
        accel_time: float = DEFAULT_ACCEL_TIME,
        jerk_time: float = DEFAULT_JERK_TIME,
    ) -> JointLimits:
        """Limits of ``joints`` (default: all 11, or ``arm``'s 5 arm joints) from the description.

        Acceleration = velocity / ``accel_time``, jerk = acceleration / ``jerk_time`` (see the
        module docstring for why these are assumptions).
        """
        from yori.robot.description import load_description

        desc = load_description()
        if joints is None:
            joints = desc.arm_joint_names(arm) if arm is not None else desc.joint_names
        idx = [desc.joint_index(j) for j in joints]
        vel = desc.velocity_limit[idx]
        if torque not in ("peak", "continuous"):
            raise UnknownNameError("torque rating", str(torque), ("peak", "continuous"))
        tau = (desc.effort_limit if torque == "peak" else desc.continuous_torque)[idx]
        acc = vel / accel_time
        return cls(
            joint_names=tuple(desc.joint_names[i] for i in idx),
            lower=desc.lower[idx],
            upper=desc.upper[idx],
            velocity=vel,
            acceleration=acc,
            jerk=acc / jerk_time,
            torque=tau,
        )

    def subset(self, joints: Sequence[str]) -> JointLimits:
        """The limits of ``joints`` (any order, a subset of ``joint_names``; these limits
        themselves when ``joints`` are their joints in their order: they are immutable)."""
        if tuple(joints) == self.joint_names:
            return self
        idx = [self.index(j) for j in joints]
        return JointLimits(
            tuple(joints),
            self.lower[idx],
            self.upper[idx],
            self.velocity[idx],
            self.acceleration[idx],
            self.jerk[idx],
            self.torque[idx],
        )

    def index(self, joint: str) -> int:
        if joint not in self.joint_names:
            raise UnknownNameError("joint", joint, self.joint_names)
        return self.joint_names.index(joint)

    def scaled(
        self,
        *,
        velocity: float = 1.0,
        acceleration: float = 1.0,
        jerk: float = 1.0,
        torque: float = 1.0,
    ) -> JointLimits:
        """A copy with the symmetric bounds multiplied by the given factors."""
        return JointLimits(
            self.joint_names,
            self.lower,
            self.upper,
            self.velocity * velocity,
            self.acceleration * acceleration,
            self.jerk * jerk,
            self.torque * torque,
        )

    def bound(self, kind: LimitKind) -> FloatArray:
        """The symmetric bound of ``kind`` (not POSITION)."""
        return {
            LimitKind.VELOCITY: self.velocity,
            LimitKind.ACCELERATION: self.acceleration,
            LimitKind.JERK: self.jerk,
            LimitKind.TORQUE: self.torque,
        }[kind]


@dataclass(frozen=True)
class LimitMargin:
    """The tightest sample of one limit kind.

    ``margin`` = limit - |value| (position: distance to the nearer bound), negative when
    violated; ``ratio`` = |value| / limit (position: 1 - margin / half-range), > 1 when violated.
    """

    kind: LimitKind
    joint: str
    time: float
    value: float
    limit: float
    margin: float
    ratio: float

    def __str__(self) -> str:
        unit = _UNITS[self.kind]
        state = "VIOLATED" if self.margin < 0 else "ok"
        return (
            f"{self.kind.value} {state}: {self.joint} at t={self.time:.4f} s, value "
            f"{self.value:+.4g} {unit}, limit {self.limit:.4g} {unit}, margin {self.margin:+.4g}"
            f" ({100 * self.ratio:.1f} % of limit)"
        )


@dataclass(frozen=True)
class LimitReport:
    """Per kind, the tightest sample; ``ok`` when none exceeds its limit by more than ``tol``.

    ``tol`` is relative to each limit (``ratio <= 1 + tol``).
    """

    margins: Mapping[LimitKind, LimitMargin]
    tol: float = 1e-6
    checked: tuple[LimitKind, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return all(m.ratio <= 1.0 + self.tol for m in self.margins.values())

    @property
    def worst(self) -> LimitMargin:
        """The kind closest to (or furthest over) its limit, by ``ratio``."""
        return max(self.margins.values(), key=lambda m: m.ratio)

    def violations(self) -> tuple[LimitMargin, ...]:
        return tuple(m for m in self.margins.values() if m.ratio > 1.0 + self.tol)

    def __getitem__(self, kind: LimitKind) -> LimitMargin:
        return self.margins[kind]

    def __str__(self) -> str:
        head = "within limits" if self.ok else "LIMITS VIOLATED"
        return "\n".join([head, *(f"  {m}" for m in self.margins.values())])
