"""IK goals clear of collisions (:mod:`yori.planning.clear_goal`): a blocked answer gives way to
the next candidate (another closed-form branch, restart or waist angle), a clear one is kept as
it was, and a target whose every goal is blocked fails naming the contacts."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from yori.planning.clear_goal import BlockedGoal, GoalCheck
from yori.planning.joint_planner import JointPlanner, ToolTarget
from yori.planning.limits import JointLimits
from yori.robot.model import RobotModel

RECIPE = Path(__file__).resolve().parents[1] / "engine" / "recipes" / "new_user_top_level.yaml"
Q_POSE = np.array([0.4, 0.3, -0.5, -0.7, 0.9, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
"""A left-arm configuration with the waist turned: its tool pose is the targets' pose."""


@pytest.fixture()
def planner() -> JointPlanner:
    return JointPlanner(RobotModel.load(), JointLimits.from_description())


def _near(q_blocked: np.ndarray, calls: list[np.ndarray]) -> GoalCheck:
    """A check that finds every goal within 0.05 rad (each joint) of ``q_blocked`` in contact."""

    def blocking(q: np.ndarray) -> tuple[str, ...]:
        calls.append(q.copy())
        if float(np.abs(q - q_blocked).max()) < 0.05:
            return ("left_upper_arm into pedestal, 31 mm",)
        return ()

    return GoalCheck(blocking, lambda: ("near", q_blocked.tobytes()))


def _pose_error(planner: JointPlanner, q: np.ndarray, target: ToolTarget) -> tuple[float, float]:
    T = planner.robot.fk(q, "left_tcp")
    axis = float(np.arccos(np.clip(T[:3, 2] @ target.axis, -1.0, 1.0)))  # type: ignore[operator]
    return float(np.linalg.norm(T[:3, 3] - target.position)), axis


def _target(planner: JointPlanner, full: bool) -> ToolTarget:
    T = planner.robot.fk(Q_POSE, "left_tcp")
    return ToolTarget(T[:3, 3].copy(), T[:3, 2].copy(), "t", T[:3, :3].copy() if full else None)


def test_a_clear_answer_is_the_planner_s_own(planner: JointPlanner) -> None:
    target = _target(planner, full=False)
    own = planner.reach("left", target, np.zeros(11))
    calls: list[np.ndarray] = []
    kept = planner.reach("left", target, np.zeros(11), clear=_near(own.q + 1.0, calls))
    assert np.array_equal(kept.q, own.q)
    assert len(calls) == 1  # one check of the answer, no search


def test_a_blocked_closed_form_branch_gives_way_to_another(planner: JointPlanner) -> None:
    target = _target(planner, full=True)
    own = planner.reach("left", target, np.zeros(11))
    branches = planner.branches("left", target, np.zeros(11), 1e-3)
    assert len(branches) >= 2
    assert any(np.allclose(own.q, b.q) for b in branches)  # the planner's own: a branch
    calls: list[np.ndarray] = []
    free = planner.reach("left", target, np.zeros(11), clear=_near(own.q, calls))
    assert float(np.abs(free.q - own.q).max()) > 0.05  # not the blocked goal
    assert any(np.allclose(free.q, b.q, atol=1e-6) for b in branches)  # another branch
    perr, aerr = _pose_error(planner, free.q, target)
    assert perr < 1e-3 and aerr < 1e-2
    assert free.position_error < 1e-3


def test_a_blocked_goal_gives_way_to_another_waist_angle(planner: JointPlanner) -> None:
    target = _target(planner, full=False)  # position and tool axis: the waist is free
    own = planner.reach("left", target, np.zeros(11))
    calls: list[np.ndarray] = []
    free = planner.reach("left", target, np.zeros(11), clear=_near(own.q, calls))
    assert abs(free.q[0] - own.q[0]) > 0.05 or float(np.abs(free.q - own.q).max()) > 0.05
    perr, aerr = _pose_error(planner, free.q, target)
    assert perr < 1e-3 and aerr < 1e-2
    assert len(calls) >= 2  # the planner's answer, then at least one more


def test_every_goal_blocked_fails_naming_the_contacts(planner: JointPlanner) -> None:
    target = _target(planner, full=False)
    check = GoalCheck(lambda q: ("left_forearm into torso, 12 mm",), lambda: "all")
    with pytest.raises(BlockedGoal) as info:
        planner.reach("left", target, np.zeros(11), clear=check)
    text = str(info.value)
    assert text.startswith("left arm: every IK goal for t collides")
    assert "left_forearm into torso, 12 mm" in text


def test_a_thorough_check_searches_where_the_planner_finds_nothing(
    planner: JointPlanner, monkeypatch: pytest.MonkeyPatch
) -> None:
    from yori.planning.joint_planner import Unreachable

    target = _target(planner, full=False)

    def nothing(*args: object) -> None:
        raise Unreachable("left arm cannot reach t", lambda: "best residual 99.0 mm")

    monkeypatch.setattr(planner, "_solve", nothing)
    clear = GoalCheck(lambda q: (), lambda: "none")
    with pytest.raises(Unreachable):  # not thorough: the planner's own answer stands
        planner.reach("left", target, np.zeros(11), clear=clear)
    found = planner.reach("left", target, np.zeros(11), clear=replace(clear, thorough=True))
    perr, aerr = _pose_error(planner, found.q, target)
    assert perr < 1e-3 and aerr < 1e-2


# -- with the kitchen's collision checker ------------------------------------------------------


@pytest.fixture(scope="module")
def cell() -> Any:
    pytest.importorskip("mujoco")
    from yori.engine.cell import Cell

    return Cell.from_recipe(RECIPE)


def _min_distance(checker: Any, q: np.ndarray, arm: str, other: str) -> float:
    """The smallest distance (m) between ``arm``'s geoms and geom ``other`` at ``q``."""
    import mujoco

    m, d = checker.model, checker.data
    d.qpos[checker._qadr_array] = q
    mujoco.mj_kinematics(m, d)
    target = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, other)
    out = np.inf
    for g in range(m.ngeom):
        if m.body(int(m.geom_bodyid[g])).name.startswith(f"{arm}_"):
            out = min(out, float(mujoco.mj_geomDistance(m, d, g, target, 0.5, None)))
    return out


def test_the_pre_grasp_of_the_basket_from_home_does_not_fold_onto_the_pedestal(cell: Any) -> None:
    from yori.skills.context import APPROACH_CLEARANCE
    from yori.skills.goal_clearance import goal_check
    from yori.skills.primitives import offset

    ctx = cell.context()
    T = offset(ctx.grasp_pose("fry_basket"), along_approach=-APPROACH_CLEARANCE)
    target = ctx.target(T, "pre-grasp fry_basket", False)  # position and tool axis
    own = ctx.planner.reach("left", target, ctx.state.q).q  # the goal IK alone finds
    check = goal_check(ctx, "left", ("fry_basket",))
    assert check is not None
    assert [c for c in check.blocking(own) if "pedestal" in c]
    assert _min_distance(ctx.collisions, own, "left", "pedestal") < -0.02  # 3 cm deep
    q = ctx.reach(
        "left", T, "pre-grasp fry_basket", ctx.state.q, ignore=("fry_basket",), clear_of="all"
    )
    assert check.blocking(q) == ()
    assert _min_distance(ctx.collisions, q, "left", "pedestal") > 0.0
    assert _min_distance(ctx.collisions, q, "left", "torso") > 0.0
    reached = ctx.tcp("left", q)[:3, 3]
    assert float(np.linalg.norm(reached - T[:3, 3])) < 1e-3  # the position is met
