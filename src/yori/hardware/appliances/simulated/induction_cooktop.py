"""Simulated induction cooktop with a pan: open-loop power or a PI hold on pan temperature."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import (
    CommandRefused,
    SimulatedModule,
    Timer,
    register_module,
)
from yori.hardware.appliances.simulated.thermal import AMBIENT, OVER_TEMPERATURE_MARGIN
from yori.hardware.appliances.status import ModuleError, StatusValue

__all__ = ["SimulatedInductionCooktop"]


@register_module
class SimulatedInductionCooktop(SimulatedModule):
    """A 1.5 kg pan (C = 750 J/K, k = 4 W/K) on a 3.5 kW coil at 90 % efficiency.

    ``heat`` applies a fixed power; ``hold`` runs a PI loop (kp = 150 W/K, ki = 10 W/(K s))
    on the pan temperature. No pan on the coil, no heat: ``hold`` and ``heat`` are refused.
    """

    type_name = "induction_cooktop"
    capacity: ClassVar[float] = 750.0
    loss: ClassVar[float] = 4.0
    max_power: ClassVar[float] = 3500.0
    efficiency: ClassVar[float] = 0.9
    kp: ClassVar[float] = 150.0
    ki: ClassVar[float] = 10.0
    band: ClassVar[float] = 5.0

    def __init__(self, module_id: int | None = None) -> None:
        super().__init__(module_id)
        self.temperature = AMBIENT
        self.ambient = AMBIENT
        self.pan_present = True
        """World state: a pan sits on the coil (the simulation may lift it)."""
        self.power_command = 0.0
        self.setpoint = 0.0
        self.power = 0.0
        self._integral = 0.0
        self.timer = Timer()
        self.max_setpoint = float(self.kind.commands["hold"].params["setpoint"].maximum or 0.0)

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command in ("heat", "hold") and not self.pan_present:
            raise CommandRefused("no pan on the coil", NackReason.REFUSED)
        if command == "heat":
            self.power_command, self.setpoint = float(params["power"]), 0.0
        elif command == "hold":
            self.power_command, self.setpoint = 0.0, float(params["setpoint"])
            self._integral = 0.0
        elif command == "start_timer":
            self.timer.start(float(params["duration"]))
        elif command == "off":
            self.stop_all()

    def integrate(self, dt: float) -> None:
        if not self.pan_present or self.error & ModuleError.OVER_TEMPERATURE:
            self.power = 0.0
        elif self.setpoint > 0.0:
            error = self.setpoint - self.temperature
            unclamped = self.kp * error + self.ki * self._integral
            self.power = min(max(unclamped, 0.0), self.max_power)
            if 0.0 < unclamped < self.max_power:  # anti-windup: integrate only when unsaturated
                self._integral += error * dt
        else:
            self.power = self.power_command
        if self.pan_present:
            net = self.efficiency * self.power - self.loss * (self.temperature - self.ambient)
            self.temperature += net * dt / self.capacity
            if self.temperature > self.max_setpoint + OVER_TEMPERATURE_MARGIN + 50.0:
                self.error |= ModuleError.OVER_TEMPERATURE
        self.timer.step(dt)

    def values(self) -> dict[str, StatusValue]:
        return {
            "temperature": self.temperature,
            "setpoint": self.setpoint,
            "heater_power": self.power,
            "at_temperature": self.setpoint > 0.0
            and abs(self.temperature - self.setpoint) <= self.band,
            "timer_remaining": self.timer.remaining,
            "timer_done": self.timer.done,
            "pan_present": self.pan_present,
            "ready": True,
        }

    def stop_all(self) -> None:
        self.power_command = self.setpoint = self.power = self._integral = 0.0
        self.timer.cancel()
