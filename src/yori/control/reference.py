"""What a controller is asked to follow: a joint reference, optionally task-space targets."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Reference", "ReferenceSource", "TaskTarget", "full_sampler"]

FloatArray = NDArray[np.float64]


def _vec(x: ArrayLike | None, n: int) -> FloatArray:
    return np.zeros(n) if x is None else np.asarray(x, dtype=float).reshape(n)


@dataclass(frozen=True)
class TaskTarget:
    """A desired tool-point motion of one arm, in the body (torso) frame.

    ``rotation`` None means "position only" (controllers then leave the orientation to the
    joint reference). ``force`` is a known external wrench [f; m] at the frame (a pressed
    tool, a held load) that inverse dynamics feeds forward as ``J^T F`` (Pseudocode 2, line 4).
    """

    position: FloatArray
    rotation: FloatArray | None = None
    velocity: FloatArray = field(default_factory=lambda: np.zeros(3))
    angular_velocity: FloatArray = field(default_factory=lambda: np.zeros(3))
    acceleration: FloatArray = field(default_factory=lambda: np.zeros(3))
    angular_acceleration: FloatArray = field(default_factory=lambda: np.zeros(3))
    force: FloatArray | None = None

    @classmethod
    def make(
        cls,
        position: ArrayLike,
        rotation: ArrayLike | None = None,
        velocity: ArrayLike | None = None,
        angular_velocity: ArrayLike | None = None,
        acceleration: ArrayLike | None = None,
        angular_acceleration: ArrayLike | None = None,
        force: ArrayLike | None = None,
    ) -> TaskTarget:
        return cls(
            position=_vec(position, 3),
            rotation=None if rotation is None else np.asarray(rotation, dtype=float).reshape(3, 3),
            velocity=_vec(velocity, 3),
            angular_velocity=_vec(angular_velocity, 3),
            acceleration=_vec(acceleration, 3),
            angular_acceleration=_vec(angular_acceleration, 3),
            force=None if force is None else _vec(force, 6),
        )


@dataclass(frozen=True)
class Reference:
    """The reference at one tick: joint position, velocity, acceleration (+ task targets)."""

    t: float
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    tasks: Mapping[str, TaskTarget] = field(default_factory=lambda: MappingProxyType({}))
    """arm -> task target; controllers that need one and find none derive it by FK of ``q``."""

    @classmethod
    def hold(cls, q: ArrayLike, t: float = 0.0) -> Reference:
        """Stand still at ``q``."""
        qv = np.asarray(q, dtype=float)
        return cls(t=t, q=qv, dq=np.zeros_like(qv), ddq=np.zeros_like(qv))

    @classmethod
    def from_source(cls, source: ReferenceSource, t: float) -> Reference:
        q, dq, ddq = source.sample(t)
        return cls(
            t=t, q=np.asarray(q, float), dq=np.asarray(dq, float), ddq=np.asarray(ddq, float)
        )


class ReferenceSource(Protocol):
    """Anything with ``sample(t) -> (q, dq, ddq)`` and a ``duration``: a planned trajectory."""

    @property
    def duration(self) -> float: ...

    def sample(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]: ...


def full_sampler(
    source: ReferenceSource, joint_names: tuple[str, ...]
) -> Callable[[float], Reference]:
    """Sample ``source`` as full references over ``joint_names`` (times clamped to its span).

    A planned :class:`~yori.planning.trajectory.Trajectory` may cover a subset of the joints
    (``source.joint_names``); the others are held at ``source.held_q`` (default zero = home).
    """
    sub = tuple(getattr(source, "joint_names", joint_names))
    idx = [joint_names.index(j) for j in sub]
    held = getattr(source, "held_q", None)
    base = np.zeros(len(joint_names)) if held is None else np.asarray(held, dtype=float)
    end = float(source.duration)
    full = len(sub) == len(joint_names) and idx == list(range(len(joint_names)))

    def sample(t: float) -> Reference:
        q, dq, ddq = source.sample(min(max(t, 0.0), end))
        if full:
            return Reference(
                t=t, q=np.asarray(q, float), dq=np.asarray(dq, float), ddq=np.asarray(ddq, float)
            )
        fq, fdq, fddq = base.copy(), np.zeros(base.size), np.zeros(base.size)
        fq[idx], fdq[idx], fddq[idx] = q, dq, ddq
        return Reference(t=t, q=fq, dq=fdq, ddq=fddq)

    return sample
