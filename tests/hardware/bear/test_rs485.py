"""Byte-for-byte tests of the RS-485 codec against the BEAR manual's examples."""

from __future__ import annotations

import struct

import pytest

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.bear import rs485
from yori.hardware.bear.registers import CONFIG, STATUS, Bank, ErrorBit, error_bits, lookup


def test_write_goal_position_golden() -> None:
    pkt = rs485.encode_write(2, Bank.STATUS, [("goal_position", 11.0)])
    assert pkt == bytes.fromhex("FF FF 02 07 03 05 00 00 30 41 7D")


def test_ping_golden() -> None:
    assert rs485.encode_ping(1) == bytes.fromhex("FF FF 01 02 01 FB")


def test_checksum_definition() -> None:
    # 255 - (sum mod 256), checked by hand: 0x02+0x07+0x03+0x05+0x30+0x41 = 0x82 -> 0x7D
    assert rs485.checksum([0x02, 0x07, 0x03, 0x05, 0x00, 0x00, 0x30, 0x41]) == 0x7D
    assert rs485.checksum([0xFF, 0xFF]) == 0xFF - (0x1FE % 256)


def test_read_save_set_posi_layouts() -> None:
    assert rs485.encode_read(3, Bank.STATUS, ["present_position", "present_velocity"]) == bytes(
        [0xFF, 0xFF, 3, 4, 0x02, 0x09, 0x08, 0xFF - ((3 + 4 + 2 + 9 + 8) % 256)]
    )
    assert rs485.encode_read(1, Bank.CONFIG, ["mode"])[4] == 0x04
    assert rs485.encode_save(5) == bytes([0xFF, 0xFF, 5, 2, 6, 0xFF - 13])
    posi = rs485.encode_set_position(1, 0.5)
    assert posi[4] == 0x08 and posi[5:9] == struct.pack("<f", 0.5)


def test_write_cfg_u32() -> None:
    pkt = rs485.encode_write(1, Bank.CONFIG, [("mode", 3)])
    assert pkt[:6] == bytes([0xFF, 0xFF, 1, 7, 0x05, 0x01])
    assert pkt[6:10] == bytes([3, 0, 0, 0])


def test_wrong_bank_and_unknown_register() -> None:
    with pytest.raises(InvalidInputError, match="cfg bank"):
        rs485.encode_write(1, Bank.STATUS, [("mode", 3)])
    with pytest.raises(UnknownNameError, match="did you mean 'goal_position'"):
        lookup("goal_positon")


def test_bulk_comm_layout() -> None:
    pkt = rs485.encode_bulk_comm(
        [1, 2], read=["present_position"], write=["goal_iq"], data=[[1.0], [2.0]]
    )
    params = pkt[5:-1]
    assert pkt[2] == 0xFE and pkt[4] == 0x12
    assert params[0] == 2 and params[1] == (1 | 1 << 4)
    assert params[2] == 0x09 and params[3] == 0x03
    assert params[4] == 1 and params[5:9] == struct.pack("<f", 1.0)
    assert params[9] == 2 and params[10:14] == struct.pack("<f", 2.0)
    assert pkt[3] == len(params) + 2
    with pytest.raises(InvalidInputError):
        rs485.encode_bulk_comm([1], read=["present_position"] * 16)


def test_status_roundtrip_and_corruption() -> None:
    data = struct.pack("<ff", 0.25, -1.5)
    raw = rs485.encode_status(4, 0x80 | 0x02, data)
    pkt = rs485.parse_status(raw)
    assert pkt.bear_id == 4 and pkt.error == 0x82
    assert pkt.values([lookup("present_position"), lookup("present_velocity")]) == [0.25, -1.5]
    bad = bytearray(raw)
    bad[6] ^= 0x01
    with pytest.raises(rs485.PacketError, match="checksum"):
        rs485.parse_status(bytes(bad))
    with pytest.raises(rs485.PacketError, match="length"):
        rs485.parse_status(raw[:-2] + raw[-1:])


def test_split_and_bulk_reply() -> None:
    r1 = rs485.encode_status(1, 0x80, struct.pack("<f", 1.0))
    r2 = rs485.encode_status(2, 0x81, struct.pack("<f", 2.0))
    corrupt = bytearray(rs485.encode_status(3, 0x80, struct.pack("<f", 3.0)))
    corrupt[-1] ^= 0xFF
    stream = b"\x00\x12" + r1 + r2 + bytes(corrupt) + r1[:3]
    packets, tail = rs485.split_packets(stream)
    assert packets[:2] == [r1, r2] and tail == r1[:3]
    out = rs485.decode_bulk_reply(stream, [1, 2, 3], ["present_position"])
    assert out == {1: (0x80, [1.0]), 2: (0x81, [2.0])}


def test_register_tables() -> None:
    assert [r.address for r in CONFIG] == list(range(0x1D))
    assert [r.address for r in STATUS] == list(range(0x0E))
    assert lookup("p_gain_force").address == 0x10 and lookup("d_gain_force").address == 0x12
    assert lookup("goal_current") is lookup("goal_iq")
    assert lookup("watchdog_timeout").dtype == "u32" and lookup("temp_limit_high").default == 100.0
    assert error_bits(0x80 | 0x02 | 0x10) == [ErrorBit.OVERHEAT, ErrorBit.JOINT_LIMIT]
