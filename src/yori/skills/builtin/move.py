"""``move``: take an arm's tool point to a kitchen frame, or the arm to a named pose."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.exceptions import NoSolutionFound
from yori.planning.trajectory import concatenate
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext, tool_rotation
from yori.skills.params.move import MoveParams
from yori.skills.primitives import (
    NAMED_POSES,
    carry_time,
    collision,
    free_path,
    move_tcp,
    offset,
    payloads,
    require_clear,
)

__all__ = ["Move"]

HOVER = 0.08
"""Tool-point height above a tool or object that ``move: {to: <object>}`` goes to, m."""
LOW_TCP = 1.05
"""Below this height (world z, m; the modules' tops are at 0.74-0.92 m) a move to a named pose
first rises by :data:`RISE` so the joint-space swing does not cut through a module."""
RISE = 0.12
BACK_OFFS = ((RISE, 0.0), (0.0, 0.15), (0.08, 0.15), (2 * RISE, 0.0))
"""(up, in towards the waist axis) moves, m, tried in turn when a swing to a named pose hits."""
NEAR = 0.2
"""Bodies resting this close (m) to a ``move: {to: frame}`` target may be touched on arrival."""


class Move(Skill):
    name = "move"
    params: MoveParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        mode = ControlMode.compliant() if p.controller == "impedance" else ControlMode.stiff()
        ctx.state = ctx.state.with_q(q_start.copy())
        if p.to is not None:
            if p.to in ctx.state.poses:  # a tool or object: hover above it, tool pointing down
                T = np.eye(4)
                T[:3, :3] = tool_rotation(np.array([0.0, 0.0, -1.0]))
                spec = ctx.layout.body(p.to)
                height = float(spec.size[2]) if spec is not None else 0.0
                T[:3, 3] = ctx.pose(p.to)[:3, 3] + [0.0, 0.0, height + HOVER]
            else:
                T = ctx.frame(p.to)
            # what rests at the frame is what the next step works on: coming close is intended
            near = tuple(
                name
                for name, pose in ctx.state.poses.items()
                if np.linalg.norm(pose[:3, 3] - T[:3, 3]) < NEAR
                and ctx.state.holder_of(name) is None
            )
            seg = move_tcp(ctx, p.arm, T, f"move to {p.to}", mode, p.duration, ignore=near)
            return SkillPlan(self._controlled((seg,)), ctx.state.q.copy())
        start = ctx.state.q.copy()
        low = ctx.tcp(p.arm)[2, 3] < LOW_TCP  # down among the modules: rise before swinging
        # when the swing hits (e.g. a basket just emptied over a plate): up first, or back in
        for up, back in ((RISE, 0.0),) if low else ((0.0, 0.0), *BACK_OFFS):
            ctx.state = ctx.state.with_q(start.copy())
            segments = _back_off(ctx, p.arm, mode, up, back) if up or back else []
            seg, q1 = self._swing(ctx, mode)
            if collision(ctx, seg.trajectory) is None:  # type: ignore[arg-type]
                break
        else:  # every swing hits: a sampled path (inside a block, of the arm alone)
            tried, ctx.state = ctx.state, ctx.state.with_q(start.copy())
            group = p.arm if ctx.with_waist else f"{p.arm}_arm"
            path = free_path(ctx, group, start, q1, f"move to {p.pose}")
            if path is None:
                ctx.state = tried
            else:
                segments = []
                seg = replace(seg, label=path.label, duration=path.duration, trajectory=path)
        segments.append(require_clear(ctx, seg, f"{p.arm} arm"))
        ctx.state = ctx.state.with_q(q1)
        return SkillPlan(self._controlled(tuple(segments)), ctx.state.q.copy())

    def _controlled(self, segments: tuple[Segment, ...]) -> tuple[Segment, ...]:
        """``controller: mpc``: each segment's arm under the MPC over that segment's own
        trajectory (planned and checked as a stiff motion)."""
        if self.params.controller != "mpc":
            return segments
        arm = self.params.arm
        return tuple(
            replace(s, modes={**s.modes, arm: ControlMode.mpc(s.trajectory)})  # type: ignore[arg-type]
            for s in segments
        )

    def _swing(self, ctx: PlanContext, mode: ControlMode) -> tuple[Segment, np.ndarray]:
        """The joint motion to the named pose from the believed configuration (via the ready
        pose when the direct one collides); the belief is left unchanged."""
        p = self.params
        q0 = ctx.state.q.copy()
        q1 = q0.copy()
        idx = list(ctx.robot.description.chain_indices(p.arm))[1:]
        q1[idx] = NAMED_POSES[p.pose or "home"]
        if ctx.with_waist and (p.pose or "home") == "home":
            q1[0] = 0.0  # outside a parallel block the waist is this step's: home is all zero
        T_move = p.duration or carry_time(ctx, q0, q1)
        seg = Segment(
            label=f"move to {p.pose}",
            duration=T_move,
            trajectory=ctx.planner.segment(q0, q1, T_move),
            modes={p.arm: mode},
            payloads=payloads(ctx),
        )
        if collision(ctx, seg.trajectory) is not None and p.pose != "ready":  # type: ignore[arg-type]
            # via the ready pose: the tool level in front of the chest, above every module
            qv = q0.copy()
            qv[idx] = NAMED_POSES["ready"]
            parts = [
                ctx.planner.segment(a, b, carry_time(ctx, a, b)) for a, b in ((q0, qv), (qv, q1))
            ]
            path = concatenate(parts, label=f"move to {p.pose} via ready")
            seg = replace(seg, label=path.label, duration=path.duration, trajectory=path)
        return seg, q1


def _back_off(
    ctx: PlanContext, arm: str, mode: ControlMode, up: float, back: float
) -> list[Segment]:
    """The tool point ``up`` m higher and ``back`` m nearer the waist axis, orientation kept
    (empty when the arm cannot)."""
    T = ctx.tcp(arm)
    radial = T[:3, 3] - ctx.world_T_body[:3, 3]
    radial[2] = 0.0
    delta = np.array([0.0, 0.0, up]) - back * radial / max(float(np.linalg.norm(radial)), 1e-9)
    try:
        return [move_tcp(ctx, arm, offset(T, delta), "rise" if not back else "back off", mode)]
    except NoSolutionFound:
        return []
