"""The food/container model is pure: each function judges the world it is given and returns a
new one (or values), and ``pour`` searches its aim without touching the shared belief."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from yori.engine.cell import Cell, make_skill
from yori.skills.context import PlanContext
from yori.skills.primitives import attach
from yori.world import food
from yori.world.food import VESSEL_FLOOR

ROOT = Path(__file__).resolve().parents[2]
POUR = Path(__file__).parent / "recipes" / "pour_basket_into_pan.yaml"


@pytest.fixture
def ctx() -> PlanContext:
    return Cell.from_recipe(ROOT / "recipes" / "warmup.yaml").context()


def _above(ctx: PlanContext, name: str, height: float) -> np.ndarray:
    T = ctx.pose(name).copy()
    T[2, 3] += height
    return T


def test_settle_returns_a_new_world_and_leaves_the_given_one(ctx: PlanContext) -> None:
    world = ctx.state
    after = food.settle(ctx, world, "chicken", _above(ctx, "fry_basket", 0.3))
    assert "chicken" not in world.inside and ctx.state is world
    container, rel = after.inside["chicken"]
    assert container == "fry_basket"
    assert rel[2, 3] == pytest.approx(VESSEL_FLOOR)
    basket_z = float(world.poses["fry_basket"][2, 3])
    assert after.poses["chicken"][2, 3] == pytest.approx(basket_z + VESSEL_FLOOR)


def test_settle_sees_a_held_basket_where_the_given_world_has_the_arm(ctx: PlanContext) -> None:
    q0 = ctx.state.q.copy()
    ctx.state = ctx.state.with_q(ctx.reach("left", ctx.grasp_pose("fry_basket"), "grasp", q0))
    attach(ctx, "left", "fry_basket")
    lifted = ctx.state.q.copy()
    lifted[2] -= 0.3  # the shoulder lifts the basket
    world = ctx.state.with_q(lifted)
    T = food.geometry_at(ctx, world).pose("fry_basket").copy()
    T[2, 3] += 0.2
    # the belief's own arm still has the basket down where it was grasped: only the world
    # passed in decides, and there the food falls in
    after = food.settle(ctx, world, "chicken", T)
    assert after.inside["chicken"][0] == "fry_basket"
    assert after.inside["chicken"][1][2, 3] == pytest.approx(VESSEL_FLOOR)
    assert "chicken" not in ctx.state.inside
    # the same let-go judged at the belief's own configuration misses the basket (0.3 rad down)
    assert "chicken" not in food.settle(ctx, ctx.state, "chicken", T).inside


def test_empty_into_predicts_a_world_and_what_was_poured(ctx: PlanContext) -> None:
    world = food.settle(ctx, ctx.state, "chicken", _above(ctx, "fry_basket", 0.2))
    tilt = food.spill_angle(ctx.layout, world, "fry_basket") + 0.1
    c, s = np.cos(tilt), np.sin(tilt)
    T = np.eye(4)
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    plate = world.poses["plate_2"][:3, 3]
    T[:3, 3] = plate + [0.0, 0.0, 0.15]
    land = food.landing(
        ctx.layout, world, "fry_basket", T, food.geometry_at(ctx, world).top("plate_2")
    )
    T[:2, 3] += plate[:2] - land[:2]  # aimed: the chicken lands on the plate's centre
    out = food.empty_into(ctx, world, "fry_basket", "plate_2", T)
    assert out.poured == ("chicken",)
    assert out.world.inside["chicken"][0] == "plate_2"
    np.testing.assert_allclose(out.world.poses["chicken"][:2, 3], plate[:2], atol=1e-9)
    assert world.inside["chicken"][0] == "fry_basket"  # the given world is as it was
    upright = food.empty_into(ctx, world, "fry_basket", "plate_2", np.eye(4))
    assert upright.poured == () and upright.world is world


def test_relocate_returns_the_moved_world(ctx: PlanContext) -> None:
    world = ctx.state
    seen = ctx.centre("chicken") + np.array([0.0, 0.04, 0.0])
    after = food.relocate(ctx, world, "chicken", seen)
    np.testing.assert_allclose(food.geometry_at(ctx, after).centre("chicken"), seen, atol=1e-12)
    np.testing.assert_allclose(ctx.centre("chicken"), seen - [0.0, 0.04, 0.0], atol=1e-12)


class _Watched(PlanContext):
    """A planning context that records every belief assigned to it (not to copies of it)."""

    written: list[Any]

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "state" and "written" in self.__dict__:
            self.written.append(value)
        super().__setattr__(name, value)


def test_pour_searches_its_aim_without_writing_the_shared_belief() -> None:
    cell = Cell.from_recipe(POUR)
    steps = cell.predict()
    k = next(i for i, s in enumerate(steps) if s.call.skill == "pour" and s.call.arms == ("right",))
    before, predicted = steps[k - 1].after, steps[k].plan
    assert before is not None and predicted is not None
    base = cell.context(before)
    ctx = _Watched(**{f.name: getattr(base, f.name) for f in fields(base)})
    object.__setattr__(ctx, "written", [])
    plan, after = make_skill(steps[k].call).plan_from(ctx, before)
    q_start = predicted.segments[0].trajectory.q[0]
    q_up = next(s for s in plan.segments if s.label == "tilt").trajectory.q[0]
    # plan_from hands the context ``before`` and takes it back; in between the pour writes its
    # start, the world above the target, the world after the pour and its end: no aim it tried
    assert ctx.written[0] is before and ctx.written[-1] is before
    own = ctx.written[1:-1]
    assert len(own) == 4
    for world in own:
        assert any(np.array_equal(world.q, q) for q in (q_start, q_up, plan.q_end))
    assert own[1].inside["penne"][0] == "pasta_basket"
    assert own[2].inside["penne"][0] == "induction_pan"
    # and the same world gives the same plan, bit for bit
    again, _ = make_skill(steps[k].call).plan_from(cell.context(before), before)
    for a, b in zip(plan.segments, again.segments, strict=True):
        assert a.label == b.label and a.duration == b.duration
        np.testing.assert_array_equal(a.trajectory.q, b.trajectory.q)
    assert after.inside["penne"][0] == "induction_pan"
