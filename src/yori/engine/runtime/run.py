"""What a run is asked to do and how it ended: :class:`ExecutionOptions`, :class:`RunStatus`,
:class:`ExecutionResult`."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from yori.skills.base import Outcome
    from yori.skills.context import Runtime

__all__ = ["ExecutionOptions", "ExecutionResult", "RunStatus"]


class RunStatus(enum.StrEnum):
    """How a run ended."""

    COMPLETED = "completed"
    FAILED = "failed"
    """A step failed (or the run exceeded its time limit)."""
    FAULTED = "faulted"
    """The safety guard, the backend or an appliance stopped the run."""
    INTERRUPTED = "interrupted"
    """Stopped by SIGINT (Ctrl-C)."""
    TERMINATED = "terminated"
    """Stopped by SIGTERM or SIGHUP (``docker stop``, systemd, a closed terminal)."""


@dataclass
class ExecutionResult:
    """How a run ended."""

    status: RunStatus
    duration: float
    outcomes: list[tuple[str, Any, Outcome]] = field(default_factory=list)
    reason: str = ""
    fault: Any = None
    max_tracking_error: float = 0.0
    """Largest joint tracking error (rad) under stiff control (compliant arms excluded)."""
    wall_time: float = 0.0
    fast_forwarded: float = 0.0
    """Simulated seconds of idle waits skipped without stepping the physics."""


@dataclass(frozen=True)
class ExecutionOptions:
    """How a run is paced and watched."""

    realtime: bool = False
    """Pace the loop to the wall clock (always on real hardware)."""
    fast_forward: bool = True
    """In simulation, skip idle waits while nothing can move (see ``Executor._fast_forward``)."""
    max_duration: float = 3600.0
    """Simulated seconds after which the run fails."""
    estimate: float | None = None
    """Planned duration of the whole run (s), for the progress display."""
    progress: Callable[[str], None] | None = None
    """Called with one line per step event (``yori-cli execute`` prints them)."""
    observers: tuple[Callable[[Runtime], None], ...] = ()
    """Called with the runtime after every simulated tick (video, probes)."""
