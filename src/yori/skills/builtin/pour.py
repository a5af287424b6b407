"""``pour``: bring the held container above a frame, tilt it by ``angle``, hold, tilt back."""

from __future__ import annotations

import numpy as np

from yori.engine.context import PlanContext
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.builtin.motions import move_tcp, payloads
from yori.skills.params.pour import PourParams

__all__ = ["Pour"]


class Pour(Skill):
    name = "pour"
    params: PourParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state.q = q_start.copy()
        above = move_tcp(ctx, p.arm, ctx.place_pose(p.arm, p.into, lift=0.12), f"above {p.into}")
        roll = ctx.robot.description.joint_index(f"{p.arm}_wrist_roll")
        q_up = ctx.state.q.copy()
        q_tilt = q_up.copy()
        desc = ctx.robot.description.joint(f"{p.arm}_wrist_roll")
        q_tilt[roll] = float(np.clip(q_up[roll] + p.angle, desc.lower, desc.upper))
        third = p.duration / 3.0
        mode: dict[str, ControlMode] = {p.arm: ControlMode.stiff()}
        tilt = Segment(
            "tilt", third, ctx.planner.segment(q_up, q_tilt, third), mode, payloads=payloads(ctx)
        )
        pour = Segment(
            "pour", third, ctx.planner.segment(q_tilt, q_tilt, third), mode, payloads=payloads(ctx)
        )
        back = Segment(
            "tilt back",
            third,
            ctx.planner.segment(q_tilt, q_up, third),
            mode,
            payloads=payloads(ctx),
        )
        ctx.state.q = q_up
        return SkillPlan(
            (above, tilt, pour, back), q_up.copy(), {"tilt_rad": float(q_tilt[roll] - q_up[roll])}
        )
