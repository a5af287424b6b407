"""Simulated convection oven: 3.5 kW, motorised door; an open door multiplies the losses."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import CommandRefused, register_module
from yori.hardware.appliances.simulated.thermal import ThermostatModule
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedConvectionOven"]


@register_module
class SimulatedConvectionOven(ThermostatModule):
    """Cavity, racks and walls lumped: C = 12 kJ/K, k = 6 W/K closed, +60 W/K with the door open.

    20 -> 180 degC in about 10 min.
    """

    type_name = "convection_oven"
    capacity = 12000.0
    loss = 6.0
    rated_power = 3500.0
    door_loss: ClassVar[float] = 60.0
    door_time: ClassVar[float] = 3.0

    def __init__(self, module_id: int | None = None) -> None:
        super().__init__(module_id)
        self.door_open = False
        self._target_open = False

    def apply_other(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command not in ("open_door", "close_door"):
            raise NotImplementedError(command)
        if self.motion.running:
            raise CommandRefused("door is still moving", NackReason.BUSY)
        opening = command == "open_door"
        if opening != self.door_open:
            self._target_open = opening
            self.motion.start(self.door_time)

    def load_heat(self, dt: float) -> float:
        del dt
        return self.door_loss * (self.temperature - self.ambient) if self.door_open else 0.0

    def integrate(self, dt: float) -> None:
        was_moving = self.motion.running
        super().integrate(dt)
        if was_moving and not self.motion.running:
            self.door_open = self._target_open

    def extra_values(self) -> dict[str, StatusValue]:
        return {"door_open": self.door_open}

    def stop_all(self) -> None:
        super().stop_all()
        self.motion.cancel()
