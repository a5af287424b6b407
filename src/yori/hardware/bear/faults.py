"""What the BEAR driver treats as a fault, the thresholds, and the per-node checks.

Every check returns :class:`~yori.hardware.backend.BackendFault` values; the driver turns the
first one into a safe stop of its bus (damping, then disable) and a fault event. The list and
the reaction are documented in docs/hardware.md.
"""

from __future__ import annotations

import enum
from collections import deque
from dataclasses import dataclass, field

from yori.exceptions import HardwareError
from yori.hardware.backend import BackendFault
from yori.hardware.bear.can_frames import RealtimeReply
from yori.hardware.bear.registers import ERROR_NAMES, TorqueEnable, error_bits

__all__ = [
    "BearFaultError",
    "BearStartupError",
    "FaultCode",
    "FaultLimits",
    "NodeLimits",
    "NodeMonitor",
    "fault",
]


class FaultCode(enum.StrEnum):
    """Stable fault codes (``BackendFault.code``)."""

    REPLY_TIMEOUT = "reply_timeout"
    MISSING_REPLIES = "missing_replies"
    STALE_REPLY = "stale_reply"
    DUPLICATE_REPLY = "duplicate_reply"
    CORRUPT_FRAME = "corrupt_frame"
    ID_CONFLICT = "id_conflict"
    NO_NODE = "no_node"
    FIRMWARE = "firmware"
    CONFIG_NOT_APPLIED = "config_not_applied"
    ENABLE_MISMATCH = "enable_mismatch"
    MODE_MISMATCH = "mode_mismatch"
    ERROR_BIT = "error_bit"
    OVER_TEMPERATURE = "over_temperature"
    OVER_CURRENT = "over_current"
    POSITION_LIMIT = "position_limit"
    VELOCITY_LIMIT = "velocity_limit"
    VOLTAGE = "voltage"
    TRACKING_ERROR = "tracking_error"
    LOOP_OVERRUN = "loop_overrun"
    CAN_ERROR_FRAME = "can_error_frame"
    BUS_OFF = "bus_off"
    NOTIFIER_DEAD = "notifier_dead"
    LISTENER_ERROR = "listener_error"
    STOP_REQUESTED = "stop_requested"


class BearFaultError(HardwareError):
    """A BEAR bus fault, raised where a caller must not continue (e.g. CLI writes)."""


class BearStartupError(BearFaultError):
    """Start-up of a bus failed (node missing, config not applied, enable failed)."""


def fault(code: FaultCode, reason: str, joint: str | None = None, **details: float) -> BackendFault:
    """A fault event."""
    return BackendFault(joint=joint, reason=reason, code=str(code), details=dict(details))


@dataclass(frozen=True)
class FaultLimits:
    """Host-side thresholds (ticks are control periods)."""

    max_consecutive_misses: int = 3
    """A node missing this many replies in a row is a fault (3 ms at 1 kHz)."""
    miss_window: int = 100
    max_window_misses: int = 10
    """More missed replies than this on a bus within ``miss_window`` ticks is a fault."""
    temperature: float = 75.0
    """Winding temperature, degC (below the firmware's 80 degC warning)."""
    voltage_min: float = 20.0
    voltage_max: float = 52.0
    position_margin: float = 0.02
    """rad beyond the joint limits before the host faults (mode 3 enforces none)."""
    velocity_margin: float = 1.1
    """Fault above this factor of the velocity limit."""
    tracking_error: float = 0.25
    tracking_ticks: int = 50
    overcurrent_ticks: int = 20
    """Consecutive ticks with a clamped current command before the host faults."""
    max_period: float | None = 0.01
    """Seconds between cycles counted as an overrun (None: off, e.g. emulated time)."""
    overrun_ticks: int = 3
    max_error_frames: int = 0
    """CAN error frames tolerated within ``miss_window`` ticks."""
    damping_ticks: int = 500
    """Ticks of damping before torque off."""
    damping_gain: float = 1.5
    """d_gain_force during damping, A s/rad."""


@dataclass(frozen=True)
class NodeLimits:
    """One joint's limits as the host enforces them (BEAR units where marked)."""

    lower: float
    upper: float
    velocity: float
    current: float
    """A; the host clamps goal_iq to this (BEAR ignores goals above limit_i_max)."""


@dataclass
class NodeMonitor:
    """Per-node counters for the checks that need history."""

    joint: str
    limits: NodeLimits
    consecutive_misses: int = 0
    saturated_ticks: int = 0
    tracking_ticks: int = 0
    misses: deque[int] = field(default_factory=lambda: deque(maxlen=1000))

    def missed(self, fl: FaultLimits) -> list[BackendFault]:
        """Called when this node's reply did not arrive this tick."""
        self.consecutive_misses += 1
        if self.consecutive_misses >= fl.max_consecutive_misses:
            return [
                fault(
                    FaultCode.REPLY_TIMEOUT,
                    f"{self.joint}: no reply for {self.consecutive_misses} ticks",
                    self.joint,
                    ticks=self.consecutive_misses,
                )
            ]
        return []

    def saturation(self, saturated: bool, fl: FaultLimits, iq: float) -> list[BackendFault]:
        """Called every tick with whether the current command had to be clamped."""
        self.saturated_ticks = self.saturated_ticks + 1 if saturated else 0
        if self.saturated_ticks >= fl.overcurrent_ticks:
            return [
                fault(
                    FaultCode.OVER_CURRENT,
                    f"{self.joint}: current command {iq:.2f} A over the limit "
                    f"{self.limits.current:.2f} A for {self.saturated_ticks} ticks",
                    self.joint,
                    iq=iq,
                    limit=self.limits.current,
                )
            ]
        return []

    def check(
        self, r: RealtimeReply, fl: FaultLimits, q_target: float | None
    ) -> list[BackendFault]:
        """Checks of one realtime reply while the bus runs (mode 3, enabled), in the order of
        the firmware's fault list: the node's status, its readings' ranges, the tracking."""
        self.consecutive_misses = 0
        out = _status_faults(self.joint, r)
        out += _range_faults(self.joint, self.limits, r, fl)
        out += self._tracking(r, fl, q_target)
        return out

    def _tracking(
        self, r: RealtimeReply, fl: FaultLimits, q_target: float | None
    ) -> list[BackendFault]:
        """TRACKING_ERROR once the position has been off its target for ``fl.tracking_ticks``."""
        j = self.joint
        if q_target is None or abs(q_target - r.position) <= fl.tracking_error:
            self.tracking_ticks = 0
            return []
        self.tracking_ticks += 1
        if self.tracking_ticks < fl.tracking_ticks:
            return []
        return [
            fault(
                FaultCode.TRACKING_ERROR,
                f"{j}: tracking error "
                f"{q_target - r.position:.3f} rad for {self.tracking_ticks} ticks",
                j,
                error=q_target - r.position,
            )
        ]


def _status_faults(j: str, r: RealtimeReply) -> list[BackendFault]:
    """Faults of a reply's status: its error byte (bit 7 set, no error bits), torque enabled,
    mode 3."""
    out: list[BackendFault] = []
    if not r.error & 0x80:
        out.append(fault(FaultCode.CORRUPT_FRAME, f"{j}: error byte {r.error:#04x} lacks bit 7", j))
    bits = error_bits(r.error) if r.error & 0x7F else []
    if bits:
        names = ", ".join(ERROR_NAMES[b] for b in bits)
        out.append(
            fault(
                FaultCode.ERROR_BIT, f"{j}: error byte {r.error:#04x} ({names})", j, error=r.error
            )
        )
    if r.torque_enable != TorqueEnable.ON:
        name = TorqueEnable(r.torque_enable).name.lower()
        out.append(
            fault(
                FaultCode.ENABLE_MISMATCH,
                f"{j}: torque_enable is {name}",
                j,
                torque_enable=r.torque_enable,
            )
        )
    if r.mode != 3:
        out.append(fault(FaultCode.MODE_MISMATCH, f"{j}: mode {r.mode}, expected 3", j))
    return out


def _range_faults(j: str, lim: NodeLimits, r: RealtimeReply, fl: FaultLimits) -> list[BackendFault]:
    """Faults of a reply's readings out of range: temperature, supply voltage, position,
    velocity."""
    out: list[BackendFault] = []
    if r.temperature >= fl.temperature:
        out.append(
            fault(
                FaultCode.OVER_TEMPERATURE,
                f"{j}: winding {r.temperature:.0f} degC >= {fl.temperature:.0f}",
                j,
                temperature=r.temperature,
            )
        )
    if not fl.voltage_min <= r.voltage <= fl.voltage_max:
        window = f"[{fl.voltage_min}, {fl.voltage_max}]"
        out.append(
            fault(
                FaultCode.VOLTAGE,
                f"{j}: supply {r.voltage:.1f} V outside {window}",
                j,
                voltage=r.voltage,
            )
        )
    m = fl.position_margin
    if not lim.lower - m <= r.position <= lim.upper + m:
        out.append(
            fault(
                FaultCode.POSITION_LIMIT,
                f"{j}: position {r.position:.3f} rad past [{lim.lower:.3f}, {lim.upper:.3f}]",
                j,
                q=r.position,
            )
        )
    if abs(r.velocity) > lim.velocity * fl.velocity_margin:
        out.append(
            fault(
                FaultCode.VELOCITY_LIMIT,
                f"{j}: velocity {r.velocity:.2f} rad/s over {lim.velocity:.2f}",
                j,
                dq=r.velocity,
            )
        )
    return out
