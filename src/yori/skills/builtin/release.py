"""``release``: put the held object down at a frame (compliant descent), let go, retreat."""

from __future__ import annotations

import numpy as np

from yori.skills.base import Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.release import ReleaseParams
from yori.skills.primitives import detach, hold, place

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
        if p.at is None:  # open in place
            seg = hold(ctx, (p.arm,), 0.2, f"open {p.object}")
            from dataclasses import replace

            seg = replace(seg, end=(detach(ctx, p.arm),))
            return SkillPlan((seg,), ctx.state.q.copy())
        return SkillPlan(tuple(place(ctx, p.arm, p.at, 400.0)), ctx.state.q.copy())
