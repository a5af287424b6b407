"""Decoding of YORI CAN layout v1 frames (the inverse of the ``make_*`` functions)."""

from __future__ import annotations

import struct
from typing import TypeAlias

from yori.hardware.bear.can_frames import (
    _RT_CMD,
    _RT_REPLY,
    CURRENT_SCALE,
    FLAG_GAINS,
    KD_SCALE,
    KP_SCALE,
    LAYOUT_VERSION,
    NAK,
    POSITION_SCALE,
    VELOCITY_SCALE,
    VOLTAGE_SCALE,
    FrameError,
    Function,
    Heartbeat,
    HeartbeatReply,
    NmtCommand,
    RealtimeCommand,
    RealtimeReply,
    RegisterOp,
    RegisterReply,
    RegisterRequest,
    split_id,
)

__all__ = ["Decoded", "parse_frame"]

Decoded: TypeAlias = (
    RealtimeCommand
    | RealtimeReply
    | RegisterRequest
    | RegisterReply
    | NmtCommand
    | Heartbeat
    | HeartbeatReply
)


def _need(data: bytes, n: int, what: str) -> None:
    if len(data) != n:
        raise FrameError(f"{what} frame has {len(data)} bytes, layout v{LAYOUT_VERSION} needs {n}")


def _version(version: int, what: str) -> None:
    if version != LAYOUT_VERSION:
        raise FrameError(f"{what} frame of layout version {version}, expected {LAYOUT_VERSION}")


def parse_frame(arb_id: int, data: bytes) -> Decoded:
    """Decode a frame; raises :class:`FrameError` if it breaks the layout."""
    function, node = split_id(arb_id)
    data = bytes(data)
    if function is Function.RT_COMMAND:
        _need(data, _RT_CMD.size, "realtime command")
        seq, flags, p, v, i, kp, kd = _RT_CMD.unpack(data)
        _version(flags >> 4, "realtime command")
        gains = bool(flags & FLAG_GAINS)
        return RealtimeCommand(
            node,
            seq,
            p * POSITION_SCALE,
            v * VELOCITY_SCALE,
            i * CURRENT_SCALE,
            kp * KP_SCALE if gains else None,
            kd * KD_SCALE if gains else None,
        )
    if function is Function.RT_REPLY:
        _need(data, _RT_REPLY.size, "realtime reply")
        seq, err, state, temp, p, v, i, volt = _RT_REPLY.unpack(data)
        _version(state >> 4, "realtime reply")
        return RealtimeReply(
            node,
            seq,
            err,
            state & 0x3,
            (state >> 2) & 0x3,
            float(temp),
            p * POSITION_SCALE,
            v * VELOCITY_SCALE,
            i * CURRENT_SCALE,
            volt * VOLTAGE_SCALE,
        )
    if function in (Function.REG_REQUEST, Function.REG_REPLY):
        _need(data, 8, "register")
        try:
            op = RegisterOp(data[0] & 0x7F)
        except ValueError:
            raise FrameError(f"register frame with unknown opcode {data[0]:#04x}") from None
        if function is Function.REG_REQUEST:
            _version(data[3], "register request")
            return RegisterRequest(node, op, data[1], data[2], data[4:8])
        return RegisterReply(node, op, data[1], data[2], data[3], data[4:8], bool(data[0] & NAK))
    if function is Function.NMT:
        _need(data, 2, "NMT")
        _version(data[1], "NMT")
        return NmtCommand(node, data[0])
    if function is Function.HEARTBEAT:
        _need(data, 4, "heartbeat")
        ver, counter = struct.unpack("<BHx", data)
        _version(ver, "heartbeat")
        return Heartbeat(node, counter)
    _need(data, 8, "heartbeat reply")
    ver, counter, err, state, temp, volt = struct.unpack("<BHBBBH", data)
    _version(ver, "heartbeat reply")
    return HeartbeatReply(
        node, counter, err, state & 0x3, (state >> 2) & 0x3, float(temp), volt * VOLTAGE_SCALE
    )
