"""Typed values read back from a run log (what :func:`yori.telemetry.reader.read_log` returns)."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import UnknownNameError
from yori.telemetry.schemas import EventKind

__all__ = [
    "ApplianceRecord",
    "EventRecord",
    "FaultRecord",
    "JointSeries",
    "LogData",
    "LogMessage",
    "PoseSeries",
    "StepOutcome",
    "StepRecord",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LogMessage:
    """One decoded message: topic, MCAP log time (ns) and the JSON object (``raw``: the bytes
    of a non-JSON message the scanner passes on, a joint block)."""

    topic: str
    log_time: int
    data: dict[str, Any]
    raw: bytes | None = None


@dataclass(frozen=True)
class EventRecord:
    t: float
    kind: EventKind
    step_id: str | None
    step_name: str | None
    source: str | None
    arms: tuple[str, ...]
    message: str
    details: Mapping[str, Any]


@dataclass(frozen=True)
class FaultRecord:
    t: float
    joint: str | None
    code: str
    reason: str
    details: Mapping[str, Any]


@dataclass(frozen=True)
class ApplianceRecord:
    t: float
    appliance: str
    type: str
    status: Mapping[str, Any]


@dataclass(frozen=True)
class JointSeries:
    """Time series of every joint: ``t`` (N,), the others (N, n_joints); NaN where null."""

    names: tuple[str, ...]
    t: FloatArray
    q: FloatArray
    dq: FloatArray
    tau: FloatArray

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def window(self, start: float, end: float) -> JointSeries:
        """The samples with start <= t <= end."""
        keep = (self.t >= start) & (self.t <= end)
        return JointSeries(self.names, self.t[keep], self.q[keep], self.dq[keep], self.tau[keep])

    @classmethod
    def empty(cls, names: tuple[str, ...]) -> JointSeries:
        z = np.zeros((0, len(names)))
        return cls(names, np.zeros(0), z, z.copy(), z.copy())


@dataclass(frozen=True)
class PoseSeries:
    """Poses of one topic: ``t`` (N,), ``position`` (N, 3), ``orientation`` (N, 4) as x, y, z, w."""

    frame_id: str
    t: FloatArray
    position: FloatArray
    orientation: FloatArray


class StepOutcome(enum.StrEnum):
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"
    UNFINISHED = "unfinished"
    """Started but no terminal event in the log (killed, interrupted before the step ended)."""


@dataclass(frozen=True)
class StepRecord:
    """One step from its first ``step_started`` to its last terminal event."""

    step_id: str
    name: str | None
    source: str | None
    arms: tuple[str, ...]
    start: float
    end: float | None
    outcome: StepOutcome
    attempts: int
    retries: int
    message: str

    @property
    def duration(self) -> float | None:
        return None if self.end is None else self.end - self.start


@dataclass(frozen=True)
class LogData:
    """A run log, read back. ``complete`` is False for a file whose writer never finished."""

    path: Path
    complete: bool
    error: str | None
    """Why reading stopped early (truncated file), else None."""
    run: Mapping[str, Any] | None
    plan: Any
    report: Any
    joints: JointSeries
    commands: Mapping[str, FloatArray]
    """``t``, ``tau_ff`` and ``tau_applied`` arrays of ``/joint_commands`` (NaN where null)."""
    poses: Mapping[str, PoseSeries]
    events: tuple[EventRecord, ...]
    faults: tuple[FaultRecord, ...]
    appliances: tuple[ApplianceRecord, ...]
    steps: tuple[StepRecord, ...]
    counts: Mapping[str, int]
    """Messages per topic."""
    spans: Mapping[str, tuple[float, float]]
    """First and last ``t`` per topic."""
    start_ns: int | None
    """Wall-clock start of the run (``/run`` timestamp), ns since the epoch."""
    t_range: tuple[float, float] | None = field(default=None)
    """Smallest and largest ``t`` of any message."""

    @property
    def duration(self) -> float:
        return 0.0 if self.t_range is None else self.t_range[1] - self.t_range[0]

    def step(self, step_id: str) -> StepRecord:
        """The step with this id (raises UnknownNameError listing the logged ids)."""
        for s in self.steps:
            if s.step_id == step_id:
                return s
        raise UnknownNameError("step", step_id, [s.step_id for s in self.steps])

    def events_of(self, kind: str | EventKind) -> tuple[EventRecord, ...]:
        """The events of one kind, in order."""
        k = EventKind.parse(kind)
        return tuple(e for e in self.events if e.kind is k)

    @property
    def status(self) -> str:
        """How the run ended: ``details.status`` of ``run_finished``, else the report's
        ``status``, else the status word a ``run_finished`` message starts with
        (``faulted: ...``), else ``interrupted`` (an interrupt event) or ``incomplete``."""
        finished = [e for e in self.events if e.kind is EventKind.RUN_FINISHED]
        if finished and "status" in finished[-1].details:
            return str(finished[-1].details["status"])
        if isinstance(self.report, Mapping) and "status" in self.report:
            return str(self.report["status"])
        if finished:
            word = finished[-1].message.partition(":")[0].strip()
            return word if word in RUN_STATUSES else "finished"
        if any(e.kind is EventKind.INTERRUPTED for e in self.events):
            return "interrupted"
        return "incomplete"

    @property
    def reason(self) -> str:
        """Why the run ended as it did ("" for a completed run, or when nothing says)."""
        finished = [e for e in self.events if e.kind is EventKind.RUN_FINISHED]
        if finished and "reason" in finished[-1].details:
            return str(finished[-1].details["reason"] or "")
        if isinstance(self.report, Mapping) and self.report.get("reason"):
            return str(self.report["reason"])
        if finished:
            word, _, rest = finished[-1].message.partition(":")
            return rest.strip() if word.strip() in RUN_STATUSES else finished[-1].message
        return ""


RUN_STATUSES = frozenset({"completed", "failed", "faulted", "interrupted", "terminated", "error"})
"""How a run ends (``run_finished`` ``details.status``)."""
