"""The executor's own step before a ``parallel`` block: turn the shared waist once.

Inside a parallel block each branch moves only its own arm (the waist is shared, so neither
branch may turn it). Before the block starts, the waist turns to the circular mean of the
bearings of the first place each branch works at, so both arms face their work.
"""

from __future__ import annotations

import numpy as np

from yori.engine.context import PlanContext
from yori.engine.plan import Parallel, PlanNode, Sequence, SkillCall
from yori.skills.base import Segment, Skill, SkillPlan
from yori.skills.builtin.motions import payloads

__all__ = ["WaistTurn", "first_location"]

_LOCATION_FIELDS = ("at", "to", "object", "tool", "into", "catch_zone", "pan", "dispenser")


def first_location(node: PlanNode, ctx: PlanContext) -> np.ndarray | None:
    """World position of the first frame/tool/object a node's skills refer to."""
    if isinstance(node, SkillCall):
        for field in _LOCATION_FIELDS:
            name = getattr(node.params, field, None)
            if not isinstance(name, str) or name == "none":
                continue
            if name in ctx.state.poses:
                return ctx.state.poses[name][:3, 3]
            if name in ctx.layout.frames():
                return ctx.frame(name)[:3, 3]
            if name in {m.name for m in ctx.layout.modules}:
                return ctx.layout.module_pose(name)[:3, 3]
        return None
    kids = node.children() if not isinstance(node, Sequence) else node.steps
    for child in kids:
        loc = first_location(child, ctx)
        if loc is not None:
            return loc
    return None


class WaistTurn(Skill):
    name = "waist_turn"

    def __init__(self, block: Parallel) -> None:
        self.block = block
        self.params = None  # type: ignore[assignment]
        self.feedback_message = ""

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        ctx.state.q = q_start.copy()
        bearings = []
        for _arm, seq in self.block.branches:
            loc = first_location(seq, ctx)
            if loc is not None:
                body = ctx.to_body(
                    np.block([[np.eye(3), loc[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])
                )
                bearings.append(np.arctan2(body[1, 3], body[0, 3]))
        q1 = q_start.copy()
        if bearings:
            angle = float(np.arctan2(np.mean(np.sin(bearings)), np.mean(np.cos(bearings))))
            waist = ctx.robot.description.joint("waist")
            q1[0] = float(np.clip(angle, waist.lower, waist.upper))
        T = ctx.planner.duration_for(q_start, q1)
        seg = Segment("turn waist", T, ctx.planner.segment(q_start, q1, T), payloads=payloads(ctx))
        ctx.state.q = q1
        return SkillPlan((seg,), q1)

    def __repr__(self) -> str:
        return f"WaistTurn({self.block.label})"
