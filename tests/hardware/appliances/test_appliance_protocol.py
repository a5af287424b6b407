"""Appliance bus framing: CRC-16, golden frames byte for byte, the streaming decoder."""

from __future__ import annotations

import binascii

import pytest

from yori.hardware.appliances.crc import crc16_ccitt
from yori.hardware.appliances.protocol import (
    MAX_PAYLOAD,
    Frame,
    FrameDecoder,
    FrameError,
    Opcode,
    decode_frame,
    encode_frame,
)

# Golden frames: written out by hand from the documented layout, CRCs from binascii.crc_hqx.
GOLDEN = [
    # PING deep fryer (id 6), seq 1
    (Frame(6, 1, Opcode.PING), "a5 5a 01 06 01 01 00 98 c5"),
    # COMMAND deep fryer heat (command 0) setpoint 453.15 K as f32 LE 33 93 e2 43, seq 0x2a
    (
        Frame(6, 0x2A, Opcode.COMMAND, bytes.fromhex("00 33 93 e2 43")),
        "a5 5a 01 06 2a 03 05 00 33 93 e2 43 3d 48",
    ),
    # its ACK
    (Frame(6, 0x2A, Opcode.COMMAND_ACK, b"\x00"), "a5 5a 01 06 2a 83 01 00 88 eb"),
    # NACK: COMMAND refused, OUT_OF_RANGE, parameter 0
    (Frame(6, 9, Opcode.NACK, bytes((3, 4, 0))), "a5 5a 01 06 09 ee 03 03 04 00 65 c6"),
]


def test_crc_check_value() -> None:
    assert crc16_ccitt(b"123456789") == 0x29B1  # the catalogued CRC-16/CCITT-FALSE check
    assert crc16_ccitt(b"") == 0xFFFF


def test_crc_matches_stdlib_and_continues() -> None:
    data = bytes(range(256)) * 3
    assert crc16_ccitt(data) == binascii.crc_hqx(data, 0xFFFF)
    assert crc16_ccitt(data[100:], crc16_ccitt(data[:100])) == crc16_ccitt(data)


@pytest.mark.parametrize(("frame", "wire"), GOLDEN)
def test_golden_frames(frame: Frame, wire: str) -> None:
    assert encode_frame(frame).hex(" ") == wire
    assert decode_frame(bytes.fromhex(wire)) == frame


def test_round_trip_every_length() -> None:
    for length in (0, 1, 17, MAX_PAYLOAD):
        frame = Frame(254, 255, Opcode.STATUS_REPLY, bytes(i & 0xFF for i in range(length)))
        wire = encode_frame(frame)
        assert len(wire) == frame.size == 9 + length
        assert decode_frame(wire) == frame


def test_every_single_bit_flip_is_detected() -> None:
    wire = bytearray(bytes.fromhex(GOLDEN[1][1]))
    for index in range(len(wire)):
        for bit in range(8):
            bad = bytearray(wire)
            bad[index] ^= 1 << bit
            with pytest.raises(FrameError):
                decode_frame(bytes(bad))


@pytest.mark.parametrize(
    ("wire", "message"),
    [
        ("a5 5a 01", "too short"),
        ("5a a5 01 06 01 01 00 98 c5", "sync"),
        ("a5 5a 02 06 01 01 00 98 c5", "version"),
        ("a5 5a 01 06 01 01 05 98 c5", "length"),
        ("a5 5a 01 06 01 01 00 98 c6", "CRC mismatch"),
    ],
)
def test_decode_errors_say_why(wire: str, message: str) -> None:
    with pytest.raises(FrameError, match=message):
        decode_frame(bytes.fromhex(wire))


def test_frame_rejects_oversized_fields() -> None:
    with pytest.raises(FrameError):
        Frame(256, 0, 1)
    with pytest.raises(FrameError):
        Frame(1, 0, 1, bytes(MAX_PAYLOAD + 1))


def test_decoder_resyncs_after_noise_and_bad_crc() -> None:
    good = [encode_frame(f) for f, _ in GOLDEN]
    corrupt = bytearray(good[1])
    corrupt[9] ^= 0x10
    stream = b"\x00\xa5\x13" + good[0] + bytes(corrupt) + b"\xa5" + good[2] + good[3]
    decoder = FrameDecoder()
    frames: list[Frame] = []
    for i in range(0, len(stream), 3):  # arrives in small chunks
        frames += decoder.feed(stream[i : i + 3])
    assert frames == [GOLDEN[0][0], GOLDEN[2][0], GOLDEN[3][0]]
    assert decoder.errors >= 2


def test_decoder_keeps_partial_frames() -> None:
    wire = encode_frame(GOLDEN[1][0])
    decoder = FrameDecoder()
    assert decoder.feed(wire[:5]) == []
    assert decoder.feed(wire[5:]) == [GOLDEN[1][0]]
    assert decoder.errors == 0
