"""``pour``: bring the held container above a frame, tilt it by ``angle``, hold, tilt back."""

from __future__ import annotations

import numpy as np

from yori.engine.context import SPILL_ANGLE, PlanContext
from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.builtin.motions import collision, move_tcp, offset, payloads
from yori.skills.params.pour import PourParams

__all__ = ["Pour"]

POUR_HEIGHT = 0.18
"""How far (m) above its target the container's bottom is held while it pours."""
RISE = 0.08
"""How far (m) the emptied container rises off the target before it retreats."""
SPILL_SAMPLES = 25
"""Samples of the tipping motion searched for the moment the food starts to slide out."""
POUR_AIM_STEPS = 4
POUR_CLEARANCE = 0.04
"""How far (m) above the target's top the tipped container's lowest point stays."""
POUR_AIM_GAIN = 0.6
"""Fraction of the rim's miss corrected per aiming step (damped: the arm's orientation moves too)."""
POUR_AIM_TOLERANCE = 0.02
"""How far (m) the tipped container's lowest rim point may be from over the target."""
NO_SPILL = 1.0
BLOCKED = 10.0
"""Aim scores (added to the rim's miss, m) of an aim that would not empty the container and of
one whose tipping hits the cell: such aims are kept only to name the problem."""


class Pour(Skill):
    name = "pour"
    params: PourParams
    blocked = ""
    """Why the last aim tried could not tip (a contact), for the error message."""

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state.q = q_start.copy()
        # the roll swings the load about the tool axis: aim so that the tipped container's
        # lowest rim point (where the food leaves it) is over the target -- damped fixed-point
        # steps, tipping whichever way brings the rim nearer
        best: tuple[float, Segment, np.ndarray, np.ndarray] | None = None
        for sign in (1.0, -1.0):
            found = self._aim(ctx, q_start, sign)
            if found is not None and (best is None or found[0] < best[0] - POUR_AIM_TOLERANCE):
                best = found
        if best is None:  # the plain approach above the target, to name the problem
            move_tcp(ctx, p.arm, ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT), f"above {p.into}")
            raise NoSolutionFound(f"{p.arm} arm: cannot tip the load above {p.into}")
        if best[0] >= BLOCKED:
            raise NoSolutionFound(f"{p.arm} arm: pour into {p.into}: {self.blocked}")
        _, above, q_up, q_tilt = best
        roll = ctx.robot.description.joint_index(f"{p.arm}_wrist_roll")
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
        held = ctx.state.held[p.arm]
        tilted = _spilling(ctx, p.arm, q_up, q_tilt)
        ctx.empty_into(held.name, p.into, tilted)  # what slid out is now there
        segments = [above, tilt, pour, back]
        # back to where it came from (the way in is known to be clear of the cell; what was
        # poured now lies below, so the retreat is checked again), unless that hits
        segments += _retreat(ctx, p.arm, q_start, above.duration, mode)
        return SkillPlan(
            tuple(segments), ctx.state.q.copy(), {"tilt_rad": float(q_tilt[roll] - q_up[roll])}
        )

    def _aim(
        self, ctx: PlanContext, q_start: np.ndarray, sign: float
    ) -> tuple[float, Segment, np.ndarray, np.ndarray] | None:
        """(rim miss, approach, aimed and tipped configurations) tipping by ``sign * angle``;
        None when the arm cannot reach even the first aim."""
        p = self.params
        roll = ctx.robot.description.joint_index(f"{p.arm}_wrist_roll")
        desc = ctx.robot.description.joint(f"{p.arm}_wrist_roll")
        target_xy = ctx.location(p.into)[:2, 3]
        T_above = ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT)
        top = _top(ctx, p.into)
        best: tuple[float, Segment, np.ndarray, np.ndarray] | None = None
        for _ in range(POUR_AIM_STEPS):
            ctx.state.q = q_start.copy()
            try:
                seg = move_tcp(ctx, p.arm, T_above, f"above {p.into}", recentre=True)
            except NoSolutionFound:
                break  # keep the best aim the arm reached
            q_aim = ctx.state.q.copy()
            q_tip = q_aim.copy()
            q_tip[roll] = float(np.clip(q_aim[roll] + sign * p.angle, desc.lower, desc.upper))
            tipped = _spilling(ctx, p.arm, q_aim, q_tip)
            name = ctx.state.held[p.arm].name
            miss = target_xy - ctx.spill_point(name, tipped)[:2]
            # the tipped container's lowest point stays POUR_CLEARANCE above the target's top
            low = _lowest(ctx, name, ctx.tcp(p.arm, q_tip) @ ctx.state.held[p.arm].tcp_T_object)
            rise = max(0.0, top + POUR_CLEARANCE - low)
            error = float(np.linalg.norm(miss)) + rise
            if float(tipped[2, 2]) > np.cos(SPILL_ANGLE):
                error += NO_SPILL
            tilt = ctx.planner.segment(q_aim, q_tip, 1.0)
            hit = collision(ctx, tilt, (p.into, *ctx.state.contents(p.into)), p.arm)
            if hit is not None:
                error += BLOCKED
                self.blocked = f"tipping it hits {hit.other_geom} ({hit.depth * 1000:.0f} mm)"
            if best is None or error < best[0]:
                best = (error, seg, q_aim, q_tip)
            if error < POUR_AIM_TOLERANCE:
                break
            T_above = T_above.copy()
            T_above[:2, 3] += POUR_AIM_GAIN * miss
            T_above[2, 3] += rise
        ctx.state.q = q_start.copy()
        return best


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


def _spilling(ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray) -> np.ndarray:
    """World pose of the held container when, tipping from ``q_up`` to ``q_tip``, its opening
    first passes :data:`SPILL_ANGLE` (food slides out then, over the rim lowest at that
    moment); the fully tipped pose if it never does."""
    held = ctx.state.held[arm]
    T = ctx.tcp(arm, q_tip) @ held.tcp_T_object
    for s in np.linspace(0.0, 1.0, SPILL_SAMPLES):
        T = ctx.tcp(arm, q_up + s * (q_tip - q_up)) @ held.tcp_T_object
        if float(T[2, 2]) <= np.cos(SPILL_ANGLE):
            return T
    return T


def _top(ctx: PlanContext, name: str) -> float:
    """World height of the top of a tool/object (its believed pose plus its height) or of a
    frame."""
    z = float(ctx.location(name)[2, 3])
    spec = ctx.layout.tools().get(name) or ctx.layout.objects().get(name)
    return z + (float(spec.size[2]) if spec is not None else 0.0)


def _lowest(ctx: PlanContext, name: str, T: np.ndarray) -> float:
    """Lowest world height of ``name``'s bounding box at world pose ``T``."""
    spec = ctx.layout.tools().get(name) or ctx.layout.objects().get(name)
    if spec is None:
        return float(T[2, 3])
    sx, sy, sz = (float(v) for v in spec.size)
    corners = np.array(
        [[x, y, z, 1.0] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (0.0, sz)]
    )
    return float(np.min((T @ corners.T)[2]))
