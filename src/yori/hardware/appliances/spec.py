"""Typed descriptions of appliance commands and status: :class:`ParamSpec` and friends.

Every physical value is in SI: temperature in kelvin, mass in kilograms, time in seconds,
angular velocity in rad/s, power in watts. ``display`` and ``to_si`` convert to and from the
units people write (degC, g, rpm) for messages and documentation; the recipe language has its
own unit parser and hands SI values to :meth:`CommandSpec.validate`.

Pure Python: no pydantic, no I/O, nothing heavy to import.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from yori.exceptions import InvalidInputError, UnknownNameError

__all__ = [
    "ApplianceCommandError",
    "ApplianceType",
    "CommandSpec",
    "Dimension",
    "ParamSpec",
    "ParamValue",
    "StatusSpec",
    "display",
    "to_si",
]

ParamValue = float | str
"""A parameter value: an SI float, or the name of a choice."""


class Dimension(enum.StrEnum):
    """Physical dimension of a parameter or status field (compares equal to its string)."""

    TEMPERATURE = "temperature"
    MASS = "mass"
    TIME = "time"
    ANGULAR_VELOCITY = "angular_velocity"
    POWER = "power"
    DIMENSIONLESS = "dimensionless"
    CHOICE = "choice"
    BOOLEAN = "boolean"


# dimension -> (display unit, SI value of one display unit, SI offset)
_DISPLAY: dict[Dimension, tuple[str, float, float]] = {
    Dimension.TEMPERATURE: ("degC", 1.0, 273.15),
    Dimension.MASS: ("g", 1e-3, 0.0),
    Dimension.TIME: ("s", 1.0, 0.0),
    Dimension.ANGULAR_VELOCITY: ("rpm", 2.0 * math.pi / 60.0, 0.0),
    Dimension.POWER: ("W", 1.0, 0.0),
    Dimension.DIMENSIONLESS: ("", 1.0, 0.0),
}

SI_UNITS: Mapping[Dimension, str] = MappingProxyType(
    {
        Dimension.TEMPERATURE: "K",
        Dimension.MASS: "kg",
        Dimension.TIME: "s",
        Dimension.ANGULAR_VELOCITY: "rad/s",
        Dimension.POWER: "W",
        Dimension.DIMENSIONLESS: "",
    }
)


def to_si(value: float, dimension: Dimension | str) -> float:
    """Convert ``value`` written in the display unit of ``dimension`` (degC, g, rpm...) to SI."""
    unit, scale, offset = _DISPLAY[Dimension(dimension)]
    del unit
    return value * scale + offset


def display(value: float, dimension: Dimension | str) -> str:
    """Format an SI ``value`` in the display unit of ``dimension``, e.g. ``'180 degC'``."""
    dim = Dimension(dimension)
    if dim not in _DISPLAY:
        return str(value)
    unit, scale, offset = _DISPLAY[dim]
    shown = (value - offset) / scale
    text = f"{shown:.6g}"
    return f"{text} {unit}" if unit else text


@dataclass(frozen=True)
class ParamSpec:
    """One typed parameter of an appliance command.

    ``minimum``/``maximum``/``default`` are SI floats (``None`` for choices); a ``default`` of
    ``None`` makes the parameter required. ``choices`` lists the valid names of a ``choice``.
    """

    name: str
    dimension: Dimension
    minimum: float | None = None
    maximum: float | None = None
    default: ParamValue | None = None
    choices: tuple[str, ...] = ()
    description: str = ""

    @property
    def required(self) -> bool:
        return self.default is None

    def range_text(self) -> str:
        """The valid range in display units, e.g. ``'20 degC..200 degC'``."""
        if self.dimension is Dimension.CHOICE:
            return "one of " + ", ".join(self.choices)
        lo = "-inf" if self.minimum is None else display(self.minimum, self.dimension)
        hi = "inf" if self.maximum is None else display(self.maximum, self.dimension)
        return f"{lo}..{hi}"

    def check(self, value: object, where: str) -> ParamValue:
        """Return ``value`` if valid for this parameter, else raise :class:`ApplianceCommandError`.

        ``where`` prefixes the message (``'deep_fryer.heat'``).
        """
        if self.dimension is Dimension.CHOICE:
            if not isinstance(value, str):
                raise ApplianceCommandError(
                    f"{where}: {self.name} must be a name ({self.range_text()}), got {value!r}"
                )
            if value not in self.choices:
                raise UnknownNameError(f"{where} {self.name}", value, self.choices)
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ApplianceCommandError(
                f"{where}: {self.name} must be a {self.dimension.value} in SI "
                f"({SI_UNITS[self.dimension] or 'dimensionless'}), got {value!r}"
            )
        number = float(value)
        too_low = self.minimum is not None and number < self.minimum
        too_high = self.maximum is not None and number > self.maximum
        if not math.isfinite(number) or too_low or too_high:
            raise ApplianceCommandError(
                f"{where}: {self.name} = {display(number, self.dimension)} is out of range; "
                f"valid: {self.range_text()}"
            )
        return number

    def encode(self, value: ParamValue) -> float:
        """The float this value travels as on the bus (a choice travels as its index)."""
        if self.dimension is Dimension.CHOICE:
            return float(self.choices.index(str(value)))
        return float(value)

    def decode(self, raw: float) -> ParamValue:
        """Inverse of :meth:`encode` (raises :class:`ApplianceCommandError` on a bad index)."""
        if self.dimension is Dimension.CHOICE:
            index = round(raw)
            if not 0 <= index < len(self.choices):
                raise ApplianceCommandError(f"{self.name}: choice index {raw} out of range")
            return self.choices[index]
        return float(raw)


@dataclass(frozen=True)
class StatusSpec:
    """One status field a module reports (SI; booleans as 0/1, choices as an index)."""

    name: str
    dimension: Dimension
    description: str = ""
    choices: tuple[str, ...] = ()


@dataclass(frozen=True)
class CommandSpec:
    """A command a recipe may send to an appliance, with its typed parameters (ordered)."""

    name: str
    description: str
    params: Mapping[str, ParamSpec] = field(default_factory=lambda: MappingProxyType({}))

    def validate(self, values: Mapping[str, object], where: str = "") -> dict[str, ParamValue]:
        """Check ``values`` (SI) and fill defaults; returns every parameter in catalog order.

        Raises :class:`UnknownNameError` for an unknown parameter and
        :class:`ApplianceCommandError` for a missing or out-of-range one.
        """
        where = where or self.name
        for key in values:
            if key not in self.params:
                raise UnknownNameError(f"{where} parameter", key, self.params)
        resolved: dict[str, ParamValue] = {}
        for name, spec in self.params.items():
            if name in values:
                resolved[name] = spec.check(values[name], where)
            elif spec.default is not None:
                resolved[name] = spec.default
            else:
                raise ApplianceCommandError(
                    f"{where}: missing parameter {name!r} ({spec.range_text()})"
                )
        return resolved


@dataclass(frozen=True)
class ApplianceType:
    """A kind of kitchen module: its commands, the status it reports, the conditions to wait on.

    ``conditions`` are the boolean status fields a recipe may wait for
    (``wait: {until: deep_fryer.at_temperature}``).
    """

    name: str
    description: str
    commands: Mapping[str, CommandSpec]
    status: Mapping[str, StatusSpec]
    conditions: tuple[str, ...]

    def command(self, name: str) -> CommandSpec:
        """The command ``name`` or :class:`UnknownNameError` listing this type's commands."""
        try:
            return self.commands[name]
        except KeyError:
            raise UnknownNameError(f"{self.name} command", name, self.commands) from None

    def condition(self, name: str) -> StatusSpec:
        """The boolean status field behind condition ``name`` (or :class:`UnknownNameError`)."""
        if name not in self.conditions:
            raise UnknownNameError(f"{self.name} condition", name, self.conditions)
        return self.status[name]

    def validate(self, command: str, values: Mapping[str, object]) -> dict[str, ParamValue]:
        """Validate ``command`` with ``values`` (SI); see :meth:`CommandSpec.validate`."""
        return self.command(command).validate(values, where=f"{self.name}.{command}")


class ApplianceCommandError(InvalidInputError):
    """An appliance command with a missing, mistyped or out-of-range parameter."""
