"""Mass properties of links built from simple parts (boxes, thin tubes, actuator housings)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.robot.description import ActuatorSpec, PartSpec

__all__ = ["MassProperties", "combine", "part_mass_properties"]

_AXIS = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class MassProperties:
    """Mass (kg), centre of mass (m) and inertia about the COM (kg m^2), in one frame."""

    mass: float
    com: NDArray[np.float64]
    inertia: NDArray[np.float64]

    def transformed(self, T: NDArray[np.float64]) -> MassProperties:
        """The same body expressed in the frame ``T`` maps into (``T`` = parent_T_this)."""
        R = T[:3, :3]
        return MassProperties(self.mass, T[:3, :3] @ self.com + T[:3, 3], R @ self.inertia @ R.T)

    def mirrored(self) -> MassProperties:
        """Mirror image in the xz-plane (y -> -y)."""
        S = np.diag([1.0, -1.0, 1.0])
        return MassProperties(self.mass, S @ self.com, S @ self.inertia @ S)


def _box(mass: float, size: NDArray[np.float64]) -> NDArray[np.float64]:
    a, b, c = size
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def part_mass_properties(part: PartSpec, actuators: Mapping[str, ActuatorSpec]) -> MassProperties:
    """Mass properties of one part in its link frame."""
    pos = np.asarray(part.pos, dtype=float)
    axis = _AXIS[part.axis]
    if part.shape == "actuator":
        if part.actuator is None:
            raise ValueError(f"part {part.name}: actuator parts need `actuator`")
        act = actuators[part.actuator]
        sx, sy, thin = act.size[0], act.size[1], act.size[2]
        size = np.array([sx, sy, sy])
        size[axis] = thin
        others = [i for i in range(3) if i != axis]
        size[others[0]], size[others[1]] = sx, sy
        return MassProperties(act.mass, pos, _box(act.mass, size))
    mass = float(part.mass or 0.0)
    if part.shape == "box":
        return MassProperties(mass, pos, _box(mass, np.asarray(part.size, dtype=float)))
    if part.shape == "tube":
        r, length = float(part.radius or 0.0), float(part.length or 0.0)
        perp = mass * (r * r / 2.0 + length * length / 12.0)
        diag = np.full(3, perp)
        diag[axis] = mass * r * r
        return MassProperties(mass, pos, np.diag(diag))
    return MassProperties(mass, pos, np.zeros((3, 3)))


def combine(parts: Iterable[MassProperties]) -> MassProperties:
    """Total mass, COM and inertia about the COM (parallel-axis theorem)."""
    items = list(parts)
    mass = sum(p.mass for p in items)
    com = sum((p.mass * p.com for p in items), np.zeros(3)) / mass
    inertia = np.zeros((3, 3))
    for p in items:
        d = p.com - com
        inertia += p.inertia + p.mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return MassProperties(mass, com, inertia)
