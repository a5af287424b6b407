"""The four shipped dishes pass the static, kinematic and dynamic levels of the check ladder.

Each dish is planned skill by skill against the predicted belief (``Cell.predict``); the test
fails with every diagnostic (file:line:col, step, arm, residual or margin) of a dish that does
not. The predicted dish time (sum of the planned segment durations, waits included) is printed
(``pytest -s`` shows it).
"""

from __future__ import annotations

import pytest
from tests.test_dishes_execute import DISHES, RECIPES

from yori.engine.cell import Cell
from yori.engine.validation.checks import validate_files


@pytest.mark.slow
@pytest.mark.parametrize("dish", DISHES)
def test_dish_passes_static_kinematic_dynamic(dish: str) -> None:
    path = RECIPES / dish
    report = validate_files([path], "dynamic")
    (file_report,) = report.files
    assert file_report.levels_run == ("static", "kinematic", "dynamic")
    assert not file_report.errors, "\n".join(
        f"{d.code} {d.position}: {d.message}" for d in file_report.errors
    )

    steps = Cell.from_recipe(path).predict()
    assert all(s.error is None for s in steps)
    arm_time = sum(s.plan.duration for s in steps if s.plan is not None and s.call.arms)
    total = sum(seg.duration for s in steps if s.plan is not None for seg in s.plan.segments)
    assert total > 0.0
    print(
        f"\n{dish}: predicted dish time {total:.1f} s ({total / 60:.1f} min), "
        f"{len(steps)} planned skill calls, arm-step time {arm_time:.1f} s"
    )
