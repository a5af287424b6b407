"""Appliance faults as values the executor can see: :class:`ApplianceFault`."""

from __future__ import annotations

import enum
from dataclasses import dataclass

from yori.exceptions import HardwareError

__all__ = ["ApplianceFault", "ApplianceFaultError", "FaultKind"]


class FaultKind(enum.StrEnum):
    """Why a module is in fault."""

    NO_REPLY = "no_reply"
    """The module did not answer a request after every retry."""
    WRONG_TYPE = "wrong_type"
    """A different appliance type answered at the configured ID."""
    BAD_REPLY = "bad_reply"
    """The module answered with a reply that does not decode against the catalog."""
    MODULE_ERROR = "module_error"
    """The module's own error byte is set (over-temperature, sensor, motor, interlock)."""


@dataclass(frozen=True)
class ApplianceFault:
    """A latched fault of one module (cleared by :meth:`ApplianceManager.clear_fault`)."""

    device: str
    module_id: int
    kind: FaultKind
    message: str
    time: float

    def __str__(self) -> str:
        return f"{self.device} (id {self.module_id}): {self.kind.value}: {self.message}"


class ApplianceFaultError(HardwareError):
    """Raised by :meth:`ApplianceManager.raise_for_faults` when any module is in fault."""

    def __init__(self, faults: tuple[ApplianceFault, ...]) -> None:
        self.faults = faults
        super().__init__("appliance fault: " + "; ".join(str(f) for f in faults))
