"""The executor: runs a compiled plan on a backend in the 1 kHz :class:`ControlLoop`.

Each tick (the loop's read -> compute -> guard -> write, with the recipe's work as the loop's
:class:`~yori.engine.runtime.recipe_ticks.RecipeTicks` strategy): read the state, tick the
runner tree (which writes the joint reference and each arm's control mode), compute the torque
command -- each arm's controller chosen by its segment's ``ControlMode``: inverse dynamics for
stiff arms, task-space impedance for compliant ones, the jerk-optimised MPC for ``mpc`` ones,
all with the payload each arm carries -- run the safety guard, write the command. Appliances
advance at 50 Hz. Any fault (guard, backend, appliance) or an
interrupt ends in a damping stop; every run writes its events (and, with a log, the MCAP
channels) to the end.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from yori.control.loop import ControlLoop
from yori.control.profile import ControlProfile
from yori.control.safety import SafetyGuard
from yori.engine.runtime.command import CommandLaw
from yori.engine.runtime.composites import make_runner
from yori.engine.runtime.log_sink import LogSink
from yori.engine.runtime.object_log import ObjectPoses
from yori.engine.runtime.recipe_ticks import End, RecipeTicks
from yori.engine.runtime.run import ExecutionOptions, ExecutionResult, RunStatus
from yori.engine.runtime.runners import Runner, hold_all
from yori.engine.runtime.stop_signals import (
    ignore_stop_signals,
    interrupt_reason,
    restore_signals,
)
from yori.hardware.backend import Backend, BackendFault, FrictionGrip, JointCommand
from yori.skills.base import Action, ControlMode
from yori.skills.context import PlanContext, Runtime

__all__ = ["ExecutionOptions", "ExecutionResult", "Executor", "RunStatus"]

REST_VELOCITY = 2e-3
"""Largest |qvel| (rad/s, m/s) of any simulated dof for the cell to count as at rest."""
STOP_TICKS = 300


class Executor:
    """Ticks a plan's runner tree on ``backend`` (see module docstring)."""

    def __init__(
        self,
        root: Any,
        ctx: PlanContext,
        backend: Backend,
        factory: Callable[[Any], Any],
        options: ExecutionOptions | None = None,
        *,
        appliances: Any = None,
        log: LogSink | None = None,
        validated: dict[Any, Any] | None = None,
    ) -> None:
        self.root = root
        self.ctx = ctx
        self.backend = backend
        self.factory = factory
        self.options = options or ExecutionOptions()
        self.appliances = appliances
        self.log = log
        self.motion_log = log if log is not None and getattr(log, "records_motion", True) else None
        """The sink for joint states, commands and poses: None where nothing keeps them (a
        sink without ``records_motion`` is taken to keep them)."""
        self.validated = dict(validated or {})
        """Pre-planned (plan, belief after) per call key, from the checks (see Cell.execute)."""
        self.skipped = 0.0
        """Simulated seconds fast-forwarded through idle waits."""
        self.events: list[dict[str, Any]] = []
        # gains, compliant arm and guard limits: one profile for every backend (and validate)
        self._profile = ControlProfile.for_robot(ctx.planner.robot.description)
        self._law = CommandLaw(ctx, self._profile)
        self._objects = ObjectPoses()
        self._loop: ControlLoop | None = None
        self._misses = 0
        """Ticks that ended after their deadline (paced runs: ``realtime``)."""

    def _log_objects(
        self, backend: Backend, t: float, poses: np.ndarray | None = None
    ) -> np.ndarray | None:
        """Object poses of a simulated cell (a backend with ``objects``: hardware has no such
        view), each when it moved or once a second (:mod:`~yori.engine.runtime.object_log`);
        ``poses`` as read before when nothing stepped since. Returns the poses read."""
        log = self.motion_log
        cell = backend.cell() if log is not None else None
        return None if cell is None else self._objects.log(cell, log, t, poses)

    def _log_resting(self, until: float) -> None:
        """Through a jump over a steady wait: every object, at rest, logged once a second
        where it was last logged, up to ``until``."""
        if self.motion_log is not None:
            self._objects.resting(self.motion_log, until)

    def _emit(self, kind: str, t: float = 0.0, **fields: Any) -> None:
        record = {"kind": kind, "t": t, **fields}
        self.events.append(record)
        if self.log is not None and kind != "action":  # actions stay in the in-memory trace
            self.log.event(
                kind,
                t,
                step_id=fields.get("step"),
                step_name=fields.get("name"),
                source=fields.get("where"),
                arms=tuple(fields.get("arms", ())),
                message=str(fields.get("message", "")),
            )
        if self.options.progress is not None and kind in (
            "step_started",
            "step_failed",
            "fault",
            "retry",
        ):
            arms = "/".join(fields.get("arms", ())) or "-"
            estimate = self.options.estimate
            left = f" (~{max(estimate - t, 0.0):.0f} s left)" if estimate else ""
            self.options.progress(
                f"[{t:8.2f} s] {kind:14s} {fields.get('step', ''):12s} {arms:10s} "
                f"{fields.get('name', '')} {fields.get('message', '')}".rstrip()
                + left
            )

    def _act(self, rt: Runtime, action: Action) -> None:
        """Carry out a segment action. Latching and releasing are the tool changer's own
        mechanics on hardware (nothing to send); in simulation they weld / free the body."""
        cell = rt.cell
        if action.kind == "attach" and action.arm is not None:
            if cell is not None:
                cell.attach(action.arm, action.target, FrictionGrip.from_args(action.args))
            rt.payloads[action.arm] = self._law.payload(action.target)
        elif action.kind == "detach" and action.arm is not None:
            if cell is not None:
                cell.detach(action.arm)
            loads = rt.payloads
            loads.pop(action.arm, None)
            held = self.ctx.state.held
            for arm in [a for a in loads if a in held]:  # let go into a held container
                loads[arm] = self._law.payload(held[arm].name)
        elif action.kind == "throw":
            if cell is None:
                rt.stop = "receive needs the simulated box: no perception on hardware yet"
            else:
                cell.throw(action.target, action.args["position"], action.args["velocity"])
        elif action.kind == "appliance" and self.appliances is not None:
            problem = self.appliances.command(action.target, action.command, action.args)
            if problem:
                rt.stop = problem
        self._emit("action", rt.t, name=f"{action.kind} {action.target}", message=action.command)

    # ---------------------------------------------------------------------------------------
    def run(self) -> ExecutionResult:
        """Tick the plan on the :class:`ControlLoop` until it ends, fails, faults or is
        interrupted; always a safe end."""
        wall0 = time.perf_counter()
        rt = self._runtime()
        tree: Runner = make_runner(self.root, self.factory)
        self._loop = loop = self._make_loop()
        end = End()
        self._emit("run_started", 0.0, name=self.root.label)
        try:
            result = loop.drive(
                RecipeTicks(self, rt, tree, end), stop_on_fault=False, stop_on_exception=False
            )
            self._misses = result.deadline_misses
        except KeyboardInterrupt as exc:  # SIGINT, and SIGTERM/SIGHUP as yori.exceptions.Terminated
            terminated, end.reason = interrupt_reason(exc)
            end.status = RunStatus.TERMINATED if terminated else RunStatus.INTERRUPTED
            self._emit("interrupted", rt.t, message=end.reason)
            self._safe_stop(rt, end.reason)
            raise
        finally:
            self._close(rt, tree, end)
        return ExecutionResult(
            end.status,
            rt.t,
            tree.outcomes(),
            end.reason,
            end.fault,
            end.max_err,
            time.perf_counter() - wall0,
            self.skipped,
        )

    def _make_loop(self) -> ControlLoop:
        """The run's loop: the profile's guard, paced by the clock only with ``realtime``."""
        guard = SafetyGuard(self._profile.limits, self.backend.joint_names)
        return ControlLoop(self.backend, guard, realtime=bool(self.options.realtime))

    def _runtime(self) -> Runtime:
        backend = self.backend
        state = backend.read_state()
        rt = Runtime(
            backend=backend,
            ctx=self.ctx,
            state=state,
            q_ref=state.q.copy(),
            dq_ref=np.zeros(backend.n),
            ddq_ref=np.zeros(backend.n),
            modes={"left": ControlMode.stiff(), "right": ControlMode.stiff()},
            appliances=self.appliances,
            events=lambda kind, t=0.0, **f: self._emit(kind, t, **f),
        )
        rt.act = lambda action: self._act(rt, action)
        rt.validated = self.validated
        return rt

    def _record(self, rt: Runtime, command: JointCommand, k: int) -> None:
        """This tick's records: joint state and command, tool and object poses at 100 Hz."""
        log = self.motion_log
        if log is None:
            return
        log.joint_state(rt.state.at(rt.t))
        log.joint_command(rt.t, command, applied=command.effort(rt.state.q, rt.state.dq))
        if k % 10 == 0:
            for arm in ("left", "right"):
                log.tool_pose(arm, rt.t, self.ctx.planner.robot.fk(rt.state.q, f"{arm}_tcp"))
            self._log_objects(self.backend, rt.t)

    def _close(self, rt: Runtime, tree: Runner, end: End) -> None:
        """The end of every run: cancel what runs and stop safely, or hold on success."""
        if end.status is not RunStatus.COMPLETED:
            if end.status is RunStatus.FAULTED:
                end.reason = _during(tree, end.reason)
            tree.cancel(rt, f"run {end.status}: {end.reason}")
            if end.status not in (RunStatus.INTERRUPTED, RunStatus.TERMINATED):
                self._safe_stop(rt, end.reason)
        else:
            hold_all(rt)
        self._finished(rt.t, end.status, end.reason)

    def _fault(self, t: float, fault: BackendFault) -> None:
        """Record a fault: in memory, and on the log's /faults channel plus a fault event."""
        self.events.append(
            {
                "kind": "fault",
                "t": t,
                "message": fault.reason,
                "joint": fault.joint,
                "code": fault.code,
            }
        )
        if self.options.progress is not None:
            self.options.progress(f"[{t:8.2f} s] fault          {fault.joint or ''} {fault.reason}")
        if self.log is not None:
            self.log.fault(t, fault)

    def _poll_appliances(self, rt: Runtime) -> None:
        """Advance the appliance bus to ``rt.t``; log statuses; a module fault stops the run."""
        appliances = self.appliances
        appliances.advance_to(rt.t)
        for f in appliances.faults():
            rt.stop = f"appliance {f.device}: {f.reason}"
        if self.log is not None:
            for name, status in appliances.statuses().items():
                if status is not None:
                    # the status's own read-only values (replaced, never changed, on a reply)
                    self.log.appliance(rt.t, name, status.type_name, status.values)

    def _at_rest(self, rt: Runtime) -> bool:
        cell = self.backend.cell()
        if cell is None:
            return False
        rest = self.backend.rest_velocity or REST_VELOCITY  # BEAR: the current is quantised
        return cell.at_rest(rest) and float(np.abs(rt.q_ref - rt.state.q).max()) < 2e-3

    def _finished(self, t: float, status: str, reason: str) -> None:
        """The ``run_finished`` event, with ``status`` and ``reason`` as details for the log."""
        message = f"{status}: {reason}".rstrip(": ")
        self.events.append({"kind": "run_finished", "t": t, "message": message})
        if self.log is not None:
            details = {
                "status": status,
                "reason": reason,
                "controllers": self._law.report(),
                "deadline_misses": self._misses,
            }
            self.log.event("run_finished", t, message=message, details=details)

    def _safe_stop(self, rt: Runtime, reason: str) -> None:
        """The loop's damping stop for ``STOP_TICKS`` ticks, then the backend's own safe stop;
        a second Ctrl-C (or SIGTERM, SIGHUP) must not cut it short."""
        self._emit("safe_stop", rt.t, message=reason)
        previous = ignore_stop_signals()
        try:
            try:
                loop = self._loop if self._loop is not None else self._make_loop()
                loop.damping_stop(reason, STOP_TICKS)
            finally:
                self._late_faults(rt.t)
        finally:
            restore_signals(previous)

    def _late_faults(self, t: float) -> None:
        """Faults a bus found while the stop ran (another bus, missing replies): logged too."""
        for bf in self.backend.faults():
            self._fault(t, bf)


def _during(tree: Runner, reason: str) -> str:
    """``reason`` prefixed with the steps that were running when the run faulted (the leaves,
    not the recipe's top-level sequence)."""
    steps = [r for r in tree.running() if r is not tree] or tree.running()
    if not steps:
        return reason
    names = ", ".join(f"{r.step_id} {r.node.label!r} ({r.node.pos})" for r in steps)
    return f"during step {names}: {reason}"
