"""What validation builds once per process: layouts, collision checkers, predicted steps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell
from yori.engine.validation import kinematic as motion_checks
from yori.engine.validation.checks import validate_files
from yori.world.collision import CollisionChecker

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


def _reference_contacts(
    checker: CollisionChecker, q: np.ndarray, carried: dict[str, np.ndarray]
) -> set[tuple[str, str, float]]:
    """Every pair generated (no collision filter), then the documented rule: deeper than the
    threshold, exactly one side the robot or what it carries."""
    import mujoco

    from yori.world.collision import PENETRATION, _name

    m, d = checker.model, checker.data
    m.geom_contype[:] = 1
    m.geom_conaffinity[:] = 1
    checker._applied = None  # the next query re-applies its own filter
    d.qpos[checker._qadr_array] = q
    checker.place(carried)
    mujoco.mj_kinematics(m, d)
    mujoco.mj_collision(m, d)
    held = {checker._body_id[n] for n in carried}
    out = set()
    for c in d.contact[: d.ncon]:
        sides = [
            bool(checker._robot_geom[g]) or int(m.geom_bodyid[g]) in held
            for g in (c.geom1, c.geom2)
        ]
        if c.dist > -PENETRATION or sides[0] == sides[1]:
            continue
        mine, other = (c.geom1, c.geom2) if sides[0] else (c.geom2, c.geom1)
        out.add((_name(m, mine), _name(m, other), float(-c.dist)))
    return out


def test_collision_filter_drops_no_contact_that_counts() -> None:
    cell = Cell.from_recipe(WARMUP)
    checker = CollisionChecker(cell.scene(), cell.robot.joint_names)
    state = cell.initial_state()
    tool = next(iter(cell.layout.tools()))
    rng = np.random.default_rng(11)
    lo, hi = cell.limits.lower, cell.limits.upper
    found = 0
    for k in range(60):
        q = rng.uniform(lo, hi)
        # every other query carries the tool at the right tool point, as a held body
        carried = {}
        if k % 2:
            T = np.eye(4)
            T[:3, 3] = cell.context().tcp("right", q)[:3, 3]
            carried = {tool: T}
        checker.place({n: p for n, p in state.poses.items() if n not in carried})
        got = {(c.robot_geom, c.other_geom, c.depth) for c in checker.contacts(q, carried)}
        checker.place({n: p for n, p in state.poses.items() if n not in carried})
        assert got == _reference_contacts(checker, q, carried)
        found += len(got)
    assert found > 0
