"""An emulated BEAR: the firmware's register machine and control laws, no bus, no physics.

Rules modelled (BEAR SDK manual, REFERENCE.md):

- the configuration bank is volatile until ``SAVE_CFG``; :meth:`power_cycle` reloads flash;
- a goal above its limit is *ignored*, not clamped (goal_iq vs limit_i_max, goal_velocity vs
  limit_velocity_max, goal_position vs limit_position_min/max in mode 2); mode 3 enforces no
  position or velocity limit; the output current saturates at limit_i_max;
- modes 0 torque, 1 velocity, 2 position, 3 force (PD + feed-forward, force gains);
- torque_enable 0 off, 1 on, 2 error (overheat; only 0 clears it), 3 damping / E-stop;
- the watchdog (``watchdog_timeout`` us) trips to damping in mode 0 only unless
  ``watchdog_all_modes``; it sets error bit 3, as an E-stop does;
- a first-order winding temperature model: warning (bit 1) at temp_limit_low, torque off and
  torque_enable = 2 at temp_limit_high;
- the error byte always has bit 7 set.
"""

from __future__ import annotations

from dataclasses import dataclass

from yori.hardware.bear.registers import (
    CONFIG,
    STATUS,
    Bank,
    ErrorBit,
    Mode,
    Register,
    TorqueEnable,
    by_address,
    lookup,
)

__all__ = ["FIRMWARE_VERSION", "BearFirmware", "ThermalModel", "WriteResult"]

# Register addresses used on the hot path (see registers.py).
_MODE, _HOMING, _PV, _PP, _DP = 0x01, 0x03, 0x0A, 0x0D, 0x0F
_PF, _DF, _IMAX, _VMAX, _PMIN, _PMAX = 0x10, 0x12, 0x14, 0x15, 0x16, 0x17
_WATCHDOG, _TLOW, _THIGH = 0x1A, 0x1B, 0x1C
_TE, _GIQ, _GV, _GP, _IQ, _V, _P, _VIN = 0x00, 0x03, 0x04, 0x05, 0x07, 0x08, 0x09, 0x0A
_ALWAYS, _OVERHEAT, _ESTOP, _LIMIT = 0x80, 0x02, 0x08, 0x10

FIRMWARE_VERSION: tuple[int, int, int] = (1, 2, 0)
#: Damping gain of torque_enable = 3 when d_gain_force is zero, A s/rad (assumption).
DEFAULT_DAMPING = 2.0


@dataclass
class ThermalModel:
    """Winding temperature: ``C dT/dt = R i^2 + extra_heat - (T - T_amb) / R_th`` (assumption)."""

    temperature: float = 25.0
    ambient: float = 25.0
    resistance: float = 0.2  # ohm, phase winding
    thermal_resistance: float = 2.0  # K/W winding -> ambient
    capacity: float = 30.0  # J/K
    extra_heat: float = 0.0  # W, for fault injection

    def step(self, iq: float, dt: float) -> None:
        power = self.resistance * iq * iq + self.extra_heat
        loss = (self.temperature - self.ambient) / self.thermal_resistance
        self.temperature += dt * (power - loss) / self.capacity


class WriteResult:
    """Outcome of a register write: the value read back, or a NAK reason."""

    OK = 0
    UNKNOWN = 1
    READ_ONLY = 2


class BearFirmware:
    """One BEAR actuator's firmware state."""

    def __init__(
        self,
        bear_id: int,
        *,
        config: dict[str, float] | None = None,
        supply_voltage: float = 48.0,
        watchdog_all_modes: bool = False,
        version: tuple[int, int, int] = FIRMWARE_VERSION,
    ) -> None:
        self.version = version
        self.watchdog_all_modes = watchdog_all_modes
        self.supply_voltage = supply_voltage
        self.thermal = ThermalModel()
        flash = {r.address: float(r.default) for r in CONFIG}
        flash[lookup("id").address] = float(bear_id)
        for name, value in (config or {}).items():
            flash[lookup(name).address] = float(value)
        self.flash = flash
        self.power_cycle()

    # ---- lifecycle -------------------------------------------------------------------------
    def power_cycle(self) -> None:
        """Reboot: configuration from flash, status to defaults, torque off."""
        self.cfg: dict[int, float] = dict(self.flash)
        self.stat: dict[int, float] = {r.address: float(r.default) for r in STATUS}
        self.bear_id = int(self.flash[0x00])
        self.flags = 0
        self.since_command = 0.0
        self.stat[0x0A] = self.supply_voltage

    def save(self) -> None:
        """SAVE_CFG: the configuration bank becomes the flash contents."""
        self.flash = dict(self.cfg)

    # ---- registers -------------------------------------------------------------------------
    def c(self, name: str) -> float:
        """Configuration value by name."""
        return self.cfg[lookup(name).address]

    def s(self, name: str) -> float:
        """Status value by name."""
        return self.stat[lookup(name).address]

    @property
    def mode(self) -> Mode:
        return Mode(int(self.cfg[0x01]) & 0x3)

    @property
    def torque_enable(self) -> TorqueEnable:
        return TorqueEnable(int(self.stat[0x00]))

    @property
    def error(self) -> int:
        """The error byte (bit 7 always set)."""
        flags = int(self.flags) | _ALWAYS
        if self.thermal.temperature >= self.cfg[_TLOW]:
            flags |= _OVERHEAT
        return flags & 0xFF

    def read(self, bank: Bank, address: int) -> tuple[Register, float] | None:
        """(register, value) or None for an unknown address."""
        reg = by_address(bank, address)
        if reg is None:
            return None
        table = self.cfg if bank is Bank.CONFIG else self.stat
        return reg, table[address]

    def write(self, bank: Bank, address: int, value: float) -> int:
        """Apply one register write with the firmware's rules; a :class:`WriteResult` code."""
        reg = by_address(bank, address)
        if reg is None:
            return WriteResult.UNKNOWN
        if not reg.writable:
            return WriteResult.READ_ONLY
        if bank is Bank.CONFIG:
            if reg.name == "mode" and self.torque_enable != TorqueEnable.OFF:
                return WriteResult.OK  # mode changes only with torque off: ignored
            if reg.in_range(value):
                self.cfg[address] = float(value)
            return WriteResult.OK
        if reg.name == "torque_enable":
            self.set_torque_enable(int(value))
        elif reg.name.startswith("goal_"):
            self._write_goal(reg.name, value)
            self.since_command = 0.0
        elif reg.in_range(value):
            self.stat[address] = float(value)
        return WriteResult.OK

    def _write_goal(self, name: str, value: float) -> None:
        """Goals over a limit are ignored, not clamped."""
        cfg = self.cfg
        mode = int(cfg[_MODE]) & 0x3
        if name == "goal_iq":
            if abs(value) <= cfg[_IMAX]:
                self.stat[_GIQ] = float(value)
        elif name == "goal_velocity":
            if mode == Mode.FORCE or abs(value) <= cfg[_VMAX]:
                self.stat[_GV] = float(value)
        elif name == "goal_position":
            if mode == Mode.POSITION and not cfg[_PMIN] <= value <= cfg[_PMAX]:
                self.flags |= _LIMIT
            else:
                self.stat[_GP] = float(value)
        else:
            self.stat[lookup(name).address] = float(value)

    def set_torque_enable(self, value: int) -> None:
        """0 off (clears E-stop/watchdog), 1 on, 3 damping (E-stop); 2 is firmware-only."""
        current = self.torque_enable
        if value == TorqueEnable.OFF:
            self.stat[0x00] = 0.0
            self.flags &= ~(ErrorBit.WATCHDOG_ESTOP | ErrorBit.JOINT_LIMIT)
        elif value == TorqueEnable.ON:
            if current in (TorqueEnable.OFF, TorqueEnable.ON):
                self.stat[0x00] = 1.0
                self.since_command = 0.0
        elif value == TorqueEnable.DAMPING:
            if current != TorqueEnable.ERROR:
                self.stat[0x00] = 3.0
            self.flags |= ErrorBit.WATCHDOG_ESTOP

    def set_position(self, position: float) -> None:
        """SET_POSI: shift homing_offset so that present_position reads ``position``."""
        raw = self.stat[0x09] - self.cfg[0x03]
        self.cfg[0x03] = position - raw
        self.stat[0x09] = position

    def realtime(
        self, position: float, velocity: float, iq: float, kp: float | None, kd: float | None
    ) -> None:
        """A realtime command frame: force gains (if sent) then the three goals."""
        if kp is not None and kp >= 0.0:
            self.cfg[_PF] = float(kp)
        if kd is not None and kd >= 0.0:
            self.cfg[_DF] = float(kd)
        self._write_goal("goal_position", position)
        self._write_goal("goal_velocity", velocity)
        self._write_goal("goal_iq", iq)
        self.since_command = 0.0

    def heartbeat(self) -> None:
        """Any host frame feeds the watchdog."""
        self.since_command = 0.0

    # ---- control ---------------------------------------------------------------------------
    def output_current(self) -> float:
        """The q-axis current the firmware drives now (A), from mode, goals and state."""
        te = int(self.stat[_TE])
        cfg, st = self.cfg, self.stat
        q, dq = st[_P], st[_V]
        i_max = cfg[_IMAX]
        mode = int(cfg[_MODE]) & 0x3
        if te in (TorqueEnable.OFF, TorqueEnable.ERROR):
            iq = 0.0
        elif te == TorqueEnable.DAMPING:
            iq = -(cfg[_DF] or DEFAULT_DAMPING) * dq
        elif mode == Mode.TORQUE:
            iq = st[_GIQ]
        elif mode == Mode.VELOCITY:
            iq = cfg[_PV] * (st[_GV] - dq)
        elif mode == Mode.POSITION:
            iq = cfg[_PP] * (st[_GP] - q) - cfg[_DP] * dq
        else:
            iq = st[_GIQ] + cfg[_PF] * (st[_GP] - q) + cfg[_DF] * (st[_GV] - dq)
        return max(-i_max, min(i_max, iq))

    def sense(self, q: float, dq: float, iq: float, dt: float) -> None:
        """After a physics step: present state, thermal model, watchdog, overheat."""
        st, cfg = self.stat, self.cfg
        st[_P] = q + cfg[_HOMING]
        st[_V] = dq
        st[_IQ] = iq
        th = self.thermal
        th.step(iq, dt)
        t, amb = th.temperature, th.ambient
        st[0x0B] = t
        st[0x0C] = amb + 0.5 * (t - amb)
        st[0x0D] = amb + 0.2 * (t - amb)
        st[_VIN] = self.supply_voltage
        if t >= cfg[_THIGH]:
            st[_TE] = float(TorqueEnable.ERROR)
        self.since_command += dt
        timeout = cfg[_WATCHDOG] * 1e-6
        watched = self.watchdog_all_modes or (int(cfg[_MODE]) & 0x3) == Mode.TORQUE
        if timeout > 0 and watched and st[_TE] == TorqueEnable.ON and self.since_command > timeout:
            st[_TE] = float(TorqueEnable.DAMPING)
            self.flags |= _ESTOP
