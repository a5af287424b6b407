"""Simulated rotating pot (mixer with a detachable pot): first-order spin-up of the pot speed."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import ParamValue
from yori.hardware.appliances.simulated.module import SimulatedModule, Timer, register_module
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedRotatingPot"]


@register_module
class SimulatedRotatingPot(SimulatedModule):
    """Speed follows the target with time constant ``tau`` (motor, gearbox and a full pot).

    ``at_speed`` holds within 5 % (at least 0.5 rad/s) of a non-zero target; ``stopped`` below
    0.1 rad/s. A timed spin spins down and sets ``spin_done`` when its duration is over.
    """

    type_name = "rotating_pot"
    tau: ClassVar[float] = 0.8
    max_step = 0.02

    def __init__(self, module_id: int | None = None) -> None:
        super().__init__(module_id)
        self.speed = 0.0
        self.target = 0.0
        self.timer = Timer()
        self.spin_done = False

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command == "spin":
            self.target = float(params["speed"])
            self.spin_done = False
            duration = float(params["duration"])
            if duration > 0.0:
                self.timer.start(duration)
            else:
                self.timer.cancel()
        else:  # stop
            self.stop_all()

    def integrate(self, dt: float) -> None:
        self.speed += (self.target - self.speed) * (1.0 - math.exp(-dt / self.tau))
        if self.timer.step(dt):
            self.target = 0.0
            self.spin_done = True

    def at_speed(self) -> bool:
        return self.target > 0.0 and abs(self.speed - self.target) <= max(0.05 * self.target, 0.5)

    def values(self) -> dict[str, StatusValue]:
        return {
            "speed": self.speed,
            "target_speed": self.target,
            "at_speed": self.at_speed(),
            "stopped": abs(self.speed) < 0.1,
            "timer_remaining": self.timer.remaining,
            "spin_done": self.spin_done,
            "ready": True,
        }

    def stop_all(self) -> None:
        self.target = 0.0
        self.timer.cancel()
