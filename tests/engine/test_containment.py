"""Food in containers: let go above one it rests in it, moves with it, weighs in the holding
arm's load, and leaves it only when the container is tipped far enough."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell
from yori.skills.primitives import attach, carry_time
from yori.world.food import GRAVITY, LOOSE_GRIP, SPILL_MARGIN, VESSEL_FLOOR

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
    ctx.state = ctx.state.with_q(ctx.reach("left", ctx.grasp_pose("fry_basket"), "grasp", q))
    attach(ctx, "left", "fry_basket")
    rel0 = np.linalg.solve(ctx.pose("fry_basket"), ctx.pose("chicken"))
    q1 = ctx.state.q.copy()
    q1[2] -= 0.3  # lift the shoulder: basket and chicken go up together
    ctx.state = ctx.state.with_q(q1)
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


def test_spill_angles_follow_the_friction_angle(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    ctx.settle("steak", _above(ctx, "plate_2", 0.1))
    # breaded chicken (0.7) on steel (0.4): it lies on the basket's wall until that tips past
    # horizontal by atan(0.7); the steak (SMDRA rubber, 0.467) slides off the ceramic plate
    # (0.5) at atan of the larger of the two
    mu = {n: ctx.layout.body(n).material.friction for n in ("steak", "plate_2")}
    assert mu["steak"] == pytest.approx(0.4674) and mu["plate_2"] == 0.5
    assert ctx.spill_angle("fry_basket") == pytest.approx(np.pi / 2 + np.arctan(0.7) + SPILL_MARGIN)
    assert ctx.spill_angle("plate_2") == pytest.approx(np.arctan(0.5) + SPILL_MARGIN)
    assert np.degrees(ctx.spill_angle("pot")) == pytest.approx(55.0)  # empty: a sauce


def test_pouring_past_the_spill_angle_empties_the_basket_onto_the_plate(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    tilt = ctx.spill_angle("fry_basket") + 0.1
    lip_over = plate - _throw(ctx, tilt, plate)
    poured = ctx.empty_into("fry_basket", "plate_2", _tipped(ctx, tilt, lip_over))
    assert poured == ["chicken"]
    assert ctx.state.inside["chicken"][0] == "plate_2"


def test_a_shallow_tip_leaves_the_food_in(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    # a 100 deg tip (past the old 55 deg rule, short of 90 deg + atan(0.7)) leaves it in
    assert ctx.empty_into("fry_basket", "plate_2", _tipped(ctx, np.radians(100.0), plate)) == []
    assert ctx.state.inside["chicken"][0] == "fry_basket"


def test_pouring_that_misses_the_plate_drops_the_food_below_the_rim(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    aside = plate + np.array([0.0, 0.3, 0.0])
    tilted = _tipped(ctx, ctx.spill_angle("fry_basket") + 0.1, aside)
    landing = ctx.landing("fry_basket", tilted, ctx.top("plate_2"))
    ctx.empty_into("fry_basket", "plate_2", tilted)
    assert "chicken" not in ctx.state.inside
    np.testing.assert_allclose(ctx.pose("chicken")[:2, 3], landing[:2], atol=1e-9)


def _throw(ctx, tilt: float, plate: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """How far (world) the food lands from the lowest rim point of the basket tipped by
    ``tilt`` with that point above ``plate`` (the landing is independent of where it is)."""
    T = _tipped(ctx, tilt, plate)
    out = ctx.landing("fry_basket", T, float(plate[2]) + 0.02) - ctx.spill_point("fry_basket", T)
    out[2] = 0.0
    return np.asarray(out)


def test_food_slides_out_along_the_wall_and_falls_from_the_rim(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("chicken", _above(ctx, "fry_basket", 0.2))
    plate = ctx.pose("plate_2")[:3, 3]
    tilt = np.radians(150.0)  # the wall lies 60 deg below horizontal
    T = _tipped(ctx, tilt, plate)
    lip = ctx.spill_point("fry_basket", T)
    height = float(lip[2]) - 0.15
    land = ctx.landing("fry_basket", T, height)
    # energy: slid 0.10 m (the basket's depth) down a 60 deg wall with mu = 0.7
    slope = tilt - np.pi / 2
    v = np.sqrt(2 * GRAVITY * (np.sin(slope) - 0.7 * np.cos(slope)) * 0.10)
    # ballistic from the rim: 0.15 m down with v sin(slope) downwards to start with
    t = (-v * np.sin(slope) + np.sqrt((v * np.sin(slope)) ** 2 + 2 * GRAVITY * 0.15)) / GRAVITY
    away = T[:2, 2] / np.linalg.norm(T[:2, 2])  # where the opening faces
    np.testing.assert_allclose(land[:2], lip[:2] + away * v * np.cos(slope) * t, atol=1e-9)
    assert land[2] == pytest.approx(height)
    # not steep enough to slide: it would leave at the rim
    shallow = _tipped(ctx, np.pi / 2 + 0.2, plate)
    np.testing.assert_allclose(
        ctx.landing("fry_basket", shallow, 0.5), ctx.spill_point("fry_basket", shallow)
    )


@pytest.mark.parametrize("law", ["min_jerk", "toppra"])
def test_carrying_loose_food_on_a_pan_is_slowed_to_what_friction_holds(ctx, law: str) -> None:  # type: ignore[no-untyped-def]
    """Under either law: the duration is found along the law's own time profile."""
    ctx.planner.law = law
    q = ctx.state.q.copy()
    ctx.state = ctx.state.with_q(ctx.reach("left", ctx.grasp_pose("induction_pan"), "grasp", q))
    attach(ctx, "left", "induction_pan")
    q0 = ctx.state.q.copy()
    q1 = q0.copy()
    q1[0] += 1.2  # a 69 deg waist turn with the pan held out
    bare = carry_time(ctx, q0, q1)
    ctx.settle("steak", _above(ctx, "induction_pan", 0.1))
    allowed = ctx.loose()["steak"]
    steak = ctx.layout.body("steak").material.friction  # SMDRA rubber, above the pan's 0.4
    assert allowed == pytest.approx(LOOSE_GRIP * steak * GRAVITY)
    slowed = carry_time(ctx, q0, q1)
    assert slowed > 1.5 * bare
    # the steak's largest acceleration on the law's motion of that duration, sampled finely
    traj = ctx.planner.segment(q0, q1, slowed)
    assert traj.label == law
    p = np.array([ctx.carried(q)["steak"][:3, 3] for q in traj.q])
    dt = float(traj.times[1] - traj.times[0])
    accel = (p[2:] - 2 * p[1:-1] + p[:-2]) / dt**2
    peak = float(np.max(np.linalg.norm(accel, axis=1)))
    assert peak <= allowed * 1.02
    assert peak >= allowed * 0.9  # and no slower than it needs
    if law == "toppra":  # the bound inside TOPP-RA beats stretching its unbounded motion
        ctx.planner.loose = None
        assert slowed < 0.97 * carry_time(ctx, q0, q1)


def test_food_let_go_onto_food_on_a_plate_rests_on_top_of_it(ctx) -> None:  # type: ignore[no-untyped-def]
    plate = ctx.pose("plate_2")
    ctx.settle("fries", _above(ctx, "plate_2", 0.1))
    assert ctx.state.inside["fries"][0] == "plate_2"
    fries_top = ctx.pose("fries")[2, 3] + 0.05  # the fries' height (layout)
    assert ctx.pose("fries")[2, 3] == pytest.approx(plate[2, 3] + 0.02)
    # the steak let go over the fries lies on them; one let go beside them, on the plate
    ctx.settle("steak", _above(ctx, "plate_2", 0.15))
    assert ctx.state.inside["steak"][0] == "plate_2"
    assert ctx.pose("steak")[2, 3] == pytest.approx(fries_top)
    ctx.settle("chicken", _above(ctx, "plate_1", 0.1))
    assert ctx.pose("chicken")[2, 3] == pytest.approx(ctx.pose("plate_1")[2, 3] + 0.02)


def test_placing_onto_an_object_puts_the_load_on_top_of_what_is_in_it(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("fries", _above(ctx, "plate_2", 0.1))
    q = ctx.state.q.copy()
    ctx.state = ctx.state.with_q(ctx.reach("left", ctx.grasp_pose("steak"), "grasp", q))
    attach(ctx, "left", "steak")
    held = ctx.state.held["left"]
    T = ctx.place_pose("left", "plate_2", lift=0.01) @ held.tcp_T_object
    assert T[2, 3] == pytest.approx(ctx.pose("fries")[2, 3] + 0.05 + 0.01)
    np.testing.assert_allclose(T[:2, 3], ctx.pose("plate_2")[:2, 3], atol=1e-9)


def test_relocating_food_in_a_container_moves_it_there_and_keeps_it_in(ctx) -> None:  # type: ignore[no-untyped-def]
    ctx.settle("penne", _above(ctx, "induction_pan", 0.1))
    seen = ctx.centre("penne") + np.array([0.01, -0.05, 0.03])
    ctx.relocate("penne", seen)
    np.testing.assert_allclose(ctx.centre("penne"), seen, atol=1e-12)
    assert ctx.state.inside["penne"][0] == "induction_pan"
    # it still moves with the pan
    T = ctx.state.poses["induction_pan"].copy()
    T[0, 3] += 0.2
    ctx.state = ctx.state.with_pose("induction_pan", T)
    np.testing.assert_allclose(ctx.centre("penne"), seen + [0.2, 0.0, 0.0], atol=1e-12)


def test_relocating_loose_food_moves_it_keeping_its_orientation(ctx) -> None:  # type: ignore[no-untyped-def]
    R = ctx.pose("chicken")[:3, :3].copy()
    seen = ctx.centre("chicken") + np.array([0.0, 0.04, 0.0])
    ctx.relocate("chicken", seen)
    np.testing.assert_allclose(ctx.centre("chicken"), seen, atol=1e-12)
    np.testing.assert_allclose(ctx.pose("chicken")[:3, :3], R)
