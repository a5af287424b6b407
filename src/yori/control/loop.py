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

import numpy as np
from numpy.typing import NDArray

from yori.control.controller import Controller
from yori.control.events import EventSink, FaultEvent, LoopEvent, LoopEventKind
from yori.control.reference import Reference, ReferenceSource, full_sampler
from yori.control.safety import SafetyGuard
from yori.hardware.backend import Backend, JointCommand, JointState

__all__ = ["ControlLoop", "LoopResult", "LoopStatus", "Recording"]

FloatArray = NDArray[np.float64]
TickHook = Callable[[int, JointState], None]


class LoopStatus(StrEnum):
    COMPLETED = "completed"
    FAULTED = "faulted"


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
        """Run until ``duration`` (default: the reference's) or the first fault.

        Long because pacing, guard, logging and the fault path share the loop's per-tick state."""
        backend, dt = self.backend, self.backend.dt
        sample = _sampler(reference, backend.joint_names)
        if duration is None:
            duration = float(getattr(reference, "duration", 0.0))
        n_ticks = round(duration / dt)
        controller.reset()
        self.guard.reset()
        log: list[tuple[float, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]] = []
        misses, worst, fault = 0, 0.0, None
        self._emit(LoopEvent(0.0, LoopEventKind.STARTED, controller.name))
        start = self.clock()
        k = 0
        try:
            for k in range(n_ticks):
                tick_start = self.clock()
                state = backend.read_state()
                if on_tick is not None:
                    on_tick(k, state)
                ref = sample(k * dt)
                command = controller.compute(state, ref)
                fault = self.guard.check(state, command, ref, backend.faults())
                if fault is not None:
                    break
                backend.write_command(command)
                if self.record:
                    log.append(
                        (
                            k * dt,
                            state.q,
                            state.dq,
                            command.effort(state.q, state.dq),
                            ref.q,
                            ref.dq,
                        )
                    )
                now = self.clock()
                worst = max(worst, now - tick_start)
                if self.paced:
                    deadline = start + (k + 1) * dt
                    if now > deadline:
                        misses += 1
                    else:
                        self.sleep(deadline - now)
            else:
                k = n_ticks
        except BaseException:
            backend.safe_stop("control loop interrupted by an exception")
            raise
        recording = _stack(log) if self.record else None
        if fault is None:
            self._emit(LoopEvent(k * dt, LoopEventKind.COMPLETED, controller.name, k, misses))
            return LoopResult(LoopStatus.COMPLETED, k, None, misses, worst, recording)
        self._emit(fault)
        self._emit(
            LoopEvent(k * dt, LoopEventKind.FAULTED, controller.name, k, misses, fault.reason)
        )
        self._damping_stop(fault)
        self._emit(
            LoopEvent(
                (k + self.stop_ticks) * dt,
                LoopEventKind.STOPPED,
                controller.name,
                k,
                misses,
                fault.reason,
            )
        )
        return LoopResult(LoopStatus.FAULTED, k, fault, misses, worst, recording)

    def _damping_stop(self, fault: FaultEvent) -> None:
        """Damping command for ``stop_duration``, then the backend's own safe stop."""
        backend = self.backend
        command = JointCommand.damping(backend.n, self.guard.limits.damping_gain)
        try:
            for _ in range(self.stop_ticks):
                backend.read_state()
                backend.write_command(command)
                if self.paced:
                    self.sleep(backend.dt)
        finally:
            backend.safe_stop(f"{fault.code}: {fault.reason}")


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
