"""The kitchen's appliances for a run: the manager on the shared bus (seed Fig. 3.4).

In simulation every module of the layout gets its simulated model on the simulated bus at the
layout's bus id (:class:`~yori.hardware.appliances.simulated.SimulatedKitchen`); the bus clock
follows the control loop, and the manager polls one module per update (its round robin). A
module that stops answering becomes a fault the executor turns into a safe stop.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["CellAppliances"]


class CellAppliances:
    """Simulated appliances of a kitchen layout behind the executor's small interface."""

    def __init__(self, layout: Any) -> None:
        from yori.hardware.appliances.device import devices_from
        from yori.hardware.appliances.simulated.kitchen import SimulatedKitchen

        self.kitchen = SimulatedKitchen(devices_from(layout.appliances().values()))
        self.kitchen.open()
        self.manager = self.kitchen.manager

    def advance_to(self, t: float) -> None:
        self.kitchen.update(t)

    def command(self, device: str, command: str, args: Mapping[str, object]) -> str:
        """Send and wait for the acknowledgement; returns '' or why it was not accepted."""
        from yori.hardware.appliances.manager import CommandState

        outcome = self.manager.execute(device, command, dict(args))
        if outcome.state is CommandState.ACCEPTED:
            return ""
        return f"{device}.{command}: {outcome.state}: {outcome.reason}"

    def condition(self, device: str, name: str) -> bool:
        return bool(self.kitchen.condition(device, name))

    def statuses(self) -> Mapping[str, Any]:
        return self.manager.statuses

    def faults(self) -> tuple[Any, ...]:
        return tuple(self.kitchen.faults)
