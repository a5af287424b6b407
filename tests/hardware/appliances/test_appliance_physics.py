"""Plausibility of the simulated modules' physics, driven over the bus like the executor would."""

from __future__ import annotations

import math

import pytest

from yori.hardware.appliances.catalog import to_si
from yori.hardware.appliances.manager import ApplianceManager, CommandState
from yori.hardware.appliances.simulated import (
    AMBIENT,
    FoodLoad,
    SimulatedBus,
    SimulatedDeepFryer,
    SimulatedPastaCooker,
)


@pytest.fixture
def kitchen() -> tuple[SimulatedBus, ApplianceManager]:
    bus = SimulatedBus.kitchen()
    manager = ApplianceManager(bus)
    manager.open()
    return bus, manager


def wait(bus: SimulatedBus, manager: ApplianceManager, condition: str, limit: float) -> float:
    """Advance in 0.5 s ticks, polling, until ``condition``; returns the time it took."""
    t0 = bus.now()
    while not manager.check(condition):
        if bus.now() - t0 > limit:
            raise AssertionError(f"{condition} not reached within {limit} s")
        bus.advance(0.5)
        manager.refresh(condition.split(".")[0])
    return bus.now() - t0


def celsius(kelvin: float) -> float:
    return kelvin - 273.15


def test_fryer_heat_up_time_matches_first_order_model(kitchen) -> None:
    bus, manager = kitchen
    fryer = bus.module("deep_fryer")
    assert isinstance(fryer, SimulatedDeepFryer)
    manager.execute("deep_fryer", "heat", {"setpoint": to_si(180.0, "temperature")})
    took = wait(bus, manager, "deep_fryer.at_temperature", 1800.0)
    # C dT/dt = P - k (T - Ta)  =>  t(T) = -C/k ln(1 - k (T - Ta) / P); at_temperature at 175 degC
    c, k, p = 7.4 * 2000.0 + 1500.0, 2.5, 3200.0
    expected = -c / k * math.log(1.0 - k * 155.0 / p)
    assert took == pytest.approx(expected, abs=1.0)
    assert 12 * 60 < took < 17 * 60  # an 8 L, 3.2 kW countertop fryer takes about a quarter hour
    # energy check: at least the sensible heat of oil and pan at full power
    assert took >= c * 155.0 / p


def test_fryer_thermostat_holds_the_setpoint(kitchen) -> None:
    bus, manager = kitchen
    manager.execute("deep_fryer", "heat", {"setpoint": to_si(180.0, "temperature")})
    bus.advance(1200.0)
    temps = []
    for _ in range(600):
        bus.advance(1.0)
        status = manager.refresh("deep_fryer")
        assert status is not None
        temps.append(celsius(status.number("temperature")))
    assert min(temps) > 177.5 and max(temps) < 180.5  # 2 K hysteresis band
    assert manager.check("deep_fryer.at_temperature")


def test_fryer_drops_on_a_frozen_load_and_recovers(kitchen) -> None:
    bus, manager = kitchen
    fryer = bus.module("deep_fryer")
    assert isinstance(fryer, SimulatedDeepFryer)
    manager.execute("deep_fryer", "heat", {"setpoint": to_si(180.0, "temperature")})
    wait(bus, manager, "deep_fryer.at_temperature", 1800.0)
    bus.advance(300.0)
    before = celsius(fryer.temperature)
    fryer.load_basket(FoodLoad.frozen_fries(0.5))
    assert manager.execute("deep_fryer", "lower_basket").state is CommandState.ACCEPTED
    manager.execute("deep_fryer", "start_timer", {"duration": 240.0})
    trace = []
    for _ in range(240):
        bus.advance(1.0)
        trace.append(celsius(fryer.temperature))
    drop = before - min(trace)
    assert 15.0 < drop < 40.0  # frozen fries pull a fryer down by 20-30 K
    assert trace.index(min(trace)) < 120  # the minimum comes early in the fry
    assert trace[-1] > min(trace) + 10.0  # and the oil recovers while frying
    manager.poll_all()
    assert manager.check("deep_fryer.timer_done")
    assert manager.check("deep_fryer.basket_down")
    assert fryer.load is not None and fryer.load.water < 0.3 * 0.5 * 0.5  # most water fried off
    recovered = wait(bus, manager, "deep_fryer.at_temperature", 600.0)
    assert recovered < 300.0


def test_empty_basket_does_not_cool_the_oil() -> None:
    fryer = SimulatedDeepFryer(temperature=to_si(180.0, "temperature"))
    fryer.apply("heat", {"setpoint": to_si(180.0, "temperature")})
    fryer.apply("lower_basket", {})
    fryer.advance(60.0)
    assert celsius(fryer.temperature) > 177.0


def test_pasta_water_boils_and_never_exceeds_100_degC(kitchen) -> None:
    bus, manager = kitchen
    cooker = bus.module("pasta_cooker")
    assert isinstance(cooker, SimulatedPastaCooker)
    manager.execute("pasta_cooker", "heat")  # default setpoint: 100 degC, keep boiling
    took = wait(bus, manager, "pasta_cooker.boiling", 1800.0)
    # 12 kg water + 3 kJ/K vessel from 20 to 100 degC at 6 kW: >= 11.6 min of sensible heat
    assert (12 * 4186.0 + 3000.0) * 80.0 / 6000.0 <= took < 16 * 60
    hottest = cooker.temperature
    water_before = cooker.water
    cooker.load_basket(FoodLoad.dry_pasta(0.5))
    manager.execute("pasta_cooker", "lower_basket")
    for _ in range(1200):
        bus.advance(1.0)
        hottest = max(hottest, cooker.temperature)
    assert hottest <= to_si(100.0, "temperature") + 1e-9
    # the heater's surplus boils water away: about P / L = 2.7 g/s less losses
    lost = water_before - cooker.water
    assert 2.0 < lost < 1200.0 * 6000.0 / 2.257e6
    manager.poll_all()
    assert manager.check("pasta_cooker.boiling")


def test_spice_dispenser_delivers_within_tolerance(kitchen) -> None:
    bus, manager = kitchen
    for grams in (0.1, 2.0, 7.5, 50.0):
        manager.execute("spice_dispenser", "dispense", {"spice": "salt", "amount": grams * 1e-3})
        took = wait(bus, manager, "spice_dispenser.done", 120.0)
        status = manager.status("spice_dispenser")
        assert status is not None
        got = status.number("amount_dispensed") * 1e3
        assert got == pytest.approx(grams, abs=0.01)  # 10 mg
        assert got >= grams - 1e-6
        # 2 g/s coarse, 0.2 g/s for the last 0.2 g: the dose takes about that long
        coarse = max(grams - 0.2, 0.0)
        assert took == pytest.approx(coarse / 2.0 + (grams - coarse) / 0.2, rel=0.15, abs=0.5)
    status = manager.status("spice_dispenser")
    assert status is not None
    assert status.number("stock_salt") * 1e3 == pytest.approx(200.0 - 59.6, abs=0.05)


def test_spice_dispenser_refuses_more_than_its_stock(kitchen) -> None:
    bus, manager = kitchen
    dispenser = bus.module("spice_dispenser")
    dispenser.stock["paprika"] = 0.004  # type: ignore[attr-defined]
    refused = manager.execute("spice_dispenser", "dispense", {"spice": "paprika", "amount": 0.005})
    assert refused.state is CommandState.REJECTED
    assert "not enough paprika: 4 g left, 5 g requested" in refused.reason
    assert dispenser.stock["paprika"] == 0.004  # type: ignore[attr-defined]
    ok = manager.execute("spice_dispenser", "dispense", {"spice": "paprika", "amount": 0.004})
    assert ok.state is CommandState.ACCEPTED
    busy = manager.execute("spice_dispenser", "dispense", {"spice": "salt", "amount": 0.001})
    assert busy.state is CommandState.REJECTED and busy.reason.startswith("busy")


def test_rotating_pot_spins_up_first_order(kitchen) -> None:
    bus, manager = kitchen
    target = to_si(120.0, "angular_velocity")
    manager.execute("rotating_pot", "spin", {"speed": target, "duration": 10.0})
    bus.advance(0.8)  # one time constant
    status = manager.refresh("rotating_pot")
    assert status is not None
    assert status.number("speed") == pytest.approx(target * (1 - math.exp(-1)), rel=0.01)
    took = 0.8 + wait(bus, manager, "rotating_pot.at_speed", 10.0)
    assert took == pytest.approx(0.8 * math.log(20), abs=0.5)  # within 5 % after 3 tau
    wait(bus, manager, "rotating_pot.spin_done", 12.0)
    wait(bus, manager, "rotating_pot.stopped", 10.0)
    assert bus.now() == pytest.approx(10.0 + 0.8 * math.log(target / 0.1), abs=1.0)


def test_oven_heats_and_loses_heat_with_the_door_open(kitchen) -> None:
    bus, manager = kitchen
    manager.execute("convection_oven", "heat", {"setpoint": to_si(180.0, "temperature")})
    took = wait(bus, manager, "convection_oven.at_temperature", 1800.0)
    assert 6 * 60 < took < 15 * 60
    manager.execute("convection_oven", "open_door")
    wait(bus, manager, "convection_oven.door_open", 5.0)
    bus.advance(60.0)
    manager.poll_all()
    assert not manager.check("convection_oven.at_temperature")
    manager.execute("convection_oven", "close_door")
    wait(bus, manager, "convection_oven.ready", 5.0)
    assert wait(bus, manager, "convection_oven.at_temperature", 600.0) < 300.0


def test_salamander_heats_faster_than_the_oven(kitchen) -> None:
    bus, manager = kitchen
    manager.execute("salamander_broiler", "heat")
    took = wait(bus, manager, "salamander_broiler.at_temperature", 1800.0)
    assert 3 * 60 < took < 8 * 60


def test_cooktop_hold_reaches_and_holds_the_pan_temperature(kitchen) -> None:
    bus, manager = kitchen
    setpoint = to_si(200.0, "temperature")
    manager.execute("induction_cooktop", "hold", {"setpoint": setpoint})
    took = wait(bus, manager, "induction_cooktop.at_temperature", 600.0)
    # 750 J/K pan, 0.9 x 3500 W: >= 43 s of sensible heat from 20 to 195 degC
    assert 750.0 * 175.0 / 3150.0 <= took < 120.0
    cooktop = bus.module("induction_cooktop")
    bus.advance(300.0)
    assert cooktop.temperature == pytest.approx(setpoint, abs=1.0)  # type: ignore[attr-defined]
    assert cooktop.temperature < setpoint + 10.0  # type: ignore[attr-defined]


def test_cooktop_refuses_without_a_pan(kitchen) -> None:
    bus, manager = kitchen
    bus.module("induction_cooktop").pan_present = False  # type: ignore[attr-defined]
    outcome = manager.execute("induction_cooktop", "heat", {"power": 2000.0})
    assert outcome.state is CommandState.REJECTED and "no pan" in outcome.reason
    assert bus.module("induction_cooktop").temperature == AMBIENT  # type: ignore[attr-defined]


def test_food_processor_and_trolley_motions(kitchen) -> None:
    bus, manager = kitchen
    manager.execute("food_processor", "dice", {"duration": 8.0})
    assert wait(bus, manager, "food_processor.done", 20.0) == pytest.approx(8.0, abs=0.5)
    manager.execute("dish_trolley", "advance")
    assert wait(bus, manager, "dish_trolley.ready", 10.0) == pytest.approx(2.5, abs=0.5)
    status = manager.status("dish_trolley")
    assert status is not None and status.number("position") == 1.0
    assert manager.check("dish_trolley.plate_present")
