"""Framing of the appliance bus (seed Fig. 3.4): one host, many modules, one at a time by ID.

Every packet, host to module and module to host, is one frame (multi-byte fields little-endian,
except the CRC, which is sent high byte first)::

    offset  size  field
    0       2     sync        0xA5 0x5A
    2       1     version     PROTOCOL_VERSION (1)
    3       1     module_id   1..254 (0 and 255 reserved)
    4       1     seq         0..255, chosen by the host, echoed by the module
    5       1     opcode      see Opcode; a reply is request | 0x80, or NACK
    6       1     length      N, payload bytes (0..MAX_PAYLOAD)
    7       N     payload
    7+N     2     crc         CRC-16/CCITT-FALSE over bytes 2 .. 6+N (version .. payload)

A module answers only frames addressed to its ID, with the same ``seq``. The host matches a
reply by (module_id, seq, opcode) and drops anything else; :class:`FrameDecoder` resynchronises
on the sync bytes after noise or a bad CRC. The encoders here are pure: the same bytes come
out for the same frame, which the golden tests pin down byte for byte.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from yori.exceptions import HardwareError
from yori.hardware.appliances.crc import crc16_ccitt

__all__ = [
    "HEADER_SIZE",
    "MAX_PAYLOAD",
    "PROTOCOL_VERSION",
    "SYNC",
    "Frame",
    "FrameDecoder",
    "FrameError",
    "NackReason",
    "Opcode",
    "decode_frame",
    "encode_frame",
]

SYNC = b"\xa5\x5a"
PROTOCOL_VERSION = 1
HEADER_SIZE = 7
CRC_SIZE = 2
MAX_PAYLOAD = 240
REPLY_BIT = 0x80


class Opcode(enum.IntEnum):
    """Frame opcodes. Requests come from the host; replies set bit 7 (``request | 0x80``)."""

    PING = 0x01
    """Who are you? Reply payload: u8 appliance type code, u8 protocol version."""
    STATUS = 0x02
    """Report status. Reply payload: u8 error byte, f32 per status field in catalog order."""
    COMMAND = 0x03
    """Run a command. Payload: u8 command index, f32 per parameter in catalog order."""
    RESET = 0x04
    """Clear latched module errors and stop all actuators. Empty payload both ways."""
    PING_REPLY = 0x81
    STATUS_REPLY = 0x82
    COMMAND_ACK = 0x83
    """Command accepted. Payload: u8 command index."""
    RESET_REPLY = 0x84
    NACK = 0xEE
    """Refused. Payload: u8 request opcode, u8 NackReason, u8 detail (param index), ASCII why."""

    @property
    def is_request(self) -> bool:
        return self in (Opcode.PING, Opcode.STATUS, Opcode.COMMAND, Opcode.RESET)

    def reply(self) -> Opcode:
        """The positive reply opcode to this request."""
        return Opcode(self | REPLY_BIT)


class NackReason(enum.IntEnum):
    """Why a module refused a request (second byte of a NACK payload)."""

    UNKNOWN_OPCODE = 1
    BAD_LENGTH = 2
    UNKNOWN_COMMAND = 3
    OUT_OF_RANGE = 4
    """A parameter outside the catalog range; detail = parameter index."""
    REFUSED = 5
    """Valid but impossible now (not enough stock, no pan on the coil...)."""
    BUSY = 6
    """A motion of the module is still running."""


class FrameError(HardwareError):
    """Bytes that are not a valid frame (bad sync, version, length or CRC)."""


@dataclass(frozen=True)
class Frame:
    """One decoded frame."""

    module_id: int
    seq: int
    opcode: int
    payload: bytes = b""

    def __post_init__(self) -> None:
        if not 0 <= self.module_id <= 0xFF or not 0 <= self.seq <= 0xFF:
            raise FrameError(f"module_id and seq must be bytes, got {self.module_id}, {self.seq}")
        if not 0 <= self.opcode <= 0xFF:
            raise FrameError(f"opcode must be a byte, got {self.opcode}")
        if len(self.payload) > MAX_PAYLOAD:
            raise FrameError(f"payload of {len(self.payload)} bytes exceeds {MAX_PAYLOAD}")

    @property
    def size(self) -> int:
        """Bytes on the wire."""
        return HEADER_SIZE + len(self.payload) + CRC_SIZE


def encode_frame(frame: Frame) -> bytes:
    """The bytes of ``frame`` on the wire (pure)."""
    body = bytes(
        (PROTOCOL_VERSION, frame.module_id, frame.seq, frame.opcode, len(frame.payload))
    ) + bytes(frame.payload)
    return SYNC + body + crc16_ccitt(body).to_bytes(2, "big")


def decode_frame(data: bytes) -> Frame:
    """Decode exactly one frame from ``data`` or raise :class:`FrameError` saying why."""
    if len(data) < HEADER_SIZE + CRC_SIZE:
        raise FrameError(f"frame too short: {len(data)} bytes")
    if data[:2] != SYNC:
        raise FrameError(f"bad sync bytes {data[:2].hex(' ')}, expected {SYNC.hex(' ')}")
    if data[2] != PROTOCOL_VERSION:
        raise FrameError(f"protocol version {data[2]} (this host speaks {PROTOCOL_VERSION})")
    length = data[6]
    if length > MAX_PAYLOAD or len(data) != HEADER_SIZE + length + CRC_SIZE:
        raise FrameError(f"length byte {length} does not match a {len(data)}-byte frame")
    body = data[2 : HEADER_SIZE + length]
    got = int.from_bytes(data[HEADER_SIZE + length :], "big")
    want = crc16_ccitt(body)
    if got != want:
        raise FrameError(f"CRC mismatch: frame says {got:04X}, bytes give {want:04X}")
    return Frame(data[3], data[4], data[5], bytes(data[HEADER_SIZE : HEADER_SIZE + length]))


class FrameDecoder:
    """Incremental decoder: feed it bytes as they arrive, get whole valid frames back.

    Noise before a sync, bad versions, impossible lengths and CRC errors are skipped (and
    counted in ``errors``); decoding resumes at the next sync pattern.
    """

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.errors = 0

    def reset(self) -> None:
        """Forget buffered bytes (the error count stays)."""
        self._buffer.clear()

    def feed(self, data: bytes) -> list[Frame]:
        """Append ``data``; return every complete valid frame now in the buffer."""
        self._buffer.extend(data)
        frames: list[Frame] = []
        buf = self._buffer
        while True:
            start = buf.find(SYNC)
            if start < 0:
                # keep a trailing first sync byte, it may start the next frame
                keep = 1 if buf.endswith(SYNC[:1]) else 0
                if len(buf) > keep:
                    self.errors += 1
                    del buf[: len(buf) - keep]
                return frames
            if start > 0:
                self.errors += 1
                del buf[:start]
            if len(buf) < HEADER_SIZE:
                return frames
            length = buf[6]
            if buf[2] != PROTOCOL_VERSION or length > MAX_PAYLOAD:
                self.errors += 1
                del buf[:1]
                continue
            total = HEADER_SIZE + length + CRC_SIZE
            if len(buf) < total:
                return frames
            try:
                frames.append(decode_frame(bytes(buf[:total])))
            except FrameError:
                self.errors += 1
                del buf[:1]
                continue
            del buf[:total]
