"""The executor: runs a compiled plan on a backend in one 1 kHz control loop.

Each tick: read the state, tick the runner tree (which writes the joint reference and each
arm's control mode), compute the torque command -- inverse dynamics for stiff arms, task-space
impedance for compliant ones, both with the payload each arm carries -- run the safety guard,
write the command. Appliances advance at 50 Hz. Any fault (guard, backend, appliance) or an
interrupt ends in a damping stop; every run writes its events (and, with a log, the MCAP
channels) to the end.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from yori.control.impedance import ArmImpedance, ImpedanceController
from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.reference import Reference, TaskTarget
from yori.control.safety import SafetyGuard, SafetyLimits
from yori.engine.context import PlanContext, Runtime
from yori.engine.runners import Runner, hold_all, make_runner
from yori.hardware.backend import Backend, JointCommand
from yori.robot.model import RobotModel
from yori.skills.base import Action, ControlMode, Outcome, Status

__all__ = ["ExecutionResult", "Executor"]

APPLIANCE_PERIOD = 0.02
STOP_TICKS = 300


@dataclass
class ExecutionResult:
    """How a run ended."""

    status: str  # completed | failed | faulted | interrupted
    duration: float
    outcomes: list[tuple[str, Any, Outcome]] = field(default_factory=list)
    reason: str = ""
    fault: Any = None
    max_tracking_error: float = 0.0
    wall_time: float = 0.0


class Executor:
    """Ticks a plan's runner tree on ``backend`` (see module docstring)."""

    def __init__(
        self,
        root: Any,
        ctx: PlanContext,
        backend: Backend,
        factory: Callable[[Any], Any],
        *,
        appliances: Any = None,
        log: Any = None,
        realtime: bool = False,
        progress: Callable[[str], None] | None = None,
        max_duration: float = 3600.0,
    ) -> None:
        self.root = root
        self.ctx = ctx
        self.backend = backend
        self.factory = factory
        self.appliances = appliances
        self.log = log
        self.realtime = realtime
        self.progress = progress
        self.max_duration = max_duration
        self.events: list[dict[str, Any]] = []
        self._models: dict[tuple[float, float], RobotModel] = {}

    # ---------------------------------------------------------------------------------------
    def _model(self, payloads: dict[str, float]) -> RobotModel:
        key = (round(payloads.get("left", 0.0), 4), round(payloads.get("right", 0.0), 4))
        if key not in self._models:
            model = self.ctx.planner.robot
            for arm, mass in zip(("left", "right"), key, strict=True):
                if mass > 0:
                    model = model.with_payload(arm, mass)
            self._models[key] = model
        return self._models[key]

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
                message=str(fields.get("message", "")),
            )
        if self.progress is not None and kind in ("step_started", "step_failed", "fault", "retry"):
            self.progress(
                f"[{t:8.2f} s] {kind:14s} {fields.get('step', '')} {fields.get('name', '')} {fields.get('message', '')}".rstrip()
            )

    def _act(self, rt: Runtime, action: Action) -> None:
        backend: Any = self.backend
        if action.kind == "attach":
            backend.attach(action.arm, action.target)
            held = self.ctx.state.held.get(action.arm or "")
            rt.extras.setdefault("payload", {})[action.arm] = held.mass if held else 0.0
        elif action.kind == "detach":
            backend.detach(action.arm)
            rt.extras.setdefault("payload", {}).pop(action.arm, None)
        elif action.kind == "throw":
            _throw(backend, action.target, action.args["position"], action.args["velocity"])
        elif action.kind == "appliance" and self.appliances is not None:
            problem = self.appliances.command(action.target, action.command, action.args)
            if problem:
                rt.extras["fault"] = problem
        self._emit("action", rt.t, name=f"{action.kind} {action.target}", message=action.command)

    def _command(self, rt: Runtime, controllers: dict[str, Any]) -> JointCommand:
        payloads = rt.extras.get("payload", {})
        model = self._model(payloads)
        ref = Reference(rt.t, rt.q_ref.copy(), rt.dq_ref.copy(), rt.ddq_ref.copy())
        stiff = controllers.setdefault(
            ("id",) + tuple(sorted(payloads.items())), InverseDynamicsController(model)
        )  # type: ignore[arg-type]
        tau = stiff.compute(rt.state, ref).tau_ff
        compliant = {arm: m for arm, m in rt.modes.items() if m.kind == "compliant"}
        if compliant:
            arms = {arm: ArmImpedance.make(m.stiffness, 20.0) for arm, m in compliant.items()}
            tasks = {}
            for arm, m in compliant.items():
                if m.press_force:
                    T = model.fk(ref.q, f"{arm}_tcp")
                    tasks[arm] = TaskTarget.make(
                        T[:3, 3], T[:3, :3], force=[0, 0, -m.press_force, 0, 0, 0]
                    )
            imp = ImpedanceController(model, arms)
            tau_c = imp.compute(rt.state, Reference(ref.t, ref.q, ref.dq, ref.ddq, tasks)).tau_ff
            for arm in compliant:
                target = tasks.get(arm)
                if target is not None and target.force is not None:
                    tau_c += model.jacobian(rt.state.q, f"{arm}_tcp").T @ target.force
                idx = list(model.description.chain_indices(arm))[1:]
                tau[idx] = tau_c[idx]
        return JointCommand.torque(tau)

    # ---------------------------------------------------------------------------------------
    def run(self) -> ExecutionResult:
        backend = self.backend
        wall0 = time.perf_counter()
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
        rt.extras["act"] = lambda action: self._act(rt, action)
        tree: Runner = make_runner(self.root, self.factory)
        guard = SafetyGuard(SafetyLimits.from_description(tracking_error=0.35), backend.joint_names)
        controllers: dict[Any, Any] = {}
        dt = backend.dt
        k = 0
        status, reason, fault = "completed", "", None
        max_err = 0.0
        next_appliance = 0.0
        self._emit("run_started", 0.0, name=self.root.label)
        try:
            while True:
                rt.t = k * dt
                rt.state = backend.read_state()
                if self.appliances is not None and rt.t >= next_appliance:
                    self.appliances.advance_to(rt.t)
                    next_appliance += APPLIANCE_PERIOD
                    for f in self.appliances.faults():
                        rt.extras["fault"] = f"appliance {f.device}: {f.reason}"
                tree_status = tree.tick(rt)
                command = self._command(rt, controllers)
                ref = Reference(rt.t, rt.q_ref, rt.dq_ref, rt.ddq_ref)
                f = guard.check(rt.state, command, ref, backend.faults())
                if f is None and "fault" in rt.extras:
                    reason = str(rt.extras.pop("fault"))
                    status = "faulted"
                    break
                if f is not None:
                    fault, reason, status = f, f.reason, "faulted"
                    self._emit("fault", rt.t, message=f.reason, name=str(f.code))
                    break
                max_err = max(max_err, float(np.max(np.abs(rt.q_ref - rt.state.q))))
                backend.write_command(command)
                if self.log is not None:
                    self.log.joint_state(rt.state)
                    self.log.joint_command(
                        rt.t, command, applied=command.effort(rt.state.q, rt.state.dq)
                    )
                    if k % 10 == 0:
                        for arm in ("left", "right"):
                            self.log.tool_pose(
                                arm, rt.t, self.ctx.planner.robot.fk(rt.state.q, f"{arm}_tcp")
                            )
                if tree_status is not Status.RUNNING:
                    if tree_status is Status.FAILURE:
                        status = "failed"
                        reason = tree.outcome.reason if tree.outcome else "failed"
                    break
                if rt.t > self.max_duration:
                    status, reason = "failed", f"run exceeded {self.max_duration:g} s"
                    break
                if self.realtime:
                    lag = wall0 + (k + 1) * dt - time.perf_counter()
                    if lag > 0:
                        time.sleep(lag)
                k += 1
        except KeyboardInterrupt:
            status, reason = "interrupted", "interrupted by SIGINT"
            self._emit("interrupted", rt.t, message=reason)
            self._safe_stop(rt, reason)
            raise
        finally:
            if status != "completed":
                if status != "interrupted":
                    self._safe_stop(rt, reason)
            else:
                hold_all(rt)
        self._emit("run_finished", rt.t, message=f"{status}: {reason}".rstrip(": "))
        return ExecutionResult(
            status, rt.t, tree.outcomes(), reason, fault, max_err, time.perf_counter() - wall0
        )

    def _safe_stop(self, rt: Runtime, reason: str) -> None:
        """Damping for ``STOP_TICKS`` ticks, then the backend's own safe stop."""
        self._emit("safe_stop", rt.t, message=reason)
        command = JointCommand.damping(self.backend.n, 5.0)
        try:
            for _ in range(STOP_TICKS):
                self.backend.read_state()
                self.backend.write_command(command)
        finally:
            self.backend.safe_stop(reason)


def _throw(backend: Any, name: str, position: Any, velocity: Any) -> None:
    """Launch a free body in the simulation (the receive experiment's thrower)."""
    model, data = backend.model, backend.data
    body = backend.body_id(name)
    jnt = int(model.body_jntadr[body])
    qadr, vadr = int(model.jnt_qposadr[jnt]), int(model.jnt_dofadr[jnt])
    data.qpos[qadr : qadr + 3] = position
    data.qpos[qadr + 3 : qadr + 7] = [1.0, 0.0, 0.0, 0.0]
    data.qvel[vadr : vadr + 3] = velocity
    data.qvel[vadr + 3 : vadr + 6] = 0.0
