"""Simulated kitchen modules that answer on the appliance bus like their microcontrollers.

Importing this package registers one simulated model per catalog type in
:data:`SIMULATED_MODULES`; :meth:`SimulatedBus.kitchen` puts one of each on a bus.
"""

from __future__ import annotations

from yori.hardware.appliances.simulated.bus import BusStats, SimulatedBus
from yori.hardware.appliances.simulated.convection_oven import SimulatedConvectionOven
from yori.hardware.appliances.simulated.deep_fryer import SimulatedDeepFryer
from yori.hardware.appliances.simulated.fixtures import (
    SimulatedDishTrolley,
    SimulatedStorageShelf,
    SimulatedToolRack,
)
from yori.hardware.appliances.simulated.food_processor import SimulatedFoodProcessor
from yori.hardware.appliances.simulated.induction_cooktop import SimulatedInductionCooktop
from yori.hardware.appliances.simulated.kitchen import SimulatedKitchen
from yori.hardware.appliances.simulated.module import (
    SIMULATED_MODULES,
    CommandRefused,
    SimulatedModule,
    Timer,
    register_module,
)
from yori.hardware.appliances.simulated.pasta_cooker import SimulatedPastaCooker
from yori.hardware.appliances.simulated.rotating_pot import SimulatedRotatingPot
from yori.hardware.appliances.simulated.salamander_broiler import SimulatedSalamanderBroiler
from yori.hardware.appliances.simulated.spice_dispenser import SimulatedSpiceDispenser
from yori.hardware.appliances.simulated.thermal import AMBIENT, FoodLoad, ThermostatModule

__all__ = [
    "AMBIENT",
    "SIMULATED_MODULES",
    "BusStats",
    "CommandRefused",
    "FoodLoad",
    "SimulatedBus",
    "SimulatedConvectionOven",
    "SimulatedDeepFryer",
    "SimulatedDishTrolley",
    "SimulatedFoodProcessor",
    "SimulatedInductionCooktop",
    "SimulatedKitchen",
    "SimulatedModule",
    "SimulatedPastaCooker",
    "SimulatedRotatingPot",
    "SimulatedSalamanderBroiler",
    "SimulatedSpiceDispenser",
    "SimulatedStorageShelf",
    "SimulatedToolRack",
    "ThermostatModule",
    "Timer",
    "register_module",
]
