"""``pour``: bring the held container above a frame, tilt it by ``angle``, hold, tilt back."""

from __future__ import annotations

import numpy as np

from yori.engine.context import PlanContext
from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.builtin.motions import collision, move_tcp, offset, payloads
from yori.skills.params.pour import PourParams

__all__ = ["Pour"]

POUR_HEIGHT = 0.18
RISE = 0.08
"""How far (m) the emptied container rises off the target before it retreats."""
POUR_AIM_STEPS = 3
POUR_AIM_TOLERANCE = 0.02
"""How far (m) the tilted container's centre may be from over the target."""
"""How far (m) above its target the container's bottom is held while it pours."""


class Pour(Skill):
    name = "pour"
    params: PourParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state.q = q_start.copy()
        T_above = ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT)
        roll = ctx.robot.description.joint_index(f"{p.arm}_wrist_roll")
        desc = ctx.robot.description.joint(f"{p.arm}_wrist_roll")
        _, centre = ctx.load_centre(p.arm)  # in the tool-point frame
        target_xy = ctx.location(p.into)[:2, 3]
        best: tuple[Segment, np.ndarray, np.ndarray] | None = None
        # the roll swings the load about the tool axis: aim so that the *tilted* load's centre
        # (where the food falls from) is over the target, a couple of fixed-point steps
        for _ in range(POUR_AIM_STEPS):
            ctx.state.q = q_start.copy()
            try:
                seg = move_tcp(ctx, p.arm, T_above, f"above {p.into}", recentre=True)
            except NoSolutionFound:
                if best is None:
                    raise
                break  # keep the last aim the arm reached
            q_aim = ctx.state.q.copy()
            q_tip = q_aim.copy()
            q_tip[roll] = float(np.clip(q_aim[roll] + p.angle, desc.lower, desc.upper))
            best = (seg, q_aim, q_tip)
            miss = target_xy - (ctx.tcp(p.arm, q_tip) @ np.append(centre, 1.0))[:2]
            if float(np.linalg.norm(miss)) < POUR_AIM_TOLERANCE:
                break
            T_above = T_above.copy()
            T_above[:2, 3] += miss
        if best is None:  # pragma: no cover - POUR_AIM_STEPS >= 1
            raise NoSolutionFound(f"{p.arm} arm: no aim above {p.into}")
        above, q_up, q_tilt = best
        ctx.state.q = q_up.copy()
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
        ctx.empty_into(ctx.state.held[p.arm].name, p.into)  # what it held is now there
        segments = [above, tilt, pour, back]
        # back to where it came from (the way in is known to be clear of the cell; what was
        # poured now lies below, so the retreat is checked again), unless that hits
        segments += _retreat(ctx, p.arm, q_start, above.duration, mode)
        return SkillPlan(
            tuple(segments), ctx.state.q.copy(), {"tilt_rad": float(q_tilt[roll] - q_up[roll])}
        )


def _retreat(
    ctx: PlanContext,
    arm: str,
    q_start: np.ndarray,
    duration: float,
    mode: dict[str, ControlMode],
) -> list[Segment]:
    """Back to the pour's start configuration, straight or after rising off what was poured
    (empty, staying above the target, when neither is clear)."""
    q_up = ctx.state.q.copy()
    direct = ctx.planner.segment(q_up, q_start, duration)
    if collision(ctx, direct, (), arm) is None:
        ctx.state.q = q_start.copy()
        return [Segment("retreat", duration, direct, mode, payloads=payloads(ctx))]
    try:
        rise = move_tcp(ctx, arm, offset(ctx.tcp(arm), np.array([0.0, 0.0, RISE])), "rise")
    except NoSolutionFound:
        ctx.state.q = q_up
        return []
    back = ctx.planner.segment(ctx.state.q, q_start, duration)
    if collision(ctx, back, (), arm) is not None:
        ctx.state.q = q_up
        return []
    ctx.state.q = q_start.copy()
    return [rise, Segment("retreat", duration, back, mode, payloads=payloads(ctx))]
