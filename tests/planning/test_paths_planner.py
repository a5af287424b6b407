"""Collision-free joint paths (OMPL RRTConnect over the kitchen's whole-robot state check)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("mujoco")
pytest.importorskip("ompl")

from yori.engine.cell import Cell
from yori.planning.limits import JointLimits
from yori.planning.paths import (
    DENSE_STEP,
    FailureReason,
    PathNotFound,
    PathPlanner,
    path_trajectory,
)

RECIPE = Path(__file__).resolve().parents[2] / "recipes" / "steak_frites.yaml"
# the right arm out of the waist's way; the left arm turns with the waist from the cooktop's
# side to the other: the straight joint motion sweeps the left hand through the cooktop
RIGHT = [-1.243, -1.46, -0.933, -1.049, 2.457]
START = np.array([-1.149, -0.719, -0.387, 1.34, -0.776, -0.742, *RIGHT])
GOAL = np.array([1.125, 0.917, -0.629, -0.526, -1.213, 1.548, *RIGHT])
# the left hand deep in the shelf
IN_SHELF = np.array([0.631, 1.001, -0.391, 0.701, -0.357, 0.35, -0.326, -0.146, 0.008, -0.127])


@pytest.fixture(scope="module")
def cell() -> Any:
    cell = Cell.from_recipe(RECIPE)
    cell.collisions().place(cell.initial_state().poses)
    return cell


@pytest.fixture(scope="module")
def planner(cell: Any) -> PathPlanner:
    return PathPlanner(cell.collisions(), cell.limits)


def _dense(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    k = max(1, int(np.ceil(np.max(np.abs(b - a)) / (DENSE_STEP / 2))))
    return a + np.linspace(0.0, 1.0, k + 1)[:, None] * (b - a)


def test_colliding_straight_motion_gets_a_clear_path(cell: Any, planner: PathPlanner) -> None:
    ch = cell.collisions()
    query = ch.state_query(START, {}, {})
    line = _dense(START, GOAL)
    hits = [c.other_geom for q in line for c in ch.state_contacts(q, query)]
    assert any(h.startswith("cooktop/") for h in hits)  # the straight motion collides
    res = planner.plan(START, GOAL, "left", seed=3, budget=5.0)
    assert res.ok, res.failure
    assert res.joint_names == ("waist", *(f"left_{j}" for j in _ARM))
    np.testing.assert_array_equal(res.waypoints[0], START)
    np.testing.assert_array_equal(res.waypoints[-1], GOAL)
    assert len(res.waypoints) >= 3
    np.testing.assert_array_equal(res.waypoints[:, 6:], np.tile(START[6:], (len(res.waypoints), 1)))
    # every state at half the planner's dense step is clear
    states = np.vstack(
        [_dense(a, b) for a, b in zip(res.waypoints, res.waypoints[1:], strict=False)]
    )
    assert all(ch.valid(q, query) for q in states)
    assert 1.0 < res.length / res.straight_length < 3.0
    # the trajectory follows the same segments: its samples are clear and within the limits
    traj = path_trajectory(res, cell.limits)
    full = np.tile(START, (len(traj.q), 1))
    full[:, list(res.indices)] = traj.q
    assert all(ch.valid(q, query) for q in full[::4])
    np.testing.assert_allclose(traj.q[-1], GOAL[list(res.indices)], atol=1e-9)
    assert traj.check_limits(cell.limits.subset(res.joint_names)).ok


_ARM = ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_roll")


def test_same_query_same_path(cell: Any, planner: PathPlanner) -> None:
    first = planner.plan(START, GOAL, "left", seed=3, budget=5.0)
    other = PathPlanner(cell.collisions(), cell.limits).plan(
        START, GOAL, "left", seed=9, budget=5.0
    )
    again = planner.plan(START, GOAL, "left", seed=3, budget=5.0)
    assert first.ok and again.ok and other.ok
    np.testing.assert_array_equal(first.waypoints, again.waypoints)
    assert first.raw_states == again.raw_states


def test_goal_inside_a_module_fails_naming_it(planner: PathPlanner) -> None:
    goal = np.r_[IN_SHELF, START[10]]
    goal[6:] = START[6:]
    res = planner.plan(START, goal, "left", budget=0.5)
    assert not res.ok and res.failure is not None
    assert res.failure.reason is FailureReason.INVALID_GOAL
    blocker = res.failure.blocker
    assert blocker is not None and blocker.where == "goal"
    assert blocker.robot_geom.startswith("left_") and blocker.other_geom == "shelf/cabinet"
    assert blocker.depth > 0.05
    assert res.planning_time < 0.5
    err = res.error("plate the steak", "left")
    assert isinstance(err, PathNotFound) and "shelf/cabinet" in str(err)
    assert "plate the steak" in str(err) and "left arm" in str(err)


def test_blocked_waist_turn_times_out_naming_the_obstacle(planner: PathPlanner) -> None:
    # the right arm at home, frozen: turning the waist sweeps it through the pan's handle
    start, goal = START.copy(), GOAL.copy()
    start[6:] = goal[6:] = 0.0
    res = planner.plan(start, goal, "left", budget=0.3)
    assert not res.ok and res.failure is not None
    assert res.failure.reason is FailureReason.TIMEOUT
    assert res.failure.blocker is not None and res.failure.blocker.where == "line"
    assert res.failure.blocker.robot_geom.startswith("right_")
    assert res.planning_time < 0.3 + 0.3


def test_arm_arm_and_arm_torso_contacts_are_detected(cell: Any) -> None:
    ch = cell.collisions()
    crossed = np.array([-2.485, -1.449, -1.183, 1.087, 1.472, -0.75, 0.054, -1.002, -0.749, -1.897])
    crossed = np.r_[crossed, 0.142]
    tucked = np.array([2.109, 1.163, 0.68, 0.574, 0.659, -0.76, -0.995, -1.821, 0.91, -0.665, 1.15])
    query = ch.state_query(np.zeros(11), {}, {})
    pairs = {(c.robot_geom, c.other_geom) for c in ch.state_contacts(crossed, query)}
    assert ("left_forearm", "right_upper_arm") in pairs
    assert not ch.valid(crossed, query)
    assert ch.contacts(crossed, {}) == []  # the kitchen check alone does not see it
    pairs = {(c.robot_geom, c.other_geom) for c in ch.state_contacts(tucked, query)}
    assert ("pedestal", "left_tool_changer") in pairs
    # moving the left forearm away clears the crossing
    apart = crossed.copy()
    apart[1:6] = 0.0
    assert not any(
        c.robot_geom.startswith("left") and c.other_geom.startswith("right")
        for c in ch.state_contacts(apart, query)
    )
    # the home pose is clear (no built-in self contact counts)
    assert ch.valid(np.zeros(11), query)


def test_carried_load_rides_on_its_arm(cell: Any) -> None:
    import mujoco

    ch = cell.collisions()
    m, d = ch.model, ch.data
    q0 = np.zeros(11)
    d.qpos[ch._qadr_array] = q0
    mujoco.mj_kinematics(m, d)
    link = m.body("left_link6").id
    world_T_link = np.eye(4)
    world_T_link[:3, :3] = d.xmat[link].reshape(3, 3)
    world_T_link[:3, 3] = d.xpos[link]
    link_T_box = np.eye(4)
    link_T_box[2, 3] = 0.15
    box = {"box": world_T_link @ link_T_box}
    query = ch.state_query(q0, box, {"box": "left"})
    rng = np.random.default_rng(5)
    lim = cell.limits
    seen = 0
    for q in rng.uniform(lim.lower, lim.upper, (150, 11)):
        d.qpos[ch._qadr_array] = q
        mujoco.mj_kinematics(m, d)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = d.xmat[link].reshape(3, 3), d.xpos[link]
        carried = {"box": T @ link_T_box}
        old = {
            (c.robot_geom, c.other_geom)
            for c in ch.contacts(q, carried, holders={"box": "left"})
            if c.robot_geom.startswith("box")
        }
        new = {
            (c.robot_geom, c.other_geom)
            for c in ch.state_contacts(q, query)
            if c.robot_geom.startswith("box")
        }
        assert old <= new, q  # the load where the arm has taken it, found as before
        seen += bool(new)
    assert seen >= 5


def test_kitchen_check_unchanged_by_state_queries(cell: Any) -> None:
    ch = cell.collisions()
    rng = np.random.default_rng(2)
    lim: JointLimits = cell.limits
    qs = rng.uniform(lim.lower, lim.upper, (60, 11))
    before = [ch.contacts(q, {}) for q in qs]
    query = ch.state_query(np.zeros(11), {}, {})
    for q in qs:
        ch.state_contacts(q, query)
    after = [ch.contacts(q, {}) for q in qs]
    assert before == after and sum(map(len, before)) > 0


def test_bad_input_is_a_clear_error(planner: PathPlanner) -> None:
    from yori.exceptions import InvalidInputError, UnknownNameError

    with pytest.raises(UnknownNameError, match="joint group"):
        planner.plan(START, GOAL, "torso")
    with pytest.raises(InvalidInputError, match="11 finite joint values"):
        planner.plan(START[:6], GOAL, "left")
    far = GOAL.copy()
    far[0] = 3.5
    res = planner.plan(START, far, "left")
    assert res.failure is not None and res.failure.reason is FailureReason.OUT_OF_LIMITS
    assert "waist" in res.failure.detail


def _box_on_left(cell: Any, q: np.ndarray) -> dict[str, np.ndarray]:
    import mujoco

    ch = cell.collisions()
    ch.data.qpos[ch._qadr_array] = q
    mujoco.mj_kinematics(ch.model, ch.data)
    b = ch.model.body("left_link6").id
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = ch.data.xmat[b].reshape(3, 3), ch.data.xpos[b]
    off = np.eye(4)
    off[2, 3] = 0.16
    return {"box": T @ off}


def test_both_arms_with_a_held_box(cell: Any, planner: PathPlanner) -> None:
    ch = cell.collisions()
    box = _box_on_left(cell, START)
    holders = {"box": "left"}
    goal = GOAL.copy()
    goal[6:] = [1.0, -1.2, -0.5, -0.8, 1.0]
    query = ch.state_query(START, box, holders)
    line = _dense(START, goal)
    assert any(c.robot_geom == "box/body" for q in line for c in ch.state_contacts(q, query))
    res = planner.plan(START, goal, "both", carried=box, holders=holders, seed=2, budget=5.0)
    assert res.ok, res.failure
    assert len(res.joint_names) == 11 and len(res.waypoints) >= 3
    states = np.vstack(
        [_dense(a, b) for a, b in zip(res.waypoints, res.waypoints[1:], strict=False)]
    )
    assert all(ch.valid(q, query) for q in states)


def test_dense_recheck_repairs_a_coarsely_checked_path(cell: Any) -> None:
    # OMPL checking motions every 0.5 rad misses thin contacts; the dense re-check finds and
    # re-plans those segments, so the result is still clear at the fine resolution
    ch = cell.collisions()
    coarse = PathPlanner(ch, cell.limits, motion_step=0.5)
    res = coarse.plan(START, GOAL, "left", seed=1, budget=5.0)
    assert res.ok, res.failure
    assert res.repaired >= 1 and res.dense_step == DENSE_STEP
    query = ch.state_query(START, {}, {})
    states = np.vstack(
        [_dense(a, b) for a, b in zip(res.waypoints, res.waypoints[1:], strict=False)]
    )
    assert all(ch.valid(q, query) for q in states)
