"""Slots entered from the side: the straight-line approach and retreat (MoveIt pick/place style).

**Which slots.** A ``slot`` frame approached horizontally (its approach within
:data:`SIDEWAYS` of the horizontal: a ``tilt`` of 80-100 deg from straight down; the oven's
``tray_slot`` has ``tilt: 1.5708``, the shelf's and the trolley's slots the default 60 deg) is
an *insertion slot*: what rests there is pushed in through the front of its module, the
side facing the robot (an oven's cavity is open there). Its **insertion axis** is the module's
x axis (horizontal, perpendicular to the front face, away from the robot); the slot lies
``depth`` in from the front face (the frame's x in the module frame). No frame field is needed:
the frame's tilt says that it is entered from the side, its module's front says from where.

**How.** Into the slot (``transport`` to it, ``release`` at it): free space to the
*pre-insertion pose* -- the held object level, :data:`SLIDE_LIFT` above the slot's height, its
far edge :data:`OPENING_MARGIN` in front of the opening, its yaw turned so the tool axis points
along the insertion axis -- then a Cartesian straight line along the axis
(:mod:`yori.planning.cartesian_line`: dense IK samples, the orientation held, every knot
collision-checked) and a short straight line down onto the slot. Out of it (after a release
there, and a ``grasp`` there once latched): straight up by :data:`SLIDE_LIFT`, then straight out
along the axis until the object (or the empty gripper, from the object it let go) is clear of
the opening by the same margin. A ``grasp`` at the slot goes in along the same line first. A
line that collides fails the step, naming what it hits and how far along.

**The waist.** A 5-DoF arm holds a full tool pose along a line only when the line lies in the
vertical plane it moves in (through its shoulder-yaw axis): :func:`aligned_waist` is the waist
angle that puts the right shoulder (or the left) on the vertical plane of the insertion axis,
behind the opening; a ``parallel`` block whose branch works at an insertion slot turns the
waist to an angle it works from there (:mod:`yori.skills.slot_waist`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound
from yori.kitchen.frames import FrameKind
from yori.planning.cartesian_line import LinePath, line_path, line_trajectory
from yori.planning.trajectory import Trajectory
from yori.skills.base import ControlMode, Segment
from yori.skills.context import PlanContext
from yori.skills.primitives import attach, collision, free_path, move_to, payloads

__all__ = [
    "OPENING_MARGIN",
    "SLIDE_LIFT",
    "Insertion",
    "aligned_waist",
    "fetch",
    "insert",
    "insertion",
    "slot_of",
    "slot_pose",
    "withdraw",
]

FloatArray = NDArray[np.float64]

SLIDE_LIFT = 0.015
"""How high (m) above the slot a held object slides in and out (clear of the cavity floor)."""
OPENING_MARGIN = 0.04
"""How far (m) in front of a slot's opening the object (or the empty gripper) is before it
goes in and after it comes out."""
SIDEWAYS = np.radians(10.0)
"""A slot frame approached within this angle of the horizontal is entered from the side."""
STANDOFFS = (0.0, 0.10, 0.20)
"""How much further out (m) than the pre-insertion pose a line may start, tried in turn where
the free-space motion to the nearer start collides."""
NEAR = 0.03
"""How close (m) a resting object's bottom must be to an insertion slot to be in it."""


@dataclass(frozen=True)
class Insertion:
    """An insertion slot (module docstring): world point, unit axis into the module, depth."""

    frame: str
    point: FloatArray
    axis: FloatArray
    depth: float


def insertion(ctx: PlanContext, frame: str) -> Insertion | None:
    """The insertion slot ``frame`` is, or None (another kind, approached from above, not a
    module's frame)."""
    frames = ctx.layout.frames()
    f = frames.get(frame)
    if f is None or f.kind != FrameKind.SLOT or f.movable or abs(f.approach[2]) >= np.sin(SIDEWAYS):
        return None
    M = ctx.layout.module_pose(f.owner)
    axis = M[:3, 0].copy()
    axis[2] = 0.0
    axis /= np.linalg.norm(axis)
    point = np.asarray(f.position, dtype=float)
    depth = float((point - M[:3, 3]) @ axis)
    return Insertion(frame, point, axis, depth)


def slot_of(ctx: PlanContext, name: str) -> Insertion | None:
    """The insertion slot the resting object ``name`` lies in, or None."""
    if name not in ctx.state.poses or ctx.state.holder_of(name) is not None:
        return None
    where = ctx.pose(name)[:3, 3]
    for frame in ctx.layout.frames():
        ins = insertion(ctx, frame)
        if ins is not None and float(np.linalg.norm(where - ins.point)) < NEAR:
            return ins
    return None


def aligned_waist(ctx: PlanContext, arm: str, ins: Insertion) -> float | None:
    """The waist angle (rad) that puts ``arm``'s shoulder-yaw axis on the vertical plane of
    the insertion axis, in front of the opening (nearest the slot's bearing); None if the
    waist's range has none."""
    from yori.kitchen.reach import shoulder_centre

    T = np.eye(4)
    T[:3, 3] = ins.point
    p = ctx.to_body(T)[:2, 3]
    u = ctx.world_T_body[:3, :3].T @ ins.axis
    u = u[:2] / np.linalg.norm(u[:2])
    waist = ctx.robot.description.joint("waist")

    def side(w: float) -> float:
        d = shoulder_centre(arm, w)[:2] - p
        return float(u[0] * d[1] - u[1] * d[0])

    grid = np.linspace(waist.lower, waist.upper, 301)
    values = [side(float(w)) for w in grid]
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if fa * fb > 0.0:
            continue
        lo, hi, flo = float(a), float(b), fa
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            fm = side(mid)
            lo, hi, flo = (mid, hi, fm) if flo * fm > 0.0 else (lo, mid, flo)
        w = 0.5 * (lo + hi)
        if float((shoulder_centre(arm, w)[:2] - p) @ u) < 0.0:
            roots.append(w)
    if not roots:
        return None
    bearing = float(np.arctan2(p[1], p[0]))
    return min(roots, key=lambda w: abs(float(np.angle(np.exp(1j * (w - bearing))))))


def _half_extent(ctx: PlanContext, name: str, T: FloatArray, axis: FloatArray) -> float:
    """Half the extent (m) along ``axis`` of body ``name`` at world pose ``T``."""
    spec = ctx.layout.body(name)
    if spec is None:
        return 0.0
    size = np.asarray(spec.size, dtype=float)
    return 0.5 * float(np.abs(T[:3, :3].T @ axis) @ size)


def slot_pose(ctx: PlanContext, arm: str, ins: Insertion, lift: float = 0.0) -> FloatArray:
    """The tool-point pose that puts what ``arm`` holds at the slot (``lift`` m up), its yaw
    turned about the load's vertical so the tool axis points along the insertion axis."""
    T = ctx.place_pose(arm, ins.frame, lift)
    held = ctx.state.held[arm]
    centre = (T @ held.tcp_T_object)[:3, 3]
    a = T[:3, 2]
    if float(np.hypot(a[0], a[1])) < 1e-3:
        return T
    turn = float(np.arctan2(ins.axis[1], ins.axis[0]) - np.arctan2(a[1], a[0]))
    c, s = np.cos(turn), np.sin(turn)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    out = np.eye(4)
    out[:3, :3] = R @ T[:3, :3]
    out[:3, 3] = centre + R @ (T[:3, 3] - centre)
    return out


def _out_distance(ctx: PlanContext, arm: str, ins: Insertion, name: str, q: FloatArray) -> float:
    """How far (m) the tool point at ``q`` goes out along the axis for ``name`` (held, or just
    let go of) to clear the opening by :data:`OPENING_MARGIN`."""
    T_obj = ctx.carried(q).get(name, ctx.pose(name) if name in ctx.state.poses else None)
    if T_obj is None:
        return ins.depth + OPENING_MARGIN
    centre_in = float((T_obj[:3, 3] - ins.point) @ ins.axis) + ins.depth
    return centre_in + _half_extent(ctx, name, T_obj, ins.axis) + OPENING_MARGIN


def _path(
    ctx: PlanContext, arm: str, q_known: FloatArray, to_world: FloatArray, label: str
) -> LinePath:
    """The joint samples of the straight tool-point line from where ``q_known`` has it to
    ``to_world``."""
    T = np.eye(4)
    T[:3, 3] = to_world
    return line_path(ctx.planner, arm, q_known, ctx.to_body(T)[:3, 3], ctx.with_waist, label)


def _segment(
    ctx: PlanContext, arm: str, line: LinePath, ins: Insertion, ignore: tuple[str, ...] = ()
) -> Segment:
    """``line`` as a timed, collision-checked stiff segment from its first sample (where the
    belief must be); the belief ends at its last. A line in contact fails the step, naming the
    contact and where along the line it starts."""
    label = line.label
    loose = ctx.loose()
    bound = min(loose.values()) if loose else None
    traj = line_trajectory(ctx.planner, line, ctx.planner.speed, bound, label)
    ctx.state = ctx.state.with_q(line.samples[0])
    hit = collision(ctx, traj, ignore, arm)
    if hit is not None:
        where = _along(ctx, arm, traj, line.start)
        raise NoSolutionFound(
            f"{arm} arm: {label}: the straight line along the axis of {ins.frame} collides "
            f"({hit.robot_geom} into {hit.other_geom}, {hit.depth * 1000:.0f} mm{where})"
        )
    seg = Segment(label, traj.duration, traj, {arm: ControlMode.stiff()}, payloads=payloads(ctx))
    ctx.state = ctx.state.with_q(line.samples[-1])
    return seg


def _line(
    ctx: PlanContext,
    arm: str,
    to_world: FloatArray,
    label: str,
    ins: Insertion,
    ignore: tuple[str, ...] = (),
) -> Segment:
    """The straight tool-point line from where the belief has it to ``to_world``."""
    line = _path(ctx, arm, ctx.state.q, to_world, label)
    return _segment(ctx, arm, line, ins, ignore)


def _free(
    ctx: PlanContext,
    arm: str,
    q_goal: FloatArray,
    label: str,
    ignore: tuple[str, ...],
    slow: float = 1.0,
) -> Segment:
    """The free-space motion to ``q_goal``: direct or over the top
    (:func:`~yori.skills.primitives.move_to`), else, inside a ``parallel`` block (the waist
    the block's), a sampled path of the arm alone (:mod:`yori.planning.paths`)."""
    start = ctx.state
    try:
        return move_to(ctx, arm, q_goal, ctx.tcp(arm, q_goal), label, slow=slow, ignore=ignore)
    except NoSolutionFound as exc:
        ctx.state = start
        if ctx.with_waist:
            raise
        traj = free_path(ctx, f"{arm}_arm", start.q, q_goal, label, ignore)
        if traj is None:
            raise exc from None
    ctx.state = ctx.state.with_q(q_goal)
    return Segment(
        traj.label, traj.duration, traj, {arm: ControlMode.stiff()}, payloads=payloads(ctx)
    )


def _along(ctx: PlanContext, arm: str, traj: Trajectory, start: FloatArray) -> str:
    """How far along the line (from ``start``, body frame) the first knot in contact lies."""
    for k in range(1, len(traj.times)):
        piece = Trajectory(
            traj.times[k - 1 : k + 1],
            traj.q[k - 1 : k + 1],
            traj.dq[k - 1 : k + 1],
            traj.ddq[k - 1 : k + 1],
            traj.jerk[k - 1 : k + 1],
            traj.joint_names,
        )
        if collision(ctx, piece, (), arm) is not None:
            d = float(np.linalg.norm(ctx.robot.fk(traj.q[k], f"{arm}_tcp")[:3, 3] - start))
            return f", {d * 1000:.0f} mm along"
    return ""


def insert(ctx: PlanContext, arm: str, ins: Insertion, slow: float = 1.0) -> list[Segment]:
    """What ``arm`` holds into the slot: free space to the pre-insertion pose, the line in
    along the axis, the short line down onto the slot (module docstring)."""
    name = ctx.state.held[arm].name
    inside = slot_pose(ctx, arm, ins, SLIDE_LIFT)
    label = f"slide into {ins.frame}"
    q_in = ctx.reach(arm, inside, label, ctx.state.q, clear_of="all")
    out = _out_distance(ctx, arm, ins, name, q_in)
    before, slide = _enter(ctx, arm, ins, q_in, out, label, (), slow)
    floor = (ctx.layout.frame(ins.frame).owner,)  # setting down is meant to touch it
    down = _line(ctx, arm, slot_pose(ctx, arm, ins)[:3, 3], f"onto {ins.frame}", ins, floor)
    return [before, slide, down]


def _enter(
    ctx: PlanContext,
    arm: str,
    ins: Insertion,
    q_in: FloatArray,
    out: float,
    label: str,
    ignore: tuple[str, ...],
    slow: float = 1.0,
) -> tuple[Segment, Segment]:
    """The free-space motion to the line's outer end and the line in to ``q_in``: the line
    starts ``out`` m out along the axis, or :data:`STANDOFFS` further where the free-space
    motion to the nearer start collides (it sweeps sideways through the module's front)."""
    tip = ctx.tcp(arm, q_in)[:3, 3]
    error: NoSolutionFound | None = None
    start = ctx.state
    for extra in STANDOFFS:
        ctx.state = start
        try:
            entry = _path(ctx, arm, q_in, tip - (out + extra) * ins.axis, label).reversed()
            q_pre = entry.samples[0]
            slide = _segment(ctx, arm, entry, ins, ignore)  # the line first: its contact named
            ctx.state = start
            before = _free(ctx, arm, q_pre, f"before {ins.frame}", ignore, slow)
            ctx.state = ctx.state.with_q(entry.samples[-1])
            return before, slide
        except NoSolutionFound as exc:
            error = error or exc
    ctx.state = start
    assert error is not None
    raise error


def withdraw(ctx: PlanContext, arm: str, ins: Insertion, name: str) -> list[Segment]:
    """Out of the slot from where ``arm`` is: straight up by :data:`SLIDE_LIFT` (clear of the
    floor, or of what it let go of), then straight out along the axis until ``name`` (held,
    or let go of) is clear of the opening by :data:`OPENING_MARGIN`."""
    holding = ctx.state.holder_of(name) == arm
    ignore = () if holding else (name,)
    floor = (ctx.layout.frame(ins.frame).owner,) if holding else ignore  # lifting off it
    up = ctx.tcp(arm)[:3, 3] + [0.0, 0.0, SLIDE_LIFT]
    rise = _line(ctx, arm, up, f"up in {ins.frame}", ins, floor)
    out = _out_distance(ctx, arm, ins, name, ctx.state.q)
    back = _line(ctx, arm, up - out * ins.axis, f"out of {ins.frame}", ins, ignore)
    return [rise, back]


def fetch(ctx: PlanContext, arm: str, name: str, ins: Insertion) -> list[Segment]:
    """Take ``name`` out of the slot: free space to the grasp pose's pre-insertion pose, the
    line in to the grasp pose, latch, then :func:`withdraw` with it."""
    T_grasp = ctx.grasp_pose(name)
    label = f"reach into {ins.frame}"
    q_grasp = ctx.reach(arm, T_grasp, label, ctx.state.q, ignore=(name,), clear_of="all")
    out = _out_distance(ctx, arm, ins, name, q_grasp)
    before, reach = _enter(ctx, arm, ins, q_grasp, out, label, (name,))
    reach = replace(reach, end=(attach(ctx, arm, name),))
    return [before, reach, *withdraw(ctx, arm, ins, name)]
