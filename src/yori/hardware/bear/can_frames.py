"""YORI's CAN / CAN-FD frame layout for BEAR actuators (layout version 1), pure functions.

BEAR has no public CAN framing; this one keeps BEAR's registers, modes, units and error byte.
Every ``make_*`` function returns a :class:`CanFrame` value (moteus style) and touches no bus;
:func:`parse_frame` turns a received frame back into a typed value.

Arbitration id (11-bit standard id, so the same ids work on classic CAN and CAN-FD)::

    id = function << 8 | bear_id          function 0..7, bear_id 0..254 (0xFE broadcast)

Lower ids win arbitration, so NMT (enable / E-stop) has the highest priority. All multi-byte
fields are little-endian. Realtime frames are 16 bytes (CAN-FD); register, NMT and heartbeat
frames fit in 8 bytes (classic CAN). See docs/hardware.md for the tables.
"""

from __future__ import annotations

import enum
import struct
from dataclasses import dataclass
from typing import TYPE_CHECKING

from yori.exceptions import HardwareError, InvalidInputError

if TYPE_CHECKING:
    from yori.hardware.bear.can_parse import Decoded

__all__ = [
    "BROADCAST",
    "LAYOUT_VERSION",
    "VALID_FD_LENGTHS",
    "CanFrame",
    "FrameError",
    "Function",
    "Heartbeat",
    "HeartbeatReply",
    "NmtCommand",
    "RealtimeCommand",
    "RealtimeReply",
    "RegisterOp",
    "RegisterReply",
    "RegisterRequest",
    "arbitration_id",
    "make_heartbeat",
    "make_heartbeat_reply",
    "make_nmt",
    "make_realtime_command",
    "make_realtime_reply",
    "make_register_reply",
    "make_register_request",
    "pad_fd",
    "parse_frame",
    "split_id",
]

LAYOUT_VERSION = 1
BROADCAST = 0xFE
VALID_FD_LENGTHS: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)

# Fixed-point scales (value = raw * scale).
POSITION_SCALE = 1e-6  # rad, i32
VELOCITY_SCALE = 1e-3  # rad/s, i16
CURRENT_SCALE = 1e-2  # A, i16
KP_SCALE = 1e-2  # A/rad, u16
KD_SCALE = 1e-3  # A s/rad, u16
VOLTAGE_SCALE = 1e-2  # V, u16

FLAG_GAINS = 0x01
NAK = 0x80


class Function(enum.IntEnum):
    """The function field (bits 10..8) of the arbitration id."""

    NMT = 0
    RT_COMMAND = 1
    RT_REPLY = 2
    REG_REQUEST = 3
    REG_REPLY = 4
    HEARTBEAT = 5
    HEARTBEAT_REPLY = 6


class RegisterOp(enum.IntEnum):
    """Register request opcodes: the RS-485 instruction codes."""

    PING = 0x01
    READ_STAT = 0x02
    WRITE_STAT = 0x03
    READ_CFG = 0x04
    WRITE_CFG = 0x05
    SAVE_CFG = 0x06


class FrameError(HardwareError):
    """A frame that does not follow the layout (length, version, function)."""


@dataclass(frozen=True)
class CanFrame:
    """One frame as it goes on the wire."""

    arbitration_id: int
    data: bytes
    is_fd: bool = True

    def hex(self) -> str:
        """candump style ``ID#DATA``."""
        return f"{self.arbitration_id:03X}#{self.data.hex().upper()}"


def arbitration_id(function: Function, bear_id: int) -> int:
    """``function << 8 | bear_id``."""
    if not 0 <= bear_id <= 0xFE:
        raise InvalidInputError(f"BEAR id {bear_id} outside 0..254")
    return (int(function) << 8) | bear_id


def split_id(arb_id: int) -> tuple[Function, int]:
    """(function, bear_id) of an arbitration id."""
    try:
        return Function(arb_id >> 8), arb_id & 0xFF
    except ValueError:
        raise FrameError(f"arbitration id {arb_id:#05x}: unknown function {arb_id >> 8}") from None


def pad_fd(data: bytes) -> bytes:
    """Zero-pad to the next valid CAN-FD length (python-can's ``check=True`` does not)."""
    for n in VALID_FD_LENGTHS:
        if n >= len(data):
            return bytes(data) + bytes(n - len(data))
    raise InvalidInputError(f"{len(data)} bytes exceed the CAN-FD maximum of 64")


def _sat(value: float, scale: float, lo: int, hi: int) -> int:
    return max(lo, min(hi, round(value / scale)))


def _i32(v: float, s: float) -> int:
    return _sat(v, s, -(2**31), 2**31 - 1)


def _i16(v: float, s: float) -> int:
    return _sat(v, s, -(2**15), 2**15 - 1)


def _u16(v: float, s: float) -> int:
    return _sat(v, s, 0, 2**16 - 1)


def _state_byte(torque_enable: int, mode: int) -> int:
    return (LAYOUT_VERSION << 4) | ((mode & 0x3) << 2) | (torque_enable & 0x3)


@dataclass(frozen=True)
class RealtimeCommand:
    """Host -> node, every tick: mode-3 goals (BEAR units) and optional force gains."""

    bear_id: int
    seq: int
    position: float
    velocity: float
    iq: float
    kp: float | None = None
    kd: float | None = None


_RT_CMD = struct.Struct("<BBihhHHxx")  # 16 bytes
_RT_REPLY = struct.Struct("<BBBBihhHxx")  # 16 bytes


def make_realtime_command(
    bear_id: int,
    seq: int,
    position: float,
    velocity: float,
    iq: float,
    kp: float | None = None,
    kd: float | None = None,
) -> CanFrame:
    """Realtime command: goal_position / goal_velocity / goal_iq, and p/d_gain_force if given.

    Values outside a field's range saturate (the driver clamps to the limits before this).
    """
    gains = kp is not None or kd is not None
    data = _RT_CMD.pack(
        seq & 0xFF,
        (LAYOUT_VERSION << 4) | (FLAG_GAINS if gains else 0),
        _i32(position, POSITION_SCALE),
        _i16(velocity, VELOCITY_SCALE),
        _i16(iq, CURRENT_SCALE),
        _u16(kp or 0.0, KP_SCALE),
        _u16(kd or 0.0, KD_SCALE),
    )
    return CanFrame(arbitration_id(Function.RT_COMMAND, bear_id), data)


@dataclass(frozen=True)
class RealtimeReply:
    """Node -> host, answering a realtime command: the present state."""

    bear_id: int
    seq: int
    error: int
    torque_enable: int
    mode: int
    temperature: float
    position: float
    velocity: float
    iq: float
    voltage: float


def make_realtime_reply(
    bear_id: int,
    seq: int,
    error: int,
    torque_enable: int,
    mode: int,
    temperature: float,
    position: float,
    velocity: float,
    iq: float,
    voltage: float,
) -> CanFrame:
    """Realtime reply (what the firmware sends)."""
    data = _RT_REPLY.pack(
        seq & 0xFF,
        error & 0xFF,
        _state_byte(torque_enable, mode),
        max(0, min(255, round(temperature))),
        _i32(position, POSITION_SCALE),
        _i16(velocity, VELOCITY_SCALE),
        _i16(iq, CURRENT_SCALE),
        _u16(voltage, VOLTAGE_SCALE),
    )
    return CanFrame(arbitration_id(Function.RT_REPLY, bear_id), data)


@dataclass(frozen=True)
class RegisterRequest:
    """Host -> node: ping, read, write or save one register; ``tag`` is echoed."""

    bear_id: int
    op: RegisterOp
    address: int
    tag: int
    raw: bytes = bytes(4)


@dataclass(frozen=True)
class RegisterReply:
    """Node -> host: every request is answered; writes echo the value read back after writing.

    ``nak`` is set when the node refused the request (unknown register, read-only); then ``raw``
    holds the reason code (1 unknown address, 2 read-only, 3 bad opcode).
    """

    bear_id: int
    op: RegisterOp
    address: int
    tag: int
    error: int
    raw: bytes
    nak: bool = False


def make_register_request(
    bear_id: int, op: RegisterOp, address: int = 0, tag: int = 0, raw: bytes = bytes(4)
) -> CanFrame:
    """Register request (8 bytes): op, address, tag, layout version, value."""
    if len(raw) != 4:
        raise InvalidInputError("register values are 4 bytes")
    data = bytes([int(op), address & 0xFF, tag & 0xFF, LAYOUT_VERSION]) + bytes(raw)
    return CanFrame(arbitration_id(Function.REG_REQUEST, bear_id), data, is_fd=False)


def make_register_reply(
    bear_id: int,
    op: RegisterOp,
    address: int,
    tag: int,
    error: int,
    raw: bytes,
    nak: bool = False,
) -> CanFrame:
    """Register reply (8 bytes): op (bit 7 = NAK), address, tag, error byte, value."""
    head = bytes([int(op) | (NAK if nak else 0), address & 0xFF, tag & 0xFF, error & 0xFF])
    return CanFrame(arbitration_id(Function.REG_REPLY, bear_id), head + bytes(raw), is_fd=False)


@dataclass(frozen=True)
class NmtCommand:
    """Enable / disable / damping (E-stop) for one node or all (``bear_id`` = 0xFE)."""

    bear_id: int
    torque_enable: int


def make_nmt(torque_enable: int, bear_id: int = BROADCAST) -> CanFrame:
    """NMT frame: sets ``torque_enable`` (0 off, 1 on, 3 damping / E-stop). No reply."""
    if torque_enable not in (0, 1, 3):
        raise InvalidInputError(f"NMT torque_enable must be 0, 1 or 3, not {torque_enable}")
    data = bytes([torque_enable, LAYOUT_VERSION])
    return CanFrame(arbitration_id(Function.NMT, bear_id), data, is_fd=False)


@dataclass(frozen=True)
class Heartbeat:
    """Host -> node(s): proof of life for the node's watchdog."""

    bear_id: int
    counter: int


@dataclass(frozen=True)
class HeartbeatReply:
    """Node -> host: slow status (error, enable state, mode, temperature, voltage)."""

    bear_id: int
    counter: int
    error: int
    torque_enable: int
    mode: int
    temperature: float
    voltage: float


def make_heartbeat(counter: int, bear_id: int = BROADCAST) -> CanFrame:
    """Heartbeat (4 bytes): version, counter u16, 0."""
    data = struct.pack("<BHx", LAYOUT_VERSION, counter & 0xFFFF)
    return CanFrame(arbitration_id(Function.HEARTBEAT, bear_id), data, is_fd=False)


def make_heartbeat_reply(
    bear_id: int,
    counter: int,
    error: int,
    torque_enable: int,
    mode: int,
    temperature: float,
    voltage: float,
) -> CanFrame:
    """Heartbeat reply (8 bytes): version, counter, error, state byte, temperature, voltage."""
    data = struct.pack(
        "<BHBBBH",
        LAYOUT_VERSION,
        counter & 0xFFFF,
        error & 0xFF,
        _state_byte(torque_enable, mode),
        max(0, min(255, round(temperature))),
        _u16(voltage, VOLTAGE_SCALE),
    )
    return CanFrame(arbitration_id(Function.HEARTBEAT_REPLY, bear_id), data, is_fd=False)


def parse_frame(arb_id: int, data: bytes) -> Decoded:
    """Decode a frame; raises :class:`FrameError` if it breaks the layout (see can_parse)."""
    from yori.hardware.bear.can_parse import parse_frame as parse

    return parse(arb_id, data)
