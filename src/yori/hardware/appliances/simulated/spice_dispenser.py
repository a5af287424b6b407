"""Simulated spice dispenser: one auger per spice, load-cell stop, finite stock."""

from __future__ import annotations

import random
from collections.abc import Mapping
from typing import ClassVar

from yori.hardware.appliances.catalog import SPICES, ParamValue, display
from yori.hardware.appliances.protocol import NackReason
from yori.hardware.appliances.simulated.module import (
    CommandRefused,
    SimulatedModule,
    register_module,
)
from yori.hardware.appliances.status import StatusValue

__all__ = ["SimulatedSpiceDispenser"]


@register_module
class SimulatedSpiceDispenser(SimulatedModule):
    """Augers dose at ``coarse_rate`` until ``fine_window`` remains, then at ``fine_rate``.

    A load cell stops the auger once the requested mass is reached, so a dose ends at most one
    step of fine flow over the request. The flow varies by +-10 % per step (seeded). A dose
    larger than the remaining stock of its spice is refused (NACK REFUSED) and nothing moves.
    """

    type_name = "spice_dispenser"
    coarse_rate: ClassVar[float] = 2.0e-3
    """kg/s (2 g/s)."""
    fine_rate: ClassVar[float] = 0.2e-3
    """kg/s (0.2 g/s)."""
    fine_window: ClassVar[float] = 0.2e-3
    """kg: switch to fine dosing when this much is left to go."""
    max_step = 0.02

    def __init__(
        self,
        module_id: int | None = None,
        stock: Mapping[str, float] | None = None,
        seed: int = 0,
    ) -> None:
        super().__init__(module_id)
        self.stock: dict[str, float] = {s: 0.2 for s in SPICES}
        """Remaining stock per spice, kg (200 g each by default)."""
        if stock:
            self.stock.update(stock)
        self.spice = SPICES[0]
        self.requested = 0.0
        self.dispensed = 0.0
        self.dispensing = False
        self.done = False
        self._rng = random.Random(seed)

    def apply(self, command: str, params: Mapping[str, ParamValue]) -> None:
        if command == "stop":
            self.dispensing = False
            return
        if self.dispensing:
            raise CommandRefused(f"still dispensing {self.spice}", NackReason.BUSY)
        spice, amount = str(params["spice"]), float(params["amount"])
        if amount > self.stock[spice] * (1.0 + 1e-6):  # f32 rounding of the request
            raise CommandRefused(
                f"not enough {spice}: {display(self.stock[spice], 'mass')} left, "
                f"{display(amount, 'mass')} requested"
            )
        self.spice, self.requested, self.dispensed = spice, amount, 0.0
        self.dispensing, self.done = True, False

    def integrate(self, dt: float) -> None:
        if not self.dispensing:
            return
        to_go = self.requested - self.dispensed
        rate = self.coarse_rate if to_go > self.fine_window else self.fine_rate
        flow = rate * (0.9 + 0.2 * self._rng.random()) * dt
        flow = min(flow, self.stock[self.spice])
        self.dispensed += flow
        self.stock[self.spice] -= flow
        if self.dispensed >= self.requested - 1e-9 or self.stock[self.spice] <= 0.0:
            self.dispensing, self.done = False, True

    def values(self) -> dict[str, StatusValue]:
        out: dict[str, StatusValue] = {
            "dispensing": self.dispensing,
            "spice": self.spice,
            "amount_requested": self.requested,
            "amount_dispensed": self.dispensed,
            "done": self.done,
        }
        out.update({f"stock_{s}": self.stock[s] for s in SPICES})
        out["ready"] = not self.dispensing
        return out

    def stop_all(self) -> None:
        self.dispensing = False
