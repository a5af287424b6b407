"""Payloads of the appliance bus, encoded and decoded against the catalog (pure functions).

=================  =========================================================================
request / reply    payload
=================  =========================================================================
PING               (empty)
PING_REPLY         u8 type code (TYPE_CODES), u8 protocol version
STATUS             (empty)
STATUS_REPLY       u8 error byte (ModuleError), then f32 LE per status field in catalog order
                   (booleans 0.0/1.0, choices as their index)
COMMAND            u8 command index in the type's catalog order, then f32 LE per parameter in
                   catalog order (SI; a choice as its index); every parameter is sent
COMMAND_ACK        u8 command index
RESET / _REPLY     (empty)
NACK               u8 request opcode, u8 NackReason, u8 detail (parameter index, else 0xFF),
                   then optional ASCII text saying why
=================  =========================================================================
"""

from __future__ import annotations

import math
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from yori.exceptions import HardwareError
from yori.hardware.appliances.catalog import CATALOG, Dimension, ParamValue, appliance_type
from yori.hardware.appliances.protocol import MAX_PAYLOAD, PROTOCOL_VERSION, NackReason, Opcode
from yori.hardware.appliances.status import ModuleError, StatusValue

__all__ = [
    "TYPE_CODES",
    "Nack",
    "PayloadError",
    "decode_command",
    "decode_nack",
    "decode_ping_reply",
    "decode_status",
    "encode_command",
    "encode_nack",
    "encode_ping_reply",
    "encode_status",
    "type_name_of",
]

TYPE_CODES: Mapping[str, int] = MappingProxyType(
    {name: index + 1 for index, name in enumerate(CATALOG)}
)
"""The type code a module reports in its PING reply (catalog order, from 1)."""

_FLOAT_TOLERANCE = 1e-6  # relative; f32 rounding of a value at a range limit


class PayloadError(HardwareError):
    """A payload that does not fit the catalog; ``reason``/``detail`` go into a NACK."""

    def __init__(self, message: str, reason: NackReason, detail: int = 0xFF) -> None:
        super().__init__(message)
        self.reason = reason
        self.detail = detail


@dataclass(frozen=True)
class Nack:
    """A decoded NACK payload."""

    opcode: int
    reason: NackReason
    detail: int
    text: str = ""


def type_name_of(code: int) -> str:
    """The appliance type name of a PING type code."""
    for name, value in TYPE_CODES.items():
        if value == code:
            return name
    raise PayloadError(f"unknown appliance type code {code}", NackReason.BAD_LENGTH)


def _floats(data: bytes, count: int, what: str) -> tuple[float, ...]:
    if len(data) != 4 * count:
        raise PayloadError(
            f"{what}: expected {count} f32 values ({4 * count} bytes), got {len(data)} bytes",
            NackReason.BAD_LENGTH,
        )
    return struct.unpack(f"<{count}f", data)


def encode_command(type_name: str, command: str, params: Mapping[str, object]) -> bytes:
    """COMMAND payload; ``params`` are validated (and defaults filled) against the catalog."""
    kind = appliance_type(type_name)
    spec = kind.command(command)
    resolved = kind.validate(command, params)
    index = list(kind.commands).index(command)
    floats = [spec.params[name].encode(value) for name, value in resolved.items()]
    return bytes((index,)) + struct.pack(f"<{len(floats)}f", *floats)


def decode_command(type_name: str, payload: bytes) -> tuple[str, dict[str, ParamValue]]:
    """(command, params) of a COMMAND payload, checked like the firmware does.

    Raises :class:`PayloadError` whose ``reason`` says which NACK to send.
    """
    kind = appliance_type(type_name)
    if not payload:
        raise PayloadError("empty COMMAND payload", NackReason.BAD_LENGTH)
    names = list(kind.commands)
    if payload[0] >= len(names):
        raise PayloadError(
            f"{type_name}: command index {payload[0]} (has {len(names)})",
            NackReason.UNKNOWN_COMMAND,
        )
    spec = kind.commands[names[payload[0]]]
    raw = _floats(payload[1:], len(spec.params), f"{type_name}.{spec.name}")
    params: dict[str, ParamValue] = {}
    for index, (param, value) in enumerate(zip(spec.params.values(), raw, strict=True)):
        if param.dimension is Dimension.CHOICE:
            if not (value.is_integer() and 0 <= value < len(param.choices)):
                raise PayloadError(
                    f"{param.name}: choice index {value}", NackReason.OUT_OF_RANGE, index
                )
            params[param.name] = param.choices[int(value)]
            continue
        lo = -math.inf if param.minimum is None else param.minimum
        hi = math.inf if param.maximum is None else param.maximum
        slack_lo = abs(lo) * _FLOAT_TOLERANCE if math.isfinite(lo) else 0.0
        slack_hi = abs(hi) * _FLOAT_TOLERANCE if math.isfinite(hi) else 0.0
        if not (math.isfinite(value) and lo - slack_lo <= value <= hi + slack_hi):
            raise PayloadError(
                f"{type_name}.{spec.name}: {param.name} = {value} outside {lo}..{hi}",
                NackReason.OUT_OF_RANGE,
                index,
            )
        params[param.name] = min(max(float(value), lo), hi)
    return spec.name, params


def encode_status(
    type_name: str, error: ModuleError | int, values: Mapping[str, StatusValue]
) -> bytes:
    """STATUS_REPLY payload; ``values`` must hold every status field of the type."""
    kind = appliance_type(type_name)
    error = int(error)
    if error & ~int(ModuleError.ANY):
        error |= int(ModuleError.ANY)
    floats: list[float] = []
    for name, spec in kind.status.items():
        value = values[name]
        if spec.dimension is Dimension.CHOICE:
            floats.append(float(spec.choices.index(str(value))))
        else:
            floats.append(float(value))
    return bytes((error,)) + struct.pack(f"<{len(floats)}f", *floats)


def decode_status(type_name: str, payload: bytes) -> tuple[ModuleError, dict[str, StatusValue]]:
    """(error byte, values) of a STATUS_REPLY payload."""
    kind = appliance_type(type_name)
    if not payload:
        raise PayloadError("empty STATUS_REPLY payload", NackReason.BAD_LENGTH)
    raw = _floats(payload[1:], len(kind.status), f"{type_name} status")
    values: dict[str, StatusValue] = {}
    for spec, value in zip(kind.status.values(), raw, strict=True):
        if spec.dimension is Dimension.BOOLEAN:
            values[spec.name] = value != 0.0
        elif spec.dimension is Dimension.CHOICE:
            index = round(value)
            values[spec.name] = spec.choices[index] if 0 <= index < len(spec.choices) else ""
        else:
            values[spec.name] = float(value)
    return ModuleError(payload[0]), values


def encode_ping_reply(type_name: str) -> bytes:
    """PING_REPLY payload of a module of ``type_name``."""
    return bytes((TYPE_CODES[type_name], PROTOCOL_VERSION))


def decode_ping_reply(payload: bytes) -> tuple[int, int]:
    """(type code, protocol version) of a PING_REPLY payload."""
    if len(payload) != 2:
        raise PayloadError(f"PING_REPLY of {len(payload)} bytes (want 2)", NackReason.BAD_LENGTH)
    return payload[0], payload[1]


def encode_nack(
    opcode: Opcode | int, reason: NackReason, detail: int = 0xFF, text: str = ""
) -> bytes:
    """NACK payload, with an optional ASCII explanation (truncated to fit a frame)."""
    words = text.encode("ascii", "replace")[: MAX_PAYLOAD - 3]
    return bytes((int(opcode), int(reason), detail & 0xFF)) + words


def decode_nack(payload: bytes) -> Nack:
    """A decoded NACK payload."""
    if len(payload) < 3:
        raise PayloadError(f"NACK of {len(payload)} bytes (want 3+)", NackReason.BAD_LENGTH)
    try:
        reason = NackReason(payload[1])
    except ValueError:
        raise PayloadError(f"unknown NACK reason {payload[1]}", NackReason.BAD_LENGTH) from None
    return Nack(payload[0], reason, payload[2], payload[3:].decode("ascii", "replace"))
