"""The torque command of one tick (step 3 of the executor's tick).

:class:`CommandLaw` turns the runtime's reference into joint torques: inverse dynamics on every
joint with the model of what each arm carries, and the task-space impedance law on the joints
of a compliant arm (a known press force fed forward as ``J^T F``), and the jerk-optimised MPC
on the joints of an arm whose segment asks for it (:mod:`yori.engine.runtime.mpc_arms`). Gains, the compliant arm and
the guard's limits come from one :class:`~yori.control.profile.ControlProfile`, the same for
every backend and for validation. Controllers are built once per (payload, compliance)
combination and reused: cheap, but not free at 1 kHz.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from yori.control.inverse_dynamics import InverseDynamicsController
from yori.control.profile import ControlProfile
from yori.engine.runtime.handover import Handover
from yori.engine.runtime.mpc_arms import MPCArms
from yori.hardware.backend import JointCommand
from yori.robot.model import RobotModel
from yori.skills.context import PlanContext, Runtime
from yori.world.loads import Payload, loaded_model, payload

__all__ = ["CommandLaw"]


class CommandLaw:
    """Torques from the reference, with the loads the arms carry (module docstring)."""

    def __init__(self, ctx: PlanContext, profile: ControlProfile) -> None:
        self.ctx = ctx
        self.profile = profile
        desc = ctx.planner.robot.description
        self.arm_joints = {arm: list(desc.chain_indices(arm))[1:] for arm in ("left", "right")}
        self._arm_idx = {arm: np.array(j, dtype=np.intp) for arm, j in self.arm_joints.items()}
        """``arm_joints`` as index arrays (a list is converted on every use)."""
        self._handover = Handover(self.arm_joints)
        self._models: dict[tuple[Any, ...], RobotModel] = {}
        self._controllers: dict[Any, Any] = {}
        self._load_keys: dict[str, tuple[str, float]] = {}
        self.mpc = MPCArms(self.arm_joints)
        self.ticks: dict[str, dict[str, int]] = {"left": {}, "right": {}}
        """Ticks per arm and controller kind (the run's report)."""

    def command(self, rt: Runtime) -> JointCommand:
        """This tick's torques (see the module docstring). Impedance gains: the rotational
        stiffness is low and the apparent inertia matches the light BEAR wrist so the damping
        stays stable at 1 kHz (a larger apparent inertia drives the wrist roll unstable)."""
        pkey = tuple(sorted(self.sync_payloads(rt).items()))
        model = self._model(pkey)
        ref = self._handover.reference(rt)
        rt.tracked = ref.q
        stiff = self._controllers.get(("id", pkey))
        if stiff is None:
            stiff = self._controllers[("id", pkey)] = InverseDynamicsController(
                model, kp=self.profile.kp, kd=self.profile.kd
            )
        tau = stiff.compute(rt.state, ref).tau_ff
        for arm, mode in rt.modes.items():
            counts, kind = self.ticks.setdefault(arm, {}), str(mode.kind)
            counts[kind] = counts.get(kind, 0) + 1
        self.mpc.apply(rt, model, ref, tau)
        compliant = {arm: m for arm, m in rt.modes.items() if m.kind == "compliant"}
        if not compliant:
            return JointCommand.torque(tau)
        ckey = ("imp", pkey, tuple(sorted((a, m.stiffness) for a, m in compliant.items())))
        imp = self._controllers.get(ckey)
        if imp is None:
            stiffness = {arm: m.stiffness for arm, m in compliant.items()}
            imp = self._controllers[ckey] = self.profile.impedance(model, stiffness)
        tau_c = imp.compute(rt.state, ref).tau_ff
        for arm, mode in compliant.items():
            if mode.press_force:  # a known contact force at the tool point, fed forward (J^T F)
                J = model.jacobian(rt.state.q, f"{arm}_tcp")
                tau_c = tau_c + J[:3].T @ np.array([0.0, 0.0, -mode.press_force])
            idx = self._arm_idx[arm]
            tau[idx] = tau_c[idx]
        return JointCommand.torque(tau)

    def report(self) -> dict[str, object]:
        """Which controller ran each arm, for how many ticks, and what the MPC did."""
        return {
            "ticks": {arm: dict(c) for arm, c in self.ticks.items()},
            "mpc": {arm: use.summary() for arm, use in self.mpc.use.items()},
        }

    def stiff_error(self, rt: Runtime) -> float:
        """Largest |q_ref - q| over the joints under stiff control (a compliant arm gives way
        by design: tossing, pressing, absorbing a catch)."""
        tracked = rt.q_ref if rt.tracked is None else rt.tracked
        err = np.abs(tracked - rt.state.q)
        for arm, mode in rt.modes.items():
            if mode.kind == "compliant":
                err[self._arm_idx[arm]] = 0.0
        return float(err.max())

    def sync_payloads(self, rt: Runtime) -> dict[str, Payload]:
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

    def payload(self, name: str) -> Payload:
        """What the arm that just latched ``name`` carries (with what rests in it)."""
        for arm, held in self.ctx.state.held.items():
            if held.name == name:
                return payload(self.ctx.load_properties(arm))
        spec = self.ctx.layout.body(name)
        return (float(spec.mass) if spec is not None else 0.0), (0.0, 0.0, 0.0), (0.0,) * 6

    def _model(self, key: tuple[tuple[str, Payload], ...]) -> RobotModel:
        """The robot model with what each arm carries (mass, centre and inertia, tool frame),
        ``key`` the sorted (arm, payload) pairs."""
        model = self._models.get(key)
        if model is None:
            model = self._models[key] = loaded_model(self.ctx.planner.robot, dict(key))
        return model
