"""``transport``: carry the held object to a frame, stiff, inverse dynamics (seed 3.2).

Path: through the ``via`` frames, to 0.15 m (or, where the arm cannot reach that high, 0.075 m)
above the target, then down onto it at two-thirds speed (from 5 mm above where exactly onto it
presses the load into its support). Into a slot entered from the side (an
oven's tray slot): to the pre-insertion pose in front of the opening, then in along the slot's
axis on a straight line (:mod:`yori.skills.slot_approach`). The controller model carries the payload, so the torques the dynamic
check sees (and the feed-forward the controller sends) include it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import RECENTRE_TOLERANCE, Held, PlanContext
from yori.skills.params.transport import TransportParams
from yori.skills.primitives import move_tcp
from yori.skills.slot_approach import insert, insertion

__all__ = ["Transport"]

CLEARANCE = 0.15
LOAD_SLOWDOWN_KG = 1.0
"""Motions take ``1 + load / LOAD_SLOWDOWN_KG`` times their limit-bound duration: a loose load
(food sliding in a basket) and the light wrists track a slower carry far better."""
PLACE_CLEARANCE = RECENTRE_TOLERANCE
"""Height (m) a load is let go from when putting it exactly onto its target presses it into
that (``Transport._onto``): the most a relaxed reach may leave its centre low."""


class Transport(Skill):
    name = "transport"
    params: TransportParams

    def _onto(self, ctx: PlanContext, mode: ControlMode, slow: float) -> Segment:
        """The last motion, the load onto ``to``; where that presses it into what it goes
        onto (a relaxed reach leaves the load's centre up to ``RECENTRE_TOLERANCE`` from where
        it was asked for, lower too: the steak tilted in the gripper into the plate by 3 mm),
        the load is let go from :data:`PLACE_CLEARANCE` above instead."""
        p = self.params
        try:
            T = ctx.place_pose(p.arm, p.to)
            return move_tcp(ctx, p.arm, T, f"onto {p.to}", mode, slow=1.5 * slow, recentre=True)
        except NoSolutionFound:
            T = ctx.place_pose(p.arm, p.to, lift=PLACE_CLEARANCE)
            label = f"onto {p.to} (from {PLACE_CLEARANCE * 1000:.0f} mm above)"
            # what it goes onto (a plate) is what the load is meant to meet: MuJoCo's convex
            # collider reports a flat load over a plate as ~150 mm deep (the sideways way out)
            onto = (p.to,) if p.to in ctx.state.poses else ()
            return move_tcp(ctx, p.arm, T, label, mode, slow=1.5 * slow, ignore=onto, recentre=True)

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        held = ctx.state.held.get(p.arm)
        if held is not None and p.payload is not None:
            ctx.state = ctx.state.with_held(p.arm, replace(held, mass=float(p.payload)))
        mode = ControlMode.compliant(1500.0) if p.controller == "impedance" else ControlMode.stiff()
        segments = []
        slow = 1.0 + ctx.load(p.arm) / LOAD_SLOWDOWN_KG  # gentler with a heavier load
        for via in p.via:
            T_via = ctx.place_pose(p.arm, via)
            segments.append(move_tcp(ctx, p.arm, T_via, f"via {via}", mode, slow=slow))
        slot = insertion(ctx, p.to) if held is not None else None
        if slot is not None:  # in through the front, along the slot's axis
            segments += insert(ctx, p.arm, slot, slow)
            return self._done(ctx, segments, held)
        for lift in (CLEARANCE, CLEARANCE / 2):  # approach from above where the arm reaches
            try:
                above = ctx.place_pose(p.arm, p.to, lift=lift)
                segments.append(
                    move_tcp(ctx, p.arm, above, f"above {p.to}", mode, slow=slow, recentre=True)
                )
                break
            except NoSolutionFound:
                continue
        segments.append(self._onto(ctx, mode, slow))
        if p.duration is not None:
            total = sum(s.duration for s in segments)
            scale = p.duration / total

            retimed = []
            for s in segments:
                traj = s.trajectory
                if traj is not None:
                    traj = ctx.planner.segment(traj.q[0], traj.q[-1], s.duration * scale)
                retimed.append(replace(s, duration=s.duration * scale, trajectory=traj))
            segments = retimed
        return self._done(ctx, segments, held)

    def _done(self, ctx: PlanContext, segments: list[Segment], held: Held | None) -> SkillPlan:
        """The plan of ``segments`` (a slot's lines: their paths kept under ``duration``)."""
        p = self.params
        if p.duration is not None and any(s.label.startswith("slide into") for s in segments):
            scale = p.duration / sum(s.duration for s in segments)
            segments = [
                replace(
                    s,
                    duration=s.duration * scale,
                    trajectory=None if s.trajectory is None else s.trajectory.retimed(scale),
                )
                for s in segments
            ]
        return SkillPlan(
            tuple(segments), ctx.state.q.copy(), {"payload_kg": held.mass if held else 0.0}
        )
