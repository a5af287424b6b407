"""ApplianceManager over the simulated bus: commands, polling, conditions, retries, faults."""

from __future__ import annotations

import pytest

from yori.exceptions import HardwareError, InvalidInputError, UnknownNameError
from yori.hardware.appliances.catalog import ApplianceCommandError, to_si
from yori.hardware.appliances.device import ApplianceDevice
from yori.hardware.appliances.fault import ApplianceFaultError, FaultKind
from yori.hardware.appliances.manager import ApplianceManager, CommandState
from yori.hardware.appliances.simulated import (
    SimulatedBus,
    SimulatedDeepFryer,
    SimulatedSpiceDispenser,
)
from yori.hardware.appliances.status import ModuleError

FRY = to_si(180.0, "temperature")


def make(**options: object) -> tuple[SimulatedBus, ApplianceManager]:
    bus = SimulatedBus.kitchen(**options)
    manager = ApplianceManager(bus)
    return bus, manager


def test_open_pings_every_module_without_faults() -> None:
    bus, manager = make()
    assert manager.open() == ()
    assert bus.stats.requests == 11


def test_command_is_applied_by_the_addressed_module_only() -> None:
    bus, manager = make()
    outcome = manager.execute("deep_fryer", "heat", {"setpoint": FRY})
    assert outcome.state is CommandState.ACCEPTED
    fryer = bus.module("deep_fryer")
    assert fryer.commands_applied == [("heat", {"setpoint": pytest.approx(FRY, rel=1e-6)})]
    assert all(not m.commands_applied for m in bus if m is not fryer)


def test_invalid_command_rejected_before_the_bus() -> None:
    bus, manager = make()
    with pytest.raises(ApplianceCommandError, match=r"20 degC\.\.200 degC"):
        manager.send("deep_fryer", "heat", {"setpoint": to_si(260.0, "temperature")})
    with pytest.raises(UnknownNameError, match="did you mean 'deep_fryer'"):
        manager.send("deep_fyer", "heat")
    assert bus.stats.requests == 0


def test_nack_reason_reaches_the_outcome() -> None:
    bus = SimulatedBus([SimulatedSpiceDispenser(stock={"salt": 0.001})])
    manager = ApplianceManager(bus, [ApplianceDevice("spice_dispenser", "spice_dispenser", 8)])
    outcome = manager.execute("spice_dispenser", "dispense", {"spice": "salt", "amount": 0.002})
    assert outcome.state is CommandState.REJECTED
    assert outcome.reason == "refused: not enough salt: 1 g left, 2 g requested"
    assert manager.faults == ()


def test_condition_waits_for_a_status_after_the_command() -> None:
    bus, manager = make()
    manager.poll_all()
    assert manager.check("deep_fryer.ready")
    manager.execute("deep_fryer", "lower_basket")
    assert not manager.check("deep_fryer.ready")  # old status predates the command
    status = manager.poll()  # the commanded device is polled first
    assert status is not None and status.device == "deep_fryer"
    assert not manager.check("deep_fryer.ready")  # the lift is moving
    bus.advance(2.5)
    manager.refresh("deep_fryer")
    assert manager.check("deep_fryer.ready")
    assert manager.check("deep_fryer.basket_down")


def test_condition_names_are_checked() -> None:
    _, manager = make()
    with pytest.raises(UnknownNameError, match="did you mean 'at_temperature'"):
        manager.check("deep_fryer.at_temp")
    with pytest.raises(InvalidInputError, match=r"device\.condition"):
        manager.check("deep_fryer")


def test_round_robin_polls_each_module_in_turn() -> None:
    _, manager = make()
    seen = [s.device for s in (manager.poll() for _ in range(22)) if s is not None]
    assert sorted(seen[:11]) == sorted(manager.devices)
    assert seen[11:] == seen[:11]


def test_lossy_bus_is_survived_by_retries() -> None:
    bus, manager = make(loss=0.05, corruption=0.02, seed=7)
    manager.open()
    for i in range(300):
        manager.send("rotating_pot", "spin", {"speed": 1.0 + (i % 10)})
        manager.poll()
        bus.advance(0.05)
    assert manager.faults == ()
    assert bus.stats.dropped > 20 and bus.stats.corrupted > 5
    assert manager.stats.retries >= bus.stats.dropped  # every loss cost a retry
    assert manager.stats.frame_errors >= 1
    pot = bus.module("rotating_pot")
    # each spin was done exactly once although some ACKs were lost and the command repeated
    assert len(pot.commands_applied) == 300


def test_silent_module_becomes_a_fault_within_the_retry_budget() -> None:
    bus, manager = make()
    manager.open()
    bus.module("pasta_cooker").online = False
    t0 = bus.now()
    assert manager.refresh("pasta_cooker") is None
    fault = manager.fault("pasta_cooker")
    assert fault is not None and fault.kind is FaultKind.NO_REPLY
    assert fault.module_id == 7
    assert "3 attempts" in fault.message
    assert bus.now() - t0 == pytest.approx(3 * manager.timeout)
    assert not manager.check("pasta_cooker.ready")
    with pytest.raises(ApplianceFaultError, match="pasta_cooker") as err:
        manager.raise_for_faults()
    assert isinstance(err.value, HardwareError)
    # commands to it fail with the fault's reason, other modules carry on
    failed = manager.execute("pasta_cooker", "heat")
    assert failed.state is CommandState.FAILED and "no reply" in failed.reason
    assert manager.execute("deep_fryer", "heat").state is CommandState.ACCEPTED
    # it comes back: status updates again, but the fault stays latched until reset
    bus.module("pasta_cooker").online = True
    assert manager.refresh("pasta_cooker") is not None
    assert manager.fault("pasta_cooker") is not None
    assert manager.reset("pasta_cooker")
    manager.refresh("pasta_cooker")
    assert manager.faults == () and manager.check("pasta_cooker.ready")
    assert [f.device for f in manager.fault_log] == ["pasta_cooker"]


def test_poll_keeps_serving_others_while_one_is_silent() -> None:
    bus, manager = make()
    bus.module("tool_rack").online = False
    polled = [manager.poll() for _ in range(22)]
    answered = {s.device for s in polled if s is not None}
    assert answered == set(manager.devices) - {"tool_rack"}


def test_module_error_byte_becomes_a_fault() -> None:
    bus, manager = make()
    bus.module("convection_oven").inject_error(ModuleError.SENSOR)
    status = manager.refresh("convection_oven")
    assert status is not None and ModuleError.SENSOR in status.error
    fault = manager.fault("convection_oven")
    assert fault is not None and fault.kind is FaultKind.MODULE_ERROR
    assert "sensor" in fault.message
    assert manager.reset("convection_oven")
    status = manager.refresh("convection_oven")
    assert status is not None and status.error == ModuleError.NONE
    assert manager.faults == ()


def test_wrong_type_at_an_id_is_a_fault() -> None:
    bus = SimulatedBus([SimulatedDeepFryer(module_id=7)])
    manager = ApplianceManager(bus, [ApplianceDevice("pasta_cooker", "pasta_cooker", 7)])
    faults = manager.open()
    assert [f.kind for f in faults] == [FaultKind.WRONG_TYPE]
    assert "expected a pasta_cooker, found a deep_fryer" in faults[0].message


def test_id_conflict_garbles_replies_into_a_fault() -> None:
    bus, manager = make()
    bus.add(SimulatedDeepFryer(module_id=9))  # same ID as the cooktop
    assert manager.refresh("induction_cooktop") is None
    fault = manager.fault("induction_cooktop")
    assert fault is not None and fault.kind is FaultKind.NO_REPLY
    assert bus.stats.collisions == 3
    assert manager.stats.frame_errors >= 3


def test_duplicate_configuration_rejected() -> None:
    bus = SimulatedBus()
    with pytest.raises(InvalidInputError, match="module ID 6 is used by both"):
        ApplianceManager(
            bus, [ApplianceDevice("a", "deep_fryer", 6), ApplianceDevice("b", "pasta_cooker", 6)]
        )
    with pytest.raises(InvalidInputError, match=r"outside 1\.\.254"):
        ApplianceDevice("a", "deep_fryer", 255)
