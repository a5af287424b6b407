"""SimulatedKitchen: the shipped kitchen layout's modules on a simulated bus, ticked by time."""

from __future__ import annotations

import pytest

from yori.exceptions import UnknownNameError
from yori.hardware.appliances.catalog import to_si
from yori.hardware.appliances.device import devices_from
from yori.hardware.appliances.fault import FaultKind
from yori.hardware.appliances.simulated import SimulatedDeepFryer, SimulatedKitchen
from yori.kitchen.loader import load_default_layout


@pytest.fixture
def kitchen() -> SimulatedKitchen:
    devices = devices_from(load_default_layout().appliances().values())
    kitchen = SimulatedKitchen(devices)
    assert kitchen.open() == ()
    return kitchen


def test_layout_names_and_ids_reach_the_bus(kitchen: SimulatedKitchen) -> None:
    assert kitchen.manager.device("cooktop").type_name == "induction_cooktop"
    assert kitchen.module("cooktop").module_id == 9
    with pytest.raises(UnknownNameError, match="did you mean 'oven'"):
        kitchen.module("ovne")


def test_update_follows_simulation_time(kitchen: SimulatedKitchen) -> None:
    kitchen.manager.send("deep_fryer", "heat", {"setpoint": to_si(180.0, "temperature")})
    t = 0.0
    while not kitchen.check("deep_fryer.at_temperature"):
        t += 0.01 * 50  # 50 executor ticks of 10 ms between manager polls
        kitchen.update(t)
        assert t < 1200.0
    assert kitchen.bus.now() == pytest.approx(t)  # nothing timed out, clocks agree
    fryer = kitchen.module("deep_fryer")
    assert isinstance(fryer, SimulatedDeepFryer)
    assert fryer.temperature > to_si(175.0, "temperature") - 1.0


def test_a_silent_module_shows_as_a_fault_while_others_update(kitchen: SimulatedKitchen) -> None:
    kitchen.module("oven").online = False
    for step in range(1, 30):
        kitchen.update(step * 0.1)
    assert [f.device for f in kitchen.faults] == ["oven"]
    assert kitchen.faults[0].kind is FaultKind.NO_REPLY
    assert kitchen.condition("trolley", "ready")
