"""What the host knows about one module: :class:`ApplianceStatus` and the module error byte."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["ApplianceStatus", "ModuleError", "StatusValue"]

StatusValue = float | bool | str
"""A decoded status field: SI float, boolean, or the name of a choice."""


class ModuleError(enum.IntFlag):
    """The error byte at the start of every status reply (latched until RESET).

    Bit 7 (``ANY``) is set whenever another bit is, as on BEAR actuators.
    """

    NONE = 0
    OVER_TEMPERATURE = 0x01
    """A thermal body is more than 20 K over its highest setpoint (heater cut)."""
    SENSOR = 0x02
    """A sensor reads out of its physical range."""
    MOTOR = 0x04
    """A motor (lift, door, auger, pot, blades, trolley) stalled or overran."""
    INTERLOCK = 0x08
    """A safety interlock is open (lid, door, guard)."""
    ANY = 0x80

    def describe(self) -> str:
        """Comma-separated names of the set bits (without ANY), or 'none'."""
        names = [
            flag.name.lower()
            for flag in ModuleError
            if flag not in (ModuleError.NONE, ModuleError.ANY) and flag in self and flag.name
        ]
        return ", ".join(names) or "none"


@dataclass(frozen=True)
class ApplianceStatus:
    """The latest status reply of one module, decoded against the catalog.

    ``time`` is the host clock when the reply arrived; ``values`` holds every catalog status
    field of the module's type, in catalog order.
    """

    device: str
    type_name: str
    module_id: int
    time: float
    error: ModuleError
    values: Mapping[str, StatusValue]

    def __getitem__(self, name: str) -> StatusValue:
        return self.values[name]

    def flag(self, name: str) -> bool:
        """A boolean status field (False when absent)."""
        return bool(self.values.get(name, False))

    def number(self, name: str) -> float:
        """A numeric status field as float."""
        value = self.values[name]
        if isinstance(value, str):
            raise TypeError(f"{self.type_name}.{name} is a choice ({value!r}), not a number")
        return float(value)
