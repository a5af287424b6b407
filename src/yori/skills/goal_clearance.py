"""What an IK goal must be clear of: the joint planner's :class:`~yori.planning.clear_goal.
GoalCheck` built from the plan-time collision checker, with the path check's own rules
(:func:`yori.skills.primitives.collision` at the goal).

A stiff motion's goal outside any block (the waist is the step's) counts the robot and its
loads against the cell (``ignore``: the bodies the motion is meant to come close to) and every
robot-robot pair (an arm against its own non-neighbour links, the torso and pedestal, the
other arm and its load). A compliant motion's goal is where contact with the cell is meant:
only its robot-robot pairs count. Inside a ``parallel`` block (the waist stays) a goal counts
the moving arm and its load against the arm's own links, the torso and the pedestal, and against
the other arm where that one holds still (a block with one branch); in a block with two
branches the other arm is its own branch's (the block's ``K003`` check). A goal against the cell fails
the motion's path check as before, which the skills' fallbacks rely on (a transport tries a
lower approach when the higher one is blocked: the fried chicken's basket under the
dispenser). A pair already touching where the motion starts is the earlier step's and does
not count (as in the path check). The common case costs one whole-state
check (:meth:`~yori.world.collision.CollisionChecker.valid`); the contacts are sorted out only
when it finds one.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from yori.planning.clear_goal import GoalCheck

if TYPE_CHECKING:
    from yori.skills.context import PlanContext
    from yori.world.collision import Contact

__all__ = ["goal_check", "holders"]

FloatArray = NDArray[np.float64]


def holders(ctx: PlanContext) -> dict[str, str]:
    """Each carried body (a held load and what lies in it) -> the arm carrying it."""
    out: dict[str, str] = {}
    for arm, h in ctx.state.held.items():
        out[h.name] = arm
        out.update(dict.fromkeys(ctx.state.contents(h.name), arm))
    return out


def goal_check(
    ctx: PlanContext, arm: str, ignore: tuple[str, ...] = (), contact: bool = False
) -> GoalCheck | None:
    """The check of ``arm``'s goals for a motion from ``ctx.state`` (module docstring;
    ``contact``: a compliant motion); None without a collision checker."""
    checker = ctx.collisions
    if checker is None:
        return None
    state, with_waist = ctx.state, ctx.with_waist
    q_start = np.asarray(state.q, dtype=float)
    carried = set(ctx.carried(q_start))
    cell = {n: ctx.pose(n) for n in state.poses if n not in carried}
    loads = holders(ctx)
    cell_too = with_waist and not contact
    # the waist fixed (a block): the arm against itself, and the other arm where it holds still
    pairs = ("robot",) if with_waist else (arm, "arms") if ctx.other_idle else (arm,)
    prepared: list[object] = []

    def query() -> object:
        checker.place(cell)  # the checker is shared: put the cell back as this motion sees it
        if not prepared:
            prepared.append(checker.state_query(q_start, ctx.carried(q_start), loads, ignore))
        return prepared[0]

    def blocking(q: FloatArray) -> tuple[str, ...]:
        prep = query()
        if checker.valid(q, prep):
            return ()
        found: list[Contact] = []
        if cell_too:
            found += checker.contacts(q, ctx.carried(q), ignore, holders=loads)
        start = {
            pair
            for b in pairs
            for c in checker.robot_contacts(q_start, prep, b)
            for pair in ((c.robot_geom, c.other_geom), (c.other_geom, c.robot_geom))
        }
        found += [
            c
            for b in pairs
            for c in checker.robot_contacts(q, prep, b)
            if (c.robot_geom, c.other_geom) not in start
        ]
        found.sort(key=lambda c: -c.depth)
        return tuple(
            dict.fromkeys(
                f"{c.robot_geom} into {c.other_geom}, {c.depth * 1000:.0f} mm" for c in found
            )
        )

    def key() -> Hashable:
        held = tuple(sorted((a, h.name, h.tcp_T_object.tobytes()) for a, h in state.held.items()))
        bodies = tuple(sorted((n, np.asarray(T).tobytes()) for n, T in cell.items()))
        return ("clear", arm, ignore, cell_too, pairs, q_start.tobytes(), held, bodies)

    return GoalCheck(blocking, key)
