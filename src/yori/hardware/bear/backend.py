"""The ``bear`` backend: BEAR actuators on CAN-FD buses behind the :class:`Backend` seam.

Example (emulated: the full hardware path with physics behind the firmware models)::

    from yori.hardware.bear.backend import BearBackend
    with BearBackend(emulate=True) as robot:
        state = robot.read_state()
        robot.write_command(JointCommand.torque(np.zeros(robot.n)))

Joint names, limits and K_T come from :func:`yori.robot.description.load_description` unless
``joints`` is given. A command is split by bus; every bus's frames go out before any reply is
awaited. A fault on a bus safe-stops that bus; :meth:`faults` reports it to the executor.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from yori.exceptions import InvalidInputError
from yori.hardware.backend import (
    Backend,
    BackendFault,
    FloatArray,
    JointCommand,
    JointState,
    SimulatedCell,
)
from yori.hardware.bear.driver import BearBusDriver, BusStatus, NodeSpec
from yori.hardware.bear.faults import FaultLimits
from yori.hardware.bear.topology import BusConfig, default_topology, validate_topology
from yori.hardware.bear.transport import CanTransport

__all__ = ["BearBackend", "nodes_from_description"]


def nodes_from_description(description: Any = None) -> tuple[NodeSpec, ...]:
    """One :class:`NodeSpec` per joint of the robot description (current limit = peak / K_T)."""
    if description is None:
        from yori.robot.description import load_description

        description = load_description()
    out = []
    for j in description.joints:
        kt = j.actuator.torque_constant
        out.append(
            NodeSpec(
                j.bear_id,
                j.name,
                kt,
                j.lower,
                j.upper,
                j.velocity_limit,
                j.actuator.peak_torque / kt,
            )
        )
    return tuple(out)


class BearBackend(Backend):
    """BEAR actuators (real or emulated) as a :class:`Backend`."""

    def __init__(
        self,
        buses: Sequence[BusConfig] | None = None,
        *,
        joints: Sequence[NodeSpec] | None = None,
        dt: float = 0.001,
        limits: FaultLimits | None = None,
        emulate: bool = False,
        plant: Backend | None = None,
        injectors: Mapping[str, Any] | None = None,
    ) -> None:
        self.joints = tuple(joints) if joints is not None else nodes_from_description()
        self.joint_names = tuple(j.joint for j in self.joints)
        self.dt = float(dt)
        self.buses = tuple(buses) if buses is not None else default_topology()
        validate_topology(self.buses, [j.bear_id for j in self.joints])
        self.emulate = emulate
        self.limits = limits or (FaultLimits(max_period=None) if emulate else FaultLimits())
        self._plant = plant
        self._injectors = dict(injectors or {})
        self.drivers: list[BearBusDriver] = []
        self._index: list[np.ndarray] = []
        self.robot: Any = None
        self._emulated_buses: list[Any] = []
        self._state: JointState | None = None
        self.ticks = 0

    # ---- lifecycle -------------------------------------------------------------------------
    def connect(self) -> None:
        """Open every bus and run its start-up (raises BearStartupError on failure)."""
        self.close()
        by_id = {j.bear_id: i for i, j in enumerate(self.joints)}
        transports = self._emulated_transports() if self.emulate else self._can_transports()
        for bus, transport in zip(self.buses, transports, strict=True):
            idx = np.array([by_id[b] for b in bus.bear_ids], dtype=int)
            nodes = [self.joints[i] for i in idx]
            self.drivers.append(BearBusDriver(bus.name, transport, nodes, limits=self.limits))
            self._index.append(idx)
        for d in self.drivers:
            d.startup()
        self.ticks = 0
        q = np.zeros(self.n)
        for d, idx in zip(self.drivers, self._index, strict=True):
            q[idx] = d._q
        self._state = JointState(0.0, q, np.zeros(self.n), np.zeros(self.n))

    def _can_transports(self) -> list[CanTransport]:
        return [
            CanTransport(
                interface=b.interface,
                channel=b.channel,
                use_notifier=b.use_notifier,
                name=b.name,
                **dict(b.options),
            )
            for b in self.buses
        ]

    def _emulated_transports(self) -> list[CanTransport]:
        from yori.hardware.bear.emulator_bus import EmulatedRobot, SyncEmulatorBus

        plant = self._plant = self._plant or _default_plant(self.joint_names, self.dt)
        if tuple(plant.joint_names) != self.joint_names:
            raise InvalidInputError("the emulator's plant must have the backend's joints in order")
        # the CAN bridge watches host frames in every mode (RS-485 BEAR firmware: mode 0 only)
        self.robot = EmulatedRobot(
            plant,
            [j.bear_id for j in self.joints],
            [j.torque_constant for j in self.joints],
            watchdog_all_modes=True,
        )
        self.robot.connect()
        out = []
        for b in self.buses:
            bus = SyncEmulatorBus(self.robot, b.bear_ids, self._injectors.get(b.name), b.name)
            self._emulated_buses.append(bus)
            out.append(CanTransport(bus, name=b.name, use_notifier=b.use_notifier))
        return out

    @property
    def plant(self) -> Backend | None:
        """The physics behind the emulated actuators (None on real hardware)."""
        return self._plant if self.emulate else None

    def cell(self) -> SimulatedCell | None:
        """The emulated plant's simulated cell (a MuJoCo plant); none on real hardware."""
        plant = self.plant
        return plant.cell() if plant is not None else None

    @property
    def simulated(self) -> bool:
        """True when emulated over a simulation: the executor may then fast-forward idle waits
        as it does on the MuJoCo backend (nothing is sent while it skips; real buses never)."""
        return self.emulate and self._plant is not None and self._plant.simulated

    rest_velocity = 0.03
    """Largest |qvel| (rad/s) of a cell at rest behind the emulated buses: the goal current's
    1e-2 A resolution holds the light wrist roll (0.0002 kg m^2, no rotor inertia in the
    simulation) in a limit cycle of +-0.021 rad/s and about 1 mrad around its reference."""

    def close(self) -> None:
        for d in self.drivers:
            d.transport.close()
        for bus in self._emulated_buses:
            bus.shutdown()
        self.drivers, self._index, self._emulated_buses = [], [], []

    # ---- the tick --------------------------------------------------------------------------
    def read_state(self) -> JointState:
        if self._state is None:
            raise InvalidInputError("BearBackend is not connected: call connect() or use `with`")
        return self._state

    def write_command(self, command: JointCommand) -> None:
        if self._state is None:
            raise InvalidInputError("BearBackend is not connected: call connect() or use `with`")

        def part(a: FloatArray | None, idx: np.ndarray) -> FloatArray | None:
            return None if a is None else np.asarray(a, dtype=float)[idx]

        tau = np.asarray(command.tau_ff, dtype=float)
        if tau.shape != (self.n,):
            raise InvalidInputError(f"command has {tau.shape} torques, the robot {self.n} joints")
        for d, idx in zip(self.drivers, self._index, strict=True):
            d.send(
                tau[idx],
                part(command.q, idx),
                part(command.dq, idx),
                part(command.kp, idx),
                part(command.kd, idx),
            )
        q, dq, tau_m = np.zeros(self.n), np.zeros(self.n), np.zeros(self.n)
        temp, fresh = np.zeros(self.n), True
        for d, idx in zip(self.drivers, self._index, strict=True):
            r = d.collect()
            q[idx], dq[idx], tau_m[idx], temp[idx] = r.q, r.dq, r.tau, r.temperature
            fresh = fresh and bool(np.all(r.fresh))
        self.ticks += 1
        self._state = JointState(self.ticks * self.dt, q, dq, tau_m, temp, fresh)

    def safe_stop(self, reason: str) -> None:
        """Damping on every bus now, then keep ticking until each bus turned torque off."""
        if not self.drivers:
            return
        for d in self.drivers:
            d.safe_stop(reason)
        zero = JointCommand.torque(np.zeros(self.n))
        for _ in range(self.limits.damping_ticks + 1):
            if all(d.status is BusStatus.DISABLED for d in self.drivers):
                break
            self.write_command(zero)

    def keep_alive(self) -> dict[str, set[int]]:
        """While the host sends no realtime commands (before the first tick, between runs): a
        HEARTBEAT on every bus, which feeds the nodes' watchdogs (``watchdog_timeout``, 50 ms);
        call at least every 20 ms. Returns the ids that answered, per bus."""
        return {d.name: d.heartbeat() for d in self.drivers}

    def faults(self) -> list[BackendFault]:
        return [f for d in self.drivers for f in d.pop_faults()]

    @property
    def bus_status(self) -> dict[str, BusStatus]:
        """Status of every bus by name."""
        return {d.name: d.status for d in self.drivers}


def _default_plant(joint_names: Sequence[str], dt: float) -> Backend:
    """MuJoCo when installed (the robot model), else independent rigid joints."""
    try:
        from yori.hardware.sim import MujocoBackend, SimOptions

        return MujocoBackend(SimOptions(dt=dt))
    except ImportError:
        from yori.hardware.bear.plant import RigidJointPlant

        return RigidJointPlant(joint_names, dt=dt)
