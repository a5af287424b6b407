"""``wait``: hold still for a duration, or until an appliance condition holds (timeout)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.skills.base import Skill, SkillPlan
from yori.skills.context import PlanContext, Runtime
from yori.skills.params.wait import WaitParams
from yori.skills.primitives import hold

__all__ = ["Wait"]


class Wait(Skill):
    name = "wait"
    params: WaitParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        if p.duration is not None:
            seg = hold(ctx, (), float(p.duration), f"wait {p.duration:g} s")
            return SkillPlan((replace(seg, idle=True),), q_start.copy())
        device, cond = p.condition or ("", "")

        def done(rt: Runtime) -> bool:
            return bool(rt.appliances is not None and rt.appliances.condition(device, cond))

        def failed(rt: Runtime) -> str | None:
            return None if done(rt) else f"{device}.{cond} not reached within {p.timeout:g} s"

        seg = hold(ctx, (), float(p.timeout or 0.0), f"wait until {p.until}")
        return SkillPlan((replace(seg, until=done, check=failed, idle=True),), q_start.copy())
