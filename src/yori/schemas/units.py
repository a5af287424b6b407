"""Physical quantities written with units (``"240 s"``, ``"180 degC"``, ``"4 cm"``) -> SI floats.

A quantity is a number, or a string ``"<number> <unit>"``. Plain numbers are SI (seconds,
metres, kilograms, kelvin, radians, ...). Each field declares its :class:`Dimension`, so
``timeout: 4 cm`` is rejected with the units that would fit. Temperatures convert with their
offset (``180 degC`` -> 453.15 K); ``degC`` may also be written ``°C`` or ``C``.

Pydantic fields use the annotated types at the bottom (``Duration``, ``Length``, ...); their
JSON Schema accepts a number or a string matching :data:`QUANTITY_PATTERN`.
"""

from __future__ import annotations

import enum
import math
import re
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import GetCoreSchemaHandler, GetJsonSchemaHandler
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import PydanticCustomError, core_schema

from yori.exceptions import closest

__all__ = [
    "QUANTITY_PATTERN",
    "UNITS",
    "Acceleration",
    "Angle",
    "AngularVelocity",
    "Dimension",
    "Duration",
    "Force",
    "Frequency",
    "Length",
    "Mass",
    "Power",
    "QuantityOf",
    "Stiffness",
    "Temperature",
    "Unit",
    "Velocity",
    "Volume",
    "format_si",
    "parse_quantity",
    "units_of",
]


class Dimension(enum.StrEnum):
    """Physical dimension (values match :class:`yori.hardware.appliances.spec.Dimension`)."""

    TIME = "time"
    LENGTH = "length"
    MASS = "mass"
    TEMPERATURE = "temperature"
    FREQUENCY = "frequency"
    ANGLE = "angle"
    ANGULAR_VELOCITY = "angular_velocity"
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"
    FORCE = "force"
    POWER = "power"
    STIFFNESS = "stiffness"
    VOLUME = "volume"
    DIMENSIONLESS = "dimensionless"


@dataclass(frozen=True)
class Unit:
    """``si = value * scale + offset``."""

    symbol: str
    dimension: Dimension
    scale: float
    offset: float = 0.0


_D = Dimension
_TABLE: tuple[Unit, ...] = (
    Unit("s", _D.TIME, 1.0),
    Unit("ms", _D.TIME, 1e-3),
    Unit("min", _D.TIME, 60.0),
    Unit("h", _D.TIME, 3600.0),
    Unit("m", _D.LENGTH, 1.0),
    Unit("cm", _D.LENGTH, 1e-2),
    Unit("mm", _D.LENGTH, 1e-3),
    Unit("kg", _D.MASS, 1.0),
    Unit("g", _D.MASS, 1e-3),
    Unit("mg", _D.MASS, 1e-6),
    Unit("K", _D.TEMPERATURE, 1.0),
    Unit("degC", _D.TEMPERATURE, 1.0, 273.15),
    Unit("°C", _D.TEMPERATURE, 1.0, 273.15),
    Unit("C", _D.TEMPERATURE, 1.0, 273.15),
    Unit("Hz", _D.FREQUENCY, 1.0),
    Unit("rad", _D.ANGLE, 1.0),
    Unit("deg", _D.ANGLE, math.pi / 180.0),
    Unit("°", _D.ANGLE, math.pi / 180.0),
    Unit("rad/s", _D.ANGULAR_VELOCITY, 1.0),
    Unit("deg/s", _D.ANGULAR_VELOCITY, math.pi / 180.0),
    Unit("rpm", _D.ANGULAR_VELOCITY, 2.0 * math.pi / 60.0),
    Unit("m/s", _D.VELOCITY, 1.0),
    Unit("cm/s", _D.VELOCITY, 1e-2),
    Unit("mm/s", _D.VELOCITY, 1e-3),
    Unit("m/s2", _D.ACCELERATION, 1.0),
    Unit("m/s^2", _D.ACCELERATION, 1.0),
    Unit("N", _D.FORCE, 1.0),
    Unit("W", _D.POWER, 1.0),
    Unit("kW", _D.POWER, 1e3),
    Unit("N/m", _D.STIFFNESS, 1.0),
    Unit("N/mm", _D.STIFFNESS, 1e3),
    Unit("l", _D.VOLUME, 1e-3),
    Unit("L", _D.VOLUME, 1e-3),
    Unit("ml", _D.VOLUME, 1e-6),
    Unit("mL", _D.VOLUME, 1e-6),
)
UNITS: dict[str, Unit] = {u.symbol: u for u in _TABLE}
"""Every accepted unit symbol."""

SI_SYMBOL: dict[Dimension, str] = {
    _D.TIME: "s",
    _D.LENGTH: "m",
    _D.MASS: "kg",
    _D.TEMPERATURE: "K",
    _D.FREQUENCY: "Hz",
    _D.ANGLE: "rad",
    _D.ANGULAR_VELOCITY: "rad/s",
    _D.VELOCITY: "m/s",
    _D.ACCELERATION: "m/s2",
    _D.FORCE: "N",
    _D.POWER: "W",
    _D.STIFFNESS: "N/m",
    _D.VOLUME: "m3",
    _D.DIMENSIONLESS: "",
}

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
QUANTITY_PATTERN = rf"^\s*{_NUMBER}\s*[A-Za-z°/^0-9]*\s*$"
_QUANTITY_RE = re.compile(rf"^\s*({_NUMBER})\s*([A-Za-z°/^0-9]*)\s*$")


def units_of(dimension: Dimension) -> tuple[str, ...]:
    """The symbols of every unit of ``dimension``."""
    return tuple(u.symbol for u in _TABLE if u.dimension is dimension)


def _fail(kind: str, message: str) -> PydanticCustomError:
    # pre-formatted message and no context: braces in user text stay literal
    return PydanticCustomError(kind, message, None)


def parse_quantity(value: object, dimension: Dimension) -> float:
    """``value`` (number or ``"<number> <unit>"``) in SI; raises ``PydanticCustomError``.

    Error types: ``unit_syntax`` (malformed or unknown unit: U001) and ``unit_dimension``
    (a unit of another dimension: U002).
    """
    valid = ", ".join(units_of(dimension)) or "none (a plain number)"
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise _fail(
            "unit_syntax",
            f"expected a {dimension.value} (number or '<number> <unit>'), "
            f"got {type(value).__name__}",
        )
    if isinstance(value, int | float):
        number = float(value)
        if not math.isfinite(number):
            raise _fail("unit_syntax", "quantity must be finite")
        return number
    match = _QUANTITY_RE.match(value)
    if match is None:
        raise _fail(
            "unit_syntax",
            f"malformed quantity {value!r}: write '<number> <unit>' with unit one of {valid}",
        )
    number, symbol = float(match.group(1)), match.group(2)
    if not math.isfinite(number):
        raise _fail("unit_syntax", "quantity must be finite")
    if not symbol:
        return number
    unit = UNITS.get(symbol)
    if unit is None:
        hint = closest(symbol, units_of(dimension)) or closest(symbol, UNITS)
        did = f" (did you mean {hint!r}?)" if hint else ""
        raise _fail(
            "unit_syntax",
            f"unknown unit {symbol!r}{did}; a {dimension.value} takes one of {valid}",
        )
    if unit.dimension is not dimension:
        raise _fail(
            "unit_dimension",
            f"{value!r} is a {unit.dimension.value}, expected a {dimension.value} (units: {valid})",
        )
    return number * unit.scale + unit.offset


def format_si(value: float, dimension: Dimension) -> str:
    """``value`` with its SI symbol, e.g. ``'453.15 K'``."""
    symbol = SI_SYMBOL[dimension]
    return f"{value:.6g} {symbol}".rstrip()


class QuantityOf:
    """Pydantic metadata: ``Annotated[float, QuantityOf(Dimension.TIME)]`` parses into SI."""

    def __init__(self, dimension: Dimension) -> None:
        self.dimension = dimension

    def __repr__(self) -> str:
        return f"QuantityOf({self.dimension.value!r})"

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        dimension = self.dimension

        def _parse(value: object) -> float:
            return parse_quantity(value, dimension)

        return core_schema.no_info_before_validator_function(_parse, handler(source))

    def __get_pydantic_json_schema__(
        self, schema: core_schema.CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        units = ", ".join(units_of(self.dimension))
        return {
            "anyOf": [{"type": "number"}, {"type": "string", "pattern": QUANTITY_PATTERN}],
            "description": f"{self.dimension.value}: a number in SI "
            f"({SI_SYMBOL[self.dimension] or '1'}) or '<number> <unit>' with unit one of {units}",
        }


Duration = Annotated[float, QuantityOf(Dimension.TIME)]
Length = Annotated[float, QuantityOf(Dimension.LENGTH)]
Mass = Annotated[float, QuantityOf(Dimension.MASS)]
Temperature = Annotated[float, QuantityOf(Dimension.TEMPERATURE)]
Frequency = Annotated[float, QuantityOf(Dimension.FREQUENCY)]
Angle = Annotated[float, QuantityOf(Dimension.ANGLE)]
AngularVelocity = Annotated[float, QuantityOf(Dimension.ANGULAR_VELOCITY)]
Velocity = Annotated[float, QuantityOf(Dimension.VELOCITY)]
Acceleration = Annotated[float, QuantityOf(Dimension.ACCELERATION)]
Force = Annotated[float, QuantityOf(Dimension.FORCE)]
Power = Annotated[float, QuantityOf(Dimension.POWER)]
Stiffness = Annotated[float, QuantityOf(Dimension.STIFFNESS)]
Volume = Annotated[float, QuantityOf(Dimension.VOLUME)]
