"""A one-bus BEAR rig on the synchronous emulator bus, with a rigid-joint plant behind it."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pytest

from yori.hardware.bear.driver import BearBusDriver, NodeSpec
from yori.hardware.bear.emulator_bus import EmulatedRobot, FaultInjector, SyncEmulatorBus
from yori.hardware.bear.faults import FaultLimits
from yori.hardware.bear.firmware import BearFirmware
from yori.hardware.bear.plant import RigidJointPlant
from yori.hardware.bear.transport import CanTransport

KT = 0.5  # N m / A in these tests
_OPEN: list[Rig] = []


@dataclass
class Rig:
    robot: EmulatedRobot
    bus: SyncEmulatorBus
    transport: CanTransport
    driver: BearBusDriver
    injector: FaultInjector

    def fw(self, bear_id: int) -> BearFirmware:
        return self.robot.firmware(bear_id)

    def hold(self, ticks: int, kp: float = 20.0, kd: float = 1.0, tau: float = 0.0) -> None:
        """Run ``ticks`` cycles holding q = 0 with a PD (joint units)."""
        n = len(self.driver.nodes)
        for _ in range(ticks):
            self.driver.cycle(
                np.full(n, tau), np.zeros(n), np.zeros(n), np.full(n, kp), np.full(n, kd)
            )


def nodes(ids: Sequence[int], current: float = 20.0) -> list[NodeSpec]:
    return [NodeSpec(b, f"j{b}", KT, -1.0, 1.0, 6.0, current) for b in ids]


def make_rig(
    ids: Sequence[int] = (2, 3, 4),
    *,
    injector: FaultInjector | None = None,
    limits: FaultLimits | None = None,
    extra_nodes: Sequence[BearFirmware] = (),
    q0: Sequence[float] | None = None,
    node_specs: Sequence[NodeSpec] | None = None,
    startup: bool = True,
) -> Rig:
    plant = RigidJointPlant([f"j{b}" for b in ids], inertia=0.05, q0=q0)
    robot = EmulatedRobot(plant, ids, KT, extra_nodes=extra_nodes)
    inj = injector or FaultInjector()
    bus = SyncEmulatorBus(robot, ids, inj)
    transport = CanTransport(bus, name="test")
    driver = BearBusDriver(
        "test",
        transport,
        node_specs or nodes(ids),
        limits=limits or FaultLimits(max_period=None),
    )
    rig = Rig(robot, bus, transport, driver, inj)
    _OPEN.append(rig)
    if startup:
        driver.startup()
    return rig


@pytest.fixture(autouse=True)
def _close_rigs() -> Iterator[None]:
    yield
    while _OPEN:
        r = _OPEN.pop()
        r.driver.transport.close()
        r.transport.close()
        r.bus.shutdown()
