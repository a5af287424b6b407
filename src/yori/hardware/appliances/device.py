"""Which module is where on the bus: :class:`ApplianceDevice`."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Protocol

from yori.exceptions import InvalidInputError
from yori.hardware.appliances.catalog import CATALOG, DEFAULT_MODULE_IDS, appliance_type

__all__ = ["ApplianceDevice", "ModuleLike", "default_devices", "devices_by_name", "devices_from"]


@dataclass(frozen=True)
class ApplianceDevice:
    """A named appliance of the kitchen: its catalog type and its bus ID.

    ``name`` is what recipes use (``device: deep_fryer``, ``deep_fryer.at_temperature``); it is
    the type name in the default single-cell kitchen.
    """

    name: str
    type_name: str
    module_id: int

    def __post_init__(self) -> None:
        appliance_type(self.type_name)
        if not 1 <= self.module_id <= 0xFE:
            raise InvalidInputError(
                f"appliance {self.name!r}: module ID {self.module_id} outside 1..254"
            )
        if not self.name or "." in self.name:
            raise InvalidInputError(f"appliance name {self.name!r} must be non-empty without '.'")


def default_devices() -> tuple[ApplianceDevice, ...]:
    """One device of every catalog type, named after its type, at its default ID."""
    return tuple(ApplianceDevice(name, name, DEFAULT_MODULE_IDS[name]) for name in CATALOG)


def devices_by_name(devices: Iterable[ApplianceDevice]) -> Mapping[str, ApplianceDevice]:
    """Index ``devices`` by name, rejecting duplicate names and duplicate IDs."""
    by_name: dict[str, ApplianceDevice] = {}
    by_id: dict[int, str] = {}
    for device in devices:
        if device.name in by_name:
            raise InvalidInputError(f"appliance name {device.name!r} is used twice")
        if device.module_id in by_id:
            raise InvalidInputError(
                f"module ID {device.module_id} is used by both {by_id[device.module_id]!r} "
                f"and {device.name!r}"
            )
        by_name[device.name] = device
        by_id[device.module_id] = device.name
    return by_name


class ModuleLike(Protocol):
    """Anything with a name, a catalog type and a bus ID (the kitchen layout's ``ModuleSpec``)."""

    @property
    def name(self) -> str: ...
    @property
    def type(self) -> str: ...
    @property
    def bus_id(self) -> int: ...


def devices_from(modules: Iterable[ModuleLike]) -> tuple[ApplianceDevice, ...]:
    """Devices of a kitchen layout: ``devices_from(layout.appliances().values())``."""
    return tuple(ApplianceDevice(m.name, m.type, m.bus_id) for m in modules)
