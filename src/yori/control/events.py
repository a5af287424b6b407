"""Typed events of the control loop (what the executor writes to the MCAP log)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

__all__ = ["ControlEvent", "EventSink", "FaultCode", "FaultEvent", "LoopEvent", "LoopEventKind"]


class FaultCode(StrEnum):
    """Why the safety guard stopped the robot."""

    POSITION_LIMIT = "position_limit"
    VELOCITY_LIMIT = "velocity_limit"
    TORQUE_LIMIT = "torque_limit"
    TRACKING_ERROR = "tracking_error"
    STALE_STATE = "stale_state"
    INVALID_STATE = "invalid_state"
    ESTOP = "estop"
    BACKEND_FAULT = "backend_fault"


@dataclass(frozen=True)
class FaultEvent:
    """A safety violation at time ``t``: what, which joint, the value and the limit."""

    t: float
    code: FaultCode
    reason: str
    joint: str | None = None
    value: float | None = None
    limit: float | None = None


class LoopEventKind(StrEnum):
    STARTED = "started"
    COMPLETED = "completed"
    FAULTED = "faulted"
    STOPPED = "stopped"
    """Damping stop finished after a fault; the loop has ended."""


@dataclass(frozen=True)
class LoopEvent:
    """Lifecycle of one control-loop run."""

    t: float
    kind: LoopEventKind
    controller: str
    ticks: int = 0
    deadline_misses: int = 0
    detail: str = ""


ControlEvent = FaultEvent | LoopEvent
#: Receives every event as it happens (the executor's MCAP writer, a list's ``append``, ...).
EventSink = Callable[[ControlEvent], None]
