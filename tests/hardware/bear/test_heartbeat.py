"""The heartbeat: the realtime cycle carries one at 10 Hz (slow status back), an idle host keeps
the nodes alive with it, and a node that hears nothing for the watchdog time goes to damping."""

from __future__ import annotations

import numpy as np

from yori.hardware.backend import JointCommand
from yori.hardware.bear import can_frames as cf
from yori.hardware.bear.backend import BearBackend
from yori.hardware.bear.driver import HEARTBEAT_TICKS, NodeSpec
from yori.hardware.bear.faults import FaultCode
from yori.hardware.bear.plant import RigidJointPlant
from yori.hardware.bear.registers import ErrorBit, TorqueEnable

NAMES = [f"j{i}" for i in range(1, 12)]
JOINTS = [NodeSpec(i, f"j{i}", 0.5, -2.0, 2.0, 6.0, 20.0) for i in range(1, 12)]


def _backend() -> BearBackend:
    return BearBackend(joints=JOINTS, emulate=True, plant=RigidJointPlant(NAMES))


def _enables(b: BearBackend) -> set[TorqueEnable]:
    return {fw.torque_enable for fw in b.robot.firmwares}


def test_cycle_sends_a_heartbeat_every_100_ticks_and_reads_the_slow_status() -> None:
    with _backend() as b:
        sent: list[int] = []
        for bus in b._emulated_buses:
            original = bus.send

            def spy(msg, timeout=None, _send=original):  # type: ignore[no-untyped-def]
                if msg.arbitration_id >> 8 == cf.Function.HEARTBEAT:
                    sent.append(msg.arbitration_id)
                return _send(msg, timeout)

            bus.send = spy  # type: ignore[method-assign]
        for _ in range(3 * HEARTBEAT_TICKS):
            b.write_command(JointCommand.torque(np.zeros(b.n)))
        assert len(sent) == 3 * len(b.drivers)  # three per bus, broadcast
        assert all(a & 0xFF == cf.BROADCAST for a in sent)
        left = next(d for d in b.drivers if d.name == "left")
        assert sorted(left.heartbeat_replies) == [2, 3, 4, 5, 6]
        reply = left.heartbeat_replies[2]
        assert reply.torque_enable == TorqueEnable.ON and reply.voltage == 48.0
        assert b.faults() == []


def test_idle_host_with_heartbeats_keeps_the_nodes_enabled() -> None:
    with _backend() as b:
        b.write_command(JointCommand.torque(np.zeros(b.n)))
        for _ in range(20):  # 200 ms without a realtime command, a heartbeat every 10 ms
            b.robot.advance(0.010)
            answered = b.keep_alive()
            assert {k: len(v) for k, v in answered.items()} == {"waist": 1, "left": 5, "right": 5}
        assert _enables(b) == {TorqueEnable.ON}
        b.write_command(JointCommand.torque(np.zeros(b.n)))
        assert b.faults() == []


def test_node_missing_heartbeats_goes_to_damping_and_the_host_sees_it() -> None:
    with _backend() as b:
        b.write_command(JointCommand.torque(np.zeros(b.n)))
        b.robot.advance(0.040)  # within the 50 ms watchdog
        assert _enables(b) == {TorqueEnable.ON}
        b.robot.advance(0.015)
        assert _enables(b) == {TorqueEnable.DAMPING}
        assert all(fw.error & ErrorBit.WATCHDOG_ESTOP for fw in b.robot.firmwares)
        b.write_command(JointCommand.torque(np.zeros(b.n)))
        codes = {f.code for f in b.faults()}
        assert codes & {FaultCode.ENABLE_MISMATCH, FaultCode.ERROR_BIT}
