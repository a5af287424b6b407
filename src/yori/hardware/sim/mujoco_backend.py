"""The MuJoCo simulation behind the :class:`~yori.hardware.backend.Backend` seam.

Example::

    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.hardware.backend import JointCommand

    with MujocoBackend(SimOptions(payloads={"left": 2.0}, friction=True)) as sim:
        state = sim.read_state()
        sim.write_command(JointCommand.torque(np.zeros(sim.n)))   # one 1 ms tick

``write_command`` turns the command into joint torques at the current *true* state with
:meth:`JointCommand.effort` (the BEAR mode-3 law), clips them to each actuator's peak torque
(the motor ``ctrlrange``), and steps the physics by one control period. The run is deterministic:
the same options, initial state and commands give the same states bit for bit.

Safe stop latches like a BEAR in damping mode (``torque_enable = 3``): once
:meth:`safe_stop` ran, every later command is replaced by the damping command until
:meth:`connect` (or :meth:`release`) is called.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori._optional import require
from yori.exceptions import HardwareError, InvalidInputError, UnknownNameError
from yori.hardware.backend import (
    Backend,
    BackendFault,
    FrictionGrip,
    JointCommand,
    JointState,
    SimulatedCell,
)
from yori.hardware.sim.grip import SLIP_DEBOUNCE_S, GripWatch, Slip, body_friction, watch
from yori.hardware.sim.options import SimOptions
from yori.hardware.sim.scene import CompiledScene, compile_scene, poses
from yori.hardware.sim.wrenches import Wrench, apply_wrenches, tick_wrenches
from yori.robot.description import ARMS, RobotDescription, load_description

__all__ = ["MujocoBackend", "SimError"]

FloatArray = NDArray[np.float64]


class SimError(HardwareError):
    """The simulation cannot do what was asked (not connected, unknown object, ...)."""


class MujocoBackend(Backend, SimulatedCell):
    """The robot (and whatever the scene holds) in MuJoCo, one control period per command."""

    @property
    def simulated(self) -> bool:
        return True

    def __init__(
        self,
        options: SimOptions | None = None,
        *,
        q0: ArrayLike | None = None,
        description: RobotDescription | None = None,
    ) -> None:
        self.options = options or SimOptions()
        self.description = description or load_description()
        self.joint_names = self.description.joint_names
        self.dt = float(self.options.dt)
        self._q0 = np.zeros(self.n) if q0 is None else np.asarray(q0, dtype=float).copy()
        if self._q0.shape != (self.n,):
            raise InvalidInputError(f"q0 must have {self.n} entries, got {self._q0.shape}")
        self._scene: CompiledScene | None = None
        self._data: Any = None
        self._rng = np.random.default_rng(self.options.seed)
        self._state: JointState | None = None
        self._applied = np.zeros(self.n)
        self._stopped: str | None = None
        self._stale_ticks = 0
        self._wrenches: list[Wrench] = []
        self._held: dict[str, str] = {}
        self._sleep_policy: dict[int, int] = {}
        """Sleep policy of each held body's kinematic tree before it was welded."""
        self._faults: list[BackendFault] = []
        self._grips: dict[str, GripWatch] = {}
        self._slips: list[Slip] = []

    # lifecycle ---------------------------------------------------------------------------
    def connect(self) -> None:
        """Compile the scene (first call only) and reset to ``q0`` at rest, t = 0."""
        mujoco = require("mujoco")
        if self._scene is None:
            self._scene = compile_scene(self.options, self.description)
            self._data = mujoco.MjData(self._scene.model)
        scene, data = self._scene, self._data
        mujoco.mj_resetData(scene.model, data)
        data.qpos[scene.qpos_idx] = self._q0
        data.eq_active[:] = scene.model.eq_active0
        mujoco.mj_forward(scene.model, data)
        self._rng = np.random.default_rng(self.options.seed)
        self._applied = np.zeros(self.n)
        self._stopped = None
        self._stale_ticks = 0
        self._wrenches.clear()
        self._held.clear()
        self._grips.clear()
        self._slips.clear()
        self._faults.clear()
        self._state = self._measure()

    def close(self) -> None:
        self._scene = None
        self._data = None
        self._state = None

    @property
    def connected(self) -> bool:
        return self._scene is not None

    @property
    def model(self) -> Any:
        """The compiled ``mujoco.MjModel`` (after :meth:`connect`)."""
        return self._require()[0].model

    @property
    def data(self) -> Any:
        """The live ``mujoco.MjData`` (after :meth:`connect`)."""
        return self._require()[1]

    def _require(self) -> tuple[CompiledScene, Any]:
        if self._scene is None:
            raise SimError("MujocoBackend is not connected: call connect() or use `with`")
        return self._scene, self._data

    # the tick ----------------------------------------------------------------------------
    def read_state(self) -> JointState:
        self._require()
        if self._state is None:  # pragma: no cover - set by connect
            self._state = self._measure()
        return self._state

    def true_state(self) -> tuple[FloatArray, FloatArray]:
        """Noise-free joint positions and velocities (the simulation's ground truth)."""
        scene, data = self._require()
        return data.qpos[scene.qpos_idx], data.qvel[scene.dof_idx]  # fancy indexing: copies

    def write_command(self, command: JointCommand) -> None:
        mujoco = require("mujoco")
        scene, data = self._require()
        if self._stopped is not None:
            command = JointCommand.damping(self.n, self._damping_gain())
        q, dq = self.true_state()
        tau = command.effort(q, dq)  # a fresh array: clipped in place (np.clip's checks cost)
        np.minimum(np.maximum(tau, scene.ctrl_low, out=tau), scene.ctrl_high, out=tau)
        if not np.isfinite(tau).all():
            self._faults.append(BackendFault(None, "non-finite torque command", "bad_command"))
            tau = np.zeros(self.n)
        data.ctrl[scene.actuator_idx] = tau
        self._applied = tau
        badqacc = data.warning[mujoco.mjtWarning.mjWARN_BADQACC]
        warnings_before = int(badqacc.number)
        model = scene.model
        for _ in range(scene.substeps):
            if self._wrenches:  # none: xfrc_applied was zeroed when the last one ended
                apply_wrenches(data, self._wrenches)
            mujoco.mj_step(model, data)
            if self._grips:
                self._watch_grips()
        if int(badqacc.number) > warnings_before:
            self._faults.append(BackendFault(None, "simulation became unstable", "sim_unstable"))
        if self._wrenches:
            self._wrenches = tick_wrenches(data, self._wrenches)
        if self._stale_ticks > 0 and self._state is not None:
            self._stale_ticks -= 1
            s = self._state
            self._state = JointState(t=s.t, q=s.q, dq=s.dq, tau=s.tau, fresh=False)
        else:
            self._state = self._measure()

    def _measure(self) -> JointState:
        q, dq = self.true_state()
        if self.options.encoder_noise > 0.0:
            q = q + self._rng.normal(0.0, self.options.encoder_noise, self.n)
        if self.options.velocity_noise > 0.0:
            dq = dq + self._rng.normal(0.0, self.options.velocity_noise, self.n)
        return JointState(t=float(self._data.time), q=q, dq=dq, tau=self._applied.copy())

    def _damping_gain(self) -> FloatArray:
        if self.options.damping_gain is not None:
            return np.full(self.n, float(self.options.damping_gain))
        return np.where(self.description.effort_limit > 20.0, 5.0, 0.2)

    def safe_stop(self, reason: str) -> None:
        """Latch the damping command (see the module docstring); does not step."""
        if self._scene is not None:
            self._stopped = reason

    @property
    def stopped(self) -> str | None:
        """The reason of the latched safe stop, or None while commands pass through."""
        return self._stopped

    def release(self) -> None:
        """Leave the latched damping state (like re-enabling torque on a BEAR)."""
        self._stopped = None

    def faults(self) -> list[BackendFault]:
        out, self._faults = self._faults, []
        return out

    # state setting and fault injection ---------------------------------------------------
    def set_state(self, q: ArrayLike, dq: ArrayLike | None = None) -> None:
        """Teleport the joints to ``q`` (and ``dq``, default rest); time keeps running."""
        mujoco = require("mujoco")
        scene, data = self._require()
        data.qpos[scene.qpos_idx] = np.asarray(q, dtype=float)
        data.qvel[scene.dof_idx] = 0.0 if dq is None else np.asarray(dq, dtype=float)
        mujoco.mj_forward(scene.model, data)
        self._state = self._measure()

    def inject_stale(self, ticks: int) -> None:
        """The next ``ticks`` reads repeat the last state with ``fresh=False`` (a lost reply)."""
        self._stale_ticks = int(ticks)

    # objects -----------------------------------------------------------------------------
    @property
    def objects(self) -> tuple[str, ...]:
        """Names of the free bodies of the scene (what the arms can hold)."""
        return self._require()[0].free_bodies

    def body_id(self, name: str) -> int:
        scene, _ = self._require()
        i = scene.id(require("mujoco").mjtObj.mjOBJ_BODY, name)
        if i < 0:
            names = [scene.model.body(k).name for k in range(scene.model.nbody)]
            raise UnknownNameError("body", name, names)
        return i

    def _site_id(self, name: str) -> int:
        """The site's id, or -1 when the scene has none of that name."""
        return self._require()[0].id(require("mujoco").mjtObj.mjOBJ_SITE, name)

    def object_pose(self, name: str) -> FloatArray:
        """World pose (4x4) of body ``name``."""
        return self.object_poses((name,))[0]

    def object_poses(self, names: Sequence[str]) -> FloatArray:
        """World poses (k x 4 x 4) of the bodies ``names``, read in one go."""
        scene, data = self._require()
        ids = scene.ids(require("mujoco").mjtObj.mjOBJ_BODY, tuple(names))
        if ids is None:  # a name the scene lacks: body_id raises, naming the choices
            ids = np.array([self.body_id(name) for name in names], dtype=np.intp)
        return poses(data.xmat[ids], data.xpos[ids])

    def site_pose(self, name: str) -> FloatArray:
        """World pose (4x4) of site ``name`` (``left_tcp``, an object's ``grasp`` site, ...)."""
        scene, data = self._require()
        s = self._site_id(name)
        if s < 0:
            names = [scene.model.site(k).name for k in range(scene.model.nsite)]
            raise UnknownNameError("site", name, names)
        return poses(data.site_xmat[[s]], data.site_xpos[[s]])[0]

    def held(self, arm: str) -> str | None:
        """The object ``arm`` holds, if any."""
        return self._held.get(arm)

    def cell(self) -> SimulatedCell:
        return self

    def object_centre(self, name: str) -> FloatArray:
        """World position of body ``name``'s centre of mass."""
        _, data = self._require()
        return np.array(data.xipos[self.body_id(name)], dtype=float)

    def throw(self, name: str, position: ArrayLike, velocity: ArrayLike) -> None:
        """Launch free body ``name`` from ``position`` (upright) at ``velocity``."""
        scene, data = self._require()
        model = scene.model
        jnt = int(model.body_jntadr[self.body_id(name)])
        qadr, vadr = int(model.jnt_qposadr[jnt]), int(model.jnt_dofadr[jnt])
        data.qpos[qadr : qadr + 3] = position
        data.qpos[qadr + 3 : qadr + 7] = [1.0, 0.0, 0.0, 0.0]
        data.qvel[vadr : vadr + 3] = velocity
        data.qvel[vadr + 3 : vadr + 6] = 0.0

    def at_rest(self, velocity: float) -> bool:
        _, data = self._require()
        return not data.qvel.size or float(np.abs(data.qvel).max()) < velocity

    def attach(self, arm: str, body_name: str, grip: FrictionGrip | None = None) -> None:
        """Hold free body ``body_name`` at ``arm``'s flange, in its current pose: rigidly, or
        -- with a ``grip`` -- only while friction can (:mod:`yori.hardware.sim.grip`)."""
        mujoco = require("mujoco")
        scene, data = self._require()
        if arm not in ARMS:
            raise UnknownNameError("arm", arm, ARMS)
        if body_name not in scene.free_bodies:
            raise UnknownNameError("free-body object", body_name, scene.free_bodies)
        self.detach(arm)
        for other, obj in self._held.items():
            if obj == body_name:
                raise SimError(f"{body_name!r} is already held by the {other} arm")
        eq = scene.hold_eq[(arm, body_name)]
        flange, obj_id = scene.flange_body[arm], self.body_id(body_name)
        # relpose = pose of the object in the flange frame, so the weld holds it where it is
        r1 = np.asarray(data.xmat[flange]).reshape(3, 3)
        rel_pos = r1.T @ (data.xpos[obj_id] - data.xpos[flange])
        q1_inv = np.zeros(4)
        mujoco.mju_negQuat(q1_inv, data.xquat[flange])
        rel_quat = np.zeros(4)
        mujoco.mju_mulQuat(rel_quat, q1_inv, data.xquat[obj_id])
        scene.model.eq_data[eq, 0:3] = 0.0
        scene.model.eq_data[eq, 3:6] = rel_pos
        scene.model.eq_data[eq, 6:10] = rel_quat
        scene.model.eq_data[eq, 10] = 1.0
        data.eq_active[eq] = 1
        self._held[arm] = body_name
        # a welded body moving with a still arm would fall asleep and stay asleep (floating)
        # once let go: it never sleeps while held
        tree = int(scene.model.body_treeid[obj_id])
        self._sleep_policy.setdefault(tree, int(scene.model.tree_sleep_policy[tree]))
        scene.model.tree_sleep_policy[tree] = mujoco.mjtSleepPolicy.mjSLEEP_NEVER
        if grip is not None:
            mu = body_friction(scene.model, obj_id)
            self._grips[arm] = GripWatch(arm, body_name, eq, grip.force, mu, grip.law_mu)

    @property
    def slips(self) -> tuple[Slip, ...]:
        """Every object a friction grip let go of since :meth:`connect`, in time order."""
        return tuple(self._slips)

    def _watch_grips(self) -> None:
        scene, data = self._require()
        ticks = max(1, round(SLIP_DEBOUNCE_S / float(scene.model.opt.timestep)))
        for arm, g in list(self._grips.items()):
            tcp = self._site_id(f"{arm}_tcp")
            slip = watch(g, data, np.array(data.site_xmat[tcp]).reshape(3, 3), ticks)
            if slip is not None:
                self._slips.append(slip)
                self.detach(arm)

    def detach(self, arm: str) -> None:
        """Let go of what ``arm`` holds (it falls under gravity). No-op if nothing is held."""
        scene, data = self._require()
        obj = self._held.pop(arm, None)
        self._grips.pop(arm, None)
        if obj is not None:
            data.eq_active[scene.hold_eq[(arm, obj)]] = 0
            tree = int(scene.model.body_treeid[self.body_id(obj)])
            policy = self._sleep_policy.pop(tree, None)
            if policy is not None:  # falling now: it may sleep again once it rests
                scene.model.tree_sleep_policy[tree] = policy

    # external forces ---------------------------------------------------------------------
    def apply_wrench(
        self,
        target: str,
        force: ArrayLike,
        torque: ArrayLike = (0.0, 0.0, 0.0),
        duration: float | None = None,
    ) -> None:
        """Push body or site ``target`` with a world-frame force (N) and torque (N m).

        A site gets the force at its origin; a body at its centre of mass. ``duration`` in
        seconds (rounded to whole ticks); None keeps it on until :meth:`clear_wrenches`.
        """
        scene, _ = self._require()
        site = self._site_id(target)
        body = int(scene.model.site_bodyid[site]) if site >= 0 else self.body_id(target)
        ticks = None if duration is None else max(1, round(duration / self.dt))
        self._wrenches.append(
            Wrench(
                body=body,
                site=site if site >= 0 else None,
                force=np.asarray(force, dtype=float).copy(),
                torque=np.asarray(torque, dtype=float).copy(),
                ticks_left=ticks,
            )
        )

    def clear_wrenches(self) -> None:
        self._wrenches.clear()
        if self._data is not None:
            self._data.xfrc_applied[:] = 0.0
