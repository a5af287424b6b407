"""The ``physics`` level: the dish really runs in MuJoCo and the findings name the step."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from yori.cli import main
from yori.engine.compiler.compile import compile_or_raise
from yori.engine.validation.checks import registered_levels, validate_files
from yori.engine.validation.physics import (
    OBJECT_TOLERANCE,
    ObjectCheck,
    appliance_problem,
    check_objects,
)
from yori.exceptions import EXIT_INFEASIBLE, EXIT_OK
from yori.schemas.diagnostics import Severity

ROOT = Path(__file__).resolve().parents[2]
RECIPES = Path(__file__).resolve().parent / "recipes"
WARMUP = ROOT / "recipes" / "warmup.yaml"


def _step_lines(path: Path) -> list[tuple[str, int, int]]:
    """(skill key, line, col) of every top-level step, read with PyYAML (not our compiler)."""
    doc = yaml.compose(path.read_text(encoding="utf-8"))
    steps = next(v for k, v in doc.value if k.value == "steps")
    return [
        (s.value[0][0].value, s.start_mark.line + 1, s.start_mark.column + 1) for s in steps.value
    ]


def _physics(path: Path):  # type: ignore[no-untyped-def]
    report = validate_files([path], level="physics")
    (file,) = report.files
    return report, file, [d for d in file.diagnostics if d.code.startswith("P")]


def _seconds(message: str, word: str) -> float:
    return float(re.search(rf"{word} ([0-9.]+) s", message).group(1))  # type: ignore[union-attr]


@pytest.mark.slow
def test_contact_free_dish_passes_with_a_time_estimate_per_step() -> None:
    path = RECIPES / "physics_ok.yaml"
    report, file, found = _physics(path)
    assert report.exit_code == EXIT_OK and file.ok, [d.format() for d in file.errors]
    assert file.levels_run == ("static", "kinematic", "dynamic", "physics")
    notes = [d for d in found if d.code == "P100"]
    plan = compile_or_raise(path)
    # one note per skill call plus the waist turn the executor inserts before the parallel block
    assert len(notes) == len(list(plan.skill_calls())) + 1 == 7
    assert all(d.severity is Severity.NOTE for d in found)
    for d in notes:  # these motions run open-loop on time: simulated = planned to the tick
        assert abs(_seconds(d.message, "planned") - _seconds(d.message, "simulated")) < 0.0015
    wait = next(d for d in notes if "'wait'" in d.message)
    assert _seconds(wait.message, "planned") == pytest.approx(0.5)  # the recipe's 0.5 s
    line = next(ln for key, ln, _c in _step_lines(path) if key == "wait")
    assert wait.position.line == line
    # the dish: sequence = sum, parallel = waist turn + longest branch (both branches equal here)
    by_line = {d.position.line: _seconds(d.message, "simulated") for d in notes}
    per_step = [n for n in notes if n.position.line not in (13, 15)]  # the two branch moves
    branch = max(by_line[13], by_line[15])
    dish = next(d for d in found if d.code == "P101")
    total = sum(_seconds(n.message, "simulated") for n in per_step) + branch
    # within one 20 ms stride: waits are fast-forwarded in strides (yori.engine.runtime.executor)
    assert _seconds(dish.message, "simulated") == pytest.approx(total, abs=0.025)


@pytest.mark.slow
def test_a_step_that_fails_in_simulation_is_named_with_exit_3() -> None:
    path = RECIPES / "wait_timeout.yaml"
    report, file, found = _physics(path)
    assert report.exit_code == EXIT_INFEASIBLE
    errors = [d for d in found if d.severity is Severity.ERROR]
    assert [d.code for d in errors] == ["P001"]
    _key, line, col = next(s for s in _step_lines(path) if s[0] == "wait")
    assert (errors[0].position.line, errors[0].position.col) == (line, col)
    assert "deep_fryer.at_temperature not reached within 0.5 s" in errors[0].message
    # the run stopped at the failing step: the last step (move home) never started
    notes = [d for d in found if d.code == "P100"]
    assert max(d.position.line for d in notes) == line
    assert main(["validate", str(path), "--level", "physics"]) == EXIT_INFEASIBLE


@pytest.mark.slow
def test_unplanned_contact_names_the_step_that_put_the_arm_there(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # the planner's own collision check would refuse this motion (K001): switch it off so the
    # plan really drives into the vat wall, and the physics level must catch it
    from yori.engine.cell import Cell
    from yori.engine.validation import kinematic as motion_checks

    monkeypatch.setattr(Cell, "collisions", lambda self: None)
    motion_checks._predicted.cache_clear()
    path = RECIPES / "forearm_contact.yaml"
    _report, file, found = _physics(path)
    motion_checks._predicted.cache_clear()
    contact = [d for d in found if d.code == "P004"]
    move_line = _step_lines(path)[0][1]
    assert [d.position.line for d in contact] == [move_line]
    assert "left_tool_changer" in contact[0].message and "deep_fryer" in contact[0].message
    ticks = int(re.search(r"in (\d+) tick", contact[0].message).group(1))  # type: ignore[union-attr]
    assert ticks > 50  # pressing on the wall until the tracking-error guard stops the arm
    assert file.exit_code == EXIT_INFEASIBLE


@pytest.mark.slow
def test_warmup_runs_to_completion_in_physics() -> None:
    _report, file, found = _physics(WARMUP)
    codes = {d.code for d in file.errors}
    assert not codes & {"P000", "P001", "P002", "P003", "P006"}
    assert len([d for d in found if d.code == "P100"]) == 7
    dish = next(d for d in found if d.code == "P101")
    assert "(completed)" in dish.message
    # open-loop timing: the simulated dish takes what was planned (within a wait stride)
    assert _seconds(dish.message, "simulated") == pytest.approx(
        _seconds(dish.message, "planned"), abs=0.05
    )
    assert file.ok, [d.format() for d in file.errors]  # and no contact or tracking problem


@pytest.mark.slow
def test_warmup_passes_physics() -> None:
    _report, file, _found = _physics(WARMUP)
    assert file.ok, [d.format() for d in file.errors]


def test_physics_level_is_registered_lazily_by_the_ladder() -> None:
    report = validate_files([RECIPES / "physics_ok.yaml"], level="static")
    assert report.ok
    import yori.engine.validation.physics  # noqa: F401 - registering on import

    assert "physics" in registered_levels()


def _node():  # type: ignore[no-untyped-def]
    return next(compile_or_raise(RECIPES / "physics_ok.yaml").skill_calls())


def test_object_within_tolerance_passes_and_a_fallen_one_is_reported() -> None:
    node = _node()
    target = np.array([0.4, 0.2, 0.9])
    near = ObjectCheck(node, "steak", "counter", target, target + [0.03, 0.0, 0.0])
    fallen = ObjectCheck(node, "fries", "counter", target, target - [0.0, 0.0, 0.2])
    found = check_objects([near, fallen])
    assert [d.code for d in found] == ["P003"]
    assert "fries ended 20.0 cm from counter" in found[0].message
    assert found[0].position == node.pos and found[0].exit_code == EXIT_INFEASIBLE
    edge = ObjectCheck(node, "x", "t", target, target + [0.0, OBJECT_TOLERANCE * 1.01, 0.0])
    assert len(check_objects([edge])) == 1


@pytest.mark.parametrize(
    ("command", "args", "status", "problem"),
    [
        ("heat", {"setpoint": 453.15}, {"setpoint": 453.15, "heater_power": 3200.0}, ""),
        ("heat", {"setpoint": 453.15}, {"setpoint": 453.15, "at_temperature": True}, ""),
        ("heat", {"setpoint": 453.15}, {"setpoint": 453.15, "heater_power": 0.0}, "not heating"),
        ("heat", {"setpoint": 453.15}, {"setpoint": 373.15, "heater_power": 10.0}, "setpoint"),
        ("off", {}, {"setpoint": 0.0, "heater_power": 800.0}, "still heating"),
        ("lower_basket", {}, {"basket_down": False, "ready": True}, "basket_down is False"),
        ("lower_basket", {}, {"basket_down": False, "ready": False}, ""),  # still moving
        ("open_door", {}, {"door_open": True, "_error": 0}, ""),
        ("open_door", {}, {"door_open": True, "_error": 0x88}, "module error 0x88"),
    ],
)
def test_appliance_state_expected_after_its_last_command(
    command: str, args: dict[str, float], status: dict[str, object], problem: str
) -> None:
    found = appliance_problem(command, args, status)
    assert (problem in found) if problem else found == ""
    assert bool(found) == bool(problem)
