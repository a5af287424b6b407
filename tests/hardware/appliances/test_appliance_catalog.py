"""The appliance catalog: names, ranges, SI conversion, validation messages."""

from __future__ import annotations

import math

import pytest

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.appliances.catalog import (
    CATALOG,
    DEFAULT_MODULE_IDS,
    SPICES,
    ApplianceCommandError,
    Dimension,
    appliance_type,
    display,
    to_si,
)

EXPECTED_TYPES = {
    "deep_fryer",
    "pasta_cooker",
    "convection_oven",
    "salamander_broiler",
    "induction_cooktop",
    "spice_dispenser",
    "rotating_pot",
    "food_processor",
    "storage_shelf",
    "dish_trolley",
    "tool_rack",
}


def test_catalog_has_every_module_of_the_cell() -> None:
    assert set(CATALOG) == EXPECTED_TYPES


def test_default_ids_are_unique_and_fit_one_byte() -> None:
    ids = list(DEFAULT_MODULE_IDS.values())
    assert len(set(ids)) == len(EXPECTED_TYPES)
    assert all(1 <= i <= 0xFE for i in ids)


def test_si_conversions() -> None:
    assert to_si(180.0, "temperature") == pytest.approx(453.15)
    assert to_si(2.0, Dimension.MASS) == pytest.approx(0.002)
    assert to_si(60.0, "angular_velocity") == pytest.approx(2 * math.pi)
    assert display(453.15, "temperature") == "180 degC"
    assert display(0.002, "mass") == "2 g"


def test_fryer_ranges_in_si() -> None:
    setpoint = appliance_type("deep_fryer").command("heat").params["setpoint"]
    assert setpoint.dimension is Dimension.TEMPERATURE
    assert setpoint.minimum == pytest.approx(293.15)
    assert setpoint.maximum == pytest.approx(473.15)
    assert setpoint.default == pytest.approx(453.15)


def test_validate_fills_defaults_in_catalog_order() -> None:
    spin = appliance_type("rotating_pot").validate("spin", {})
    assert list(spin) == ["speed", "duration"]
    assert spin["speed"] == pytest.approx(2 * math.pi)
    assert spin["duration"] == 0.0


def test_out_of_range_names_the_valid_range() -> None:
    with pytest.raises(ApplianceCommandError) as err:
        appliance_type("deep_fryer").validate("heat", {"setpoint": to_si(250.0, "temperature")})
    message = str(err.value)
    assert "deep_fryer.heat" in message
    assert "250 degC" in message
    assert "20 degC..200 degC" in message
    assert isinstance(err.value, InvalidInputError)


def test_oven_accepts_its_wider_range() -> None:
    out = appliance_type("convection_oven").validate("heat", {"setpoint": 523.15})
    assert out["setpoint"] == pytest.approx(523.15)


@pytest.mark.parametrize("amount_g", [0.05, 50.5])
def test_dispense_amount_bounds(amount_g: float) -> None:
    with pytest.raises(ApplianceCommandError, match=r"0\.1 g\.\.50 g"):
        appliance_type("spice_dispenser").validate(
            "dispense", {"spice": "salt", "amount": amount_g * 1e-3}
        )


def test_required_choice_is_required_and_checked() -> None:
    dispenser = appliance_type("spice_dispenser")
    with pytest.raises(ApplianceCommandError, match="missing parameter 'spice'"):
        dispenser.validate("dispense", {"amount": 0.002})
    with pytest.raises(UnknownNameError, match="did you mean 'paprika'"):
        dispenser.validate("dispense", {"spice": "paprica"})
    assert dispenser.validate("dispense", {"spice": "salt"})["amount"] == pytest.approx(0.002)


def test_unknown_names_suggest() -> None:
    with pytest.raises(UnknownNameError, match="did you mean 'deep_fryer'"):
        appliance_type("deep_fyer")
    with pytest.raises(UnknownNameError, match="did you mean 'lower_basket'"):
        appliance_type("deep_fryer").command("lower_baskit")
    with pytest.raises(UnknownNameError, match="did you mean 'setpoint'"):
        appliance_type("deep_fryer").validate("heat", {"setpont": 400.0})
    with pytest.raises(UnknownNameError, match="did you mean 'at_temperature'"):
        appliance_type("deep_fryer").condition("at_temprature")


@pytest.mark.parametrize("bad", ["hot", True, float("nan")])
def test_wrong_types_rejected(bad: object) -> None:
    with pytest.raises(ApplianceCommandError):
        appliance_type("deep_fryer").validate("heat", {"setpoint": bad})


def test_every_condition_is_a_boolean_status_field() -> None:
    for t in CATALOG.values():
        assert t.conditions, t.name
        assert "ready" in t.conditions
        for cond in t.conditions:
            assert t.condition(cond).dimension is Dimension.BOOLEAN


def test_every_default_is_inside_its_range() -> None:
    for t in CATALOG.values():
        for c in t.commands.values():
            for p in c.params.values():
                if p.default is not None:
                    assert p.check(p.default, f"{t.name}.{c.name}") == p.default


def test_choice_encoding_round_trips() -> None:
    spice = appliance_type("spice_dispenser").command("dispense").params["spice"]
    for index, name in enumerate(SPICES):
        assert spice.encode(name) == float(index)
        assert spice.decode(float(index)) == name
    with pytest.raises(ApplianceCommandError):
        spice.decode(float(len(SPICES)))
