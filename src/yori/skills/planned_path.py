"""The sampling-based fallback of a motion the direct path and the detours over the top
cannot clear: a collision-free joint path (OMPL RRTConnect, :mod:`yori.planning.paths`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from yori.planning.trajectory import Trajectory
    from yori.skills.context import PlanContext
    from yori.world.collision import Contact

__all__ = ["PATH_BUDGET", "PATH_PACE", "by_other_arm", "free_path"]

FloatArray = NDArray[np.float64]


def by_other_arm(ctx: PlanContext, arm: str, hit: Contact) -> bool:
    """Whether ``hit`` is with the other arm or what it holds."""
    other = "right" if arm == "left" else "left"
    held = ctx.state.held.get(other)
    loads = set() if held is None else {held.name, *ctx.state.contents(held.name)}
    return any(
        g.startswith(f"{other}_") or g.split("/", 1)[0] in loads
        for g in (hit.robot_geom, hit.other_geom)
    )


PATH_BUDGET = 1.0
"""Seconds the sampling-based path planner may take for one motion."""
PATH_PACE = 0.5
"""A planned path's speed as a share of a direct motion's: it stops at every waypoint and
winds around obstacles, so the stiff loop's tracking error (the physics level's 0.05 rad
bound) grows on it; at half the pace a held pot's turn around the dispenser tracks within it."""


def free_path(
    ctx: PlanContext,
    group: str,
    q0: FloatArray,
    q1: FloatArray,
    label: str,
    ignore: tuple[str, ...] = (),
) -> Trajectory | None:
    """A collision-free joint path moving ``group`` (an arm and the waist, ``both`` arms and
    the waist, or ``<arm>_arm``: the arm alone) from ``q0`` to ``q1`` (OMPL RRTConnect, seeded,
    densely re-checked: :mod:`yori.planning.paths`), for when neither the direct motion nor a
    detour over the top clears. Inside a ``parallel`` block the waist is the block's: an arm's
    group moves the arm alone there, where the other arm holds still (a block with one
    branch) or where the caller asks for the arm alone (``<arm>_arm``). None when it finds none
    in :data:`PATH_BUDGET`, for the waist inside a block, or without the ``paths`` extra."""
    if ctx.collisions is None:
        return None
    if not ctx.with_waist and not group.endswith("_arm"):
        if not ctx.other_idle or group == "both":
            return None
        group = f"{group}_arm"
    from yori.exceptions import MissingExtraError
    from yori.planning.paths import PathPlanner

    moving = set(ctx.carried(q0))
    holders: dict[str, str] = {}
    for holder, h in ctx.state.held.items():
        holders[h.name] = holder
        holders.update(dict.fromkeys(ctx.state.contents(h.name), holder))
    try:
        planner = PathPlanner(ctx.collisions, ctx.planner.limits)
        result = planner.plan(
            q0,
            q1,
            group,
            carried=ctx.carried(q0),
            holders=holders,
            ignore=ignore,
            poses={n: ctx.pose(n) for n in ctx.state.poses if n not in moving},
            budget=PATH_BUDGET,
            seed=1,
        )
    except MissingExtraError:
        return None
    if not result.ok:
        return None
    speed = ctx.planner.speed * PATH_PACE  # gentler than a direct motion (module docstring)
    timing = ctx.planner.limits.scaled(velocity=speed, acceleration=speed, jerk=speed)
    return ctx.planner.time_path(result, timing, label=f"{label} (planned path)")
