"""``pour``: bring the held container above a frame, tilt it by ``angle``, hold, tilt back.

The aim is searched by pure evaluation: each candidate is scored against the world the pour
starts from (planned on a trial context when it needs its way there), and only the chosen
pour advances the planning context's belief.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.builtin.pour_tilt import (
    POUR_RIM_SPEED,
    lowest,
    spilling,
    tilt_of,
    tilt_time,
    tip,
)
from yori.skills.context import PlanContext
from yori.skills.params.pour import PourParams
from yori.skills.primitives import collision, move_tcp, move_to, offset, payloads
from yori.world.food import empty_into, landing, spill_angle
from yori.world.state import WorldState

__all__ = ["POUR_RIM_SPEED", "Pour", "tilt_of", "tilt_time"]

POUR_HEIGHT = 0.18
"""How far (m) above its target the container's bottom is held while it pours."""
RISE = 0.08
"""How far (m) the emptied container rises off the target before it retreats."""
POUR_AIM_STEPS = 8
"""Aiming steps tried per tipping direction (a step the arm cannot reach is retried shorter)."""
POUR_CLEARANCE = 0.04
"""How far (m) above the target's top the tipped container's lowest point stays."""
POUR_AIM_GAIN = 0.6
"""Fraction of the rim's miss corrected per aiming step (damped: the arm's orientation moves too)."""
POUR_AIM_TOLERANCE = 0.02
"""How far (m) the tipped container's lowest rim point may be from over the target."""
TIPS = (("wrist_roll", 1.0), ("wrist_roll", -1.0), ("wrist_pitch", 1.0), ("wrist_pitch", -1.0))
"""How a pour may tip its container: the wrist roll tips it about the tool axis (a basket
gripped by its handle: sideways), the pitch across it (a pan: over its far rim)."""
NO_SPILL = 1.0
BLOCKED = 10.0
"""Aim scores (added to the rim's miss, m) of an aim that would not empty the container and of
one whose tipping hits the cell: such aims are kept only to name the problem."""


def _trial(ctx: PlanContext, world: WorldState) -> PlanContext:
    """A planning context like ``ctx`` whose belief is ``world``: a candidate is planned on it
    (primitives advance their context's belief) and ``ctx`` stays as it was."""
    return replace(ctx, state=world)


class Pour(Skill):
    name = "pour"
    params: PourParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        """Tip the held container over its target: aim where what slides out lands, go above
        the target, tilt (no faster than the rim-speed limit), pour, tip back, retreat."""
        p = self.params
        start = ctx.state.with_q(q_start.copy())
        ctx.state = start
        best = self._best(ctx, start)
        assert best.above is not None  # _best returns only an aim with its way there
        q_up, q_tilt = best.q_aim, best.q_tip
        mode: dict[str, ControlMode] = {p.arm: ControlMode.stiff()}
        tipping = _tipping(ctx, p.arm, q_up, q_tilt, p.duration / 3.0, mode)
        ctx.state = start.with_q(q_up.copy())
        held = ctx.state.held[p.arm]
        _check_empties(ctx, p.arm, p.into, q_tilt)
        tilted = spilling(ctx, p.arm, q_up, q_tilt)
        emptied = empty_into(ctx, ctx.state, held.name, p.into, tilted)
        ctx.state = emptied.world  # what slid out is now there
        _check_lands(ctx, p.into, list(emptied.poured))
        # back to where it came from (the way in is known to be clear of the cell; what was
        # poured now lies below, so the retreat is checked again), unless that hits
        retreat, q_end = _retreat(ctx, p.arm, q_up, q_start, best.above.duration, mode)
        ctx.state = ctx.state.with_q(q_end)
        return SkillPlan(
            (best.above, *tipping, *retreat),
            ctx.state.q.copy(),
            {"tilt_rad": tilt_of(ctx.tcp(p.arm, q_tilt) @ held.tcp_T_object)},
        )

    def _best(self, ctx: PlanContext, start: WorldState) -> _Aim:
        """The aim to pour with, with its way there from ``start``; :class:`NoSolutionFound`
        naming the problem when there is none.

        Tipping swings the load: the aim is where what slides out of the tipped container lands
        on the target (damped fixed-point steps, tipping whichever way lands nearest). The aims
        are IK only first; the lowest-scoring one the arm gets to wins, else each aim is tried
        again with its way there."""
        p = self.params
        aims: list[_Aim] = []
        best = self._choose(ctx, start, approach=False, tried=aims)
        if best is not None and best.error < BLOCKED:
            best = self._reachable(ctx, start, aims)
            if best is None:
                best = self._choose(ctx, start, approach=True, tried=[])
        if best is None:  # the plain approach above the target, to name the problem
            trial = _trial(ctx, start)
            move_tcp(
                trial, p.arm, trial.place_pose(p.arm, p.into, lift=POUR_HEIGHT), f"above {p.into}"
            )
            raise NoSolutionFound(f"{p.arm} arm: cannot tip the load above {p.into}")
        if best.error >= BLOCKED or best.above is None:
            raise NoSolutionFound(f"{p.arm} arm: pour into {p.into}: {best.blocked}")
        return best

    def _reachable(self, ctx: PlanContext, start: WorldState, aims: list[_Aim]) -> _Aim | None:
        """The lowest-scoring of the IK-only ``aims`` (clear of the cell) that the arm gets to
        from ``start``, with its way there (the tipping directions tried are
        :meth:`_choose`'s, which stops at the first one on target)."""
        p = self.params
        for aim in sorted((a for a in aims if a.error < BLOCKED), key=lambda a: a.error):
            try:
                above = move_to(
                    _trial(ctx, start), p.arm, aim.q_aim, aim.T_above, f"above {p.into}"
                )
            except NoSolutionFound:
                continue
            return replace(aim, above=above)
        return None

    def _choose(
        self, ctx: PlanContext, start: WorldState, approach: bool, tried: list[_Aim]
    ) -> _Aim | None:
        """The best aim over the ways of tipping (:data:`TIPS`, the first one on target);
        every aim tried is added to ``tried``."""
        best: _Aim | None = None
        for joint, sign in TIPS:
            aim = self._aim(ctx, start, joint, sign, approach, tried)
            if aim is not None and (best is None or aim.error < best.error - POUR_AIM_TOLERANCE):
                best = aim
            if best is not None and best.error < POUR_AIM_TOLERANCE:
                break  # on target: no other way of tipping can beat it by the tolerance
        return best

    def _aim(
        self,
        ctx: PlanContext,
        start: WorldState,
        joint: str,
        sign: float,
        approach: bool,
        tried: list[_Aim],
    ) -> _Aim | None:
        """The aim that lands nearest, tipping with the wrist ``joint`` in the ``sign``
        direction; None when the arm cannot reach even the first aim. ``approach``: each aim
        with its way there (an aim the arm cannot get to counts as out of reach); else the
        aims are IK only and ``plan`` plans the way to the chosen one (most often clear: the
        detour search per aim was most of a dish's planning time)."""
        p = self.params
        T_above = ctx.place_pose(p.arm, p.into, lift=POUR_HEIGHT)
        best: _Aim | None = None
        gain, last = POUR_AIM_GAIN, None  # last: the previous aim reached and its correction
        relaxed = 0  # the aims are centimetres apart: what the first one relaxed, all do
        for _ in range(POUR_AIM_STEPS):
            try:
                q_aim, above, relaxed = self._reach(ctx, start, T_above, approach, relaxed)
            except NoSolutionFound:
                if last is None:
                    break  # not even the first aim: keep nothing
                gain /= 2.0  # a shorter step from the last aim reached
                T_above = last[0].copy()
                T_above[:3, 3] += gain * last[1]
                continue
            aim, miss, rise = self._score(ctx, T_above, q_aim, above, joint, sign)
            tried.append(aim)
            if best is None or aim.error < best.error:
                best = aim
            if aim.error < POUR_AIM_TOLERANCE:
                break
            last = (T_above.copy(), np.array([miss[0], miss[1], rise / gain]))
            T_above = T_above.copy()
            T_above[:2, 3] += gain * miss
            T_above[2, 3] += rise
        return best

    def _reach(
        self,
        ctx: PlanContext,
        start: WorldState,
        T_above: np.ndarray,
        approach: bool,
        relaxed: int,
    ) -> tuple[np.ndarray, Segment | None, int]:
        """The configuration at the aim ``T_above`` (from ``start``), its way there when
        ``approach`` (planned on a trial context), and how far its IK relaxed the orientation."""
        p = self.params
        if approach:
            trial = _trial(ctx, start)
            above = move_tcp(trial, p.arm, T_above, f"above {p.into}", recentre=True)
            return trial.state.q.copy(), above, relaxed
        q_aim, relaxed = ctx.reach_relaxed(
            p.arm, T_above, f"above {p.into}", start.q.copy(), True, relaxed
        )
        return q_aim, None, relaxed

    def _score(
        self,
        ctx: PlanContext,
        T_above: np.ndarray,
        q_aim: np.ndarray,
        above: Segment | None,
        joint: str,
        sign: float,
    ) -> tuple[_Aim, np.ndarray, float]:
        """The aim at ``q_aim`` tipped with ``joint`` (the tipping and the landing evaluated,
        nothing planned), with the landing's miss (m, world x-y) and how far the container must
        rise to keep its lowest point :data:`POUR_CLEARANCE` above the target's top."""
        p = self.params
        world = ctx.state
        name = world.held[p.arm].name
        top = ctx.top(p.into)
        q_tip = tip(ctx, p.arm, q_aim, joint, sign, p.angle)
        tipped = spilling(ctx, p.arm, q_aim, q_tip)
        miss = ctx.location(p.into)[:2, 3] - landing(ctx.layout, world, name, tipped, top)[:2]
        low = lowest(ctx, name, ctx.tcp(p.arm, q_tip) @ world.held[p.arm].tcp_T_object)
        rise = max(0.0, top + POUR_CLEARANCE - low)
        error = float(np.linalg.norm(miss)) + rise
        if float(tipped[2, 2]) > np.cos(spill_angle(ctx.layout, world, name)):
            error += NO_SPILL
        blocked = ""
        tilt = ctx.planner.segment(q_aim, q_tip, 1.0)
        hit = collision(ctx, tilt, (p.into, *world.contents(p.into)), p.arm)
        if hit is not None:
            error += BLOCKED
            blocked = f"tipping it hits {hit.other_geom} ({hit.depth * 1000:.0f} mm)"
        return _Aim(error, T_above.copy(), q_aim, q_tip, above, blocked), miss, rise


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
    blocked: str = ""
    """Why its tipping cannot be done (a contact), for the error message; empty if it can."""


def _tipping(
    ctx: PlanContext,
    arm: str,
    q_up: np.ndarray,
    q_tilt: np.ndarray,
    third: float,
    mode: dict[str, ControlMode],
) -> list[Segment]:
    """Tilt (no faster than :func:`tilt_time` allows, at least ``third``), pour, tilt back."""
    tilting = max(third, tilt_time(ctx, arm, q_up, q_tilt))
    plan = ctx.planner.segment
    return [
        Segment("tilt", tilting, plan(q_up, q_tilt, tilting), mode, payloads=payloads(ctx)),
        Segment("pour", third, plan(q_tilt, q_tilt, third), mode, payloads=payloads(ctx)),
        Segment("tilt back", third, plan(q_tilt, q_up, third), mode, payloads=payloads(ctx)),
    ]


def _retreat(
    ctx: PlanContext,
    arm: str,
    q_up: np.ndarray,
    q_start: np.ndarray,
    duration: float,
    mode: dict[str, ControlMode],
) -> tuple[list[Segment], np.ndarray]:
    """Back from ``q_up`` to the pour's start configuration, straight or after rising off what
    was poured (empty, staying above the target, when neither is clear), and the configuration
    it ends in."""
    direct = ctx.planner.segment(q_up, q_start, duration)
    if collision(ctx, direct, (), arm) is None:
        return [Segment("retreat", duration, direct, mode, payloads=payloads(ctx))], q_start
    trial = _trial(ctx, ctx.state.with_q(q_up))
    try:
        rise = move_tcp(trial, arm, offset(ctx.tcp(arm, q_up), np.array([0.0, 0.0, RISE])), "rise")
    except NoSolutionFound:
        return [], q_up
    back = ctx.planner.segment(trial.state.q, q_start, duration)
    if collision(ctx, back, (), arm) is not None:
        return [], q_up
    return [rise, Segment("retreat", duration, back, mode, payloads=payloads(ctx))], q_start


def _check_empties(ctx: PlanContext, arm: str, into: str, q_tilt: np.ndarray) -> None:
    """Refuse a pour that would leave food in the container (tipped too little)."""
    held = ctx.state.held[arm]
    tilt = tilt_of(ctx.tcp(arm, q_tilt) @ held.tcp_T_object)
    for food in ctx.state.contents(held.name):
        need = spill_angle(ctx.layout, ctx.state, held.name, food)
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
