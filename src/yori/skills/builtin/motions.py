"""Building blocks the skills share: move the tool point, grasp, place (all pure planning)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from yori.engine.context import APPROACH_CLEARANCE, LIFT, Held, PlanContext
from yori.exceptions import NoSolutionFound
from yori.skills.base import Action, ControlMode, Segment

__all__ = ["attach", "detach", "hold", "move_tcp", "offset", "payloads", "pick", "place"]

FloatArray = NDArray[np.float64]


def offset(
    T: FloatArray, world_delta: FloatArray | None = None, along_approach: float = 0.0
) -> FloatArray:
    """``T`` moved by a world vector and/or along its own z (approach) axis."""
    out = T.copy()
    if world_delta is not None:
        out[:3, 3] += world_delta
    out[:3, 3] += along_approach * T[:3, 2]
    return out


def payloads(ctx: PlanContext) -> Mapping[str, float]:
    return {arm: held.mass for arm, held in ctx.state.held.items()}


def move_tcp(
    ctx: PlanContext,
    arm: str,
    world_T_tcp: FloatArray,
    label: str,
    mode: ControlMode | None = None,
    duration: float | None = None,
    slow: float = 1.0,
) -> Segment:
    """A min-jerk segment taking ``arm``'s tool point to a world pose; updates ``ctx.state.q``."""
    q0 = ctx.state.q
    q1 = ctx.reach(arm, world_T_tcp, label, q0)
    T = duration if duration is not None else ctx.planner.duration_for(q0, q1) * slow
    seg = Segment(
        label=label,
        duration=T,
        trajectory=ctx.planner.segment(q0, q1, T),
        modes={arm: mode or ControlMode.stiff()},
        payloads=payloads(ctx),
    )
    ctx.state.q = q1
    return seg


def hold(ctx: PlanContext, arms: tuple[str, ...], duration: float, label: str) -> Segment:
    """Keep the current configuration for ``duration`` seconds."""
    q = ctx.state.q
    traj = ctx.planner.segment(q, q, max(duration, 0.02))
    return Segment(
        label=label, duration=max(duration, 0.02), trajectory=traj, payloads=payloads(ctx)
    )


def attach(ctx: PlanContext, arm: str, name: str) -> Action:
    """Belief update + action: ``arm`` now holds ``name`` rigidly at its current relative pose."""
    T_tcp = ctx.tcp(arm)
    tcp_T_obj = np.asarray(np.linalg.solve(T_tcp, ctx.pose(name)), dtype=float)
    spec = ctx.layout.tools().get(name) or ctx.layout.objects().get(name)
    mass = float(spec.mass) if spec is not None else 0.0
    ctx.state.held[arm] = Held(name, tcp_T_obj, mass)
    return Action("attach", arm=arm, target=name)


def detach(ctx: PlanContext, arm: str) -> Action:
    """Belief update + action: ``arm`` lets go; the object stays where the tool point put it."""
    held = ctx.state.held.pop(arm)
    ctx.state.poses[held.name] = ctx.tcp(arm) @ held.tcp_T_object
    return Action("detach", arm=arm, target=held.name)


def pick(ctx: PlanContext, arm: str, name: str, stiffness: float) -> list[Segment]:
    """Pre-grasp (stiff), approach (compliant), latch, lift (stiff)."""
    T_grasp = ctx.grasp_pose(name)
    pre = move_tcp(
        ctx, arm, offset(T_grasp, along_approach=-APPROACH_CLEARANCE), f"pre-grasp {name}"
    )
    approach = move_tcp(
        ctx, arm, T_grasp, f"approach {name}", ControlMode.compliant(stiffness), slow=2.0
    )
    latch = attach(ctx, arm, name)
    lift = move_tcp(ctx, arm, offset(T_grasp, np.array([0.0, 0.0, LIFT])), f"lift {name}")
    approach = replace(approach, end=(latch,))
    return [pre, approach, lift]


def place(ctx: PlanContext, arm: str, frame: str, stiffness: float) -> list[Segment]:
    """Hover above ``frame``, descend (compliant), let go, retreat (stiff)."""
    held = ctx.state.held.get(arm)
    if held is None:
        from yori.exceptions import InfeasibleError

        raise InfeasibleError(f"the {arm} arm holds nothing to put down at {frame}")
    above = move_tcp(ctx, arm, ctx.place_pose(arm, frame, lift=LIFT + 0.1), f"above {frame}")
    down = move_tcp(
        ctx,
        arm,
        ctx.place_pose(arm, frame, lift=0.01),
        f"lower {held.name}",
        ControlMode.compliant(stiffness),
        slow=2.0,
    )
    let_go = detach(ctx, arm)
    T_now = ctx.tcp(arm)
    retreat = []
    try:  # straight up first, so the arm does not sweep through what it just put down
        retreat.append(
            move_tcp(ctx, arm, offset(T_now, np.array([0.0, 0.0, LIFT])), f"up from {frame}")
        )
        T_now = ctx.tcp(arm)
    except NoSolutionFound:
        pass
    back = move_tcp(
        ctx, arm, offset(T_now, along_approach=-APPROACH_CLEARANCE), f"retreat from {frame}"
    )
    down = replace(down, end=(let_go,))
    return [above, down, *retreat, back]
