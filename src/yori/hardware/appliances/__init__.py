"""The appliance bus: catalog of kitchen modules, framed protocol, manager, simulation."""

from __future__ import annotations

from yori.hardware.appliances.catalog import (
    CATALOG,
    DEFAULT_MODULE_IDS,
    SPICES,
    ApplianceCommandError,
    ApplianceType,
    CommandSpec,
    Dimension,
    ParamSpec,
    StatusSpec,
    appliance_type,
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
    "StatusSpec",
    "appliance_type",
]
