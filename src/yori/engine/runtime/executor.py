"""The executor: runs a compiled plan on a backend in one 1 kHz control loop.

Each tick: read the state, tick the runner tree (which writes the joint reference and each
arm's control mode), compute the torque command -- inverse dynamics for stiff arms, task-space
impedance for compliant ones, both with the payload each arm carries -- run the safety guard,
write the command. Appliances advance at 50 Hz. Any fault (guard, backend, appliance) or an
interrupt ends in a damping stop; every run writes its events (and, with a log, the MCAP
channels) to the end.
"""

from __future__ import annotations

import enum
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.profile import ControlProfile
from yori.control.reference import Reference
from yori.control.safety import SafetyGuard, SafetyLimits
from yori.engine.runtime.composites import make_runner
from yori.engine.runtime.handover import Handover
from yori.engine.runtime.log_sink import LogSink
from yori.engine.runtime.runners import Runner, hold_all
from yori.hardware.backend import Backend, BackendFault, JointCommand
from yori.robot.model import RobotModel
from yori.skills.base import Action, ControlMode, Outcome, Status
from yori.skills.context import PlanContext, Runtime
from yori.world.loads import Payload, loaded_model, payload

__all__ = ["ExecutionResult", "Executor"]

APPLIANCE_PERIOD = 0.02
FAST_FORWARD_MIN = 0.5
"""Shortest idle hold (s) worth fast-forwarding."""
REST_VELOCITY = 2e-3
"""Largest |qvel| (rad/s, m/s) of any simulated dof for the cell to count as at rest."""
STOP_TICKS = 300
STEADY_STRIDES = 50
"""Fast-forward strides (1 s) with every appliance status unchanged after which a wait jumps
to its end: no heater, timer or dose is running, so no condition can come true meanwhile
(O(1) wall time for a wait that only runs into its timeout)."""
OBJECT_LOG_MOVE = 1e-3
"""An object's pose is logged again once any entry of it moved this much (m; rotation entries
~0.06 deg) since it was last logged ..."""
OBJECT_LOG_KEEP = 1.0
"""... or this long (s) after: a resting object costs the log one message a second."""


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
        log: LogSink | None = None,
        realtime: bool = False,
        fast_forward: bool = True,
        observers: tuple[Callable[[Runtime], None], ...] = (),
        estimate: float | None = None,
        validated: dict[Any, Any] | None = None,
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
        self.fast_forward = fast_forward
        self.observers = observers
        self.estimate = estimate
        self.validated = dict(validated or {})
        """Pre-planned (plan, belief after) per call key, from the checks (see Cell.execute)."""
        """Planned duration of the whole run (s), for the progress display."""
        """Called with the runtime after every simulated tick (video, probes)."""
        self.skipped = 0.0
        """Simulated seconds fast-forwarded through idle waits."""
        self.progress = progress
        self.max_duration = max_duration
        self.events: list[dict[str, Any]] = []
        self._models: dict[tuple[Any, ...], RobotModel] = {}
        desc = ctx.planner.robot.description
        self._arm_joints = {arm: list(desc.chain_indices(arm))[1:] for arm in ("left", "right")}
        # gains, compliant arm and guard limits: one profile for every backend (and validate)
        self._profile = ControlProfile.for_robot(desc)
        self._kp, self._kd = self._profile.kp, self._profile.kd
        self._load_keys: dict[str, tuple[str, float]] = {}
        self._handover = Handover(self._arm_joints)
        self._objects_logged: dict[str, tuple[float, np.ndarray]] = {}

    # ---------------------------------------------------------------------------------------
    def _model(self, payloads: dict[str, Payload]) -> RobotModel:
        """The robot model with what each arm carries (mass, centre and inertia, tool frame)."""
        key = tuple(sorted(payloads.items()))
        if key not in self._models:
            self._models[key] = loaded_model(self.ctx.planner.robot, dict(key))
        return self._models[key]

    def _log_objects(self, backend: Backend, t: float) -> None:
        """Object poses of a simulated cell (a backend with ``objects``: hardware has no such
        view), each when it moved (:data:`OBJECT_LOG_MOVE`) or every :data:`OBJECT_LOG_KEEP`."""
        cell = backend.cell()
        if cell is None or self.log is None:
            return
        for name in cell.objects:
            T: np.ndarray = np.array(cell.object_pose(name), dtype=np.float64)
            last = self._objects_logged.get(name)
            if (
                last is not None
                and t - last[0] < OBJECT_LOG_KEEP
                and float(np.abs(T - last[1]).max()) < OBJECT_LOG_MOVE
            ):
                continue
            if self.log.object_pose(name, t, T):
                self._objects_logged[name] = (t, T)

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
        if self.progress is not None and kind in ("step_started", "step_failed", "fault", "retry"):
            arms = "/".join(fields.get("arms", ())) or "-"
            left = f" (~{max(self.estimate - t, 0.0):.0f} s left)" if self.estimate else ""
            self.progress(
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
                cell.attach(action.arm, action.target)
            rt.payloads[action.arm] = self._payload(action.target)
        elif action.kind == "detach" and action.arm is not None:
            if cell is not None:
                cell.detach(action.arm)
            loads = rt.payloads
            loads.pop(action.arm, None)
            held = self.ctx.state.held
            for arm in [a for a in loads if a in held]:  # let go into a held container
                loads[arm] = self._payload(held[arm].name)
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

    def _command(self, rt: Runtime, controllers: dict[Any, Any]) -> JointCommand:
        """Inverse dynamics on every joint; compliant arms' joints from the impedance law.

        Controllers are built once per (payload, compliance) combination and reused: they are
        cheap, but not free at 1 kHz. Impedance gains: the rotational stiffness is low and the
        apparent inertia matches the light BEAR wrist (Koala) so the damping stays stable at
        1 kHz (a larger apparent inertia drives the wrist roll unstable).
        """
        payloads = self._sync_payloads(rt)
        pkey = tuple(sorted(payloads.items()))
        model = self._model(payloads)
        ref = self._handover.reference(rt)
        rt.tracked = ref.q
        stiff = controllers.get(("id", pkey))
        if stiff is None:
            stiff = controllers[("id", pkey)] = InverseDynamicsController(
                model, kp=self._kp, kd=self._kd
            )
        tau = stiff.compute(rt.state, ref).tau_ff
        compliant = {arm: m for arm, m in rt.modes.items() if m.kind == "compliant"}
        if not compliant:
            return JointCommand.torque(tau)
        ckey = ("imp", pkey, tuple(sorted((a, m.stiffness) for a, m in compliant.items())))
        imp = controllers.get(ckey)
        if imp is None:
            stiffness = {arm: m.stiffness for arm, m in compliant.items()}
            imp = controllers[ckey] = self._profile.impedance(model, stiffness)
        tau_c = imp.compute(rt.state, ref).tau_ff
        for arm, mode in compliant.items():
            if mode.press_force:  # a known contact force at the tool point, fed forward (J^T F)
                J = model.jacobian(rt.state.q, f"{arm}_tcp")
                tau_c = tau_c + J[:3].T @ np.array([0.0, 0.0, -mode.press_force])
            idx = self._arm_joints[arm]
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
        rt.act = lambda action: self._act(rt, action)
        rt.validated = self.validated
        tree: Runner = make_runner(self.root, self.factory)
        guard = SafetyGuard(self._profile.limits, backend.joint_names)
        controllers: dict[Any, Any] = {}
        dt = backend.dt
        k = 0
        status, reason, fault = RunStatus.COMPLETED, "", None
        max_err = 0.0
        next_appliance = 0.0
        self._emit("run_started", 0.0, name=self.root.label)
        try:
            while True:
                rt.t = k * dt
                rt.state = backend.read_state()
                if self.appliances is not None and rt.t >= next_appliance:
                    self._poll_appliances(rt)
                    next_appliance = rt.t + APPLIANCE_PERIOD
                tree_status = tree.tick(rt)
                command = self._command(rt, controllers)
                ref = Reference(rt.t, rt.q_ref, rt.dq_ref, rt.ddq_ref)
                backend_faults = backend.faults()
                for bf in backend_faults:
                    self._fault(rt.t, bf)
                f = guard.check(rt.state, command, ref, backend_faults)
                if f is None and rt.stop is not None:
                    reason, rt.stop = rt.stop, None
                    status = RunStatus.FAULTED
                    self._fault(rt.t, BackendFault(None, reason, "appliance"))
                    break
                if f is not None:
                    fault, reason, status = f, f.reason, RunStatus.FAULTED
                    if not backend_faults:  # the guard's own finding (limits, tracking, stale)
                        self._fault(rt.t, BackendFault(f.joint, f.reason, str(f.code)))
                    break
                max_err = max(max_err, self._stiff_error(rt))
                backend.write_command(command)
                if self.log is not None:
                    self.log.joint_state(replace(rt.state, t=rt.t))
                    self.log.joint_command(
                        rt.t, command, applied=command.effort(rt.state.q, rt.state.dq)
                    )
                    if k % 10 == 0:
                        for arm in ("left", "right"):
                            self.log.tool_pose(
                                arm, rt.t, self.ctx.planner.robot.fk(rt.state.q, f"{arm}_tcp")
                            )
                        self._log_objects(backend, rt.t)
                for observe in self.observers:
                    observe(rt)
                if tree_status is not Status.RUNNING:
                    if tree_status is Status.FAILURE:
                        status = RunStatus.FAILED
                        reason = tree.outcome.reason if tree.outcome else "failed"
                    break
                if rt.t > self.max_duration:
                    status, reason = RunStatus.FAILED, f"run exceeded {self.max_duration:g} s"
                    break
                if self.realtime:
                    lag = wall0 + (k + 1) * dt - time.perf_counter()
                    if lag > 0:
                        time.sleep(lag)
                elif self.fast_forward:
                    k = self._fast_forward(rt, tree, k)
                k += 1
        except KeyboardInterrupt as exc:  # SIGINT, and SIGTERM/SIGHUP as yori.exceptions.Terminated
            status, reason = _interrupt_status(exc)
            self._emit("interrupted", rt.t, message=reason)
            self._safe_stop(rt, reason)
            raise
        finally:
            if status is not RunStatus.COMPLETED:
                reason = _during(tree, reason) if status is RunStatus.FAULTED else reason
                tree.cancel(rt, f"run {status}: {reason}")
                if status not in (RunStatus.INTERRUPTED, RunStatus.TERMINATED):
                    self._safe_stop(rt, reason)
            else:
                hold_all(rt)
            self._finished(rt.t, status, reason)
        return ExecutionResult(
            status,
            rt.t,
            tree.outcomes(),
            reason,
            fault,
            max_err,
            time.perf_counter() - wall0,
            self.skipped,
        )

    def _stiff_error(self, rt: Runtime) -> float:
        """Largest |q_ref - q| over the joints under stiff control (a compliant arm gives way
        by design: tossing, pressing, absorbing a catch)."""
        tracked = rt.q_ref if rt.tracked is None else rt.tracked
        err = np.abs(tracked - rt.state.q)
        for arm, mode in rt.modes.items():
            if mode.kind == "compliant":
                err[self._arm_joints[arm]] = 0.0
        return float(np.max(err))

    def _fast_forward(self, rt: Runtime, tree: Runner, k: int) -> int:
        """Skip ahead through a wait in simulation while nothing can move.

        When every running step is an idle hold (a ``wait``, a dispense) for more than
        :data:`FAST_FORWARD_MIN` seconds and every body of the simulation is at rest, the robot
        under a stable hold stays where it is, so stepping the physics would only reproduce the
        same state. The executor then advances time in 20 ms strides (appliances keep their own
        physics and the wait conditions are checked at 50 Hz) and resumes 1 kHz simulation as
        soon as a step ends or something else starts. Off with ``--realtime`` or
        ``fast_forward=False``; hardware backends never fast-forward.
        """
        if not self.backend.simulated:
            return k
        idle = tree.idle_for(rt)
        if idle < FAST_FORWARD_MIN or not self._at_rest(rt):
            return k
        dt = self.backend.dt
        stride = round(APPLIANCE_PERIOD / dt)
        start = k
        steady = _Steady()
        while tree.idle_for(rt) > APPLIANCE_PERIOD * 2:
            k += stride
            if steady.count >= STEADY_STRIDES:  # nothing changes any more: straight to the end
                k += stride * max(
                    int((tree.idle_for(rt) - APPLIANCE_PERIOD * 2) / (stride * dt)), 0
                )
                steady.count = 0
            rt.t = k * dt
            if self.appliances is not None:
                self._poll_appliances(rt)
                steady.see(self.appliances)
            if self.log is not None:  # resting objects: their 1 Hz poses through the skip
                self._log_objects(self.backend, rt.t)
            if tree.tick(rt) is not Status.RUNNING:
                break
        if k > start and self.log is not None:
            self.log.joint_state(replace(rt.state, t=rt.t))
        self.skipped += (k - start) * dt
        return k

    def _sync_payloads(self, rt: Runtime) -> dict[str, Payload]:
        """What each arm carries, kept to the belief: a step that declares the load it carries
        (``transport: {payload: ...}``) changes the held mass the checks planned with."""
        loads = rt.payloads
        held = self.ctx.state.held
        for arm in [a for a in loads if a in held]:
            key = (held[arm].name, float(held[arm].mass))
            if self._load_keys.get(arm) != key:
                self._load_keys[arm] = key
                loads[arm] = payload(self.ctx.load_properties(arm))
        return loads

    def _payload(self, name: str) -> Payload:
        """What the arm that just latched ``name`` carries (with what rests in it)."""
        for arm, held in self.ctx.state.held.items():
            if held.name == name:
                return payload(self.ctx.load_properties(arm))
        spec = self.ctx.layout.body(name)
        return (float(spec.mass) if spec is not None else 0.0), (0.0, 0.0, 0.0), (0.0,) * 6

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
        if self.progress is not None:
            self.progress(f"[{t:8.2f} s] fault          {fault.joint or ''} {fault.reason}")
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
                    self.log.appliance(rt.t, name, status.type_name, dict(status.values))

    def _at_rest(self, rt: Runtime) -> bool:
        cell = self.backend.cell()
        if cell is None:
            return False
        cell = self.backend.cell()
        if cell is None:
            return False
        rest = self.backend.rest_velocity or REST_VELOCITY  # BEAR: the current is quantised
        return cell.at_rest(rest) and float(np.max(np.abs(rt.q_ref - rt.state.q))) < 2e-3

    def _finished(self, t: float, status: str, reason: str) -> None:
        """The ``run_finished`` event, with ``status`` and ``reason`` as details for the log."""
        message = f"{status}: {reason}".rstrip(": ")
        self.events.append({"kind": "run_finished", "t": t, "message": message})
        if self.log is not None:
            details = {"status": status, "reason": reason}
            self.log.event("run_finished", t, message=message, details=details)

    def _safe_stop(self, rt: Runtime, reason: str) -> None:
        """Damping for ``STOP_TICKS`` ticks, then the backend's own safe stop."""
        self._emit("safe_stop", rt.t, message=reason)
        # light wrists need little damping to stay stable at 1 kHz (see yori.control.gains)
        description = self.ctx.planner.robot.description
        kd = SafetyLimits.from_description(description).damping_gain  # the guard's own gains
        command = JointCommand.damping(self.backend.n, kd)
        previous = _ignore_stop_signals()
        try:  # a second Ctrl-C (or SIGTERM, SIGHUP) must not cut the damping stop short
            for _ in range(STOP_TICKS):
                self.backend.read_state()
                self.backend.write_command(command)
        finally:
            try:
                self.backend.safe_stop(reason)
                self._late_faults(rt.t)
            finally:
                _restore_signals(previous)

    def _late_faults(self, t: float) -> None:
        """Faults a bus found while the stop ran (another bus, missing replies): logged too."""
        for bf in self.backend.faults():
            self._fault(t, bf)


class _Steady:
    """Counts consecutive fast-forward strides in which no appliance status changed."""

    def __init__(self) -> None:
        self.count = 0
        self._last: Any = None

    def see(self, appliances: Any) -> None:
        snap = tuple(
            (name, None if st is None else tuple(sorted(st.values.items())))
            for name, st in sorted(appliances.statuses().items())
        )
        self.count = self.count + 1 if snap == self._last else 0
        self._last = snap


def _interrupt_status(exc: BaseException) -> tuple[RunStatus, str]:
    """(status, reason) of an interrupt: ``terminated`` for SIGTERM/SIGHUP, else SIGINT."""
    signum = getattr(exc, "signum", None)
    if signum is None:
        return RunStatus.INTERRUPTED, "interrupted by SIGINT"
    import signal

    return RunStatus.TERMINATED, f"terminated by {signal.Signals(signum).name}"


_STOP_SIGNALS = ("SIGINT", "SIGTERM", "SIGHUP")


def _ignore_stop_signals() -> dict[int, Any]:
    """Ignore SIGINT/SIGTERM/SIGHUP (main thread only) while damping; returns the handlers."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return {}
    previous: dict[int, Any] = {}
    for name in _STOP_SIGNALS:
        if hasattr(signal, name):
            sig = getattr(signal, name)
            previous[sig] = signal.signal(sig, signal.SIG_IGN)
    return previous


def _restore_signals(previous: dict[int, Any]) -> None:
    import signal

    for sig, handler in previous.items():
        signal.signal(sig, handler if handler is not None else signal.SIG_DFL)


def _during(tree: Runner, reason: str) -> str:
    """``reason`` prefixed with the steps that were running when the run faulted (the leaves,
    not the recipe's top-level sequence)."""
    steps = [r for r in tree.running() if r is not tree] or tree.running()
    if not steps:
        return reason
    names = ", ".join(f"{r.step_id} {r.node.label!r} ({r.node.pos})" for r in steps)
    return f"during step {names}: {reason}"
