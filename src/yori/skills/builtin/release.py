"""``release``: put the held object down at a frame (compliant descent), let go, retreat.

In a slot entered from the side (an oven's tray slot: :mod:`yori.skills.slot_approach`), where
a transport left the object or at ``at:``, the gripper opens and leaves the way the object went
in: up off it, then out along the slot's axis on a straight line.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.skills.base import Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.release import ReleaseParams
from yori.skills.primitives import detach, hold, place
from yori.skills.slot_approach import insert, insertion, slot_of, withdraw

__all__ = ["Release"]


class Release(Skill):
    name = "release"
    params: ReleaseParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        if p.arm not in ctx.state.held:
            from yori.exceptions import InfeasibleError

            raise InfeasibleError(f"the {p.arm} arm holds nothing to let go of ({p.object})")
        name = ctx.state.held[p.arm].name
        slot = None if p.at is None else insertion(ctx, p.at)
        segments: list[Segment] = []
        if slot is not None:  # in along the slot's axis, as a transport there
            segments += insert(ctx, p.arm, slot)
        if p.at is None or slot is not None:  # open in place
            seg = hold(ctx, (p.arm,), 0.2, f"open {p.object}")
            segments.append(replace(seg, end=(detach(ctx, p.arm),)))
            slot = slot or slot_of(ctx, name)
            if slot is not None:  # let go in a slot: out the way it went in
                segments += withdraw(ctx, p.arm, slot, name)
            return SkillPlan(tuple(segments), ctx.state.q.copy())
        return SkillPlan(tuple(place(ctx, p.arm, p.at, 400.0)), ctx.state.q.copy())
