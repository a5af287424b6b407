"""Per-joint gain vectors: defaults sized to the actuators, and broadcasting helpers."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.robot.description import RobotDescription

__all__ = ["joint_gains", "per_joint"]

FloatArray = NDArray[np.float64]


def per_joint(value: ArrayLike, n: int, what: str) -> FloatArray:
    """Broadcast a scalar or an ``n``-vector to an ``n``-vector (a copy)."""
    arr = np.asarray(value, dtype=float)
    try:
        return np.broadcast_to(arr, (n,)).copy()
    except ValueError as exc:
        raise InvalidInputError(f"{what} must be a scalar or have {n} entries") from exc


def joint_gains(description: RobotDescription, big: float, small: float) -> FloatArray:
    """``big`` for joints with a peak torque over 20 N m (Panda class), ``small`` otherwise."""
    return np.where(description.effort_limit > 20.0, big, small).astype(float)
