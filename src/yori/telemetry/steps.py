"""Per-step segmentation of a run from its ``/events``.

A step is identified by ``step_id``. Its record spans from the first ``step_started`` to the
last terminal event (``step_succeeded`` / ``step_failed`` / ``step_cancelled``) with that id;
``attempts`` counts ``step_started`` events and ``retries`` the ``retry`` events, so a step
that failed, was retried and then succeeded is one record with outcome ``succeeded``. A step
with no terminal event is ``unfinished`` and ends at the run's last event if the run was
aborted (``end`` None when nothing came after it). Steps are ordered by start time.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from yori.telemetry.records import EventRecord, StepOutcome, StepRecord
from yori.telemetry.schemas import EventKind

__all__ = ["segment_steps", "step_at"]

_TERMINAL = {
    EventKind.STEP_SUCCEEDED: StepOutcome.SUCCEEDED,
    EventKind.STEP_FAILED: StepOutcome.FAILED,
    EventKind.STEP_CANCELLED: StepOutcome.CANCELLED,
}


@dataclass
class _Open:
    step_id: str
    name: str | None
    source: str | None
    arms: tuple[str, ...]
    start: float
    end: float | None = None
    outcome: StepOutcome = StepOutcome.UNFINISHED
    attempts: int = 0
    retries: int = 0
    message: str = ""
    order: int = 0
    running: bool = field(default=False)


def segment_steps(events: Sequence[EventRecord]) -> tuple[StepRecord, ...]:
    steps: dict[str, _Open] = {}
    for e in events:
        if e.step_id is None:
            continue
        s = steps.get(e.step_id)
        if s is None:
            s = _Open(e.step_id, e.step_name, e.source, e.arms, e.t, order=len(steps))
            steps[e.step_id] = s
        s.name = s.name or e.step_name
        s.source = s.source or e.source
        s.arms = s.arms or e.arms
        if e.kind is EventKind.STEP_STARTED:
            s.attempts += 1
            s.running = True
            s.start = min(s.start, e.t)
        elif e.kind is EventKind.RETRY:
            s.retries += 1
        elif e.kind in _TERMINAL:
            s.outcome = _TERMINAL[e.kind]
            s.end = e.t
            s.message = e.message
            s.running = False
    last_t = events[-1].t if events else None
    out = []
    for s in sorted(steps.values(), key=lambda s: (s.start, s.order)):
        if s.running:  # started again (or never ended): the last attempt did not finish
            s.outcome = StepOutcome.UNFINISHED
            s.end = last_t if last_t is not None and last_t > s.start else None
        out.append(
            StepRecord(
                step_id=s.step_id,
                name=s.name,
                source=s.source,
                arms=s.arms,
                start=s.start,
                end=s.end,
                outcome=s.outcome,
                attempts=s.attempts,
                retries=s.retries,
                message=s.message,
            )
        )
    return tuple(out)


def step_at(steps: Sequence[StepRecord], t: float) -> StepRecord | None:
    """The innermost step running at ``t`` (the latest-started one whose span contains ``t``)."""
    best: StepRecord | None = None
    for s in steps:
        end = s.end if s.end is not None else float("inf")
        if s.start <= t <= end and (best is None or s.start >= best.start):
            best = s
    return best
