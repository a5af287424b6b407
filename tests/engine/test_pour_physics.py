"""A pour empties a basket into a pan in MuJoCo, where the plan says the food lands.

The penne (one rigid 10 cm cup) lies on the basket's wall until the wall tips past horizontal
by its friction angle (``PlanContext.spill_angle``), slides out over the lowest rim and falls
into the pan (``PlanContext.landing``): the physics level must find it resting in the pan.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.engine.validation.checks import validate_files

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
    assert error.position.line == 30


def test_the_rim_the_food_leaves_over_moves_no_faster_than_the_limit() -> None:
    import numpy as np

    from yori.engine.cell import Cell
    from yori.skills.builtin.pour import POUR_RIM_SPEED

    cell = Cell.from_recipe(RECIPE)
    steps = cell.predict()
    k = next(i for i, s in enumerate(steps) if s.call.skill == "pour" and s.call.arms == ("right",))
    before, plan = steps[k - 1].after, steps[k].plan
    assert before is not None and plan is not None
    ctx = cell.context(before)
    held = before.held["right"]
    assert held.name == "pasta_basket" and before.inside["penne"][0] == "pasta_basket"
    spill = ctx.spill_angle("pasta_basket")
    (tilt,) = [seg for seg in plan.segments if seg.label == "tilt"]
    # a 3 s pour tilts for a third of it unless that swings the rim too fast: here it does
    assert tilt.duration > 1.0 + 0.1
    q, dt = np.asarray(tilt.trajectory.q), tilt.duration / (len(tilt.trajectory.q) - 1)
    poses = [ctx.tcp("right", qk) @ held.tcp_T_object for qk in q]
    first = next(i for i, T in enumerate(poses) if np.arccos(np.clip(T[2, 2], -1, 1)) > spill)
    lip = np.linalg.solve(poses[first], np.append(ctx.spill_point("pasta_basket", poses[first]), 1))
    speed = np.linalg.norm((poses[first + 1] @ lip - poses[first - 1] @ lip)[:3]) / (2 * dt)
    assert 0.8 * POUR_RIM_SPEED < speed < 1.1 * POUR_RIM_SPEED, speed
