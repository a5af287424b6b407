"""RS-485 client against firmware models behind an emulated serial port."""

from __future__ import annotations

import pytest

from yori.hardware.bear.firmware import BearFirmware
from yori.hardware.bear.registers import TorqueEnable
from yori.hardware.bear.serial_link import EmulatedSerial, Rs485Client


def _client() -> tuple[Rs485Client, dict[int, BearFirmware]]:
    fws = {i: BearFirmware(i) for i in (1, 2)}
    return Rs485Client(EmulatedSerial(fws)), fws


def test_ping_read_write_save() -> None:
    c, fws = _client()
    assert c.ping(1) == 0x80 and c.ping(7) is None
    assert c.read(2, "temp_limit_low") == 80.0
    assert c.write(2, "limit_i_max", 7.5).applied
    assert not c.write(2, "goal_iq", 9.0).applied  # over the 7.5 A limit: ignored
    fws[2].power_cycle()
    assert c.read(2, "limit_i_max") == 20.0  # not saved
    c.write(2, "limit_i_max", 7.5)
    c.save(2)
    fws[2].power_cycle()
    assert c.read(2, "limit_i_max") == 7.5


def test_bulk_comm_writes_and_reads() -> None:
    c, fws = _client()
    for fw in fws.values():
        fw.set_torque_enable(TorqueEnable.ON)
        fw.sense(0.25 * fw.bear_id, 0.0, 0.0, 0.0)
    out = c.bulk(
        [1, 2], read=["present_position", "goal_iq"], write=["goal_iq"], data=[[1.0], [2.0]]
    )
    assert out == {1: (0x80, [0.25, 1.0]), 2: (0x80, [0.5, 2.0])}
    assert c.bulk([1, 2], read=[], write=["goal_iq"], data=[[0.5], [0.5]]) == {}
    assert fws[1].s("goal_iq") == pytest.approx(0.5)
