"""``pour``: bring the held container above a frame, tilt it by ``angle``, hold, tilt back."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.pour import PourParams
from yori.skills.primitives import collision, move_tcp, move_to, offset, payloads

__all__ = ["Pour", "tilt_time"]

POUR_HEIGHT = 0.18
"""How far (m) above its target the container's bottom is held while it pours."""
RISE = 0.08
"""How far (m) the emptied container rises off the target before it retreats."""
SPILL_SAMPLES = 25
"""Samples of the tipping motion searched for the moment the food starts to slide out."""
TIP_SAMPLES = 73
"""Wrist-roll samples (2.5 deg apart over half a turn) searched for the asked tilt."""
POUR_AIM_STEPS = 8
"""Aiming steps tried per tipping direction (a step the arm cannot reach is retried shorter)."""
POUR_CLEARANCE = 0.04
"""How far (m) above the target's top the tipped container's lowest point stays."""
POUR_AIM_GAIN = 0.6
"""Fraction of the rim's miss corrected per aiming step (damped: the arm's orientation moves too)."""
POUR_AIM_TOLERANCE = 0.02
"""How far (m) the tipped container's lowest rim point may be from over the target."""
POUR_RIM_SPEED = 0.15
"""Fastest (m/s) the rim moves as the food leaves over it (:func:`tilt_time`). In MuJoCo the
fried chicken tipped out of its basket with that rim at 0.14 m/s (a 3 s tilt) lands 3.5 cm from
where the landing model has it, at 0.42 m/s (1 s) 13 cm off, beside the plate."""
TIPS = (("wrist_roll", 1.0), ("wrist_roll", -1.0), ("wrist_pitch", 1.0), ("wrist_pitch", -1.0))
"""How a pour may tip its container: the wrist roll tips it about the tool axis (a basket
gripped by its handle: sideways), the pitch across it (a pan: over its far rim)."""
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
        """Tip the held container over its target: aim where what slides out lands, go above
        the target, tilt (no faster than the rim-speed limit), pour, tip back, retreat.

        Long because it is the pour's one sequence of phases, each a few lines, in the order
        they run."""
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        # tipping swings the load: aim so that what slides out of the tipped container lands
        # on the target -- damped fixed-point steps, tipping whichever way lands nearest
        aims: list[_Aim] = []
        best = self._choose(ctx, q_start, approach=False, tried=aims)
        if best is not None and best.error < BLOCKED:
            # the aims are IK only: the lowest-scoring one the arm gets to (the tipping
            # directions tried are _choose's, which stops at the first one on target)
            best = None
            for aim in sorted((a for a in aims if a.error < BLOCKED), key=lambda a: a.error):
                ctx.state = ctx.state.with_q(q_start.copy())
                try:
                    above = move_to(ctx, p.arm, aim.q_aim, aim.T_above, f"above {p.into}")
                except NoSolutionFound:
                    continue
                best = replace(aim, above=above)
                break
            if best is None:  # aim again, each aim with its way there
                best = self._choose(ctx, q_start, approach=True, tried=[])
        if best is None:  # the plain approach above the target, to name the problem
            ctx.state = ctx.state.with_q(q_start.copy())
            move_tcp(ctx, p.arm, ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT), f"above {p.into}")
            raise NoSolutionFound(f"{p.arm} arm: cannot tip the load above {p.into}")
        if best.error >= BLOCKED or best.above is None:
            raise NoSolutionFound(f"{p.arm} arm: pour into {p.into}: {self.blocked}")
        above = best.above
        q_up, q_tilt = best.q_aim, best.q_tip
        ctx.state = ctx.state.with_q(q_up.copy())
        third = p.duration / 3.0
        mode: dict[str, ControlMode] = {p.arm: ControlMode.stiff()}
        tilting = max(third, tilt_time(ctx, p.arm, q_up, q_tilt))
        tilt = Segment(
            "tilt",
            tilting,
            ctx.planner.segment(q_up, q_tilt, tilting),
            mode,
            payloads=payloads(ctx),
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
        ctx.state = ctx.state.with_q(q_up)
        held = ctx.state.held[p.arm]
        _check_empties(ctx, p.arm, p.into, q_tilt)
        tilted = _spilling(ctx, p.arm, q_up, q_tilt)
        poured = ctx.empty_into(held.name, p.into, tilted)  # what slid out is now there
        _check_lands(ctx, p.into, poured)
        segments = [above, tilt, pour, back]
        # back to where it came from (the way in is known to be clear of the cell; what was
        # poured now lies below, so the retreat is checked again), unless that hits
        segments += _retreat(ctx, p.arm, q_start, above.duration, mode)
        return SkillPlan(
            tuple(segments),
            ctx.state.q.copy(),
            {"tilt_rad": tilt_of(ctx.tcp(p.arm, q_tilt) @ held.tcp_T_object)},
        )

    def _choose(
        self, ctx: PlanContext, q_start: np.ndarray, approach: bool, tried: list[_Aim]
    ) -> _Aim | None:
        """The best aim over the ways of tipping (:data:`TIPS`, the first one on target);
        every aim tried is added to ``tried``."""
        best: _Aim | None = None
        for joint, sign in TIPS:
            aim = self._aim(ctx, q_start, joint, sign, approach, tried)
            if aim is not None and (best is None or aim.error < best.error - POUR_AIM_TOLERANCE):
                best = aim
            if best is not None and best.error < POUR_AIM_TOLERANCE:
                break  # on target: no other way of tipping can beat it by the tolerance
        ctx.state = ctx.state.with_q(q_start.copy())
        return best

    def _aim(
        self,
        ctx: PlanContext,
        q_start: np.ndarray,
        joint: str,
        sign: float,
        approach: bool,
        tried: list[_Aim],
    ) -> _Aim | None:
        """The aim that lands nearest, tipping with the wrist ``joint`` in the ``sign``
        direction; None when the arm cannot reach even the first aim. ``approach``: each aim
        with its way there (an aim the arm cannot get to counts as out of reach); else the
        aims are IK only and ``plan`` plans the way to the chosen one (most often clear: the
        detour search per aim was most of a dish's planning time).

        Long because the two passes (IK only, then with the approach) share the scoring loop."""
        p = self.params
        target_xy = ctx.location(p.into)[:2, 3]
        T_above = ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT)
        top = ctx.top(p.into)
        best: _Aim | None = None
        gain, last = POUR_AIM_GAIN, None  # last: the previous aim reached and its correction
        relaxed = 0  # the aims are centimetres apart: what the first one relaxed, all do
        name = ctx.state.held[p.arm].name
        for _ in range(POUR_AIM_STEPS):
            ctx.state = ctx.state.with_q(q_start.copy())
            above = None
            try:
                if approach:
                    above = move_tcp(ctx, p.arm, T_above, f"above {p.into}", recentre=True)
                    q_aim = ctx.state.q.copy()
                else:
                    q_aim, relaxed = ctx.reach_relaxed(
                        p.arm, T_above, f"above {p.into}", q_start, True, relaxed
                    )
            except NoSolutionFound:
                if last is None:
                    break  # not even the first aim: keep nothing
                gain /= 2.0  # a shorter step from the last aim reached
                T_above = last[0].copy()
                T_above[:3, 3] += gain * last[1]
                continue
            ctx.state = ctx.state.with_q(q_aim.copy())
            q_tip = _tip(ctx, p.arm, q_aim, joint, sign, p.angle)
            tipped = _spilling(ctx, p.arm, q_aim, q_tip)
            miss = target_xy - ctx.landing(name, tipped, top)[:2]
            # the tipped container's lowest point stays POUR_CLEARANCE above the target's top
            low = _lowest(ctx, name, ctx.tcp(p.arm, q_tip) @ ctx.state.held[p.arm].tcp_T_object)
            rise = max(0.0, top + POUR_CLEARANCE - low)
            error = float(np.linalg.norm(miss)) + rise
            if float(tipped[2, 2]) > np.cos(ctx.spill_angle(name)):
                error += NO_SPILL
            tilt = ctx.planner.segment(q_aim, q_tip, 1.0)
            hit = collision(ctx, tilt, (p.into, *ctx.state.contents(p.into)), p.arm)
            if hit is not None:
                error += BLOCKED
                self.blocked = f"tipping it hits {hit.other_geom} ({hit.depth * 1000:.0f} mm)"
            tried.append(_Aim(error, T_above.copy(), q_aim, q_tip, above))
            if best is None or error < best.error:
                best = tried[-1]
            if error < POUR_AIM_TOLERANCE:
                break
            last = (T_above.copy(), np.array([miss[0], miss[1], rise / gain]))
            T_above = T_above.copy()
            T_above[:2, 3] += gain * miss
            T_above[2, 3] += rise
        ctx.state = ctx.state.with_q(q_start.copy())
        return best


@dataclass(frozen=True, eq=False)
class _Aim:
    """One aim of a pour: its score (the landing's miss, m, plus penalties), the tool-point
    pose above the target and the configurations there and tipped."""

    error: float
    T_above: np.ndarray
    q_aim: np.ndarray
    q_tip: np.ndarray
    above: Segment | None = None
    """The way there (planned for the aim chosen, or for each aim when aiming with it)."""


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
        ctx.state = ctx.state.with_q(q_start.copy())
        return [Segment("retreat", duration, direct, mode, payloads=payloads(ctx))]
    try:
        rise = move_tcp(ctx, arm, offset(ctx.tcp(arm), np.array([0.0, 0.0, RISE])), "rise")
    except NoSolutionFound:
        ctx.state = ctx.state.with_q(q_up)
        return []
    back = ctx.planner.segment(ctx.state.q, q_start, duration)
    if collision(ctx, back, (), arm) is not None:
        ctx.state = ctx.state.with_q(q_up)
        return []
    ctx.state = ctx.state.with_q(q_start.copy())
    return [rise, Segment("retreat", duration, back, mode, payloads=payloads(ctx))]


def _check_empties(ctx: PlanContext, arm: str, into: str, q_tilt: np.ndarray) -> None:
    """Refuse a pour that would leave food in the container (tipped too little)."""
    held = ctx.state.held[arm]
    tilt = tilt_of(ctx.tcp(arm, q_tilt) @ held.tcp_T_object)
    for food in ctx.state.contents(held.name):
        need = ctx.spill_angle(held.name, food)
        if tilt <= need:
            raise NoSolutionFound(
                f"{arm} arm: pour into {into}: {held.name} tips to {np.degrees(tilt):.0f} deg, "
                f"{food} slides out of it only past {np.degrees(need):.0f} deg (raise 'angle')"
            )


def _check_lands(ctx: PlanContext, into: str, poured: list[str]) -> None:
    """Refuse a pour into a container (a tool or object) whose food would not come to rest in
    it: it would land beside it. (A pour at a kitchen frame pours there, whatever is below:
    the physics level judges where the food ends.)"""
    if into not in ctx.state.poses:
        return
    for food in poured:
        inside = ctx.state.inside.get(food)
        if inside is None or inside[0] != into:
            where = ctx.pose(food)[:3, 3]
            aim = ctx.location(into)[:3, 3]
            miss = float(np.linalg.norm(where[:2] - aim[:2]))
            raise NoSolutionFound(
                f"pour into {into}: {food} would land at ({where[0]:.2f}, {where[1]:.2f}), "
                f"{miss * 100:.0f} cm from it, "
                + (f"in {inside[0]}" if inside is not None else "not in a container")
            )


def tilt_of(T: np.ndarray) -> float:
    """Tilt (rad) of a world pose's z axis (a container's up axis) from vertical."""
    return float(np.arccos(np.clip(T[2, 2], -1.0, 1.0)))


def _tip(
    ctx: PlanContext, arm: str, q_aim: np.ndarray, joint: str, sign: float, angle: float
) -> np.ndarray:
    """The configuration that tips the held container to ``angle`` from vertical by turning
    the wrist ``joint`` from ``q_aim`` in the ``sign`` direction (the roll turns about the
    tool axis, which a 5-DoF arm cannot always hold level, the pitch about a horizontal axis
    across it: the turn is solved for, in :data:`TIP_SAMPLES` steps up to half a turn or the
    joint limit); the most tipped one when the joint cannot reach ``angle``."""
    held = ctx.state.held[arm]
    index = ctx.robot.description.joint_index(f"{arm}_{joint}")
    desc = ctx.robot.description.joint(f"{arm}_{joint}")
    room = (desc.upper - q_aim[index]) if sign > 0 else (q_aim[index] - desc.lower)
    best, most = q_aim, -1.0
    for turn in np.linspace(0.0, min(max(room, 0.0), np.pi), TIP_SAMPLES)[1:]:
        q = q_aim.copy()
        q[index] += sign * turn
        tilt = tilt_of(ctx.tcp(arm, q) @ held.tcp_T_object)
        if tilt >= angle:
            return q
        if tilt > most:
            best, most = q, tilt
    return best


def _spilling(ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray) -> np.ndarray:
    """World pose of the held container when, tipping from ``q_up`` to ``q_tip``, its opening
    first passes its :meth:`~yori.skills.context.PlanContext.spill_angle` (food slides out
    then, over the rim lowest at that moment); the fully tipped pose if it never does."""
    held = ctx.state.held[arm]
    return ctx.tcp(arm, _path(q_up, q_tip, _spill_at(ctx, arm, q_up, q_tip))) @ held.tcp_T_object


def _path(q_up: np.ndarray, q_tip: np.ndarray, s: float) -> np.ndarray:
    return q_up + s * (q_tip - q_up)


def _spill_at(
    ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray, exact: bool = False
) -> float:
    """Where along the tipping path (0: upright, 1: tipped; the segment's joint motion is the
    straight line between them) the opening first passes the spill angle, at the first of
    :data:`SPILL_SAMPLES` samples past it (``exact``: the crossing itself, by bisection); 1 if
    it never does."""
    held = ctx.state.held[arm]
    spill = np.cos(ctx.spill_angle(held.name))

    def past(s: float) -> bool:
        return float((ctx.tcp(arm, _path(q_up, q_tip, s)) @ held.tcp_T_object)[2, 2]) <= spill

    samples = np.linspace(0.0, 1.0, SPILL_SAMPLES)
    for i, s in enumerate(samples):
        if past(float(s)):
            if not exact or i == 0:
                return float(s)
            lo, hi = float(samples[i - 1]), float(s)
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if past(mid) else (mid, hi)
            return hi
    return 1.0


def tilt_time(ctx: PlanContext, arm: str, q_up: np.ndarray, q_tip: np.ndarray) -> float:
    """Shortest duration (s) of the min-jerk tipping motion for which the rim the food leaves
    over moves at most :data:`POUR_RIM_SPEED` when it does: a rim swinging faster flings what
    leaves it past where :meth:`~yori.skills.context.PlanContext.landing` (which counts the
    slide, not the container's own motion) has it land."""
    held = ctx.state.held[arm]
    s = _spill_at(ctx, arm, q_up, q_tip, exact=True)
    T = ctx.tcp(arm, _path(q_up, q_tip, s)) @ held.tcp_T_object
    lip = np.append(ctx.spill_point(held.name, T), 1.0)
    body_lip = np.linalg.solve(T, lip)  # the rim point, fixed in the container
    h = 1e-3
    a, b = max(0.0, s - h), min(1.0, s + h)
    pa = ctx.tcp(arm, _path(q_up, q_tip, a)) @ held.tcp_T_object @ body_lip
    pb = ctx.tcp(arm, _path(q_up, q_tip, b)) @ held.tcp_T_object @ body_lip
    ds = float(np.linalg.norm(pb[:3] - pa[:3])) / (b - a)  # m of rim travel per unit of path
    # min-jerk: s(u) = 10u^3 - 15u^4 + 6u^5 over u = t / T, ds/du = 30 u^2 (1 - u)^2
    lo_u, hi_u = 0.0, 1.0
    for _ in range(40):
        u = 0.5 * (lo_u + hi_u)
        if u**3 * (10.0 - 15.0 * u + 6.0 * u * u) < s:
            lo_u = u
        else:
            hi_u = u
    u = 0.5 * (lo_u + hi_u)
    return ds * 30.0 * u * u * (1.0 - u) ** 2 / POUR_RIM_SPEED


def _lowest(ctx: PlanContext, name: str, T: np.ndarray) -> float:
    """Lowest world height of ``name``'s bounding box at world pose ``T``."""
    spec = ctx.layout.body(name)
    if spec is None:
        return float(T[2, 3])
    sx, sy, sz = (float(v) for v in spec.size)
    corners = np.array(
        [[x, y, z, 1.0] for x in (-sx / 2, sx / 2) for y in (-sy / 2, sy / 2) for z in (0.0, sz)]
    )
    return float(np.min((T @ corners.T)[2]))
