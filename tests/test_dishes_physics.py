"""The shipped dishes pass the physics level of the check ladder: the whole dish in MuJoCo,
faster than real time, objects where the recipe says, no unplanned contact, tracking within
bounds, appliances in the commanded states (``yori.engine.validation.physics``).

Each run simulates the whole dish (20-40 minutes of cooking, waits fast-forwarded) in about a
minute of wall time; the test fails with every finding of a dish that does not pass.
"""

from __future__ import annotations

import pytest
from tests.test_dishes_execute import RECIPES

from yori.engine.validation.checks import validate_files

DISHES = [
    "steak_frites.yaml",
    "tomato_penne_pasta.yaml",
    "spicy_fried_chicken.yaml",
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
