"""Units: SI conversion and dimension checks."""

from __future__ import annotations

import math

import pytest
from pydantic_core import PydanticCustomError

from yori.schemas.units import Dimension, parse_quantity


@pytest.mark.parametrize(
    ("text", "dim", "si"),
    [
        ("240 s", Dimension.TIME, 240.0),
        ("4 min", Dimension.TIME, 240.0),
        ("250 ms", Dimension.TIME, 0.25),
        ("180 degC", Dimension.TEMPERATURE, 453.15),
        ("180°C", Dimension.TEMPERATURE, 453.15),
        ("300 K", Dimension.TEMPERATURE, 300.0),
        ("4 cm", Dimension.LENGTH, 0.04),
        ("0.6 kg", Dimension.MASS, 0.6),
        ("20 g", Dimension.MASS, 0.02),
        ("2 Hz", Dimension.FREQUENCY, 2.0),
        ("30 deg", Dimension.ANGLE, math.pi / 6),
        ("120 rpm", Dimension.ANGULAR_VELOCITY, 4 * math.pi),
        ("3 N", Dimension.FORCE, 3.0),
        ("500 W", Dimension.POWER, 500.0),
        ("1.5 kW", Dimension.POWER, 1500.0),
        ("200 ml", Dimension.VOLUME, 2e-4),
        ("1e-3 m", Dimension.LENGTH, 0.001),
        (12, Dimension.LENGTH, 12.0),
        (0.5, Dimension.TIME, 0.5),
    ],
)
def test_converts_to_si(text: object, dim: Dimension, si: float) -> None:
    assert parse_quantity(text, dim) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "dim", "kind", "fragment"),
    [
        ("4 cm", Dimension.TIME, "unit_dimension", "is a length, expected a time"),
        ("180 degC", Dimension.MASS, "unit_dimension", "is a temperature"),
        ("4 cmm", Dimension.LENGTH, "unit_syntax", "did you mean 'mm'"),
        ("four cm", Dimension.LENGTH, "unit_syntax", "malformed quantity"),
        (True, Dimension.TIME, "unit_syntax", "got bool"),
        ([1], Dimension.TIME, "unit_syntax", "got list"),
        (float("nan"), Dimension.TIME, "unit_syntax", "finite"),
        ("inf s", Dimension.TIME, "unit_syntax", "malformed"),
    ],
)
def test_rejects_wrong_units(text: object, dim: Dimension, kind: str, fragment: str) -> None:
    with pytest.raises(PydanticCustomError) as info:
        parse_quantity(text, dim)
    assert info.value.type == kind
    assert fragment in info.value.message()


def test_braces_in_input_are_kept_literally() -> None:
    with pytest.raises(PydanticCustomError) as info:
        parse_quantity("{x} s{", Dimension.TIME)
    assert "'{x} s{'" in info.value.message()
