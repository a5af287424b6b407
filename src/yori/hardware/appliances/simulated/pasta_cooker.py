"""Simulated pasta cooker: 12 L of water, 6 kW heater, basket lift; water never exceeds 100 degC."""

from __future__ import annotations

from yori.hardware.appliances.simulated.basket import BasketBath
from yori.hardware.appliances.simulated.module import register_module
from yori.hardware.appliances.simulated.thermal import BOILING, LATENT_HEAT, FoodLoad
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedPastaCooker"]

WATER_HEAT_CAPACITY = 4186.0
"""J/(kg K)."""
VESSEL_HEAT_CAPACITY = 3000.0
"""J/K."""


@register_module
class SimulatedPastaCooker(BasketBath):
    """Water bath: at 100 degC extra heat boils water off instead of raising the temperature.

    20 -> 100 degC takes about 12 min (12 kg of water, 6 kW, 8 W/K losses).
    """

    type_name = "pasta_cooker"
    capacity = 12.0 * WATER_HEAT_CAPACITY + VESSEL_HEAT_CAPACITY
    loss = 8.0
    rated_power = 6000.0
    band = 2.0

    def __init__(
        self,
        module_id: int | None = None,
        temperature: float | None = None,
        default_load: FoodLoad | None = None,
    ) -> None:
        super().__init__(module_id, temperature, default_load)
        self.water = 12.0
        """kg of water left in the cooker."""
        self.boiling = False

    def keeps_boiling(self) -> bool:
        return self.setpoint >= BOILING - 0.01  # 100 degC means: keep it at a rolling boil

    def after_step(self, dt: float, net_power: float) -> None:
        if self.temperature >= BOILING:
            excess = (self.temperature - BOILING) * self.capacity  # J above boiling
            self.water = max(self.water - excess / LATENT_HEAT, 0.0)
            self.temperature = BOILING
            self.boiling = net_power > 0.0
        else:
            self.boiling = False

    def extra_values(self) -> dict[str, StatusValue]:
        out = super().extra_values()
        out["boiling"] = self.boiling
        return out
