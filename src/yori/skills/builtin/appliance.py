"""``appliance``: send one command to a kitchen module over the appliance bus."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.skills.base import Action, ActionKind, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.appliance import ApplianceParams
from yori.skills.primitives import hold

__all__ = ["ApplianceSkill"]


class ApplianceSkill(Skill):
    name = "appliance"
    params: ApplianceParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        seg = hold(ctx, (), 0.05, f"{p.device}.{p.command}")
        action = Action(ActionKind.APPLIANCE, target=p.device, command=p.command, args=dict(p.args))
        return SkillPlan((replace(seg, start=(action,)),), ctx.state.q.copy())
