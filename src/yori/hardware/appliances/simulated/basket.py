"""A heated bath with a motorised basket lift (deep fryer, pasta cooker): :class:`BasketBath`."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import CommandRefused
from yori.hardware.appliances.simulated.thermal import FoodLoad, ThermostatModule
from yori.hardware.appliances.status import StatusValue

__all__ = ["BasketBath"]


class BasketBath(ThermostatModule):
    """Thermostat bath whose basket lift takes ``lift_time`` to go down or up.

    Food put in the basket (:meth:`load_basket`, a world event of the simulation) exchanges heat
    with the bath while the basket is down. ``default_load`` (if given) is what a basket
    lowered empty holds, so a dry run without world events still sees the temperature drop.
    """

    lift_time: ClassVar[float] = 2.0

    def __init__(
        self,
        module_id: int | None = None,
        temperature: float | None = None,
        default_load: FoodLoad | None = None,
    ) -> None:
        if temperature is None:
            super().__init__(module_id)
        else:
            super().__init__(module_id, temperature)
        self.basket_down = False
        self._target_down = False
        self.load: FoodLoad | None = None
        self.default_load = default_load

    def load_basket(self, food: FoodLoad | None) -> None:
        """Put ``food`` into the basket (None empties it)."""
        self.load = food

    def apply_other(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command not in ("lower_basket", "raise_basket"):
            raise NotImplementedError(command)
        if self.motion.running:
            raise CommandRefused("basket lift is still moving", NackReason.BUSY)
        down = command == "lower_basket"
        if down == self.basket_down:
            return
        if down and self.load is None and self.default_load is not None:
            self.load = dataclasses.replace(self.default_load)  # a fresh copy each time
        self._target_down = down
        self.motion.start(self.lift_time)

    def integrate(self, dt: float) -> None:
        was_moving = self.motion.running
        super().integrate(dt)
        if was_moving and not self.motion.running:
            self.basket_down = self._target_down

    def load_heat(self, dt: float) -> float:
        if self.basket_down and self.load is not None:
            return self.load.exchange(self.temperature, dt)
        return 0.0

    def extra_values(self) -> dict[str, StatusValue]:
        return {"basket_down": self.basket_down}

    def stop_all(self) -> None:
        super().stop_all()
        self.motion.cancel()
