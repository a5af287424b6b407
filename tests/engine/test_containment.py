"""Food in containers: let go above one it rests in it, moves with it, weighs in the holding
arm's load, and leaves it only when the container is tipped far enough."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.context import SPILL_ANGLE, VESSEL_FLOOR
from yori.engine.session import Cell
from yori.skills.builtin.motions import attach

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def ctx():  # type: ignore[no-untyped-def]
    return Cell.from_recipe(ROOT / "recipes" / "warmup.yaml").context()


def _above(ctx, name: str, height: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    T = ctx.pose(name).copy()
    T[2, 3] += height
    return T


def test_food_let_go_above_a_basket_rests_on_its_floor(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.32))
    container, rel = ctx.state.inside["chicken"]
    assert container == "fry_basket"
    assert rel[2, 3] == pytest.approx(VESSEL_FLOOR)
    basket = ctx.pose("fry_basket")
    assert ctx.pose("chicken")[2, 3] == pytest.approx(basket[2, 3] + VESSEL_FLOOR)


def test_food_let_go_beside_a_container_stays_where_it_was_let_go(ctx) -> None:  # type: ignore[no-untyped-def]
    T = _above(ctx, "fry_basket", 0.1)
    T[0, 3] += 0.3  # beyond the basket's footprint
    ctx.settle("chicken", T)
    assert "chicken" not in ctx.state.inside
    np.testing.assert_allclose(ctx.pose("chicken"), T)


def test_food_in_a_held_basket_moves_with_it_and_weighs_in_the_load(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    q = ctx.state.q.copy()
    ctx.state.q = ctx.reach("left", ctx.grasp_pose("fry_basket"), "grasp", q)
    attach(ctx, "left", "fry_basket")
    rel0 = np.linalg.solve(ctx.pose("fry_basket"), ctx.pose("chicken"))
    q1 = ctx.state.q.copy()
    q1[2] -= 0.3  # lift the shoulder: basket and chicken go up together
    ctx.state.q = q1
    rel1 = np.linalg.solve(ctx.pose("fry_basket"), ctx.pose("chicken"))
    np.testing.assert_allclose(rel1, rel0, atol=1e-12)
    carried = ctx.carried(q1)
    assert set(carried) == {"fry_basket", "chicken"}
    chicken, basket = ctx.layout.objects()["chicken"], ctx.layout.tools()["fry_basket"]
    assert ctx.load("left") == pytest.approx(chicken.mass + basket.mass)
    assert ctx.load_properties("left").mass == pytest.approx(chicken.mass + basket.mass)


def _tipped(ctx, angle: float, lip_over: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The fry basket tipped by ``angle`` about its x axis, its lowest rim point over a point."""
    c, s = np.cos(angle), np.sin(angle)
    T = np.eye(4)
    T[:3, :3] = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    lip = ctx.spill_point("fry_basket", T)
    T[:2, 3] = lip_over[:2] - lip[:2]
    T[2, 3] = lip_over[2] + 0.15
    return T


def test_pouring_past_the_spill_angle_empties_the_basket_onto_the_plate(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    poured = ctx.empty_into("fry_basket", "plate_2", _tipped(ctx, SPILL_ANGLE + 0.3, plate))
    assert poured == ["chicken"]
    assert ctx.state.inside["chicken"][0] == "plate_2"


def test_a_shallow_tip_leaves_the_food_in(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    assert ctx.empty_into("fry_basket", "plate_2", _tipped(ctx, SPILL_ANGLE - 0.2, plate)) == []
    assert ctx.state.inside["chicken"][0] == "fry_basket"


def test_pouring_that_misses_the_plate_drops_the_food_below_the_rim(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    aside = plate + np.array([0.0, 0.3, 0.0])
    ctx.empty_into("fry_basket", "plate_2", _tipped(ctx, SPILL_ANGLE + 0.3, aside))
    assert "chicken" not in ctx.state.inside
    np.testing.assert_allclose(ctx.pose("chicken")[:2, 3], aside[:2], atol=1e-9)
