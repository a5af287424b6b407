"""``sweep``: two arms -- the pan arm stiff holds the pan, the squeegee arm compliant strokes
across it pressing down (seed 3.2, Fig. 3.3 h/i).

The squeegee comes down into contact by minimum jerk whatever the step's timing law: its
speed tapers off over the whole approach, where TOPP-RA's time-optimal profile brakes only at
the end and strikes the pan hard enough to saturate the pan arm's wrist
(docs/limitations.md).

The squeegee arm's reference runs ``press_force / stiffness`` below the pan's top (the tool
point placed so that the held blade's lowest edge is there: :func:`blade_height`), and the
executor feeds ``press_force`` forward at the tool point: the spring's preload keeps the blade
on the pan through the strokes (the held pan gives way ~3 mm under it; with the feed-forward
alone the blade lifted off for a third of the strokes), so the blade presses with about twice
``press_force`` (3-5 N measured for 2 N). The mode names the pan arm (``against``), which takes
the force, so the dynamic level adds the press to both arms' torques. Strokes go towards ``into`` (or
along the pan arm's forward direction) and back.
"""

from __future__ import annotations

import numpy as np

from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.sweep import SweepParams
from yori.skills.primitives import move_tcp, offset

__all__ = ["Sweep", "blade_height"]

STIFFNESS = 300.0


class Sweep(Skill):
    name = "sweep"
    params: SweepParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        waist, idle = ctx.with_waist, ctx.other_idle
        ctx.with_waist = False  # the pan arm must not move: the waist stays put
        # the pan arm is this skill's own: the squeegee meets the pan it holds on purpose
        ctx.other_idle = False
        try:
            T_pan = ctx.pose(p.pan)
            if p.into is not None:
                d = ctx.location(p.into)[:3, 3] - T_pan[:3, 3]
            else:
                d = T_pan[:3, 0].copy()
            d[2] = 0.0
            d /= max(float(np.linalg.norm(d)), 1e-9)
            T0 = ctx.tcp(p.squeegee_arm)
            start = T0.copy()
            start[:3, 3] = T_pan[:3, 3] - 0.5 * p.stroke_length * d
            # the tool point where the blade's lowest edge just touches the pan's top
            start[2, 3] = ctx.top(p.pan) + blade_height(ctx, p.squeegee_arm, start)
            sink = np.array([0.0, 0.0, -p.press_force / STIFFNESS])
            press = ControlMode.compliant(
                STIFFNESS, p.press_force, against=p.pan_arm, preload=p.press_force
            )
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
            return SkillPlan(tuple(segments), ctx.state.q.copy(), {"sweep_time_s": total})
        finally:
            ctx.with_waist, ctx.other_idle = waist, idle


def blade_height(ctx: PlanContext, arm: str, world_T_tcp: np.ndarray) -> float:
    """Height (m) of ``arm``'s tool point above the lowest point of what it holds (its bounding
    box, bottom centre at the body origin), with the tool point at ``world_T_tcp``: where the
    tool point must be for the held tool's lowest edge to touch a surface below it."""
    held = ctx.state.held.get(arm)
    spec = None if held is None else ctx.layout.body(held.name)
    if held is None or spec is None:
        return 0.0
    sx, sy, sz = (float(v) for v in spec.size)
    corners = np.array(
        [[x, y, z, 1.0] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (0.0, sz)]
    )
    world = (world_T_tcp @ held.tcp_T_object @ corners.T)[2]
    return float(world_T_tcp[2, 3] - np.min(world))


def _down(ctx: PlanContext, arm: str, target: np.ndarray, press: ControlMode) -> Segment:
    """The squeegee down into contact, by minimum jerk whatever the step's law (its speed
    tapers off all the way: module docstring)."""
    with ctx.timed("min_jerk"):
        return move_tcp(ctx, arm, target, "squeegee down", press, slow=2.0)
