"""What a collision check reports: :class:`Contact`, the depths that count, and the helpers the
segment and whole-state checks share."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["ARM_PENETRATION", "PENETRATION", "Contact", "geom_name", "pose_from"]

FloatArray = NDArray[np.float64]

PENETRATION = 0.003
ARM_PENETRATION = 0.010
"""Deeper than this (m) a carried load touching the other arm counts: a graze of a few mm (a
basket's wall brushing the idle arm's wrist) shows in the physics as a small tracking error,
a real crossing (a pan swept through the other arm) blocks the motion."""
"""Contacts shallower than this (m) do not count: resting contact and numerical slack."""


@dataclass(frozen=True)
class Contact:
    """A robot (or carried) geom touching something in the cell."""

    robot_geom: str
    other_geom: str
    depth: float


def pose_from(p: FloatArray, xmat: FloatArray) -> FloatArray:
    T = np.eye(4)
    T[:3, :3] = np.asarray(xmat).reshape(3, 3)
    T[:3, 3] = p
    return T


def geom_name(model: Any, geom: int) -> str:
    name = model.geom(geom).name
    return name or f"{model.body(int(model.geom_bodyid[geom])).name}/geom{geom}"
