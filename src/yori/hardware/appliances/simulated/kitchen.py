"""A whole simulated appliance bus with its manager: :class:`SimulatedKitchen`.

What a simulated run uses: one simulated module per device (from a kitchen layout or the
default cell) on a :class:`SimulatedBus`, and an :class:`ApplianceManager` on top. The
executor calls :meth:`SimulatedKitchen.update` with its simulation time every tick and asks
conditions the same way it would of a real manager::

    kitchen = SimulatedKitchen()
    kitchen.open()
    kitchen.manager.send("deep_fryer", "heat", {"setpoint": 453.15})
    kitchen.update(t)                       # every tick: physics to t, then one bus poll
    kitchen.condition("deep_fryer", "at_temperature")
"""

from __future__ import annotations

from collections.abc import Iterable

from yori.hardware.appliances.device import ApplianceDevice, default_devices, devices_by_name
from yori.hardware.appliances.fault import ApplianceFault
from yori.hardware.appliances.manager import ApplianceManager
from yori.hardware.appliances.simulated.bus import SimulatedBus
from yori.hardware.appliances.simulated.module import SIMULATED_MODULES, SimulatedModule

__all__ = ["SimulatedKitchen"]


class SimulatedKitchen:
    """Simulated modules for ``devices`` on one bus, driven through a real manager."""

    def __init__(
        self,
        devices: Iterable[ApplianceDevice] | None = None,
        *,
        loss: float = 0.0,
        corruption: float = 0.0,
        seed: int = 0,
        timeout: float = 0.02,
        retries: int = 2,
    ) -> None:
        import yori.hardware.appliances.simulated  # noqa: F401 - registers every model

        by_name = devices_by_name(default_devices() if devices is None else devices)
        self.modules: dict[str, SimulatedModule] = {
            name: SIMULATED_MODULES[d.type_name](d.module_id) for name, d in by_name.items()
        }
        self.bus = SimulatedBus(self.modules.values(), loss=loss, corruption=corruption, seed=seed)
        self.manager = ApplianceManager(
            self.bus, by_name.values(), timeout=timeout, retries=retries
        )

    def open(self) -> tuple[ApplianceFault, ...]:
        """PING every module (see :meth:`ApplianceManager.open`)."""
        return self.manager.open()

    def update(self, t: float) -> None:
        """Advance the modules' physics to simulation time ``t``, then one manager poll."""
        self.bus.advance_to(t)
        self.manager.poll()

    def module(self, device: str) -> SimulatedModule:
        """The simulated module behind ``device`` (for world events and fault injection)."""
        self.manager.device(device)  # UnknownNameError with the choices
        return self.modules[device]

    def condition(self, device: str, name: str) -> bool:
        return self.manager.condition(device, name)

    def check(self, expression: str) -> bool:
        return self.manager.check(expression)

    @property
    def faults(self) -> tuple[ApplianceFault, ...]:
        return self.manager.faults
