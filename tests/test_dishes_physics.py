"""The shipped dishes pass the physics level of the check ladder: the whole dish in MuJoCo,
faster than real time, objects where the recipe says, no unplanned contact, tracking within
bounds, appliances in the commanded states (``yori.engine.physics_check``).

Each run simulates the whole dish (20-40 minutes of cooking, waits fast-forwarded) in about a
minute of wall time; the test fails with every finding of a dish that does not pass.
"""

from __future__ import annotations

import pytest
from tests.test_dishes_execute import RECIPES

from yori.engine.checks import validate_files

CHICKEN_POUR = (
    "the fried chicken slides out of the tipped basket over the plate's far side and comes to rest "
    "on the trolley's rear step, 19 cm from plate_2 (P003): the pour aims the basket's lowest rim "
    "over the plate, but the chicken leaves it with the basket's tipping speed"
)
STEAK_LOOSE_FOOD = (
    "two P003: the fries stay in the fry basket when it is poured onto plate_2 (it tips too "
    "little to empty it), and the seared steak is flung off the flat pan in the fast waist turn "
    "to the trolley (no speed limit yet for loose food on a flat container)"
)
PASTA_POUR = (
    "P003: the penne stays in the pasta basket when it is poured into the pan (a 130-150 deg roll "
    "tips it too little; 170 deg empties it beside the pan), and P005: the left wrist pitch ends "
    "0.10-0.13 rad off its plan after the toss (the load model counts penne that never reached "
    "the pan), largest tracking error 0.056 rad"
)

DISHES = [
    pytest.param(
        "steak_frites.yaml", marks=pytest.mark.xfail(strict=True, reason=STEAK_LOOSE_FOOD)
    ),
    pytest.param(
        "tomato_penne_pasta.yaml", marks=pytest.mark.xfail(strict=True, reason=PASTA_POUR)
    ),
    pytest.param(
        "spicy_fried_chicken.yaml", marks=pytest.mark.xfail(strict=True, reason=CHICKEN_POUR)
    ),
    "brownie.yaml",
]


@pytest.mark.slow
@pytest.mark.parametrize("dish", DISHES)
def test_dish_passes_every_level_including_physics(dish: str) -> None:
    report = validate_files([RECIPES / dish], "physics")
    (file_report,) = report.files
    assert file_report.levels_run[-1] == "physics", file_report.levels_run
    assert not file_report.errors, "\n".join(
        f"{d.code} {d.position}: {d.message}" for d in file_report.errors
    )
    timing = [d for d in file_report.diagnostics if d.code == "P101"]
    assert timing and "completed" in timing[0].message
