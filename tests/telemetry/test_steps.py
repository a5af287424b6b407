"""Per-step segmentation of events (yori.telemetry.steps)."""

from __future__ import annotations

from yori.telemetry import EventKind, EventRecord, StepOutcome
from yori.telemetry.steps import segment_steps, step_at


def _e(t: float, kind: str, step: str | None = None, **kw: object) -> EventRecord:
    return EventRecord(
        t=t,
        kind=EventKind(kind),
        step_id=step,
        step_name=kw.get("name"),  # type: ignore[arg-type]
        source=kw.get("source"),  # type: ignore[arg-type]
        arms=tuple(kw.get("arms", ())),  # type: ignore[arg-type]
        message=str(kw.get("message", "")),
        details={},
    )


def test_parallel_and_nested_steps() -> None:
    events = [
        _e(0.0, "run_started"),
        _e(0.0, "step_started", "par", name="parallel", arms=["left", "right"]),
        _e(0.0, "step_started", "a", name="fetch", arms=["left"]),
        _e(0.1, "step_started", "b", name="tool_change", arms=["right"]),
        _e(1.5, "step_succeeded", "b"),
        _e(2.0, "step_failed", "a", message="object slipped"),
        _e(2.0, "step_failed", "par"),
        _e(2.1, "run_finished"),
    ]
    par, a, b = segment_steps(events)
    assert [s.step_id for s in (par, a, b)] == ["par", "a", "b"]
    assert (a.outcome, a.duration, a.message) == (StepOutcome.FAILED, 2.0, "object slipped")
    assert (b.outcome, b.start, b.end) == (StepOutcome.SUCCEEDED, 0.1, 1.5)
    assert par.arms == ("left", "right")
    assert step_at((par, a, b), 1.0) is b  # the innermost (latest started) running step
    assert step_at((par, a, b), 1.8) is a
    assert step_at((par, a, b), 2.05) is None


def test_unfinished_and_retried_steps() -> None:
    events = [
        _e(0.0, "step_started", "1"),
        _e(1.0, "step_failed", "1"),
        _e(1.0, "retry", "1"),
        _e(1.2, "step_started", "1"),
        _e(3.0, "interrupted"),
    ]
    (s,) = segment_steps(events)
    # it failed once, but the retry never finished: the step is unfinished, not failed
    assert (s.outcome, s.attempts, s.retries, s.start, s.end) == (
        StepOutcome.UNFINISHED,
        2,
        1,
        0.0,
        3.0,
    )
    (only,) = segment_steps([_e(4.0, "step_started", "x")])
    assert only.end is None and only.duration is None
    assert segment_steps([]) == ()
