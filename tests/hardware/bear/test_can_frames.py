"""Golden-frame tests of YORI's CAN layout v1 (expected bytes worked out by hand)."""

from __future__ import annotations

import pytest

from yori.exceptions import InvalidInputError
from yori.hardware.bear import can_frames as cf


def test_realtime_command_golden() -> None:
    f = cf.make_realtime_command(2, seq=7, position=0.5, velocity=-1.0, iq=2.5, kp=10.0, kd=0.5)
    assert f.arbitration_id == 0x102 and f.is_fd
    assert f.data == bytes.fromhex("07 11 20A10700 18FC FA00 E803 F401 0000")
    back = cf.parse_frame(f.arbitration_id, f.data)
    assert back == cf.RealtimeCommand(2, 7, 0.5, -1.0, 2.5, 10.0, 0.5)


def test_realtime_command_without_gains() -> None:
    f = cf.make_realtime_command(11, seq=256 + 3, position=0.0, velocity=0.0, iq=-1.0)
    assert f.arbitration_id == 0x10B
    assert f.data == bytes.fromhex("03 10 00000000 0000 9CFF 0000 0000 0000")
    back = cf.parse_frame(f.arbitration_id, f.data)
    assert isinstance(back, cf.RealtimeCommand) and back.kp is None and back.kd is None


def test_realtime_reply_golden() -> None:
    f = cf.make_realtime_reply(2, 7, 0x80, 1, 3, 41.4, -0.25, 0.1, -0.5, 48.0)
    assert f.arbitration_id == 0x202
    assert f.data == bytes.fromhex("07 80 1D 29 702FFCFF 6400 CEFF C012 0000")
    r = cf.parse_frame(f.arbitration_id, f.data)
    assert isinstance(r, cf.RealtimeReply)
    assert (r.torque_enable, r.mode, r.temperature) == (1, 3, 41.0)
    assert r.position == pytest.approx(-0.25) and r.voltage == pytest.approx(48.0)


def test_register_frames_golden() -> None:
    req = cf.make_register_request(5, cf.RegisterOp.WRITE_CFG, 0x01, tag=9, raw=b"\x03\0\0\0")
    assert (req.arbitration_id, req.data, req.is_fd) == (
        0x305,
        bytes.fromhex("05 01 09 01 03000000"),
        False,
    )
    rep = cf.make_register_reply(5, cf.RegisterOp.WRITE_CFG, 1, 9, 0x80, b"\x03\0\0\0")
    assert rep.arbitration_id == 0x405 and rep.data == bytes.fromhex("05 01 09 80 03000000")
    nak = cf.make_register_reply(5, cf.RegisterOp.READ_STAT, 0x30, 1, 0x80, b"\x01\0\0\0", True)
    assert nak.data[0] == 0x82
    parsed = cf.parse_frame(nak.arbitration_id, nak.data)
    assert isinstance(parsed, cf.RegisterReply) and parsed.nak and parsed.address == 0x30


def test_nmt_and_heartbeat_golden() -> None:
    estop = cf.make_nmt(3)
    assert (estop.arbitration_id, estop.data) == (0x0FE, bytes.fromhex("03 01"))
    assert cf.parse_frame(0x0FE, estop.data) == cf.NmtCommand(0xFE, 3)
    hb = cf.make_heartbeat(0x1234)
    assert (hb.arbitration_id, hb.data) == (0x5FE, bytes.fromhex("01 3412 00"))
    hr = cf.make_heartbeat_reply(4, 0x1234, 0x82, 3, 3, 85.0, 47.5)
    assert hr.arbitration_id == 0x604 and hr.data == bytes.fromhex("01 3412 82 1F 55 8E12")
    with pytest.raises(InvalidInputError):
        cf.make_nmt(2)


def test_estop_has_highest_priority() -> None:
    ids = [
        cf.make_nmt(3).arbitration_id,
        cf.make_realtime_command(1, 0, 0, 0, 0).arbitration_id,
        cf.make_heartbeat(0).arbitration_id,
    ]
    assert ids[0] < ids[1] < ids[2]


def test_saturation() -> None:
    f = cf.make_realtime_command(1, 0, position=1e6, velocity=-1e6, iq=1e6, kp=-5.0, kd=1e9)
    r = cf.parse_frame(f.arbitration_id, f.data)
    assert isinstance(r, cf.RealtimeCommand)
    assert r.position == pytest.approx((2**31 - 1) * 1e-6)
    assert r.velocity == pytest.approx(-32.768) and r.iq == pytest.approx(327.67)
    assert r.kp == 0.0 and r.kd == pytest.approx(65.535)


@pytest.mark.parametrize(
    ("n", "padded"), [(0, 0), (5, 5), (8, 8), (9, 12), (13, 16), (17, 20), (25, 32), (33, 48)]
)
def test_pad_fd(n: int, padded: int) -> None:
    out = cf.pad_fd(b"\x01" * n)
    assert len(out) == padded and out[n:] == bytes(padded - n)
    assert len(out) in cf.VALID_FD_LENGTHS


def test_pad_fd_too_long() -> None:
    with pytest.raises(InvalidInputError):
        cf.pad_fd(bytes(65))


def test_corrupt_frames_rejected() -> None:
    good = cf.make_realtime_reply(2, 1, 0x80, 1, 3, 30, 0, 0, 0, 48)
    with pytest.raises(cf.FrameError, match="bytes"):
        cf.parse_frame(good.arbitration_id, good.data[:12])
    bad_version = bytearray(good.data)
    bad_version[2] = (2 << 4) | 0x0D
    with pytest.raises(cf.FrameError, match="version 2"):
        cf.parse_frame(good.arbitration_id, bytes(bad_version))
    with pytest.raises(cf.FrameError, match="unknown function"):
        cf.parse_frame(0x7FF, b"")
    with pytest.raises(cf.FrameError, match="opcode"):
        cf.parse_frame(0x401, bytes([0x09, 0, 0, 0x80, 0, 0, 0, 0]))
