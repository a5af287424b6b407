"""``tool_change``: put the mounted tool back in its rack slot, then latch the new one."""

from __future__ import annotations

import numpy as np

from yori.skills.base import Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.tool_change import ToolChangeParams
from yori.skills.primitives import pick, place

__all__ = ["ToolChange"]


class ToolChange(Skill):
    name = "tool_change"
    params: ToolChangeParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        segments = []
        current = ctx.state.tool.get(p.arm)
        if current is not None and current != p.tool:
            home = p.at or ctx.layout.tools()[current].at  # where to leave it (default: its home)
            segments += place(ctx, p.arm, home, 600.0)
            ctx.state = ctx.state.with_tool(p.arm, None)
        if p.tool != "none" and current != p.tool:
            segments += pick(ctx, p.arm, p.tool, 600.0)
            ctx.state = ctx.state.with_tool(p.arm, p.tool)
        return SkillPlan(tuple(segments), ctx.state.q.copy())
