"""A step's planned effect is applied to the belief the executor has when the step runs.

Prediction plans a ``parallel`` block's branches one after the other, so the belief planned
after the right branch's ``move`` already has the left arm holding the fries. The executor
used to adopt that whole belief when the move started -- while the left arm was still on its
way to the fries -- and the left arm's grasp then failed ("the left arm already holds fries"):
any block whose branches both had work, the README's example among them, failed at run time
though it validated. It now applies only what changed from the step's own ``before`` to its
``after`` (:meth:`WorldState.rebased`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from yori.engine.cell import Cell
from yori.world.state import Held, WorldState

RECIPE = Path(__file__).parent / "recipes" / "two_branches_grasp.yaml"


def test_rebased_applies_only_the_steps_own_change() -> None:
    q0 = np.zeros(11)
    start = WorldState(q=q0, poses={"fries": np.eye(4), "steak": np.eye(4)})
    # planned: the left branch grasped the fries (joints 1-5), then the right moved (6-10)
    left_done = start.with_held("left", Held("fries", np.eye(4), 0.3)).with_q(
        np.r_[0.0, np.full(5, 0.2), np.zeros(5)]
    )
    right_after = left_done.with_q(np.r_[0.0, np.full(5, 0.2), np.full(5, -0.4)])
    # at run time the right move ends first: the left arm holds nothing yet
    now = start.with_q(np.r_[0.0, np.full(5, 0.1), np.zeros(5)])
    got = now.rebased(left_done, right_after)
    assert "left" not in got.held
    np.testing.assert_allclose(got.q, np.r_[0.0, np.full(5, 0.1), np.full(5, -0.4)])
    # and the left branch's own effect, applied to a belief where the right arm has moved
    got2 = got.rebased(start, left_done)
    assert got2.held["left"].name == "fries"
    np.testing.assert_allclose(got2.q, np.r_[0.0, np.full(5, 0.2), np.full(5, -0.4)])
    assert now.rebased(None, right_after) is right_after


def test_both_branches_working_execute_in_mujoco() -> None:
    cell = Cell.from_recipe(RECIPE)
    predicted = cell.predict()
    assert all(s.error is None for s in predicted)
    result = cell.execute(predicted=predicted)
    assert result.status == "completed", result.reason
