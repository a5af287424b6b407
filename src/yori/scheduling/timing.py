"""How long each appliance wait of a recipe takes: the predicted plans replayed on the models.

A ``wait: {until: deep_fryer.at_temperature}`` plans as its timeout (900 s), which is a bound,
not a duration. :func:`replay` walks the predicted steps in file order on the simulated
appliances of the kitchen (the thermal, lift and timer models the executor runs against),
advances the appliance clock by each plan's duration, sends each appliance command when its
segment starts, and measures every wait until its condition holds. For each wait it reports the
command that started the process it waits for (the last command to that appliance before it)
and the process time from that command's end: the scheduler anchors the wait there.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from yori.exceptions import InfeasibleError

__all__ = ["StepTiming", "replay"]

_DT = 0.5  # s: clock step while a wait polls its condition


@dataclass(frozen=True)
class StepTiming:
    start: float
    end: float
    trigger: int | None = None
    """For a wait: index (in the predicted steps) of the command it waits on."""
    process: float | None = None
    """For a wait: time from the end of ``trigger`` until the condition held (s)."""


class _Direct:
    """Conditions read from the modules' own state: the executor polls the bus every control
    tick, so it sees a change within milliseconds; polling the bus once per clock step here
    would see it up to a round robin later."""

    def __init__(self, appliances: Any) -> None:
        self.appliances = appliances

    def condition(self, device: str, name: str) -> bool:
        value = self.appliances.kitchen.module(device).values().get(name)
        if isinstance(value, bool):
            return value
        return bool(self.appliances.condition(device, name))


class _Runtime:
    """The little of a runtime a wait's condition reads (the appliances)."""

    def __init__(self, appliances: Any) -> None:
        self.appliances = _Direct(appliances)


def replay(layout: Any, predicted: Sequence[Any]) -> list[StepTiming]:
    """Timing of each predicted step (a :class:`~yori.engine.cell.PredictedStep`) on the
    simulated appliances of ``layout``, one after the other as the file orders them."""
    from yori.world.appliances import CellAppliances

    clock = _Clock(CellAppliances(layout), _watched(predicted))
    last_cmd: dict[str, tuple[int, float]] = {}  # device -> (step index, end of that step)
    out: list[StepTiming] = []
    for k, step in enumerate(predicted):
        if step.plan is None:
            raise InfeasibleError(f"{step.call.pos}: {step.call.label}: {step.error}")
        start = clock.t
        sent: set[str] = set()
        for seg in step.plan.segments:
            sent |= clock.send(seg.start)
            _run_segment(clock, seg, step)
            sent |= clock.send(seg.end)
        for device in sent:
            last_cmd[device] = (k, clock.t)
        cond = getattr(step.call.params, "condition", None)
        if step.call.skill == "wait" and cond is not None and cond[0] in last_cmd:
            idx, end = last_cmd[cond[0]]
            met = clock.first_true.get(cond, clock.t)
            out.append(StepTiming(start, clock.t, idx, max(0.0, min(met, clock.t) - end)))
        else:
            out.append(StepTiming(start, clock.t))
    return out


def _watched(predicted: Sequence[Any]) -> set[tuple[str, str]]:
    """The (appliance, condition) pairs the recipe waits on."""
    out = set()
    for step in predicted:
        cond = getattr(step.call.params, "condition", None) if step.call.skill == "wait" else None
        if cond is not None:
            out.add(cond)
    return out


class _Clock:
    """The appliance clock; notes when each watched condition first holds after a command."""

    def __init__(self, appliances: Any, watched: set[tuple[str, str]]) -> None:
        self.appliances = appliances
        self.rt = _Runtime(appliances)
        self.t = 0.0
        self.watched = watched
        self.pending: set[tuple[str, str]] = set()
        self.first_true: dict[tuple[str, str], float] = {}

    def send(self, actions: Sequence[Any]) -> set[str]:
        devices = set()
        for action in actions:
            if action.kind == "appliance":
                self.appliances.command(action.target, action.command, dict(action.args))
                devices.add(action.target)
        for cond in self.watched:
            if cond[0] in devices:
                self.pending.add(cond)
                self.first_true.pop(cond, None)
        return devices

    def advance(self, t: float) -> None:
        while self.t < t - 1e-12:
            self.t = min(t, self.t + _DT) if self.pending else t
            self.appliances.advance_to(self.t)
            for cond in list(self.pending):
                if self.rt.appliances.condition(*cond):
                    self.first_true[cond] = self.t
                    self.pending.discard(cond)


def _run_segment(clock: _Clock, seg: Any, step: Any) -> None:
    if seg.until is None:
        clock.advance(clock.t + float(seg.duration))
        return
    deadline = clock.t + float(seg.duration)
    while True:
        try:
            done = bool(seg.until(clock.rt))
        except AttributeError:  # a condition on more than the appliances: its planned time
            clock.advance(deadline)
            return
        if done:
            return
        if clock.t >= deadline - 1e-9:  # the segment ends at its timeout; its check decides
            why = seg.check(clock.rt) if seg.check is not None else None
            if why:
                raise InfeasibleError(
                    f"{step.call.pos}: {step.call.label}: on the appliance models: {why}"
                )
            return
        clock.advance(min(deadline, clock.t + _DT))
