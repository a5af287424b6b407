"""``dispense``: hold a container under the dispenser outlet and dispense an amount."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.skills.base import Action, ActionKind, Skill, SkillPlan
from yori.skills.context import PlanContext, Runtime
from yori.skills.primitives import hold, move_tcp

__all__ = ["Dispense"]

RATE_G_PER_S = 2.0
"""Nominal dispensing rate used for the time estimate (the simulated module has its own)."""


class Dispense(Skill):
    name = "dispense"

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params  # DispenseParams
        ctx.state = ctx.state.with_q(q_start.copy())
        segments = []
        if p.arm is not None and p.container is not None:  # type: ignore[attr-defined]
            at = p.at or f"{p.dispenser}.outlet"  # type: ignore[attr-defined]
            segments.append(move_tcp(ctx, p.arm, ctx.place_pose(p.arm, at), f"container to {at}"))  # type: ignore[attr-defined]
        grams = float(p.amount) * 1000.0  # type: ignore[attr-defined]
        action = Action(
            ActionKind.APPLIANCE,
            target=p.dispenser,  # type: ignore[attr-defined]
            command="dispense",
            args={"spice": p.spice, "amount": float(p.amount)},  # type: ignore[attr-defined]
        )
        device = p.dispenser  # type: ignore[attr-defined]

        def done(rt: Runtime) -> bool:
            return bool(rt.appliances is not None and rt.appliances.condition(device, "done"))

        seg = hold(ctx, (), 1.0 + 2.0 * grams / RATE_G_PER_S, f"dispense {grams:g} g {p.spice}")  # type: ignore[attr-defined]
        segments.append(replace(seg, start=(action,), until=done, idle=True))
        return SkillPlan(tuple(segments), ctx.state.q.copy(), {"amount_g": grams})
