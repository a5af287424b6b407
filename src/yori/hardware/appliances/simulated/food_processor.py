"""Simulated food processor with a dicing chamber: timed runs behind a lid interlock."""

from __future__ import annotations

from collections.abc import Mapping

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import (
    CommandRefused,
    SimulatedModule,
    Timer,
    register_module,
)
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedFoodProcessor"]


@register_module
class SimulatedFoodProcessor(SimulatedModule):
    """``dice`` runs the blades for its duration; refused while running or with the lid open."""

    type_name = "food_processor"

    def __init__(self, module_id: int | None = None) -> None:
        super().__init__(module_id)
        self.timer = Timer()
        self.lid_closed = True
        """World state: the dicing chamber lid is closed (the simulation may open it)."""

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command == "stop":
            self.stop_all()
            return
        if self.timer.running:
            raise CommandRefused("blades are still running", NackReason.BUSY)
        if not self.lid_closed:
            raise CommandRefused("dicing chamber lid is open")
        self.timer.start(float(params["duration"]))

    def integrate(self, dt: float) -> None:
        if not self.lid_closed:
            self.timer.cancel()  # the interlock stops the blades
        self.timer.step(dt)

    def values(self) -> dict[str, StatusValue]:
        return {
            "running": self.timer.running,
            "timer_remaining": self.timer.remaining,
            "done": self.timer.done,
            "ready": not self.timer.running,
        }

    def stop_all(self) -> None:
        self.timer.cancel()
