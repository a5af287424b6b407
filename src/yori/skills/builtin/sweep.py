"""``sweep``: two arms -- the pan arm stiff holds the pan, the squeegee arm compliant strokes
across it pressing down (seed 3.2, Fig. 3.3 h/i).

The squeegee comes down into contact by minimum jerk whatever the step's timing law: its
speed tapers off over the whole approach, where TOPP-RA's time-optimal profile brakes only at
the end and strikes the pan hard enough to saturate the pan arm's wrist
(docs/limitations.md).

The squeegee arm's reference runs ``press_force / stiffness`` below the pan surface, so the
impedance law presses with about ``press_force`` on contact. Strokes go towards ``into`` (or
along the pan arm's forward direction) and back.
"""

from __future__ import annotations

import numpy as np

from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.sweep import SweepParams
from yori.skills.primitives import hold, move_tcp, offset

__all__ = ["Sweep"]

STIFFNESS = 300.0


class Sweep(Skill):
    name = "sweep"
    params: SweepParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        waist = ctx.with_waist
        ctx.with_waist = False  # the pan arm must not move: the waist stays put
        try:
            T_pan = ctx.pose(p.pan)
            if p.into is not None:
                d = ctx.location(p.into)[:3, 3] - T_pan[:3, 3]
            else:
                d = T_pan[:3, 0].copy()
            d[2] = 0.0
            d /= max(float(np.linalg.norm(d)), 1e-9)
            held = ctx.state.held.get(p.squeegee_arm)
            T0 = ctx.tcp(p.squeegee_arm)
            centre = T_pan[:3, 3] + np.array([0.0, 0.0, 0.06])
            start = T0.copy()
            start[:3, 3] = centre - 0.5 * p.stroke_length * d
            press = ControlMode.compliant(STIFFNESS, p.press_force)
            sink = np.array([0.0, 0.0, -p.press_force / STIFFNESS])
            # the pan and what it sweeps in it: the squeegee touches them by design
            food = (p.pan, *ctx.state.contents(p.pan))
            segments = [
                move_tcp(
                    ctx,
                    p.squeegee_arm,
                    offset(start, np.array([0, 0, 0.05])),
                    "squeegee over pan",
                    ignore=food,
                )
            ]
            segments.append(_down(ctx, p.squeegee_arm, offset(start, sink), press))
            for k in range(p.strokes):
                end = offset(start, sink + p.stroke_length * d)
                segments.append(
                    move_tcp(ctx, p.squeegee_arm, end, f"stroke {k + 1}", press, slow=1.5)
                )
                segments.append(
                    move_tcp(
                        ctx, p.squeegee_arm, offset(start, sink), f"return {k + 1}", press, slow=1.5
                    )
                )
            segments.append(
                move_tcp(
                    ctx,
                    p.squeegee_arm,
                    offset(start, np.array([0, 0, 0.08])),
                    "squeegee up",
                    ignore=food,
                )
            )
            total = sum(s.duration for s in segments)
            pan_hold = hold(ctx, (p.pan_arm,), 0.0, "pan held")
            del held, pan_hold
            return SkillPlan(tuple(segments), ctx.state.q.copy(), {"sweep_time_s": total})
        finally:
            ctx.with_waist = waist


def _down(ctx: PlanContext, arm: str, target: np.ndarray, press: ControlMode) -> Segment:
    """The squeegee down into contact, by minimum jerk whatever the step's law (its speed
    tapers off all the way: module docstring)."""
    with ctx.timed("min_jerk"):
        return move_tcp(ctx, arm, target, "squeegee down", press, slow=2.0)
