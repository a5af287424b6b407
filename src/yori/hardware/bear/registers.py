"""The BEAR register model: configuration and status banks, types, units, defaults, limits.

Addresses, names and types follow Westwood's public PyBEAR control table. Values travel as four
little-endian bytes, either ``u32`` or IEEE-754 ``f32``. The configuration bank lives in flash
and is volatile until ``SAVE_CFG``; the status bank is RAM. Defaults and limits marked
"assumption" are ours (BEAR does not publish them).

Mode semantics (which goal register a mode honours)::

    mode 0 torque    -> goal_iq
    mode 1 velocity  -> goal_velocity
    mode 2 position  -> goal_position
    mode 3 force     -> goal_position, goal_velocity, goal_iq (PD + feed-forward,
                        gains p_gain_force / d_gain_force)
"""

from __future__ import annotations

import enum
import struct
from dataclasses import dataclass
from typing import Literal

from yori.exceptions import UnknownNameError

__all__ = [
    "ALIASES",
    "CONFIG",
    "CONFIG_BY_ADDRESS",
    "ERROR_NAMES",
    "MODE_GOALS",
    "STATUS",
    "STATUS_BY_ADDRESS",
    "Bank",
    "ErrorBit",
    "Mode",
    "Register",
    "TorqueEnable",
    "by_address",
    "decode_value",
    "encode_value",
    "error_bits",
    "lookup",
]

DType = Literal["u32", "f32"]


class Bank(enum.Enum):
    """Which register bank: configuration (flash) or status (RAM)."""

    CONFIG = "cfg"
    STATUS = "stat"


class Mode(enum.IntEnum):
    """BEAR operating modes (config register ``mode``)."""

    TORQUE = 0
    VELOCITY = 1
    POSITION = 2
    FORCE = 3


class TorqueEnable(enum.IntEnum):
    """Values of status register ``torque_enable``."""

    OFF = 0
    ON = 1
    ERROR = 2
    DAMPING = 3


class ErrorBit(enum.IntFlag):
    """The error byte on every reply. Bit 7 is always set by the firmware."""

    COMM = 0x01
    OVERHEAT = 0x02
    ABSOLUTE_POSITION = 0x04
    WATCHDOG_ESTOP = 0x08
    JOINT_LIMIT = 0x10
    HARDWARE = 0x20
    INIT = 0x40
    ALWAYS = 0x80


#: Human names of the error bits (for fault reasons).
ERROR_NAMES: dict[ErrorBit, str] = {
    ErrorBit.COMM: "communication warning",
    ErrorBit.OVERHEAT: "overheat warning",
    ErrorBit.ABSOLUTE_POSITION: "absolute position error",
    ErrorBit.WATCHDOG_ESTOP: "watchdog / E-stop",
    ErrorBit.JOINT_LIMIT: "joint limit",
    ErrorBit.HARDWARE: "hardware fault",
    ErrorBit.INIT: "initialisation error",
}


def error_bits(error: int) -> list[ErrorBit]:
    """The set fault bits (0-6) of an error byte, lowest first."""
    return [bit for bit in ERROR_NAMES if error & bit]


@dataclass(frozen=True)
class Register:
    """One BEAR register."""

    name: str
    bank: Bank
    address: int
    dtype: DType
    unit: str
    default: float
    minimum: float | None = None
    maximum: float | None = None
    writable: bool = True
    description: str = ""

    def encode(self, value: float) -> bytes:
        """Four little-endian bytes of ``value`` in this register's type."""
        return encode_value(self.dtype, value)

    def decode(self, raw: bytes) -> float:
        """The value of four little-endian bytes."""
        return decode_value(self.dtype, raw)

    def in_range(self, value: float) -> bool:
        """Whether ``value`` lies within the register's documented range."""
        lo_ok = self.minimum is None or value >= self.minimum
        hi_ok = self.maximum is None or value <= self.maximum
        return lo_ok and hi_ok


def encode_value(dtype: DType, value: float) -> bytes:
    """Pack a register value: ``u32`` (rounded, must be 0..2^32-1) or ``f32``."""
    if dtype == "u32":
        return struct.pack("<I", round(value) & 0xFFFFFFFF)
    return struct.pack("<f", float(value))


def decode_value(dtype: DType, raw: bytes) -> float:
    """Unpack four little-endian bytes as ``u32`` or ``f32``."""
    if dtype == "u32":
        return float(struct.unpack("<I", bytes(raw[:4]))[0])
    return float(struct.unpack("<f", bytes(raw[:4]))[0])


def _cfg(
    address: int, name: str, dtype: DType, unit: str, default: float, **kw: object
) -> Register:
    return Register(name, Bank.CONFIG, address, dtype, unit, default, **kw)  # type: ignore[arg-type]


def _st(address: int, name: str, dtype: DType, unit: str, default: float, **kw: object) -> Register:
    return Register(name, Bank.STATUS, address, dtype, unit, default, **kw)  # type: ignore[arg-type]


_PID = {
    "id": "d-axis current",
    "iq": "q-axis current",
    "velocity": "velocity",
    "position": "position",
}

CONFIG: tuple[Register, ...] = (
    _cfg(0x00, "id", "u32", "", 1, minimum=0, maximum=0xFC, description="bus id"),
    _cfg(0x01, "mode", "u32", "", 0, minimum=0, maximum=3, description="operating mode 0-3"),
    _cfg(0x02, "baudrate", "u32", "Mbit/s", 8, minimum=1, maximum=8, description="RS-485 rate"),
    _cfg(0x03, "homing_offset", "f32", "rad", 0.0, description="added to the encoder angle"),
    *(
        _cfg(
            0x04 + 3 * i + j,
            f"{g}_gain_{loop}",
            "f32",
            "",
            0.0,
            minimum=0.0,
            description=f"{g.upper()} gain of the {_PID[loop]} loop",
        )
        for i, loop in enumerate(("id", "iq", "velocity", "position"))
        for j, g in enumerate(("p", "i", "d"))
    ),
    _cfg(0x10, "p_gain_force", "f32", "A/rad", 0.0, minimum=0.0, description="mode 3 spring"),
    _cfg(0x11, "i_gain_force", "f32", "A/(rad s)", 0.0, minimum=0.0, description="mode 3 I"),
    _cfg(0x12, "d_gain_force", "f32", "A s/rad", 0.0, minimum=0.0, description="mode 3 damper"),
    _cfg(0x13, "limit_acc_max", "f32", "rad/s^2", 100.0, minimum=0.0, description="assumption"),
    _cfg(
        0x14,
        "limit_i_max",
        "f32",
        "A",
        20.0,
        minimum=0.0,
        maximum=100.0,
        description="goal_iq above this is ignored; output current is clamped to it",
    ),
    _cfg(0x15, "limit_velocity_max", "f32", "rad/s", 6.0, minimum=0.0, maximum=60.0),
    _cfg(0x16, "limit_position_min", "f32", "rad", -3.14159, description="mode 2 only"),
    _cfg(0x17, "limit_position_max", "f32", "rad", 3.14159, description="mode 2 only"),
    _cfg(0x18, "min_voltage", "f32", "V", 9.0, minimum=0.0, maximum=60.0),
    _cfg(0x19, "max_voltage", "f32", "V", 50.4, minimum=0.0, maximum=60.0),
    _cfg(0x1A, "watchdog_timeout", "u32", "us", 0, minimum=0, description="0 = off; mode 0 only"),
    _cfg(
        0x1B,
        "temp_limit_low",
        "f32",
        "degC",
        80.0,
        minimum=0.0,
        maximum=150.0,
        description="overheat warning (error bit 1)",
    ),
    _cfg(
        0x1C,
        "temp_limit_high",
        "f32",
        "degC",
        100.0,
        minimum=0.0,
        maximum=150.0,
        description="torque off, torque_enable = 2",
    ),
)

STATUS: tuple[Register, ...] = (
    _st(
        0x00,
        "torque_enable",
        "u32",
        "",
        0,
        minimum=0,
        maximum=3,
        description="0 off, 1 on, 2 error, 3 damping / E-stop",
    ),
    _st(0x01, "homing_complete", "u32", "", 0, minimum=0, maximum=1),
    _st(0x02, "goal_id", "f32", "A", 0.0),
    _st(0x03, "goal_iq", "f32", "A", 0.0, description="modes 0 and 3 (feed-forward)"),
    _st(0x04, "goal_velocity", "f32", "rad/s", 0.0, description="modes 1 and 3"),
    _st(0x05, "goal_position", "f32", "rad", 0.0, description="modes 2 and 3"),
    _st(0x06, "present_id", "f32", "A", 0.0, writable=False),
    _st(0x07, "present_iq", "f32", "A", 0.0, writable=False),
    _st(0x08, "present_velocity", "f32", "rad/s", 0.0, writable=False),
    _st(0x09, "present_position", "f32", "rad", 0.0, writable=False),
    _st(0x0A, "input_voltage", "f32", "V", 48.0, writable=False),
    _st(0x0B, "winding_temperature", "f32", "degC", 25.0, writable=False),
    _st(0x0C, "powerstage_temperature", "f32", "degC", 25.0, writable=False),
    _st(0x0D, "ic_temperature", "f32", "degC", 25.0, writable=False),
)

#: Which goal registers each mode honours (the others are stored but have no effect).
MODE_GOALS: dict[Mode, tuple[str, ...]] = {
    Mode.TORQUE: ("goal_iq",),
    Mode.VELOCITY: ("goal_velocity",),
    Mode.POSITION: ("goal_position",),
    Mode.FORCE: ("goal_position", "goal_velocity", "goal_iq"),
}

#: Names used by firmware releases and SDK helpers for the same registers.
ALIASES: dict[str, str] = {
    "goal_current": "goal_iq",
    "present_current": "present_iq",
    "goal_torque": "goal_iq",
    "p_gain_direct_force": "p_gain_force",
    "i_gain_direct_force": "i_gain_force",
    "d_gain_direct_force": "d_gain_force",
    "limit_iq_max": "limit_i_max",
    "limit_current_max": "limit_i_max",
    "limit_vel_max": "limit_velocity_max",
    "min_position": "limit_position_min",
    "max_position": "limit_position_max",
    "winding_temp": "winding_temperature",
    "powerstage_temp": "powerstage_temperature",
    "ic_temp": "ic_temperature",
    "temperature": "winding_temperature",
    "voltage": "input_voltage",
}

_BY_NAME: dict[str, Register] = {r.name: r for r in (*CONFIG, *STATUS)}
CONFIG_BY_ADDRESS: dict[int, Register] = {r.address: r for r in CONFIG}
STATUS_BY_ADDRESS: dict[int, Register] = {r.address: r for r in STATUS}


def lookup(name: str) -> Register:
    """The register called ``name`` (or a firmware alias of it); lists the choices if unknown."""
    key = name.strip().lower()
    key = ALIASES.get(key, key)
    try:
        return _BY_NAME[key]
    except KeyError:
        raise UnknownNameError("BEAR register", name, [*_BY_NAME, *ALIASES]) from None


def by_address(bank: Bank, address: int) -> Register | None:
    """The register at ``address`` in ``bank``, or None."""
    table = CONFIG_BY_ADDRESS if bank is Bank.CONFIG else STATUS_BY_ADDRESS
    return table.get(address)
