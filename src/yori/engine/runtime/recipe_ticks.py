"""What a recipe does on each tick of the :class:`~yori.control.loop.ControlLoop`.

:class:`RecipeTicks` is the executor's :class:`~yori.control.loop.TickStrategy`: the loop reads
the state, asks for the reference (the appliances advance at 50 Hz and the runner tree ticks:
step events, segment actions at boundaries), the command (:class:`CommandLaw`: each arm's
controller from its segment's ``ControlMode``), runs the guard, lets the strategy vet the
finding (faults recorded; an appliance fault or a throw without a simulation stops the run),
writes, and then the strategy records the tick and says whether the run is over. Between
ticks it fast-forwards over waits in which nothing can move (simulation only).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from yori.control.events import FaultEvent
from yori.control.reference import Reference
from yori.engine.runtime.run import RunStatus
from yori.engine.runtime.runners import Runner
from yori.hardware.backend import BackendFault, JointCommand, JointState
from yori.skills.base import Status
from yori.skills.context import Runtime

if TYPE_CHECKING:
    from yori.engine.runtime.executor import Executor

__all__ = ["APPLIANCE_PERIOD", "End", "RecipeTicks"]

APPLIANCE_PERIOD = 0.02
FAST_FORWARD_MIN = 0.5
"""Shortest idle hold (s) worth fast-forwarding."""
STEADY_STRIDES = 50
"""Fast-forward strides (1 s) with every appliance status unchanged after which a wait jumps
to its end: no heater, timer or dose is running, so no condition can come true meanwhile
(O(1) wall time for a wait that only runs into its timeout)."""


@dataclass
class End:
    """How the run is ending, filled in by the tick that ends it."""

    status: RunStatus = RunStatus.COMPLETED
    reason: str = ""
    fault: Any = None
    done: bool = False
    max_err: float = 0.0
    next_appliance: float = 0.0

    def finish(self, status: RunStatus, reason: str, fault: Any = None) -> None:
        self.status, self.reason, self.fault, self.done = status, reason, fault, True


class RecipeTicks:
    """The executor's per-tick work around the loop (module docstring)."""

    name = "command law"

    def __init__(self, executor: Executor, rt: Runtime, tree: Runner, end: End) -> None:
        self.ex, self.rt, self.tree, self.end = executor, rt, tree, end
        self.status = Status.RUNNING

    def reference(self, k: int, t: float, state: JointState) -> Reference:
        rt, end, ex = self.rt, self.end, self.ex
        rt.t, rt.state = t, state
        if ex.appliances is not None and rt.t >= end.next_appliance:
            ex._poll_appliances(rt)
            end.next_appliance = rt.t + APPLIANCE_PERIOD
        self.status = self.tree.tick(rt)
        return Reference(rt.t, rt.q_ref, rt.dq_ref, rt.ddq_ref)

    def command(self, state: JointState, reference: Reference) -> JointCommand:
        return self.ex._law.command(self.rt)

    def vet(self, t: float, fault: FaultEvent | None, backend_faults: list[Any]) -> bool:
        rt, end, ex = self.rt, self.end, self.ex
        for bf in backend_faults:
            ex._fault(t, bf)
        if fault is None and rt.stop is not None:
            end.finish(RunStatus.FAULTED, rt.stop)
            rt.stop = None
            ex._fault(t, BackendFault(None, end.reason, "appliance"))
            return True
        if fault is not None:
            end.finish(RunStatus.FAULTED, fault.reason, fault)
            if not backend_faults:  # the guard's own finding (limits, tracking, stale)
                ex._fault(t, BackendFault(fault.joint, fault.reason, str(fault.code)))
            return True
        return False

    def written(self, k: int, t: float, state: JointState, command: JointCommand) -> bool:
        rt, end, ex = self.rt, self.end, self.ex
        end.max_err = max(end.max_err, ex._law.stiff_error(rt))
        ex._record(rt, command, k)
        for observe in ex.options.observers:
            observe(rt)
        if self.status is not Status.RUNNING:
            if self.status is Status.FAILURE:
                outcome = self.tree.outcome
                end.finish(RunStatus.FAILED, outcome.reason if outcome else "failed")
            else:
                end.done = True
        elif rt.t > ex.options.max_duration:
            end.finish(RunStatus.FAILED, f"run exceeded {ex.options.max_duration:g} s")
        return end.done

    def next_tick(self, k: int) -> int:
        if self.ex.options.fast_forward and not self.ex.options.realtime:
            return self._fast_forward(k)
        return k

    def _fast_forward(self, k: int) -> int:
        """Skip ahead through a wait in simulation while nothing can move.

        When every running step is an idle hold (a ``wait``, a dispense) for more than
        :data:`FAST_FORWARD_MIN` seconds and every body of the simulation is at rest, the robot
        under a stable hold stays where it is, so stepping the physics would only reproduce the
        same state. Time then advances in 20 ms strides (appliances keep their own physics and
        the wait conditions are checked at 50 Hz) and 1 kHz simulation resumes as soon as a
        step ends or something else starts. Off with ``--realtime`` or ``fast_forward=False``;
        hardware backends never fast-forward.
        """
        ex, rt, tree = self.ex, self.rt, self.tree
        if not ex.backend.simulated:
            return k
        if tree.idle_for(rt) < FAST_FORWARD_MIN or not ex._at_rest(rt):
            return k
        dt = ex.backend.dt
        stride = round(APPLIANCE_PERIOD / dt)
        start = k
        steady = _Steady()
        poses = None  # the simulation does not step in the strides: the objects stay put
        while tree.idle_for(rt) > APPLIANCE_PERIOD * 2:
            k += stride
            if steady.count >= STEADY_STRIDES:  # nothing changes any more: straight to the end
                jump = stride * max(
                    int((tree.idle_for(rt) - APPLIANCE_PERIOD * 2) / (stride * dt)), 0
                )
                ex._log_resting((k + jump) * dt)
                k += jump
                steady.count = 0
            rt.t = k * dt
            if ex.appliances is not None:
                ex._poll_appliances(rt)
                steady.see(ex.appliances)
            if ex.motion_log is not None:  # resting objects: their 1 Hz poses through the skip
                poses = ex._log_objects(ex.backend, rt.t, poses)
            if tree.tick(rt) is not Status.RUNNING:
                break
        if k > start and ex.motion_log is not None:
            ex.motion_log.joint_state(rt.state.at(rt.t))
        ex.skipped += (k - start) * dt
        return k


class _Steady:
    """Counts consecutive fast-forward strides in which no appliance status changed."""

    def __init__(self) -> None:
        self.count = 0
        self._last: Any = None

    def see(self, appliances: Any) -> None:
        # dicts compare as their sorted items do (same keys, equal values), without the sort
        snap = {
            name: None if st is None else dict(st.values)
            for name, st in appliances.statuses().items()
        }
        self.count = self.count + 1 if snap == self._last else 0
        self._last = snap
