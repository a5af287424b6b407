"""The 1 kHz control loop: read, compute, guard, write; damping stop on any fault.

Example::

    loop = ControlLoop(backend, SafetyGuard.for_robot(), events=log.append)
    result = loop.run(InverseDynamicsController(model), trajectory)
    if result.status is LoopStatus.FAULTED:
        print(result.fault.reason)

A simulated backend (``backend.simulated``) steps as fast as the CPU allows unless
``realtime=True``; any other backend is paced by the clock, and a tick that ends after its
deadline counts as a deadline miss. Reference time is loop time: tick ``k`` samples ``k * dt``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from yori.control.controller import Controller
from yori.control.events import EventSink, FaultEvent, LoopEvent, LoopEventKind
from yori.control.reference import Reference, ReferenceSource, full_sampler
from yori.control.safety import SafetyGuard
from yori.hardware.backend import Backend, JointCommand, JointState

__all__ = ["ControlLoop", "LoopResult", "LoopStatus", "Recording", "TickStrategy"]

FloatArray = NDArray[np.float64]
TickHook = Callable[[int, JointState], None]


class LoopStatus(StrEnum):
    COMPLETED = "completed"
    FAULTED = "faulted"
    STOPPED = "stopped"
    """The run's strategy stopped it before a write, with no guard finding (it winds down)."""


@dataclass(frozen=True)
class Recording:
    """Per-tick log of a run (``record=True``): loop time, state, commanded torque, reference."""

    t: FloatArray
    q: FloatArray
    dq: FloatArray
    tau: FloatArray
    q_ref: FloatArray
    dq_ref: FloatArray


@dataclass(frozen=True)
class LoopResult:
    status: LoopStatus
    ticks: int
    fault: FaultEvent | None
    deadline_misses: int
    max_tick_s: float
    """Longest compute time of one tick (read + compute + guard + write), seconds."""
    recording: Recording | None = None


class TickStrategy(Protocol):
    """What a run does around the loop's read -> compute -> guard -> write (one per run).

    :meth:`ControlLoop.run` drives a controller along a reference with one; the engine's
    executor drives its runner tree (step events, segment actions, appliances, fast-forward)
    with another, so both share one loop, one guard and one damping stop.
    """

    name: str
    """The controller (or law) that computes the commands, for the loop's events."""

    def reference(self, k: int, t: float, state: JointState) -> Reference:
        """This tick's reference, after the state was read (the run's own per-tick work)."""
        ...

    def command(self, state: JointState, reference: Reference) -> JointCommand:
        """The command the guard checks and the backend receives."""
        ...

    def vet(self, t: float, fault: FaultEvent | None, backend_faults: list[Any]) -> bool:
        """Told the guard's finding and the backend's faults; True stops the run before the
        write (with no finding: a stop the run itself asks for)."""
        ...

    def written(self, k: int, t: float, state: JointState, command: JointCommand) -> bool:
        """After the write; True when the run is over."""
        ...

    def next_tick(self, k: int) -> int:
        """The tick index to continue from (``k``; later where a run skips idle time)."""
        ...


class ControlLoop:
    """Runs a controller against a reference on a backend, one command per period."""

    def __init__(
        self,
        backend: Backend,
        guard: SafetyGuard | None = None,
        events: EventSink | None = None,
        *,
        realtime: bool | None = None,
        stop_duration: float = 0.2,
        record: bool = False,
        clock: Callable[[], float] = time.perf_counter,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.backend = backend
        self.guard = guard or SafetyGuard.for_robot()
        self.events = events
        simulated = bool(getattr(backend, "simulated", False))
        self.paced = (not simulated) if realtime is None else realtime
        self.stop_ticks = max(0, round(stop_duration / backend.dt))
        self.record = record
        self.clock = clock
        self.sleep = sleep

    def _emit(self, event: FaultEvent | LoopEvent) -> None:
        if self.events is not None:
            self.events(event)

    def run(
        self,
        controller: Controller,
        reference: ReferenceSource | Callable[[float], Reference],
        duration: float | None = None,
        on_tick: TickHook | None = None,
    ) -> LoopResult:
        """Run until ``duration`` (default: the reference's) or the first fault."""
        sample = _sampler(reference, self.backend.joint_names)
        if duration is None:
            duration = float(getattr(reference, "duration", 0.0))
        controller.reset()
        return self.drive(
            _Follow(controller, sample, round(duration / self.backend.dt), on_tick),
            ticks=round(duration / self.backend.dt),
        )

    def drive(
        self,
        strategy: TickStrategy,
        *,
        ticks: int | None = None,
        stop_on_fault: bool = True,
        stop_on_exception: bool = True,
    ) -> LoopResult:
        """Tick ``strategy`` until it is over, ``ticks`` ticks ran, or the first fault.

        On a fault the loop emits it and, with ``stop_on_fault``, runs :meth:`damping_stop`;
        a run that first winds down on its own (the executor cancels its steps) passes False
        and calls :meth:`damping_stop` itself. An exception safe-stops the backend (unless the
        run stops it itself: ``stop_on_exception=False``) and propagates. Long because pacing, guard, recording and the fault path share the loop's
        per-tick state."""
        backend, dt = self.backend, self.backend.dt
        self.guard.reset()
        log: list[tuple[float, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]] = []
        misses, worst, fault, k, stopped = 0, 0.0, None, 0, False
        self._emit(LoopEvent(0.0, LoopEventKind.STARTED, strategy.name))
        start = self.clock()
        try:
            while ticks is None or k < ticks:
                tick_start = self.clock()
                state = backend.read_state()
                ref = strategy.reference(k, k * dt, state)
                command = strategy.command(state, ref)
                backend_faults = backend.faults()
                fault = self.guard.check(state, command, ref, backend_faults)
                if strategy.vet(k * dt, fault, backend_faults) or fault is not None:
                    stopped = True
                    break
                backend.write_command(command)
                if self.record:
                    applied = command.effort(state.q, state.dq)
                    log.append((k * dt, state.q, state.dq, applied, ref.q, ref.dq))
                now = self.clock()
                worst = max(worst, now - tick_start)
                if strategy.written(k, k * dt, state, command):
                    break
                if self.paced:
                    deadline = start + (k + 1) * dt
                    if now > deadline:
                        misses += 1
                    else:
                        self.sleep(deadline - now)
                k = strategy.next_tick(k) + 1
        except BaseException:
            if stop_on_exception:
                backend.safe_stop("control loop interrupted by an exception")
            raise
        recording = _stack(log) if self.record else None
        if fault is None and stopped:
            return LoopResult(LoopStatus.STOPPED, k, None, misses, worst, recording)
        if fault is None:
            ends = k if ticks is not None and k >= ticks else k + 1
            self._emit(LoopEvent(ends * dt, LoopEventKind.COMPLETED, strategy.name, ends, misses))
            return LoopResult(LoopStatus.COMPLETED, ends, None, misses, worst, recording)
        self._emit(fault)
        name = strategy.name
        self._emit(LoopEvent(k * dt, LoopEventKind.FAULTED, name, k, misses, fault.reason))
        if stop_on_fault:
            self.damping_stop(f"{fault.code}: {fault.reason}")
            stop_t = (k + self.stop_ticks) * dt
            self._emit(LoopEvent(stop_t, LoopEventKind.STOPPED, name, k, misses, fault.reason))
        return LoopResult(LoopStatus.FAULTED, k, fault, misses, worst, recording)

    def damping_stop(self, reason: str, ticks: int | None = None) -> None:
        """The damping command for ``ticks`` (default ``stop_duration``), then the backend's
        own safe stop with ``reason``."""
        backend = self.backend
        command = JointCommand.damping(backend.n, self.guard.limits.damping_gain)
        try:
            for _ in range(self.stop_ticks if ticks is None else ticks):
                backend.read_state()
                backend.write_command(command)
                if self.paced:
                    self.sleep(backend.dt)
        finally:
            backend.safe_stop(reason)


class _Follow:
    """:meth:`ControlLoop.run`'s strategy: a controller along a sampled reference."""

    def __init__(
        self,
        controller: Controller,
        sample: Callable[[float], Reference],
        ticks: int,
        on_tick: TickHook | None,
    ) -> None:
        self.controller, self.sample, self.ticks, self.on_tick = controller, sample, ticks, on_tick
        self.name = controller.name

    def reference(self, k: int, t: float, state: JointState) -> Reference:
        if self.on_tick is not None:
            self.on_tick(k, state)
        return self.sample(t)

    def command(self, state: JointState, reference: Reference) -> JointCommand:
        return self.controller.compute(state, reference)

    def vet(self, t: float, fault: FaultEvent | None, backend_faults: list[Any]) -> bool:
        return False

    def written(self, k: int, t: float, state: JointState, command: JointCommand) -> bool:
        return False

    def next_tick(self, k: int) -> int:
        return k


def _sampler(
    reference: ReferenceSource | Callable[[float], Reference], joint_names: tuple[str, ...]
) -> Callable[[float], Reference]:
    if hasattr(reference, "sample"):
        return full_sampler(reference, joint_names)  # type: ignore[arg-type]
    return reference  # type: ignore[return-value]


def _stack(
    log: list[tuple[float, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]],
) -> Recording:
    if not log:
        empty = np.zeros((0, 0))
        return Recording(np.zeros(0), empty, empty, empty, empty, empty)
    cols = list(zip(*log, strict=True))
    return Recording(
        t=np.array(cols[0]),
        q=np.array(cols[1]),
        dq=np.array(cols[2]),
        tau=np.array(cols[3]),
        q_ref=np.array(cols[4]),
        dq_ref=np.array(cols[5]),
    )
