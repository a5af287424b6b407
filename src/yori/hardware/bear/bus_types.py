"""Values of a BEAR bus: the actuators on it (:class:`NodeSpec`), where it is in its life
(:class:`BusStatus`) and what one tick read back (:class:`BusReadout`)."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from yori.hardware.backend import FloatArray
from yori.hardware.bear.faults import NodeLimits

__all__ = ["BusReadout", "BusStatus", "NodeSpec"]


@dataclass(frozen=True)
class NodeSpec:
    """One actuator on a bus: its joint, K_T and limits, and config register overrides."""

    bear_id: int
    joint: str
    torque_constant: float
    """N m per A of q-axis current."""
    lower: float
    upper: float
    velocity_limit: float
    current_limit: float
    """A: written to limit_i_max and clamped by the host."""
    config: Mapping[str, float] = field(default_factory=dict)

    @property
    def limits(self) -> NodeLimits:
        return NodeLimits(self.lower, self.upper, self.velocity_limit, self.current_limit)


class BusStatus(enum.Enum):
    """Where a bus is in its life."""

    IDLE = "idle"
    RUNNING = "running"
    DAMPING = "damping"
    DISABLED = "disabled"


@dataclass(frozen=True)
class BusReadout:
    """Joint-unit state of the bus's nodes after one tick (node order)."""

    q: FloatArray
    dq: FloatArray
    tau: FloatArray
    temperature: FloatArray
    voltage: FloatArray
    fresh: np.ndarray
