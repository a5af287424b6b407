"""Simulated salamander broiler: a light radiant element, 3 kW, heats in about 6 min."""

from __future__ import annotations

from yori.hardware.appliances.simulated.module import register_module
from yori.hardware.appliances.simulated.thermal import ThermostatModule

__all__ = ["SimulatedSalamanderBroiler"]


@register_module
class SimulatedSalamanderBroiler(ThermostatModule):
    """Element and reflector lumped: C = 4 kJ/K, k = 5 W/K; 20 -> 245 degC in about 6 min."""

    type_name = "salamander_broiler"
    capacity = 4000.0
    loss = 5.0
    rated_power = 3000.0
