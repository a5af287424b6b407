"""Lumped thermal models shared by the heated modules: :class:`ThermostatModule`, :class:`FoodLoad`.

One thermal body (oil, water, oven cavity, broiler element) of heat capacity ``C`` (J/K) with
losses ``k (T - T_ambient)`` (W) to the room, heated by an on/off thermostat of power ``P``::

    C dT/dt = P_heater - k (T - T_ambient) - Q_load

The thermostat switches on below ``setpoint - hysteresis`` and off at the setpoint. Above the
highest catalog setpoint + 20 K the module latches OVER_TEMPERATURE and cuts the heater.
A :class:`FoodLoad` in the bath takes ``Q_load = G (T - T_food)``; once the food core reaches
100 degC its water boils off, with the conductance shrinking with the remaining water (a
crust forms), which gives the drop-and-recover curve of a fryer after a cold basket goes in.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.simulated.module import SimulatedModule, Timer
from yori.hardware.appliances.status import ModuleError, StatusValue

__all__ = ["AMBIENT", "FoodLoad", "ThermostatModule"]

AMBIENT = 293.15
"""Room temperature, K (20 degC)."""
BOILING = 373.15
LATENT_HEAT = 2.257e6
"""Latent heat of vaporisation of water, J/kg."""
OVER_TEMPERATURE_MARGIN = 20.0


@dataclass
class FoodLoad:
    """Food in a basket: a second lumped body exchanging heat with the bath (mutable state)."""

    mass: float
    """kg."""
    heat_capacity: float
    """Effective specific heat up to 100 degC, J/(kg K) (includes thawing for frozen food)."""
    temperature: float
    """K."""
    water: float
    """Water that boils off once the food reaches 100 degC, kg (0 for food cooked in water)."""
    conductance: float
    """Bath-to-food heat transfer coefficient times area, W/K."""

    def __post_init__(self) -> None:
        self._water0 = max(self.water, 1e-9)

    @classmethod
    def frozen_fries(cls, mass: float = 0.5) -> FoodLoad:
        """Frozen fries at -18 degC; about 30 % of their mass is water that fries off."""
        return cls(mass, 5000.0, 255.15, 0.3 * mass, 300.0 * mass)

    @classmethod
    def chicken(cls, mass: float = 0.6) -> FoodLoad:
        """Chilled battered chicken at 4 degC."""
        return cls(mass, 3500.0, 277.15, 0.15 * mass, 200.0 * mass)

    @classmethod
    def dry_pasta(cls, mass: float = 0.5) -> FoodLoad:
        """Dry penne at room temperature (absorbs water, nothing boils off)."""
        return cls(mass, 1800.0, AMBIENT, 0.0, 200.0 * mass)

    def exchange(self, bath_temperature: float, dt: float) -> float:
        """Heat (W) drawn from the bath during ``dt``; updates the food's state."""
        if self.temperature < BOILING or self.water <= 0.0 or bath_temperature <= BOILING:
            q = self.conductance * (bath_temperature - self.temperature)
            self.temperature += q * dt / (self.mass * self.heat_capacity)
            if self.water > 0.0 and bath_temperature > BOILING:
                self.temperature = min(self.temperature, BOILING)
            return q
        q = self.conductance * (self.water / self._water0) * (bath_temperature - BOILING)
        self.water = max(self.water - q * dt / LATENT_HEAT, 0.0)
        return q


class ThermostatModule(SimulatedModule):
    """A heated module with a thermostat and a countdown timer (answers heat/off/start_timer)."""

    capacity: ClassVar[float]
    """Heat capacity of the body, J/K."""
    loss: ClassVar[float]
    """Loss coefficient to the room, W/K."""
    rated_power: ClassVar[float]
    """Heater power, W."""
    hysteresis: ClassVar[float] = 2.0
    band: ClassVar[float] = 5.0
    """at_temperature holds within this many kelvin of the setpoint."""

    def __init__(self, module_id: int | None = None, temperature: float = AMBIENT) -> None:
        super().__init__(module_id)
        self.temperature = float(temperature)
        self.ambient = AMBIENT
        self.setpoint = 0.0
        self.heater_on = False
        self.heater_failed = False
        """Fault injection: the heater delivers nothing (a blown element)."""
        self.timer = Timer()
        self.motion = Timer()
        """A running lift or door motion; the module is not ``ready`` while it runs."""
        heat = self.kind.commands["heat"].params["setpoint"]
        self.max_setpoint = float(heat.maximum or 0.0)

    # -- hooks for subclasses ---------------------------------------------------------------
    def load_heat(self, dt: float) -> float:
        """Heat (W) drawn by food, extra losses etc. during ``dt``; default none."""
        del dt
        return 0.0

    def keeps_boiling(self) -> bool:
        """True when the heater should stay on at the setpoint (a water bath set to boil)."""
        return False

    def after_step(self, dt: float, net_power: float) -> None:
        """Called after the temperature update (the pasta cooker clamps at boiling here)."""

    def apply_other(self, command: str, params: Mapping[str, ParamValue]) -> None:
        """Commands beyond heat/off/start_timer (basket, door)."""
        raise NotImplementedError(command)

    def extra_values(self) -> dict[str, StatusValue]:
        return {}

    # -- SimulatedModule --------------------------------------------------------------------
    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command == "heat":
            self.setpoint = float(params["setpoint"])
        elif command == "off":
            self.setpoint = 0.0
            self.heater_on = False
        elif command == "start_timer":
            self.timer.start(float(params["duration"]))
        else:
            self.apply_other(command, params)

    def heater_power(self) -> float:
        return self.rated_power if self.heater_on and not self.heater_failed else 0.0

    def integrate(self, dt: float) -> None:
        if (
            self.setpoint <= 0.0
            or self.error & ModuleError.OVER_TEMPERATURE
            or (self.temperature >= self.setpoint and not self.keeps_boiling())
        ):
            self.heater_on = False
        elif self.temperature < self.setpoint - self.hysteresis:
            self.heater_on = True
        net = (
            self.heater_power() - self.loss * (self.temperature - self.ambient) - self.load_heat(dt)
        )
        self.temperature += net * dt / self.capacity
        self.after_step(dt, net)
        if self.temperature > self.max_setpoint + OVER_TEMPERATURE_MARGIN:
            self.error |= ModuleError.OVER_TEMPERATURE
        self.timer.step(dt)
        self.motion.step(dt)

    def at_temperature(self) -> bool:
        return self.setpoint > 0.0 and abs(self.temperature - self.setpoint) <= self.band

    def values(self) -> dict[str, StatusValue]:
        out: dict[str, StatusValue] = {
            "temperature": self.temperature,
            "setpoint": self.setpoint,
            "heater_power": self.heater_power(),
            "at_temperature": self.at_temperature(),
            "timer_remaining": self.timer.remaining,
            "timer_done": self.timer.done,
            "ready": not self.motion.running,
        }
        out.update(self.extra_values())
        return out

    def stop_all(self) -> None:
        self.setpoint = 0.0
        self.heater_on = False
        self.timer.cancel()
