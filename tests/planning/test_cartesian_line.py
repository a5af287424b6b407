"""Straight-line approach and retreat of a slot entered from the side (the oven's tray slot).

Measured on tests/engine/recipes/new_user_oven.yaml: the tray slid in under the salamander
grill on a straight line along the slot's axis, the empty gripper out the same way, the tray
taken out again. The tool point keeps to the line within 1 mm at the control rate's
interpolation (1 kHz), the tray and the arm stay clear of the salamander all along the line
(the collision model's distance), and a line blocked by something in the opening fails the
step naming what it hits.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.engine.cell import Cell, PredictedStep
from yori.planning.cartesian_line import line_deviation
from yori.skills.base import Segment

pytest.importorskip("mujoco")

RECIPES = Path(__file__).resolve().parents[1] / "engine" / "recipes"
KITCHEN = Path(__file__).resolve().parents[2] / "src/yori/data/kitchens/yori_cell.yaml"
CONTROL_RATE = 1000.0
LINES = ("slide into", "out of", "reach into")


@pytest.fixture(scope="module")
def planned() -> tuple[Cell, list[PredictedStep]]:
    cell = Cell.from_recipe(RECIPES / "new_user_oven.yaml")
    predicted = cell.predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    return cell, predicted


def _lines(predicted: list[PredictedStep]) -> list[tuple[PredictedStep, Segment]]:
    return [
        (p, s)
        for p in predicted
        if p.plan is not None
        for s in p.plan.segments
        if s.label.startswith(LINES) and "oven.tray_slot" in s.label
    ]


def test_the_tool_point_keeps_to_the_straight_line_within_1_mm(
    planned: tuple[Cell, list[PredictedStep]],
) -> None:
    cell, predicted = planned
    lines = _lines(predicted)
    # in with the tray, the empty gripper out, in to grasp, out with the tray
    assert [s.label.split(" oven")[0] for _p, s in lines] == [
        "slide into",
        "out of",
        "reach into",
        "out of",
    ]
    robot = cell.planner.robot
    for _p, seg in lines:
        traj = seg.trajectory
        assert traj is not None
        arm = "right"  # the dish works with the right arm alone
        start = robot.fk(np.asarray(traj.q[0]), f"{arm}_tcp")[:3, 3]
        end = robot.fk(np.asarray(traj.q[-1]), f"{arm}_tcp")[:3, 3]
        length = float(np.linalg.norm(end - start))
        deviation = line_deviation(robot, traj, arm, start, end, CONTROL_RATE)
        assert length > 0.30, (seg.label, length)  # the whole depth of the slot and more
        assert deviation < 1e-3, (seg.label, deviation)
        axis = (end - start) / length
        assert abs(float(axis[2])) < 1e-3, seg.label  # level: along the slot's axis


def test_the_tray_and_the_arm_stay_clear_of_the_salamander_over_the_insertion(
    planned: tuple[Cell, list[PredictedStep]],
) -> None:
    cell, predicted = planned
    checker = cell.collisions()
    lines = _lines(predicted)
    for p, seg in (lines[0], lines[3]):  # the tray going in and coming out
        before = p.before if seg.label.startswith("slide") else p.after
        assert before is not None
        ctx = cell.context(before)
        traj = seg.trajectory
        assert traj is not None
        checker.place({n: ctx.pose(n) for n in before.poses if n != "brownie_tray"})
        held = before.held.get("right") or p.after.held.get("right")  # type: ignore[union-attr]
        assert held is not None and held.name == "brownie_tray"
        worst = (1.0, "", "")
        for q in np.asarray(traj.q):
            tray = ctx.tcp("right", q) @ held.tcp_T_object
            worst = min(worst, checker.clearance(q, {"brownie_tray": tray}, "salamander"))
        assert worst[0] > 0.0, (seg.label, worst)


def test_a_line_blocked_in_the_opening_fails_naming_the_step_and_the_obstacle(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = KITCHEN.read_text(encoding="utf-8").replace("name: yori_cell", "name: blocked_cell")
    # a bar lying across the oven's opening, 3 cm high: the tray sliding in 1.5 cm over the
    # cavity floor runs into it; the tray's place behind it is clear
    text = text.replace(
        "      - {name: tray_slot, kind: slot, position: [0.22, 0.0, 0.80], tilt: 1.5708,",
        "      - {name: sill, kind: slot, position: [0.03, 0.0, 0.80]}\n"
        "      - {name: tray_slot, kind: slot, position: [0.22, 0.0, 0.80], tilt: 1.5708,",
    )
    text += (
        "  - {name: bar, type: box, mass: 0.2, size: [0.04, 0.30, 0.03], at: oven.sill, "
        "material: {smdra: cardboard}}\n"
    )
    (tmp_path / "kitchens").mkdir()
    (tmp_path / "kitchens" / "blocked.yaml").write_text(text, encoding="utf-8")
    dish = (RECIPES / "new_user_oven.yaml").read_text(encoding="utf-8")
    dish = dish.replace("kitchens/yori_cell.yaml", "kitchens/blocked.yaml")
    (tmp_path / "dish.yaml").write_text(dish, encoding="utf-8")
    assert main(["validate", str(tmp_path / "dish.yaml"), "--level", "kinematic"]) == 3
    out = capsys.readouterr().out
    (error,) = [t for t in out.splitlines() if "error[K001]" in t]
    assert "step 'transport'" in error
    assert "the straight line along the axis of oven.tray_slot collides" in error
    assert "into bar/" in error
