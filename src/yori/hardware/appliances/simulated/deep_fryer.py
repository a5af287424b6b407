"""Simulated deep fryer: 8 L of oil, 3.2 kW heater, thermostat, basket lift."""

from __future__ import annotations

from yori.hardware.appliances.simulated.basket import BasketBath
from yori.hardware.appliances.simulated.module import register_module

__all__ = ["SimulatedDeepFryer"]

OIL_MASS = 7.4
"""kg: 8 L of frying oil at about 0.92 kg/L."""
OIL_HEAT_CAPACITY = 2000.0
"""J/(kg K), vegetable oil."""
VESSEL_HEAT_CAPACITY = 1500.0
"""J/K: about 3 kg of stainless steel pan and element."""


@register_module
class SimulatedDeepFryer(BasketBath):
    """Countertop fryer: 20 -> 180 degC in about 14 min (C = 16.3 kJ/K, P = 3.2 kW, k = 2.5 W/K).

    Steady losses at 180 degC are about 400 W; frozen fries drop the oil by some 20-30 K.
    """

    type_name = "deep_fryer"
    capacity = OIL_MASS * OIL_HEAT_CAPACITY + VESSEL_HEAT_CAPACITY
    loss = 2.5
    rated_power = 3200.0
