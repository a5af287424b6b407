"""Emulated firmware rules, through the register protocol on the synchronous bus where possible."""

from __future__ import annotations

import pytest

from yori.hardware.bear import can_frames as cf
from yori.hardware.bear.firmware import DEFAULT_DAMPING, BearFirmware
from yori.hardware.bear.registers import Bank, ErrorBit, Mode, TorqueEnable, lookup
from yori.hardware.bear.registers_io import RegisterClient

from .conftest import make_rig


def _client(ids: tuple[int, ...] = (2,)) -> tuple[RegisterClient, BearFirmware]:
    rig = make_rig(ids, startup=False)
    return RegisterClient(rig.transport), rig.fw(ids[0])


def test_config_is_volatile_until_save() -> None:
    client, fw = _client()
    assert client.write(2, "limit_i_max", 5.0).applied
    fw.power_cycle()
    assert client.read(2, "limit_i_max") == lookup("limit_i_max").default
    client.write(2, "limit_i_max", 5.0)
    client.save(2)
    fw.power_cycle()
    assert client.read(2, "limit_i_max") == 5.0


def test_goal_over_limit_is_ignored_not_clamped() -> None:
    client, _ = _client()
    client.write(2, "limit_i_max", 10.0)
    assert client.write(2, "goal_iq", 4.0).applied
    ack = client.write(2, "goal_iq", 10.5)
    assert not ack.applied and ack.value == 4.0  # kept the old goal, not 10.0
    client.write(2, "mode", 1)
    ack = client.write(2, "goal_velocity", 7.0)  # limit_velocity_max default 6
    assert not ack.applied and ack.value == 0.0


def test_mode_laws_and_output_clamp() -> None:
    fw = BearFirmware(
        1,
        config={
            "limit_i_max": 8.0,
            "p_gain_velocity": 2.0,
            "p_gain_position": 10.0,
            "d_gain_position": 1.0,
        },
    )
    fw.sense(0.5, 0.2, 0.0, 0.0)
    fw.set_torque_enable(1)
    fw.write(Bank.STATUS, 0x03, 3.0)  # goal_iq
    assert fw.output_current() == pytest.approx(3.0)  # mode 0
    for mode, expected in ((1, 2.0 * (1.5 - 0.2)), (2, 10.0 * (0.6 - 0.5) - 1.0 * 0.2)):
        fw.set_torque_enable(0)
        fw.write(Bank.CONFIG, 0x01, mode)
        fw.set_torque_enable(1)
        fw.write(Bank.STATUS, 0x04, 1.5)
        fw.write(Bank.STATUS, 0x05, 0.6)
        assert fw.output_current() == pytest.approx(expected)
    fw.set_torque_enable(0)
    fw.write(Bank.CONFIG, 0x01, 3)
    fw.set_torque_enable(1)
    fw.realtime(position=0.7, velocity=0.0, iq=1.0, kp=5.0, kd=2.0)
    assert fw.output_current() == pytest.approx(1.0 + 5.0 * 0.2 + 2.0 * (0.0 - 0.2))
    fw.realtime(position=3.0, velocity=0.0, iq=1.0, kp=5.0, kd=0.0)
    assert fw.output_current() == pytest.approx(8.0)  # saturated at limit_i_max


def test_mode3_enforces_no_position_limit_mode2_does() -> None:
    fw = BearFirmware(1, config={"mode": 3, "limit_position_max": 1.0})
    fw.write(Bank.STATUS, 0x05, 2.5)
    assert fw.s("goal_position") == 2.5 and not fw.error & ErrorBit.JOINT_LIMIT
    fw2 = BearFirmware(1, config={"mode": 2, "limit_position_max": 1.0})
    fw2.write(Bank.STATUS, 0x05, 2.5)
    assert fw2.s("goal_position") == 0.0 and fw2.error & ErrorBit.JOINT_LIMIT


def test_mode_change_needs_torque_off() -> None:
    client, _ = _client()
    client.write(2, "torque_enable", 1)
    ack = client.write(2, "mode", 2)
    assert not ack.applied and ack.value == 0.0
    client.write(2, "torque_enable", 0)
    assert client.write(2, "mode", 2).applied


def test_torque_enable_states_and_damping() -> None:
    fw = BearFirmware(1, config={"mode": 0})
    fw.sense(0.0, 0.4, 0.0, 0.0)
    fw.write(Bank.STATUS, 0x03, 2.0)
    assert fw.output_current() == 0.0  # off
    fw.set_torque_enable(1)
    assert fw.output_current() == 2.0
    fw.set_torque_enable(3)
    assert fw.torque_enable is TorqueEnable.DAMPING and fw.error & ErrorBit.WATCHDOG_ESTOP
    assert fw.output_current() == pytest.approx(-DEFAULT_DAMPING * 0.4)
    fw.set_torque_enable(1)
    assert fw.torque_enable is TorqueEnable.DAMPING  # E-stop latches until 0
    fw.set_torque_enable(0)
    assert fw.torque_enable is TorqueEnable.OFF and not fw.error & ErrorBit.WATCHDOG_ESTOP


def test_watchdog_mode0_only() -> None:
    for mode, all_modes, trips in ((0, False, True), (3, False, False), (3, True, True)):
        fw = BearFirmware(
            1, config={"mode": mode, "watchdog_timeout": 5000}, watchdog_all_modes=all_modes
        )
        fw.set_torque_enable(1)
        for _ in range(4):
            fw.sense(0.0, 0.0, 0.0, 0.001)
        assert fw.torque_enable is TorqueEnable.ON
        fw.heartbeat()
        for _ in range(6):
            fw.sense(0.0, 0.0, 0.0, 0.001)
        assert (fw.torque_enable is TorqueEnable.DAMPING) is trips, (mode, all_modes)
        assert bool(fw.error & ErrorBit.WATCHDOG_ESTOP) is trips


def test_estop_broadcast_over_can() -> None:
    rig = make_rig((2, 3))
    rig.transport.send(cf.make_nmt(3))
    assert all(rig.fw(b).torque_enable is TorqueEnable.DAMPING for b in (2, 3))


def test_overheat_model() -> None:
    fw = BearFirmware(1, config={"mode": 0})
    fw.set_torque_enable(1)
    fw.thermal.extra_heat = 3000.0  # 100 K/s at C = 30 J/K
    t_warn = t_off = None
    for k in range(5000):
        fw.sense(0.0, 0.0, 0.0, 0.001)
        if t_warn is None and fw.error & ErrorBit.OVERHEAT:
            t_warn = k
        if fw.torque_enable is TorqueEnable.ERROR:
            t_off = k
            break
    assert t_warn is not None and t_off is not None and t_warn < t_off
    assert 80.0 <= fw.s("winding_temperature") < 100.5
    fw.set_torque_enable(1)
    assert fw.torque_enable is TorqueEnable.ERROR  # only 0 clears the error state
    fw.thermal.temperature = 30.0
    fw.sense(0.0, 0.0, 0.0, 0.001)
    fw.set_torque_enable(0)
    fw.set_torque_enable(1)
    assert fw.torque_enable is TorqueEnable.ON


def test_error_byte_bit7_always_set() -> None:
    fw = BearFirmware(1)
    assert fw.error == 0x80
    fw.set_torque_enable(3)
    assert fw.error == 0x88


def test_register_naks_and_ping() -> None:
    client, _ = _client()
    with pytest.raises(Exception, match="read-only"):
        client._one(2, cf.RegisterOp.WRITE_STAT, 0x09, bytes(4))
    with pytest.raises(Exception, match="unknown register"):
        client._one(2, cf.RegisterOp.READ_CFG, 0x40, bytes(4))
    (info,) = client.ping(2)
    assert info.layout_version == cf.LAYOUT_VERSION and info.firmware == (1, 2, 0)
    assert client.ping(9) == []


def test_mode_register_semantics_table() -> None:
    from yori.hardware.bear.registers import MODE_GOALS

    assert MODE_GOALS[Mode.FORCE] == ("goal_position", "goal_velocity", "goal_iq")
    assert MODE_GOALS[Mode.TORQUE] == ("goal_iq",)
