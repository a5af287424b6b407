"""A pour empties a basket into a pan in MuJoCo, where the plan says the food lands.

The penne (one rigid 10 cm cup) lies on the basket's wall until the wall tips past horizontal
by its friction angle (``PlanContext.spill_angle``), slides out over the lowest rim and falls
into the pan (``PlanContext.landing``): the physics level must find it resting in the pan.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.engine.checks import validate_files

RECIPE = Path(__file__).parent / "recipes" / "pour_basket_into_pan.yaml"


@pytest.mark.slow
def test_a_basket_pour_lands_the_penne_in_the_pan() -> None:
    report = validate_files([RECIPE], "physics")
    (file_report,) = report.files
    assert file_report.levels_run[-1] == "physics"
    assert not file_report.errors, "\n".join(
        f"{d.code} {d.position}: {d.message}" for d in file_report.errors
    )


def test_a_pour_that_tips_too_little_is_refused_at_plan_time(tmp_path: Path) -> None:
    text = RECIPE.read_text().replace(
        "into: induction_pan, angle: 130 deg", "into: induction_pan, angle: 100 deg"
    )
    path = tmp_path / "shallow.yaml"
    path.write_text(text)
    report = validate_files([path], "kinematic")
    (file_report,) = report.files
    (error,) = file_report.errors
    assert error.code == "K001"
    assert "slides out of it only past 122 deg" in error.message
    assert error.position.line == 24
