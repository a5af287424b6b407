"""``stir``: a third-party YORI skill, installed through the ``yori.skills`` entry point.

The arm moves its tool point in ``turns`` horizontal circles of ``radius`` around a frame
(e.g. above the pot), tool pointing down, then back to the circle's start. Everything YORI
needs is declared here: the parameter model (checked, with references to the kitchen), where
the call works (``places``, default: the ``at`` field) and the plan (IK + minimum-jerk segments
from YORI's skill building blocks).
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from yori.schemas.units import Length
from yori.skills.base import ControlMode, Skill, SkillPlan
from yori.skills.context import tool_rotation
from yori.skills.params.base import Arm, FrameRef, SkillParams
from yori.skills.primitives import move_tcp
from yori.skills.registry import SkillSpec

POINTS_PER_TURN = 8


class StirParams(SkillParams):
    """Stir: circle the tool point around a frame."""

    skill_name = "stir"

    arm: Arm = Field(description="Arm that stirs.")
    at: FrameRef = Field(description="Centre of the circles.")
    radius: Length = Field(default=0.04, gt=0.0, le=0.1, description="Circle radius.")
    depth: Length = Field(default=0.0, ge=0.0, le=0.1, description="How far below the frame.")
    turns: int = Field(default=2, ge=1, le=10, description="Number of circles.")


class Stir(Skill):
    name = "stir"
    params: StirParams

    def plan(self, ctx, q_start):  # type: ignore[no-untyped-def]
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        centre = ctx.frame(p.at)[:3, 3] - np.array([0.0, 0.0, p.depth])
        R = tool_rotation(np.array([0.0, 0.0, -1.0]))
        segments = []
        angles = np.linspace(0.0, 2.0 * np.pi * p.turns, POINTS_PER_TURN * p.turns + 1)
        for k, a in enumerate(angles):
            T = np.eye(4)
            T[:3, :3] = R
            T[:3, 3] = centre + p.radius * np.array([np.cos(a), np.sin(a), 0.0])
            label = "to the circle" if k == 0 else f"stir {k}"
            segments.append(move_tcp(ctx, p.arm, T, label, ControlMode.stiff()))
        return SkillPlan(tuple(segments), ctx.state.q.copy())


SPEC = SkillSpec(
    name="stir",
    params=StirParams,
    summary="Stir: circle the tool point around a frame.",
    implementation="yori_stir:Stir",
)
