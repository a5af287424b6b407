"""Simulated passive modules: storage shelf, tool rack (occupancy) and the dish trolley."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import (
    CommandRefused,
    SimulatedModule,
    Timer,
    register_module,
)
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedDishTrolley", "SimulatedStorageShelf", "SimulatedToolRack"]


class _Occupancy(SimulatedModule):
    """A module that only reports how many of its slots are occupied."""

    def __init__(self, module_id: int | None = None, occupied_slots: int = 0) -> None:
        super().__init__(module_id)
        self.occupied_slots = occupied_slots
        self.identify = Timer()

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        self.identify.start(1.0)  # blink for a second

    def integrate(self, dt: float) -> None:
        self.identify.step(dt)

    def values(self) -> dict[str, StatusValue]:
        return {"occupied_slots": float(self.occupied_slots), "ready": True}


@register_module
class SimulatedStorageShelf(_Occupancy):
    type_name = "storage_shelf"


@register_module
class SimulatedToolRack(_Occupancy):
    type_name = "tool_rack"


@register_module
class SimulatedDishTrolley(SimulatedModule):
    """Indexes ``positions`` plate positions; each move takes ``move_time`` (home: longer)."""

    type_name = "dish_trolley"
    move_time: ClassVar[float] = 2.5
    home_time: ClassVar[float] = 4.0

    def __init__(self, module_id: int | None = None, positions: int = 6) -> None:
        super().__init__(module_id)
        self.plates = [True] * positions
        """World state: a plate stands at each position (``take_plate`` removes one)."""
        self.position = 0
        self._target = 0
        self.motion = Timer()

    def take_plate(self) -> None:
        """World event: the plate at the plating spot leaves (served)."""
        self.plates[self.position] = False

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if self.motion.running:
            raise CommandRefused("trolley is still moving", NackReason.BUSY)
        if command == "advance":
            if self.position + 1 >= len(self.plates):
                raise CommandRefused(f"already at the last of {len(self.plates)} positions")
            self._target = self.position + 1
            self.motion.start(self.move_time)
        else:  # home
            self._target = 0
            self.motion.start(self.home_time if self.position else 0.0)

    def integrate(self, dt: float) -> None:
        if self.motion.step(dt):
            self.position = self._target

    def values(self) -> dict[str, StatusValue]:
        moving = self.motion.running
        return {
            "position": float(self.position),
            "moving": moving,
            "plate_present": not moving and self.plates[self.position],
            "ready": not moving,
        }

    def stop_all(self) -> None:
        self.motion.cancel()
