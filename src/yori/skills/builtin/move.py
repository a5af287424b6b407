"""``move``: take an arm's tool point to a kitchen frame, or the arm to a named pose."""

from __future__ import annotations

import numpy as np

from yori.engine.context import PlanContext
from yori.skills.base import ControlMode, Skill, SkillPlan
from yori.skills.builtin.motions import move_tcp, payloads
from yori.skills.params.move import MoveParams

__all__ = ["NAMED_POSES", "Move"]

#: Named arm poses (model convention, the five arm joints).
NAMED_POSES: dict[str, tuple[float, ...]] = {
    "home": (0.0, 0.0, 0.0, 0.0, 0.0),
    "ready": (0.0, -0.4, -0.6, 1.0, 0.0),  # tool level in front of the chest, inside the ring
    "stow": (0.0, 0.0, 1.0, -1.2, 0.0),
}


class Move(Skill):
    name = "move"
    params: MoveParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        mode = ControlMode.compliant() if p.controller == "impedance" else ControlMode.stiff()
        ctx.state.q = q_start.copy()
        if p.to is not None:
            seg = move_tcp(ctx, p.arm, ctx.frame(p.to), f"move to {p.to}", mode, p.duration)
            return SkillPlan((seg,), ctx.state.q.copy())
        q1 = q_start.copy()
        idx = list(ctx.robot.description.chain_indices(p.arm))[1:]
        q1[idx] = NAMED_POSES[p.pose or "home"]
        T = p.duration or ctx.planner.duration_for(q_start, q1)
        from yori.skills.base import Segment

        seg = Segment(
            label=f"move to {p.pose}",
            duration=T,
            trajectory=ctx.planner.segment(q_start, q1, T),
            modes={p.arm: mode},
            payloads=payloads(ctx),
        )
        ctx.state.q = q1
        return SkillPlan((seg,), q1)
