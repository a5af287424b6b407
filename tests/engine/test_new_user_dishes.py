"""Dishes written as a new user would from docs/recipes.md: the default kitchen, no waypoint
frames, no empty-arm moves to steer the waist. The planner chooses each block's waist angle
from every frame the block's branches work at.

* ``new_user_one_arm``: one block in which the left arm takes the steak off the shelf and
  puts it into the pan (shelf and cooktop ~110 deg apart: the waist faces both).
* ``new_user_two_modules``: the left arm at the shelf while the right arm takes the fry basket
  off the fryer, in one ``parallel`` block.
* ``new_user_plating``: the left arm at the shelf and the cooktop, the right arm plating the
  steak onto a plate on the trolley (behind the robot: a turn of ~130 deg from the cooktop).
* ``new_user_top_level``: no block at all: the left arm takes the fry basket from home, then
  the right arm a plate, each step's IK free to use the waist. The basket's pre-grasp IK
  alone folds the left upper arm 31 mm into the pedestal (K001 before goals were checked for
  contact); the planner takes the next goal that is clear.
* ``new_user_oven``: the right arm slides the brownie tray from the trolley into the oven
  under the salamander grill and takes it out again, with no waypoint frame: the planner
  approaches the oven's tray slot along its axis on a straight line and turns the block's waist
  to an angle the arm works from there.
* ``new_user_sequential``: no block, two arms one after the other: the right arm's grasp of
  the steak in the pan (the whole-body WDLS from the left arm's last pose stalled 36 mm short:
  the arm alone is then tried with the waist set on a grid nearest the target's bearing, here
  0 deg, which reaches it), then plating it onto plate_1.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.engine.cell import Cell
from yori.exceptions import EXIT_OK

RECIPES = Path(__file__).resolve().parent / "recipes"
DISHES = [
    "new_user_one_arm.yaml",
    "new_user_two_modules.yaml",
    "new_user_plating.yaml",
    "new_user_top_level.yaml",
    "new_user_oven.yaml",
    "new_user_sequential.yaml",
]


def test_the_dishes_name_no_waypoint_frame() -> None:
    from yori.kitchen import load_layout

    kitchen = Path(__file__).resolve().parents[2] / "src/yori/data/kitchens/yori_cell.yaml"
    waypoints = {n for n, f in load_layout(kitchen).frames().items() if f.kind == "work"}
    for dish in DISHES:
        text = (RECIPES / dish).read_text(encoding="utf-8")
        assert not [w for w in waypoints if w in text], dish


def test_each_dish_passes_static_kinematic_dynamic(capsys: pytest.CaptureFixture[str]) -> None:
    paths = [str(RECIPES / d) for d in DISHES]
    assert main(["validate", *paths, "--level", "dynamic", "--format", "json"]) == 0
    files = json.loads(capsys.readouterr().out)["files"]
    assert [f["levels_run"] for f in files] == [["static", "kinematic", "dynamic"]] * len(DISHES)
    assert [f["diagnostics"] for f in files] == [[]] * len(DISHES)


def test_the_planner_turns_the_waist_to_face_every_place_of_a_branch() -> None:
    predicted = Cell.from_recipe(RECIPES / "new_user_plating.yaml").predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    turns = [np.degrees(float(p.plan.q_end[0])) for p in predicted if p.call.skill == "waist_turn"]  # type: ignore[union-attr]
    # shelf (bearing 108 deg) and cooktop (0 deg) from one angle; the cooktop for the right
    # arm's grasp; the trolley (180 deg) behind the robot for the right arm's plating
    assert len(turns) == 3
    assert 0.0 < turns[0] < 60.0, turns
    assert turns[2] < -90.0, turns
    placed = predicted[-1].after
    assert placed is not None and placed.inside.get("steak", ("",))[0] == "plate_1"


def test_a_top_level_step_takes_a_goal_clear_of_the_pedestal() -> None:
    from yori.world.collision import CollisionChecker

    cell = Cell.from_recipe(RECIPES / "new_user_top_level.yaml")
    predicted = cell.predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    change = predicted[0].plan
    assert change is not None
    pre = next(s for s in change.segments if s.label == "pre-grasp fry_basket")
    checker: CollisionChecker = cell.collisions()
    checker.place(cell.initial_state().poses)
    q = np.asarray(pre.trajectory.q)[-1]  # type: ignore[union-attr]
    query = checker.state_query(q, {}, {})
    assert checker.state_contacts(q, query) == []
    # the IK's own goal for it lies 31 mm deep in the pedestal: this one is another
    assert abs(float(q[1]) - 1.388) > 0.5


@pytest.mark.slow
@pytest.mark.parametrize("dish", [DISHES[0], DISHES[3], DISHES[4], DISHES[5]])
def test_the_dish_executes_in_mujoco(
    dish: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.telemetry.reader import read_log

    log = tmp_path / "dish.mcap"
    code = main(["execute", str(RECIPES / dish), "--record", str(log), "--quiet"])
    out = capsys.readouterr()
    assert code == EXIT_OK, out.out + out.err
    data = read_log(log)
    started = {e.step_id for e in data.events if e.kind == "step_started"}
    succeeded = {e.step_id for e in data.events if e.kind == "step_succeeded"}
    assert data.complete and started and started == succeeded
    assert not [e for e in data.events if e.kind in ("step_failed", "fault", "safe_stop")]


def test_steps_without_blocks_plan_for_both_arms() -> None:
    predicted = Cell.from_recipe(RECIPES / "new_user_sequential.yaml").predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    placed = predicted[-2].after
    assert placed is not None and placed.inside.get("steak", ("",))[0] == "plate_1"


def test_a_load_pressed_into_its_plate_is_let_go_from_above_it(tmp_path: Path) -> None:
    # plate_2: the steak, tilted in the right gripper, put exactly onto the plate meets it by
    # 3 mm; it is let go from 5 mm above instead
    text = (RECIPES / "new_user_plating.yaml").read_text(encoding="utf-8")
    path = tmp_path / "plate_2.yaml"
    path.write_text(text.replace("plate_1", "plate_2"), encoding="utf-8")
    predicted = Cell.from_recipe(path).predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    carry = [p for p in predicted if p.call.skill == "transport" and p.call.arms == ("right",)]
    assert carry and carry[-1].plan is not None
    assert carry[-1].plan.segments[-1].label == "onto plate_2 (from 5 mm above)"
    placed = predicted[-2].after
    assert placed is not None and placed.inside.get("steak", ("",))[0] == "plate_2"


def test_an_idle_arm_in_the_way_is_named_with_what_to_do(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    recipe = RECIPES / "new_user_idle_arm.yaml"
    assert main(["validate", str(recipe), "--level", "kinematic"]) == 3
    out = capsys.readouterr().out
    (error,) = [t for t in out.splitlines() if "error[K001]" in t]
    assert "left_tool_changer into induction_pan" in error
    assert "the left arm, idle, is carried into it as the waist turns" in error
    assert "`move: {arm: left, pose: stow}`" in error
    # and the advice holds: the left arm stowed first, the same steps plan
    text = recipe.read_text(encoding="utf-8").replace(
        "steps:\n", "steps:\n  - move: {arm: left, pose: stow}\n", 1
    )
    stowed = tmp_path / "stowed.yaml"
    stowed.write_text(text, encoding="utf-8")
    assert main(["validate", str(stowed), "--level", "kinematic"]) == 0


@pytest.mark.slow
def test_the_oven_dish_ends_with_the_tray_on_the_trolley(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The physics level runs the dish in MuJoCo and judges where the tray ends: on the
    trolley's tray slot (no P-level error), every contact planned."""
    recipe = str(RECIPES / "new_user_oven.yaml")
    assert main(["validate", recipe, "--format", "json"]) == 0
    (file,) = json.loads(capsys.readouterr().out)["files"]
    assert file["levels_run"] == ["static", "kinematic", "dynamic", "physics"]
    assert not [d for d in file["diagnostics"] if d["severity"] == "error"]
