"""The belief about the cell: :class:`WorldState` (joints, where every tool and object is, what
each arm holds, what rests in which container) and :class:`Held`.

The kinematic/dynamic checks advance a predicted ``WorldState`` skill by skill; the executor
re-synchronises it from the simulation (or the hardware) before each skill plans. Poses are
world 4x4 matrices.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["Held", "WorldState"]

FloatArray = NDArray[np.float64]


@dataclass
class Held:
    """An object held by an arm: its name and its pose in the arm's tool-point frame."""

    name: str
    tcp_T_object: FloatArray
    mass: float


@dataclass
class WorldState:
    """Belief about the cell (see module docstring). Poses are world 4x4 matrices."""

    q: FloatArray
    poses: dict[str, FloatArray]
    held: dict[str, Held] = field(default_factory=dict)
    tool: dict[str, str] = field(default_factory=dict)
    """Tool mounted on each arm's tool changer (absent = bare flange)."""
    inside: dict[str, tuple[str, FloatArray]] = field(default_factory=dict)
    """Food resting in (or on) a container: object -> (container, container_T_object). It
    moves with the container, and its mass counts in the load of the arm that holds it."""

    def copy(self) -> WorldState:
        return copy.deepcopy(self)

    def holder_of(self, name: str) -> str | None:
        for arm, held in self.held.items():
            if held.name == name:
                return arm
        return None

    def contents(self, container: str) -> list[str]:
        """What rests in ``container`` (directly)."""
        return [name for name, (c, _) in self.inside.items() if c == container]
