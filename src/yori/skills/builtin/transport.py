"""``transport``: carry the held object to a frame, stiff, inverse dynamics (seed 3.2).

Path: through the ``via`` frames, to 0.15 m (or, where the arm cannot reach that high, 0.075 m)
above the target, then down onto it at two-thirds speed. Into a slot entered from the side (an
oven's tray slot): to the pre-insertion pose in front of the opening, then in along the slot's
axis on a straight line (:mod:`yori.skills.slot_approach`). The controller model carries the payload, so the torques the dynamic
check sees (and the feed-forward the controller sends) include it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import Held, PlanContext
from yori.skills.params.transport import TransportParams
from yori.skills.primitives import move_tcp
from yori.skills.slot_approach import insert, insertion

__all__ = ["Transport"]

CLEARANCE = 0.15
LOAD_SLOWDOWN_KG = 1.0
"""Motions take ``1 + load / LOAD_SLOWDOWN_KG`` times their limit-bound duration: a loose load
(food sliding in a basket) and the light wrists track a slower carry far better."""


class Transport(Skill):
    name = "transport"
    params: TransportParams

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
        segments.append(
            move_tcp(
                ctx,
                p.arm,
                ctx.place_pose(p.arm, p.to),
                f"onto {p.to}",
                mode,
                slow=1.5 * slow,
                recentre=True,
            )
        )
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
