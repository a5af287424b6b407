"""The catalog of kitchen appliance types, their commands and their status (seed Fig. 3.2/3.3).

The recipe language validates ``appliance:`` steps and ``wait: {until: device.condition}``
against :data:`CATALOG`; the appliance manager and the simulated modules encode commands and
status on the bus in catalog order. **Names and order are stable**: add new commands, params
and status fields only at the end of their mapping.

Values are SI (kelvin, kilograms, seconds, rad/s, watts); see :mod:`.spec` for conversions::

    >>> from yori.hardware.appliances.catalog import appliance_type
    >>> appliance_type("deep_fryer").validate("heat", {"setpoint": 453.15})
    {'setpoint': 453.15}
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from yori.exceptions import UnknownNameError
from yori.hardware.appliances.spec import (
    ApplianceCommandError,
    ApplianceType,
    CommandSpec,
    Dimension,
    ParamSpec,
    ParamValue,
    StatusSpec,
    display,
    to_si,
)

__all__ = [
    "CATALOG",
    "DEFAULT_MODULE_IDS",
    "SPICES",
    "ApplianceCommandError",
    "ApplianceType",
    "CommandSpec",
    "Dimension",
    "ParamSpec",
    "ParamValue",
    "StatusSpec",
    "appliance_type",
    "display",
    "to_si",
]

D = Dimension

SPICES: tuple[str, ...] = (
    "salt",
    "black_pepper",
    "paprika",
    "chili_powder",
    "garlic_powder",
    "cajun_seasoning",
    "oregano",
    "sugar",
)
"""The spice dispenser's ingredient modules, in slot order."""


def _temp(name: str, lo_c: float, hi_c: float, default_c: float | None, text: str) -> ParamSpec:
    default = None if default_c is None else to_si(default_c, D.TEMPERATURE)
    return ParamSpec(
        name,
        D.TEMPERATURE,
        to_si(lo_c, D.TEMPERATURE),
        to_si(hi_c, D.TEMPERATURE),
        default,
        (),
        text,
    )


def _duration(lo: float, hi: float, default: float | None, text: str) -> ParamSpec:
    return ParamSpec("duration", D.TIME, lo, hi, default, (), text)


def _cmd(name: str, text: str, *params: ParamSpec) -> CommandSpec:
    return CommandSpec(name, text, MappingProxyType({p.name: p for p in params}))


def _st(name: str, dim: Dimension, text: str, choices: tuple[str, ...] = ()) -> StatusSpec:
    return StatusSpec(name, dim, text, choices)


def _type(
    name: str,
    text: str,
    commands: tuple[CommandSpec, ...],
    status: tuple[StatusSpec, ...],
    conditions: tuple[str, ...],
) -> ApplianceType:
    fields = {s.name: s for s in status}
    for cond in conditions:  # import-time consistency check of the table below
        if fields[cond].dimension is not D.BOOLEAN:
            raise TypeError(f"{name}: condition {cond!r} is not a boolean status field")
    return ApplianceType(
        name,
        text,
        MappingProxyType({c.name: c for c in commands}),
        MappingProxyType(fields),
        conditions,
    )


# Shared pieces -------------------------------------------------------------------------------

_OFF = _cmd("off", "Switch the heater off (the module keeps reporting).")
_START_TIMER = _cmd(
    "start_timer",
    "Start the module's countdown timer; timer_done becomes true when it expires.",
    _duration(1.0, 4 * 3600.0, None, "Countdown length."),
)
_READY = _st("ready", D.BOOLEAN, "Idle: the last command has finished and a new one is accepted.")


def _thermal_status(what: str) -> tuple[StatusSpec, ...]:
    return (
        _st("temperature", D.TEMPERATURE, f"Measured {what} temperature."),
        _st("setpoint", D.TEMPERATURE, "Thermostat setpoint (0 K when off)."),
        _st("heater_power", D.POWER, "Heater power now applied."),
        _st("at_temperature", D.BOOLEAN, "Heating and within the thermostat band of setpoint."),
        _st("timer_remaining", D.TIME, "Seconds left on the timer (0 when idle)."),
        _st("timer_done", D.BOOLEAN, "The last started timer has expired."),
    )


_BASKET_STATUS = _st("basket_down", D.BOOLEAN, "The basket lift is down (basket immersed).")
_LOWER = _cmd("lower_basket", "Lower the basket lift into the bath.")
_RAISE = _cmd("raise_basket", "Raise the basket lift out of the bath to drain.")

# The table ----------------------------------------------------------------------------------

_TYPES: tuple[ApplianceType, ...] = (
    _type(
        "storage_shelf",
        "Ingredient and tool storage shelf with slot occupancy sensors.",
        (_cmd("identify", "Blink the module's indicator (bring-up aid)."),),
        (_st("occupied_slots", D.DIMENSIONLESS, "Number of occupied slots."), _READY),
        ("ready",),
    ),
    _type(
        "rotating_pot",
        "Rotating mixer with a detachable pot (mixing, stirring).",
        (
            _cmd(
                "spin",
                "Spin the pot at a speed; for a duration, or until stop when duration is 0.",
                ParamSpec(
                    "speed",
                    D.ANGULAR_VELOCITY,
                    0.0,
                    to_si(120.0, D.ANGULAR_VELOCITY),
                    to_si(60.0, D.ANGULAR_VELOCITY),
                    (),
                    "Target pot speed.",
                ),
                _duration(0.0, 4 * 3600.0, 0.0, "How long to spin; 0 spins until stop."),
            ),
            _cmd("stop", "Spin the pot down to rest."),
        ),
        (
            _st("speed", D.ANGULAR_VELOCITY, "Measured pot speed."),
            _st("target_speed", D.ANGULAR_VELOCITY, "Commanded pot speed."),
            _st("at_speed", D.BOOLEAN, "Spinning within 5 % (or 0.5 rad/s) of the target."),
            _st("stopped", D.BOOLEAN, "The pot is at rest."),
            _st("timer_remaining", D.TIME, "Seconds left of a timed spin."),
            _st("spin_done", D.BOOLEAN, "The last timed spin has finished."),
            _READY,
        ),
        ("at_speed", "stopped", "spin_done", "ready"),
    ),
    _type(
        "dish_trolley",
        "Dish trolley that indexes plates past the plating position.",
        (
            _cmd("advance", "Move the next plate position to the plating spot."),
            _cmd("home", "Return the trolley to its first position."),
        ),
        (
            _st("position", D.DIMENSIONLESS, "Index of the plate position at the plating spot."),
            _st("moving", D.BOOLEAN, "The trolley is moving."),
            _st("plate_present", D.BOOLEAN, "A plate is at the plating spot."),
            _READY,
        ),
        ("plate_present", "ready"),
    ),
    _type(
        "convection_oven",
        "Convection oven with a motorised door.",
        (
            _cmd(
                "heat",
                "Heat the cavity to a setpoint (thermostat).",
                _temp("setpoint", 50.0, 260.0, 180.0, "Cavity temperature."),
            ),
            _cmd("open_door", "Open the door."),
            _cmd("close_door", "Close the door."),
            _START_TIMER,
            _OFF,
        ),
        (
            *_thermal_status("cavity"),
            _st("door_open", D.BOOLEAN, "The door is fully open."),
            _READY,
        ),
        ("at_temperature", "timer_done", "door_open", "ready"),
    ),
    _type(
        "salamander_broiler",
        "Salamander broiler (overhead radiant heater) for finishing and browning.",
        (
            _cmd(
                "heat",
                "Heat the element to a setpoint (thermostat).",
                _temp("setpoint", 50.0, 300.0, 250.0, "Element temperature."),
            ),
            _START_TIMER,
            _OFF,
        ),
        (*_thermal_status("element"), _READY),
        ("at_temperature", "timer_done", "ready"),
    ),
    _type(
        "deep_fryer",
        "Deep fryer with a thermostat and a motorised basket lift.",
        (
            _cmd(
                "heat",
                "Heat the oil to a setpoint (thermostat).",
                _temp("setpoint", 20.0, 200.0, 180.0, "Oil temperature."),
            ),
            _LOWER,
            _RAISE,
            _START_TIMER,
            _OFF,
        ),
        (*_thermal_status("oil"), _BASKET_STATUS, _READY),
        ("at_temperature", "timer_done", "basket_down", "ready"),
    ),
    _type(
        "pasta_cooker",
        "Pasta cooker (water boiler) with a basket lift.",
        (
            _cmd(
                "heat",
                "Heat the water to a setpoint; 100 degC keeps it boiling.",
                _temp("setpoint", 20.0, 100.0, 100.0, "Water temperature."),
            ),
            _LOWER,
            _RAISE,
            _START_TIMER,
            _OFF,
        ),
        (
            *_thermal_status("water"),
            _BASKET_STATUS,
            _st("boiling", D.BOOLEAN, "The water is at a rolling boil."),
            _READY,
        ),
        ("at_temperature", "boiling", "timer_done", "basket_down", "ready"),
    ),
    _type(
        "spice_dispenser",
        "Spice dispenser with one dosing module per ingredient.",
        (
            _cmd(
                "dispense",
                "Dose an amount of one spice; refused when the stock is too low.",
                ParamSpec("spice", D.CHOICE, None, None, None, SPICES, "Which ingredient."),
                ParamSpec("amount", D.MASS, 0.1e-3, 50e-3, 2e-3, (), "Mass to dispense."),
            ),
            _cmd("stop", "Stop dispensing now."),
        ),
        (
            _st("dispensing", D.BOOLEAN, "A dose is in progress."),
            _st("spice", D.CHOICE, "Ingredient of the current or last dose.", SPICES),
            _st("amount_requested", D.MASS, "Mass requested by the current or last dose."),
            _st("amount_dispensed", D.MASS, "Mass delivered so far by the current or last dose."),
            _st("done", D.BOOLEAN, "The last dose has completed."),
            *(_st(f"stock_{s}", D.MASS, f"Remaining stock of {s}.") for s in SPICES),
            _READY,
        ),
        ("done", "ready"),
    ),
    _type(
        "induction_cooktop",
        "Induction cooktop with a pan-temperature sensor.",
        (
            _cmd(
                "heat",
                "Heat at a fixed power (open loop).",
                ParamSpec("power", D.POWER, 0.0, 3500.0, 2000.0, (), "Coil power."),
            ),
            _cmd(
                "hold",
                "Hold the pan at a temperature (closed loop, up to 3500 W).",
                _temp("setpoint", 50.0, 250.0, 200.0, "Pan temperature."),
            ),
            _START_TIMER,
            _OFF,
        ),
        (
            *_thermal_status("pan"),
            _st("pan_present", D.BOOLEAN, "A pan is detected on the coil."),
            _READY,
        ),
        ("at_temperature", "timer_done", "pan_present", "ready"),
    ),
    _type(
        "food_processor",
        "Food processor with a dicing chamber.",
        (
            _cmd(
                "dice",
                "Run the dicing blades for a duration.",
                _duration(1.0, 300.0, 10.0, "How long to dice."),
            ),
            _cmd("stop", "Stop the blades now."),
        ),
        (
            _st("running", D.BOOLEAN, "The blades are turning."),
            _st("timer_remaining", D.TIME, "Seconds left of the dicing run."),
            _st("done", D.BOOLEAN, "The last dicing run has finished."),
            _READY,
        ),
        ("done", "ready"),
    ),
    _type(
        "tool_rack",
        "Tool rack for the tool changer, with tool presence sensors.",
        (_cmd("identify", "Blink the module's indicator (bring-up aid)."),),
        (_st("occupied_slots", D.DIMENSIONLESS, "Number of tools in the rack."), _READY),
        ("ready",),
    ),
)

CATALOG: Mapping[str, ApplianceType] = MappingProxyType({t.name: t for t in _TYPES})
"""Every appliance type by name."""

DEFAULT_MODULE_IDS: Mapping[str, int] = MappingProxyType(
    {name: index + 1 for index, name in enumerate(CATALOG)}
)
"""Default bus ID of each module (Fig. 3.2 order A-I, then food processor and tool rack)."""


def appliance_type(name: str) -> ApplianceType:
    """The appliance type ``name`` or :class:`UnknownNameError` listing the valid types."""
    try:
        return CATALOG[name]
    except KeyError:
        raise UnknownNameError("appliance type", name, CATALOG) from None
