"""The appliance bus: catalog of kitchen modules, framed protocol, manager, simulation.

Light to import (no pyserial until a :class:`SerialTransport` opens); the simulated modules
live in :mod:`yori.hardware.appliances.simulated`.
"""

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
from yori.hardware.appliances.device import ApplianceDevice, default_devices, devices_from
from yori.hardware.appliances.fault import ApplianceFault, ApplianceFaultError, FaultKind
from yori.hardware.appliances.manager import ApplianceManager, CommandOutcome, CommandState
from yori.hardware.appliances.protocol import Frame, FrameDecoder, FrameError, Opcode
from yori.hardware.appliances.status import ApplianceStatus, ModuleError
from yori.hardware.appliances.transport import SerialTransport, Transport, TransportError

__all__ = [
    "CATALOG",
    "DEFAULT_MODULE_IDS",
    "SPICES",
    "ApplianceCommandError",
    "ApplianceDevice",
    "ApplianceFault",
    "ApplianceFaultError",
    "ApplianceManager",
    "ApplianceStatus",
    "ApplianceType",
    "CommandOutcome",
    "CommandSpec",
    "CommandState",
    "Dimension",
    "FaultKind",
    "Frame",
    "FrameDecoder",
    "FrameError",
    "ModuleError",
    "Opcode",
    "ParamSpec",
    "SerialTransport",
    "StatusSpec",
    "Transport",
    "TransportError",
    "appliance_type",
    "default_devices",
    "devices_from",
]
