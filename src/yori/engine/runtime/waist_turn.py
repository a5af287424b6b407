"""The executor's own step before a ``parallel`` block: turn the shared waist once.

Inside a parallel block each branch moves only its own arm (the waist is shared, so neither
branch may turn it). Before the block starts, the waist turns to the circular mean of the
bearings of the first place each branch works at, so both arms face their work (a branch that
starts by grasping: at an angle from which the grasp pose itself is reachable). A block with
``waist: keep`` works from the angle it starts at: its turn is empty; one with ``waist: <angle>``
turns to that angle.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from yori.engine.compiler.plan import Parallel, PlanNode, Sequence, SkillCall
from yori.exceptions import NoSolutionFound
from yori.planning.joint_planner import ToolTarget
from yori.skills.base import Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.planned_path import free_path
from yori.skills.primitives import (
    NAMED_POSES,
    carry_time,
    collision,
    move_tcp,
    payloads,
    require_clear,
)

__all__ = ["WaistTurn", "first_location"]

TUCKS = (0.15, 0.25, 0.35)
"""How far (m) a loaded arm pulls its tool point in towards the waist axis (and half that up)
before a blocked turn, in the order tried."""


def _where(name: str, ctx: PlanContext) -> np.ndarray | None:
    if name in ctx.state.poses:  # believed: where it rests, or in the hand
        return ctx.pose(name)[:3, 3]
    if name in ctx.layout.frames():
        return ctx.frame(name)[:3, 3]
    if name in ctx.layout.appliances():
        return ctx.layout.module_pose(name)[:3, 3]
    return None


def first_location(node: PlanNode, ctx: PlanContext) -> np.ndarray | None:
    """World position of the first frame/tool/object a node's skills refer to."""
    if isinstance(node, SkillCall):
        for name in node.params.places():
            loc = _where(name, ctx)
            if loc is not None:
                return loc
        return None
    kids = node.children() if not isinstance(node, Sequence) else node.steps
    for child in kids:
        loc = first_location(child, ctx)
        if loc is not None:
            return loc
    return None


def later_locations(node: PlanNode, ctx: PlanContext) -> list[np.ndarray]:
    """World positions of the frames a branch works at after its first place: the first
    place of each of its later steps that names a kitchen frame (objects move as the branch
    works, so only frames, where they are now)."""
    out = []
    for call in list(node.skill_calls())[1:]:
        for name in call.params.places():
            if name in ctx.layout.frames():
                out.append(ctx.frame(name)[:3, 3])
                break
    return out


class WaistTurn(Skill):
    name = "waist_turn"

    def __init__(self, block: Parallel) -> None:
        self.block = block
        self.params = None  # type: ignore[assignment]
        self.feedback_message = ""

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        ctx.state = ctx.state.with_q(q_start.copy())
        goals: list[tuple[str, np.ndarray]] = []
        if self.block.keep_waist:
            return SkillPlan((), ctx.state.q.copy())
        grasps: dict[str, str] = {}
        later: list[tuple[str, np.ndarray, float]] = []
        for arm, seq in self.block.branches:
            loc = first_location(seq, ctx)
            if loc is not None:
                goals.append((arm, loc))
            held = _held_reach(ctx, arm, seq)
            later += [(arm, p, held) for p in later_locations(seq, ctx)]
            first = seq.first_call()
            picked = first.params.picks_up() if first is not None else None
            if picked is not None:
                grasps[arm] = picked
        tries = None if self.block.waist_angle is not None else _slot_waist(ctx, self.block)
        slot: float | None = None
        if tries is not None:  # a branch works in a slot entered from the side: the first
            every = goals + [(a, p) for a, p, _h in later]  # angle it works from, all reached
            found = (self._search(ctx, q_start, every, grasps, goals, (w,)) for w in tries)
            slot = next((w for w in found if w is not None), None)
        if self.block.waist_angle is not None:  # written: the author's angle
            angle = float(self.block.waist_angle)
        elif slot is not None:
            angle = slot
        else:
            angle = self._choose(ctx, q_start, goals, grasps, later) if goals else float(q_start[0])
        turn = self._turn(ctx, angle)
        if collision(ctx, turn.trajectory) is None:  # type: ignore[arg-type]
            return SkillPlan((turn,), ctx.state.q.copy())
        # tuck in: an empty arm goes to its ready pose (tool level in front of the chest, above
        # the modules); a loaded one pulls its tool point towards the torso and up, keeping the
        # load's orientation; further each try, until the turn sweeps clear of the cell
        # (empty arms stay where they are on a first try: parked low, at home, they are out
        # of the way of the other arm's load and inside the ring)
        for tuck, empty_too in [(t, e) for t in TUCKS for e in (False, True)]:
            ctx.state = ctx.state.with_q(q_start.copy())
            segments = self._tuck(ctx, tuck, empty_too)
            turn = self._turn(ctx, angle)
            if collision(ctx, turn.trajectory) is None:  # type: ignore[arg-type]
                return SkillPlan((*segments, turn), ctx.state.q.copy())
        ctx.state = ctx.state.with_q(q_start.copy())
        path = free_path(ctx, "both", q_start, self._goal(q_start, angle), "turn waist")
        if path is not None:  # no tuck clears: a planned path of both arms and the waist
            seg = Segment("turn waist (planned path)", path.duration, path, payloads=payloads(ctx))
            ctx.state = ctx.state.with_q(self._goal(q_start, angle))
            return SkillPlan((seg,), ctx.state.q.copy())
        require_clear(ctx, turn, "waist")  # raises, naming the contact
        return SkillPlan(tuple(segments), ctx.state.q.copy())

    @staticmethod
    def _goal(q_start: np.ndarray, angle: float) -> np.ndarray:
        q = q_start.copy()
        q[0] = angle
        return q

    @staticmethod
    def _tuck(ctx: PlanContext, tuck: float, empty_too: bool = True) -> list[Segment]:
        segments = []
        for arm in ("left", "right"):
            if arm not in ctx.state.held:
                if empty_too:
                    segments.append(_ready(ctx, arm))
                continue
            T = ctx.tcp(arm)
            radial = T[:3, 3] - ctx.world_T_body[:3, 3]
            radial[2] = 0.0
            tucked = T.copy()
            tucked[:3, 3] += -tuck * radial / max(float(np.linalg.norm(radial)), 1e-9)
            tucked[2, 3] += tuck / 2
            with_waist, ctx.with_waist = ctx.with_waist, False
            try:
                segments.append(move_tcp(ctx, arm, tucked, f"tuck {arm} arm"))
            except NoSolutionFound:
                pass
            finally:
                ctx.with_waist = with_waist
        return segments

    @staticmethod
    def _turn(ctx: PlanContext, angle: float) -> Segment:
        q0 = ctx.state.q.copy()
        q1 = q0.copy()
        q1[0] = angle
        T = carry_time(ctx, q0, q1)
        seg = Segment("turn waist", T, ctx.planner.segment(q0, q1, T), payloads=payloads(ctx))
        ctx.state = ctx.state.with_q(q1)
        return seg

    @staticmethod
    def _choose(
        ctx: PlanContext,
        q: np.ndarray,
        goals: list[tuple[str, np.ndarray]],
        grasps: dict[str, str] | None = None,
        later: list[tuple[str, np.ndarray, float]] | None = None,
    ) -> float:
        """The waist angle from which every branch reaches every frame it works at (``later``:
        the frames after the first places; the waist stays put inside the block), or failing
        that its first place (tool point at the place, tool axis free; a branch that starts by
        grasping reaches the grasp pose itself): of those, the one nearest the mean bearing of
        the first places; the mean bearing if none is found."""
        first = WaistTurn._search(ctx, q, goals, grasps, goals)
        if later and (
            first is None or not all(_plausible(ctx, arm, p, first, held) for arm, p, held in later)
        ):  # a later frame is out of reach from there: search for an angle for all
            more = [(arm, p) for arm, p, _held in later]
            every = WaistTurn._search(ctx, q, goals + more, grasps, goals + more, wide=True)
            if every is not None:
                return every
        if first is not None:
            return first
        waist = ctx.robot.description.joint("waist")
        return float(np.clip(WaistTurn._mean(ctx, goals), waist.lower, waist.upper))

    @staticmethod
    def _mean(ctx: PlanContext, goals: list[tuple[str, np.ndarray]]) -> float:
        """Circular mean of the goals' bearings from the robot (rad, body frame)."""
        bearings = []
        for _arm, loc in goals:
            p = ctx.to_body(
                np.block([[np.eye(3), loc[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])
            )
            bearings.append(np.arctan2(p[1, 3], p[0, 3]))
        return float(np.arctan2(np.mean(np.sin(bearings)), np.mean(np.cos(bearings))))

    @staticmethod
    def _search(
        ctx: PlanContext,
        q: np.ndarray,
        goals: list[tuple[str, np.ndarray]],
        grasps: dict[str, str] | None,
        facing: list[tuple[str, np.ndarray]],
        only: tuple[float, ...] | None = None,
        wide: bool = False,
    ) -> float | None:
        """The waist angle nearest the mean bearing of ``facing`` from which each arm reaches
        every one of its ``goals`` (and its ``grasps``), on a 10 deg grid within 90 deg of that
        bearing (``wide``: the whole range; ``only``: just these angles); None if none."""
        from yori.exceptions import NoSolutionFound

        mean = WaistTurn._mean(ctx, facing)
        waist = ctx.robot.description.joint("waist")
        grid = np.arange(waist.lower, waist.upper + 1e-9, np.radians(10.0))
        order = sorted(grid, key=lambda w: abs(np.angle(np.exp(1j * (w - mean)))))
        candidates = list(only) if only is not None else order if wide else order[:18]
        with_waist = ctx.with_waist
        ctx.with_waist = False
        try:
            for w in candidates:
                if not all(_plausible(ctx, arm, loc, float(w)) for arm, loc in goals):
                    continue  # cheap geometric test first: IK only where it can succeed
                qw = q.copy()
                qw[0] = w
                try:
                    for arm, loc in goals:
                        T = np.eye(4)
                        T[:3, 3] = loc + np.array([0.0, 0.0, 0.08])
                        point = ctx.to_body(T)[:3, 3]  # position only: the choice needs no axis
                        ctx.planner.reach(arm, ToolTarget(point, None, "waist choice"), qw, False)
                    for arm, name in (grasps or {}).items():  # then the grasp pose itself
                        ctx.reach(arm, ctx.grasp_pose(name), "waist choice", qw, clear_of="robot")
                except NoSolutionFound:
                    continue
                return float(w)
        finally:
            ctx.with_waist = with_waist
        return None

    def __repr__(self) -> str:
        return f"WaistTurn({self.block.label})"


REACH = 0.3988 + 0.3748 + 0.15 + 0.05
"""Upper bound of the shoulder-to-tool-point distance (upper arm + forearm + tool point + the
shoulder offsets), m: beyond it no IK can succeed."""


HELD_REACH = 0.35
"""How far (m) a held load may put the frame it is carried to from the tool point (the pan's
0.30 m handle and its radius): a later frame of a branch may be a load's."""


def _held_reach(ctx: PlanContext, arm: str, seq: Sequence) -> float:
    """How far from ``arm``'s tool point the frames of its branch may be: :data:`HELD_REACH`
    when it holds something at the start or the branch names a tool (worn on the changer, held
    out on a handle), else the largest size of the objects the branch names (0: none)."""
    if arm in ctx.state.held:
        return HELD_REACH
    out = 0.0
    for call in seq.skill_calls():
        for name in call.params.places():
            if name in ctx.layout.tools():
                return HELD_REACH
            spec = ctx.layout.objects().get(name)
            if spec is not None:
                out = max(out, float(max(spec.size)))
    return out


def _plausible(
    ctx: PlanContext, arm: str, loc: np.ndarray, waist: float, held: float = 0.0
) -> bool:
    """Can ``arm`` possibly reach world point ``loc`` with the waist at ``waist``? (distance from
    its shoulder and the shoulder-yaw range, ``held`` m further for a load's frame; a necessary
    condition only)."""
    from yori.kitchen.reach import shoulder_centre

    T = np.eye(4)
    T[:3, 3] = loc
    p = ctx.to_body(T)[:3, 3]
    d = p - shoulder_centre(arm, waist)
    distance = float(np.linalg.norm(d))
    if distance > REACH + held:
        return False
    yaw = float(np.arctan2(d[1], d[0])) - waist
    limit = ctx.robot.description.joint(f"{arm}_shoulder_yaw")
    wrapped = float(np.angle(np.exp(1j * yaw)))
    slack = 0.3 + float(np.arcsin(min(1.0, held / max(distance, held, 1e-9))))
    return limit.lower - slack <= wrapped <= limit.upper + slack


SLOT_TRIES = 12
"""Waist angles tried for a block working in a slot entered from the side."""


def _slot_waist(ctx: PlanContext, block: Parallel) -> Iterator[float] | None:
    """The waist angles from which the arm of the block's first branch working in a slot
    entered from the side does its work there (:func:`~yori.skills.slot_approach.works_from`):
    the angle that puts its shoulder in line with the slot's axis, then the 10 deg grid
    nearest the slot's bearing (at most :data:`SLOT_TRIES` tried); None: no branch works in
    such a slot."""
    from yori.skills.slot_approach import aligned_waist, insertion, slot_of

    for arm, seq in block.branches:
        for call in seq.skill_calls():
            for name in call.params.places():
                slot = insertion(ctx, name) if name in ctx.layout.frames() else None
                if slot is None and name in ctx.state.poses:
                    slot = slot_of(ctx, name)
                if slot is None:
                    continue
                T = np.eye(4)
                T[:3, 3] = slot.point
                p = ctx.to_body(T)[:3, 3]
                bearing = float(np.arctan2(p[1], p[0]))
                waist = ctx.robot.description.joint("waist")
                grid = np.arange(waist.lower, waist.upper + 1e-9, np.radians(10.0))
                near = sorted(grid, key=lambda w: abs(np.angle(np.exp(1j * (w - bearing)))))
                aligned = aligned_waist(ctx, arm, slot)
                tries = ([] if aligned is None else [aligned]) + [float(w) for w in near]
                return _working(ctx, arm, slot, tries[:SLOT_TRIES])
    return None


def _working(ctx: PlanContext, arm: str, slot: Any, tries: list[float]) -> Iterator[float]:
    """The angles of ``tries`` from which ``arm`` works at ``slot``, then (when none does) the
    first from which it reaches the goal inside: the step then fails naming what blocks its
    line."""
    from yori.skills.slot_waist import works_from

    reached: list[float] = []
    for w in tries:
        score = works_from(ctx, arm, slot, w)
        if score == 2:
            yield w
        elif score == 1:
            reached.append(w)
    yield from reached[:1]


def _ready(ctx: PlanContext, arm: str) -> Segment:
    """The joint motion of an empty ``arm`` to its ready pose (see :mod:`...move`)."""
    q0 = ctx.state.q.copy()
    q1 = q0.copy()
    q1[list(ctx.robot.description.chain_indices(arm))[1:]] = NAMED_POSES["ready"]
    T = carry_time(ctx, q0, q1)
    ctx.state = ctx.state.with_q(q1)
    return Segment(f"{arm} arm to ready", T, ctx.planner.segment(q0, q1, T), payloads=payloads(ctx))
