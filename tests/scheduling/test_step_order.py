"""``after:`` and ``hold_max:`` on a recipe's top-level steps: checked by the compiler (S008,
file:line:col), carried into the scheduler's task graph as edges."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.engine.compiler.compile import compile_file

TWO_ARMS = """yori: 1
kind: recipe
name: two_arms
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - move: {arm: left, pose: stow}
    name: left arm away
    LEFT
  - parallel:
      right:
        - move: {arm: right, pose: stow}
    name: right arm away
    MODIFIER
"""


def _recipe(modifier: str, left: str = "") -> str:
    return TWO_ARMS.replace("MODIFIER", modifier).replace("LEFT", left)


def _diags(tmp_path: Path, modifier: str) -> list:  # type: ignore[type-arg]
    path = tmp_path / "two_arms.yaml"
    path.write_text(_recipe(modifier), encoding="utf-8")
    return [d for d in compile_file(path).diagnostics if d.code == "S008"]


def test_after_naming_an_earlier_step_is_accepted(tmp_path: Path) -> None:
    assert _diags(tmp_path, "after: left arm away") == []
    assert _diags(tmp_path, "after: [left arm away]\n    hold_max: 30 s") == []


def test_after_naming_no_earlier_step_is_refused_with_the_valid_names(tmp_path: Path) -> None:
    (d,) = _diags(tmp_path, "after: left arm awy")
    assert (d.position.line, d.position.col) == (11, 5)  # the step
    assert "no earlier top-level step is named 'left arm awy'" in d.message
    assert "did you mean 'left arm away'?" in d.message and "valid: 'left arm away'" in d.message
    path = tmp_path / "later.yaml"
    path.write_text(_recipe("", "after: right arm away"), encoding="utf-8")
    (d,) = [d for d in compile_file(path).diagnostics if d.code == "S008"]
    assert "'right arm away' comes later in the file" in d.message, d.message


def test_a_nested_step_with_after_is_refused(tmp_path: Path) -> None:
    text = _recipe("").replace(
        "        - move: {arm: right, pose: stow}",
        "        - move: {arm: right, pose: stow}\n          hold_max: 10 s",
    )
    path = tmp_path / "nested.yaml"
    path.write_text(text, encoding="utf-8")
    (d,) = [d for d in compile_file(path).diagnostics if d.code == "S008"]
    assert (d.position.line, d.position.col) == (13, 11)
    assert "belongs to a top-level step" in d.message
    assert "move it to 'right arm away'" in d.message


def test_the_scheduler_follows_after_and_hold_max(tmp_path: Path) -> None:
    pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")
    pytest.importorskip("mujoco", reason="plan-time collision checks need the 'sim' extra")
    from yori.scheduling import SolveOptions, solve
    from yori.scheduling.from_recipe import Dish

    def graph(modifier: str, left: str = ""):  # type: ignore[no-untyped-def]
        path = tmp_path / f"d{len(modifier)}.yaml"
        path.write_text(_recipe(modifier, left), encoding="utf-8")
        return Dish.from_recipe(path).order("o1")

    def one(g, label: str) -> str:  # type: ignore[no-untyped-def]
        (task,) = [t.id for t in g.tasks if t.label.startswith(label)]
        return task  # type: ignore[no-any-return]

    plain, ordered = graph(""), graph("after: left arm away", "hold_max: 2 s")
    left, right = one(plain, "left arm away"), one(plain, "right arm away")
    # the two blocks share nothing (one arm each, stowed): no edge, they may overlap
    assert not [e for e in plain.edges if (e.before, e.after) == (left, right)]
    left, right = one(ordered, "left arm away"), one(ordered, "right arm away")
    (edge,) = [e for e in ordered.edges if (e.before, e.after) == (left, right)]
    assert (edge.min_lag, edge.max_lag) == (0.0, 2.0)  # after:, and the left step's hold_max
    sched = solve(ordered, SolveOptions(time_limit=5.0, deterministic_limit=5.0))
    a, b = sched.slots[left], sched.slots[right]
    assert a.end - 1e-9 <= b.start <= a.end + 2.0 + 1e-9
