"""What validation builds once per process: layouts, collision checkers, predicted steps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine import motion_checks
from yori.engine.checks import validate_files
from yori.engine.collision import CollisionChecker
from yori.engine.session import Cell

ROOT = Path(__file__).resolve().parents[2]
WARMUP = ROOT / "recipes" / "warmup.yaml"


def test_cells_of_one_kitchen_share_a_checker_reset_to_the_scene() -> None:
    first = Cell.from_recipe(WARMUP)
    checker = first.collisions()
    assert checker is not None
    initial = checker.data.qpos.copy()
    # leave it in some other state: arms moved, a tool carried away
    q = np.full(first.robot.nq, 0.3)
    tool = next(iter(first.layout.tools()))
    far = np.eye(4)
    far[:3, 3] = (5.0, 5.0, 1.0)
    checker.contacts(q, {tool: far})
    assert not np.array_equal(checker.data.qpos, initial)

    second = Cell.from_recipe(WARMUP)
    assert second.layout is first.layout  # parsed once
    assert second.collisions() is checker
    np.testing.assert_array_equal(checker.data.qpos, initial)  # as a fresh one starts
    fresh = CollisionChecker(second.scene(), second.robot.joint_names)
    np.testing.assert_array_equal(fresh.data.qpos, initial)


def test_shared_checker_answers_as_a_fresh_one() -> None:
    cell = Cell.from_recipe(WARMUP)
    shared = cell.collisions()
    fresh = CollisionChecker(cell.scene(), cell.robot.joint_names)
    rng = np.random.default_rng(7)
    lo, hi = cell.limits.lower, cell.limits.upper
    poses = cell.initial_state().poses
    hits = 0
    for _ in range(40):
        q = rng.uniform(lo, hi)
        for checker in (shared, fresh):
            checker.place(poses)
        a, b = shared.contacts(q, {}), fresh.contacts(q, {})
        assert a == b
        hits += bool(a)
    assert hits > 0  # some random configurations do hit the cell


def test_kinematic_and_dynamic_levels_plan_the_recipe_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[Path] = []
    original = Cell.predict

    def counting(self: Cell) -> list:  # type: ignore[type-arg]
        calls.append(self.recipe)
        return original(self)

    monkeypatch.setattr(Cell, "predict", counting)
    motion_checks._predicted.cache_clear()
    report = validate_files([WARMUP], level="dynamic")
    assert report.ok and report.files[0].levels_run == ("static", "kinematic", "dynamic")
    assert len(calls) == 1
    validate_files([WARMUP], level="dynamic")  # same file version: planned already
    assert len(calls) == 1
    motion_checks._predicted.cache_clear()
    validate_files([WARMUP], level="kinematic")
    assert len(calls) == 2
    motion_checks._predicted.cache_clear()
