"""How well an arm works at a slot entered from the side from a given waist angle: what a
``parallel`` block's waist choice asks (:mod:`yori.engine.runtime.waist_turn`) before it turns
the waist for a branch that works there (:mod:`yori.skills.slot_approach`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.planning.trajectory import Trajectory
from yori.skills.context import PlanContext
from yori.skills.slot_approach import (
    SLIDE_LIFT,
    Insertion,
    _out_distance,
    _path,
    _segment,
    slot_of,
    slot_pose,
)

__all__ = ["AROUND", "CLEARANCE", "works_from"]

CLEARANCE = 0.005
"""How close (m) the arm and its load may come to the slot's module (and the one stacked on
it) along the lines from the waist angle a block chooses: the contact check lets a graze of
3 mm pass, which the physics level reports as an unplanned contact."""
AROUND = 0.6
"""Modules whose origin lies this close (m, horizontally) to a slot are its neighbours."""


def works_from(ctx: PlanContext, arm: str, ins: Insertion, waist: float) -> int:
    """How well ``arm`` can work at the slot with the waist at ``waist`` (held still): 2, the
    goal inside (what it holds at the slot, or the grasp of what rests there) clear of
    collisions and the straight line out of the opening solved, clear and :data:`CLEARANCE`
    away from the modules around (the free-space motion to its outer end is planned with the
    step); 1, the goal inside reached but not the line; 0, not even the goal."""
    q = ctx.state.q.copy()
    q[0] = waist
    trial = replace(ctx, state=ctx.state.with_q(q), with_waist=False)
    held = ctx.state.held.get(arm)
    resting = [n for n in ctx.state.poses if getattr(slot_of(ctx, n), "frame", None) == ins.frame]
    if held is None and not resting:
        return 2  # nothing to do there yet: no reason against
    name = held.name if held is not None else resting[0]
    T = slot_pose(trial, arm, ins, SLIDE_LIFT) if held is not None else trial.grasp_pose(name)
    ignore = () if held is not None else (name,)
    label = f"waist choice ({ins.frame})"
    try:
        q_in = trial.reach(arm, T, label, q, ignore=ignore, clear_of="all")
    except NoSolutionFound:
        return 0
    try:
        outside = T[:3, 3] - _out_distance(trial, arm, ins, name, q_in) * ins.axis
        line = _path(trial, arm, q_in, outside, label).reversed()
        from yori.skills.goal_clearance import goal_check

        check = goal_check(trial, arm, ignore)
        if check is not None and check.blocking(line.samples[0]):
            return 1
        seg = _segment(trial, arm, line, ins, ignore)
    except NoSolutionFound:
        return 1
    if seg.trajectory is None or _clearance(trial, arm, ins, seg.trajectory) > CLEARANCE:
        return 2
    return 1


def _clearance(ctx: PlanContext, arm: str, ins: Insertion, traj: Trajectory) -> float:
    """The smallest distance (m) along ``traj`` (every fourth knot) between the robot or what
    it carries and the modules within :data:`AROUND` of the slot (its own, one stacked on it):
    a graze too shallow for the contact check still counts here."""
    checker = ctx.collisions
    if checker is None:
        return np.inf
    near = tuple(
        m.name
        for m in ctx.layout.module_specs
        if float(np.linalg.norm((ctx.layout.module_pose(m.name)[:3, 3] - ins.point)[:2])) < AROUND
    )
    checker.place({n: ctx.pose(n) for n in ctx.state.poses if ctx.state.holder_of(n) is None})
    qs = np.asarray(traj.q)
    return min(checker.clearance(q, ctx.carried(q), near, 0.05)[0] for q in qs[::4])
