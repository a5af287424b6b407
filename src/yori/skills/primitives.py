"""Building blocks the skills share: move the tool point, grasp, place (all pure planning)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.min_jerk import min_jerk_profile
from yori.planning.trajectory import Trajectory, concatenate
from yori.skills.base import Action, ActionKind, ControlMode, Segment
from yori.skills.context import APPROACH_CLEARANCE, LIFT, Held, PlanContext
from yori.skills.idle_arm import idle_arm_hint
from yori.world.collision import Contact

DETOUR_HEIGHTS = (0.15, 0.08, 0.25)
"""How far above the start and the goal a detour passes, m, in the order tried."""
LOOSE_SAMPLES = 41
"""Samples of a carrying motion searched for the largest acceleration of loose food."""

__all__ = [
    "NAMED_POSES",
    "attach",
    "carry_time",
    "collision",
    "detach",
    "free_path",
    "hold",
    "move_tcp",
    "move_to",
    "offset",
    "payloads",
    "pick",
    "place",
    "require_clear",
]

FloatArray = NDArray[np.float64]

#: Named arm poses (model convention, the five arm joints).
NAMED_POSES: dict[str, tuple[float, ...]] = {
    "home": (0.0, 0.0, 0.0, 0.0, 0.0),
    "ready": (0.0, -0.4, -0.6, 1.0, 0.0),  # tool level in front of the chest, inside the ring
    "stow": (0.0, 0.0, 1.0, -1.2, 0.0),
}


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
    """What each arm carries now (kg, with each load's full mass properties attached)."""
    from yori.world.loads import Loads, payload

    return Loads({arm: payload(ctx.load_properties(arm)) for arm in ctx.state.held})


def carry_time(ctx: PlanContext, q0: FloatArray, q1: FloatArray, slow: float = 1.0) -> float:
    """Duration of the joint motion ``q0`` -> ``q1`` under the step's timing law: ``slow`` times
    the shortest one within the joint limits (:meth:`JointPlanner.duration_for`), or longer where food lies loose on a held pan, plate or tray
    (:meth:`~yori.skills.context.PlanContext.loose`) and the motion would accelerate it past
    what friction holds (under ``toppra`` a constraint of the law itself:
    :meth:`~yori.skills.context.PlanContext.loose_load`). The path is fixed and every law's
    motion is uniformly time-scaled to a given duration, so the food's acceleration scales with
    1/T^2: it is found once, along the law's own time profile (``p'(s) s'' + p''(s) s'^2``, the
    path derivatives by finite differences; minimum jerk: its quintic profile), and the
    duration stretched to suit."""
    T = ctx.planner.duration_for(q0, q1) * slow
    loose = ctx.loose()
    if not loose:
        return T
    s = np.linspace(0.0, 1.0, LOOSE_SAMPLES)
    dq = np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float)
    h = float(s[1] - s[0])
    if ctx.planner.law == "min_jerk":
        path = [ctx.carried(q0 + b * dq) for b in min_jerk_profile(s)[0]]
        base = 1.0
        for food, allowed in loose.items():
            p = np.array([poses[food][:3, 3] for poses in path])
            accel = (p[2:] - 2.0 * p[1:-1] + p[:-2]) / (h * h)  # at T = 1 s
            peak = float(np.max(np.linalg.norm(accel, axis=1)))
            T = max(T, base * float(np.sqrt(peak / allowed)))
        return T
    traj = ctx.planner.segment(q0, q1, T)  # the law's motion, T long
    unit = dq / float(dq @ dq)
    st, sd, sdd = traj.q @ unit - float(q0 @ unit), traj.dq @ unit, traj.ddq @ unit
    path = [ctx.carried(q0 + b * dq) for b in s]
    base = T
    for food, allowed in loose.items():
        p = np.array([poses[food][:3, 3] for poses in path])
        d1, d2 = np.gradient(p, h, axis=0), np.gradient(np.gradient(p, h, axis=0), h, axis=0)
        at = np.clip(st, 0.0, 1.0)
        p1 = np.stack([np.interp(at, s, d1[:, k]) for k in range(3)], axis=1)
        p2 = np.stack([np.interp(at, s, d2[:, k]) for k in range(3)], axis=1)
        accel = p1 * sdd[:, None] + p2 * (sd**2)[:, None]  # at duration ``base``
        peak = float(np.max(np.linalg.norm(accel, axis=1)))
        T = max(T, base * float(np.sqrt(peak / allowed)))
    return T


def move_tcp(
    ctx: PlanContext,
    arm: str,
    world_T_tcp: FloatArray,
    label: str,
    mode: ControlMode | None = None,
    duration: float | None = None,
    slow: float = 1.0,
    ignore: tuple[str, ...] = (),
    recentre: bool = False,
) -> Segment:
    """A min-jerk segment taking ``arm``'s tool point to a world pose; updates ``ctx.state.q``.

    ``recentre``: see :meth:`PlanContext.reach` (the held load's centre is what must be there).

    A stiff segment is collision-checked (``ignore``: bodies it is meant to come close to, e.g.
    the handle it is about to grasp) and detours over the top when the direct motion hits."""
    clear_of = "all" if mode is None or mode.kind == "stiff" else "robot"
    q1 = ctx.reach(arm, world_T_tcp, label, ctx.state.q, recentre, ignore, clear_of)
    return move_to(ctx, arm, q1, world_T_tcp, label, mode, duration, slow, ignore)


def move_to(
    ctx: PlanContext,
    arm: str,
    q1: FloatArray,
    world_T_tcp: FloatArray,
    label: str,
    mode: ControlMode | None = None,
    duration: float | None = None,
    slow: float = 1.0,
    ignore: tuple[str, ...] = (),
) -> Segment:
    """:func:`move_tcp` to a configuration already solved for (``q1``, which puts the tool
    point at ``world_T_tcp``: the detour's way down aims there)."""
    q0 = ctx.state.q
    T = duration if duration is not None else carry_time(ctx, q0, q1, slow)
    traj = ctx.planner.segment(q0, q1, T)
    mode = mode or ControlMode.stiff()
    if mode.kind == "stiff" and collision(ctx, traj, ignore, arm) is not None:
        traj = _detour(ctx, arm, q0, q1, world_T_tcp, label, ignore, slow)
        T = traj.duration
    seg = Segment(
        label=label,
        duration=T,
        trajectory=traj,
        modes={arm: mode},
        payloads=payloads(ctx),
    )
    ctx.state = ctx.state.with_q(q1)
    return seg


def collision(
    ctx: PlanContext,
    traj: Trajectory,
    ignore: tuple[str, ...] = (),
    arm: str | None = None,
) -> Contact | None:
    """The first contact along a planned joint motion (None: clear, or no checker): the robot
    and its loads against the cell, then robot against robot (arm against arm, a load against
    the other arm, an arm against itself and the torso).

    ``arm``: inside a parallel block (waist fixed) the motion moves only that arm, and the other
    arm's contacts belong to its own branch, which checks its own motion (the two branches are
    checked against each other in time by the kinematic level); a moving waist carries the
    whole robot, so then every part counts."""
    if ctx.collisions is None:
        return None
    moving = set(ctx.carried(ctx.state.q))
    ctx.collisions.place({n: ctx.pose(n) for n in ctx.state.poses if n not in moving})
    parts = None if arm is None or ctx.with_waist else (arm,)
    holders = {}
    for holder, h in ctx.state.held.items():  # each load also against the other arm
        holders[h.name] = holder
        holders.update(dict.fromkeys(ctx.state.contents(h.name), holder))
    qs = np.asarray(traj.q)
    hit = ctx.collisions.first_contact(qs, ctx.carried, ignore, parts=parts, holders=holders)
    if hit is None and len(qs):
        query = ctx.collisions.state_query(qs[0], ctx.carried(qs[0]), holders, ignore)
        pairs = ("robot",) if arm is None or parts is None else (arm,)
        hit = ctx.collisions.first_robot_contact(qs, query, pairs)
    return None if hit is None else hit[1]


def require_clear(ctx: PlanContext, seg: Segment, who: str) -> Segment:
    """``seg`` if its motion is collision-free; else :class:`NoSolutionFound` naming the contact."""
    if seg.trajectory is not None:
        hit = collision(ctx, seg.trajectory)
        if hit is not None:
            raise NoSolutionFound(
                f"{who}: {seg.label} collides ({hit.robot_geom} into {hit.other_geom}, "
                f"{hit.depth * 1000:.0f} mm)"
            )
    return seg


def _detour(
    ctx: PlanContext,
    arm: str,
    q0: FloatArray,
    q1: FloatArray,
    target: FloatArray,
    label: str,
    ignore: tuple[str, ...] = (),
    slow: float = 1.0,
) -> Trajectory:
    """Up from where the tool is, across above the target, down onto it (one trajectory).

    Tries :data:`DETOUR_HEIGHTS` in turn (the first the arm reaches that clears the cell)."""
    hit: Contact | None = None
    for height in DETOUR_HEIGHTS:
        up = np.array([0.0, 0.0, height])
        try:
            rise, above = offset(ctx.tcp(arm, q0), up), offset(target, up)
            qa = ctx.reach(arm, rise, f"{label} (rise)", q0, ignore=ignore, clear_of="all")
            qb = ctx.reach(arm, above, f"{label} (above)", qa, ignore=ignore, clear_of="all")
        except NoSolutionFound:
            continue
        pieces = [
            ctx.planner.segment(a, b, carry_time(ctx, a, b, slow))
            for a, b in ((q0, qa), (qa, qb), (qb, q1))
        ]
        path = concatenate(pieces, label=f"{label} (detour)")
        hit = collision(ctx, path, ignore, arm)
        if hit is None:
            return path
    planned = free_path(ctx, arm, q0, q1, label, ignore)
    if planned is not None:
        return planned
    what = f" ({hit.robot_geom} into {hit.other_geom}, {hit.depth * 1000:.0f} mm)" if hit else ""
    raise NoSolutionFound(
        f"{arm} arm: {label}: the direct path collides and no detour over the top clears{what}"
        + idle_arm_hint(ctx, arm, hit)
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
    detour over the top clears; None when it finds none in :data:`PATH_BUDGET`, moving the
    waist inside a parallel block (the waist is the block's) or without the ``paths`` extra."""
    if ctx.collisions is None or not (ctx.with_waist or group.endswith("_arm")):
        return None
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
    spec = ctx.layout.body(name)
    mass = float(spec.mass) if spec is not None else 0.0
    # taken out of the container it rested in
    ctx.state = ctx.state.with_inside(name, None).with_held(arm, Held(name, tcp_T_obj, mass))
    return Action(ActionKind.ATTACH, arm=arm, target=name)


def detach(ctx: PlanContext, arm: str) -> Action:
    """Belief update + action: ``arm`` lets go; the object stays where the tool point put it
    (food falls into the container below it, see :meth:`PlanContext.settle`)."""
    held = ctx.state.held[arm]
    ctx.state = ctx.state.with_held(arm, None)
    ctx.settle(held.name, ctx.tcp(arm) @ held.tcp_T_object)
    return Action(ActionKind.DETACH, arm=arm, target=held.name)


def pick(ctx: PlanContext, arm: str, name: str, stiffness: float) -> list[Segment]:
    """Pre-grasp (stiff), approach (compliant), latch, lift (stiff). Food taken out of a
    container lifts straight up out of it: the lift may start touching it (a steak lying over
    the pan's rim against the handle's riser)."""
    T_grasp = ctx.grasp_pose(name)
    inside = ctx.state.inside.get(name)
    container = () if inside is None else (inside[0],)
    pre = move_tcp(
        ctx,
        arm,
        offset(T_grasp, along_approach=-APPROACH_CLEARANCE),
        f"pre-grasp {name}",
        ignore=(name,),
    )
    approach = move_tcp(
        ctx, arm, T_grasp, f"approach {name}", ControlMode.compliant(stiffness), slow=2.0
    )
    latch = attach(ctx, arm, name)
    lift = move_tcp(
        ctx, arm, offset(T_grasp, np.array([0.0, 0.0, LIFT])), f"lift {name}", ignore=container
    )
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
            move_tcp(
                ctx,
                arm,
                offset(T_now, np.array([0.0, 0.0, LIFT])),
                f"up from {frame}",
                ignore=(held.name,),  # leaving what was just let go: the gripper starts at it
            )
        )
        T_now = ctx.tcp(arm)
    except NoSolutionFound:
        pass
    back = move_tcp(
        ctx,
        arm,
        offset(T_now, along_approach=-APPROACH_CLEARANCE),
        f"retreat from {frame}",
        ignore=(held.name,),
    )
    down = replace(down, end=(let_go,))
    return [above, down, *retreat, back]
