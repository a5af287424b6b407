"""Behaviour-tree runners over the compiled plan (py_trees lifecycle: initialise/tick/terminate).

* :class:`SkillRunner` plans its skill from the *measured* configuration when it starts, then
  walks the segments: it writes the reference of the joints it owns, sets its arms' control
  modes, performs segment actions, and checks segment conditions.
* The composites (:mod:`yori.engine.runtime.composites`) run children in order, one branch
  per arm on the same tick, and add a node's policy (timeout, retry, on_failure).
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from typing import Any

import numpy as np

from yori.engine.compiler.plan import PlanNode, SkillCall
from yori.exceptions import YoriError
from yori.skills.base import Outcome, Segment, Skill, SkillPlan, Status
from yori.skills.context import Runtime

__all__ = ["Runner", "SegmentTable", "SkillFactory", "SkillRunner", "all_joints", "hold_all"]

SkillFactory = Callable[[SkillCall], Skill]


class Runner(abc.ABC):
    """One node of the running tree."""

    def __init__(self, node: PlanNode, step_id: str) -> None:
        self.node = node
        self.step_id = step_id
        self.status = Status.INVALID
        self.started = 0.0
        self.outcome: Outcome | None = None

    def tick(self, rt: Runtime) -> Status:
        if self.status is Status.INVALID:
            self.started = rt.t
            self.status = Status.RUNNING
            rt.emit(
                "step_started",
                step=self.step_id,
                name=self.node.label,
                where=str(self.node.pos),
                arms=_arms(self.node),
            )
            self.initialise(rt)
        if self.status is Status.RUNNING:
            status, reason = self.update(rt)
            if status is not Status.RUNNING:
                self.finish(rt, status, reason)
        return self.status

    def finish(self, rt: Runtime, status: Status, reason: str = "") -> None:
        self.status = status
        self.outcome = Outcome(status, reason, self.started, rt.t, self.margins())
        kind = "step_succeeded" if status is Status.SUCCESS else "step_failed"
        rt.emit(
            kind, step=self.step_id, name=self.node.label, where=str(self.node.pos), message=reason
        )
        self.terminate(rt, status)

    def cancel(self, rt: Runtime, reason: str) -> None:
        """Stop a running node; its arms hold where they are."""
        if self.status is Status.RUNNING:
            self.status = Status.FAILURE
            self.outcome = Outcome(Status.FAILURE, reason, self.started, rt.t)
            rt.emit("step_cancelled", step=self.step_id, name=self.node.label, message=reason)
            self.terminate(rt, Status.FAILURE)

    def initialise(self, rt: Runtime) -> None:  # noqa: B027 - optional hook
        """Called on the first tick."""

    @abc.abstractmethod
    def update(self, rt: Runtime) -> tuple[Status, str]:
        """Advance one control tick."""

    def terminate(self, rt: Runtime, status: Status) -> None:  # noqa: B027 - optional hook
        """Called once when the node stops."""

    def margins(self) -> dict[str, float]:
        return {}

    def idle_for(self, rt: Runtime) -> float:
        """How long this running node will certainly do nothing but hold still (0 = busy)."""
        return 0.0

    def outcomes(self) -> list[tuple[str, PlanNode, Outcome]]:
        """This node's outcome and its children's (depth first)."""
        return [(self.step_id, self.node, self.outcome)] if self.outcome else []

    def running(self) -> list[Runner]:
        """The innermost nodes running now (the steps a fault interrupts)."""
        return [self] if self.status is Status.RUNNING else []


class SkillRunner(Runner):
    """Runs one skill's segments (see module docstring)."""

    def __init__(
        self,
        node: SkillCall,
        step_id: str,
        skill: Skill,
        with_waist: bool,
        extra: tuple[int, ...] = (),
        other_idle: bool = True,
    ) -> None:
        super().__init__(node, step_id)
        self.extra = extra
        self.other_idle = other_idle
        """Whether the other arm holds still meanwhile (:attr:`PlanContext.other_idle`)."""
        self.key: Any = id(node)
        """Key of this call's validated plan (see :meth:`yori.engine.cell.Cell.execute`)."""
        """Joints the step owns besides its arms' (the waist turn owns the waist)."""
        self.skill = skill
        self.with_waist = with_waist
        self.plan: SkillPlan | None = None
        self.index = 0
        self.t0 = 0.0
        self.owned: list[int] = []
        self._idx = np.zeros(0, dtype=np.intp)
        """``owned`` as an index array (a list is converted on every use, 1000 times a second)."""
        self.table: SegmentTable | None = None
        self.arms = node.arms

    def initialise(self, rt: Runtime) -> None:
        ctx = rt.ctx
        ctx.with_waist, ctx.other_idle = self.with_waist, self.other_idle
        stored = rt.validated.pop(self.key, None)
        # the food about to be grasped (by this step, or by a branch of the block this waist
        # turn starts) is not where the checks planned the grasp: plan afresh
        block = getattr(self.skill, "block", None)
        grasps = [self.node] if block is None else [seq.first_call() for _a, seq in block.branches]
        for node in [n for n in grasps if n is not None and _relocate_food(rt, n)]:
            stored = None
            rt.validated.pop(id(node), None)  # the grasp plans afresh too
        owned: set[int] = set(self.extra)
        for arm in self.arms:
            owned.update(ctx.planner.owned(arm, self.with_waist))
        self.owned = sorted(owned)
        self._idx = np.array(self.owned, dtype=np.intp)
        try:
            if stored is not None and _starts_at(stored[0], rt.q_ref, self.owned):
                self.plan = stored[0]  # the very plan the checks validated, and its effect
                ctx.state = ctx.state.rebased(stored[2], stored[1])
            else:
                self.plan, ctx.state = self.skill.plan_from(ctx, ctx.state.with_q(rt.q_ref))
        except YoriError as exc:
            self.plan = None
            self.error = str(exc)
            return
        self._start_segment(rt)

    def _segment(self) -> Segment | None:
        if self.plan is None or self.index >= len(self.plan.segments):
            return None
        return self.plan.segments[self.index]

    def _start_segment(self, rt: Runtime) -> None:
        seg = self._segment()
        if seg is None:
            return
        self.t0 = rt.t
        self.table = None
        if seg.trajectory is not None:
            self.table = SegmentTable(seg.trajectory, rt.backend.dt)
        rt.modes.update(seg.modes)
        for action in seg.start:
            rt.perform(action)

    def update(self, rt: Runtime) -> tuple[Status, str]:
        if self.plan is None:
            return Status.FAILURE, getattr(self, "error", "planning failed")
        seg = self._segment()
        while seg is not None:
            elapsed = rt.t - self.t0
            if self.table is not None:
                q, dq, ddq = self.table.row(round(elapsed / rt.backend.dt))
                idx = self._idx
                rt.q_ref[idx] = q[idx]
                rt.dq_ref[idx] = dq[idx]
                rt.ddq_ref[idx] = ddq[idx]
            early = seg.until is not None and seg.until(rt)
            if elapsed < seg.duration - 1e-9 and not early:
                return Status.RUNNING, ""
            if seg.check is not None:
                problem = seg.check(rt)
                if problem:
                    return Status.FAILURE, f"{seg.label}: {problem}"
            rt.dq_ref[self._idx] = 0.0
            rt.ddq_ref[self._idx] = 0.0
            for action in seg.end:
                rt.perform(action)
            self.index += 1
            seg = self._segment()
            if seg is not None:
                self._start_segment(rt)
                return Status.RUNNING, ""
        return Status.SUCCESS, ""

    def idle_for(self, rt: Runtime) -> float:
        seg = self._segment()
        if self.status is not Status.RUNNING or seg is None or not seg.idle:
            return 0.0
        return max(seg.duration - (rt.t - self.t0), 0.0)

    def terminate(self, rt: Runtime, status: Status) -> None:
        if self.owned:
            rt.dq_ref[self.owned] = 0.0
            rt.ddq_ref[self.owned] = 0.0
            if status is not Status.SUCCESS:  # hold where the arm is now
                rt.q_ref[self.owned] = rt.state.q[self.owned]

    def margins(self) -> dict[str, float]:
        return dict(self.plan.margins) if self.plan else {}


class SegmentTable:
    """A segment's reference at the control rate, sampled a chunk of :data:`CHUNK` ticks at a
    time (vectorised) as the segment reaches it: a long wait's hold (15 minutes: 900,001
    ticks) is mostly fast-forwarded, so sampling all of it up front was wasted, and a hold
    whose samples are all alike (``Trajectory.is_constant``) is sampled once. Each tick's row
    is the one sampling the whole grid at once gives, bit for bit (the interpolant is
    evaluated per time point)."""

    CHUNK = 250

    def __init__(self, trajectory: Any, dt: float) -> None:
        self.trajectory = trajectory
        self.grid = np.arange(0.0, trajectory.duration + dt, dt)
        self._start = -1
        self._rows: tuple[np.ndarray, np.ndarray, np.ndarray] = (np.zeros((0, 0)),) * 3
        self._last = 0 if getattr(trajectory, "is_constant", False) else self.grid.size - 1
        """The last tick sampled: every tick's row is the first one's for a constant hold."""

    def row(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, dq, ddq) at tick ``i`` of the segment (the last tick's after its end)."""
        i = min(i, self._last)
        j = i - self._start
        if self._start < 0 or not 0 <= j < self._rows[0].shape[0]:
            self._start, j = i, 0
            self._rows = self.trajectory.sample(self.grid[i : i + self.CHUNK])
        q, dq, ddq = self._rows
        return q[j], dq[j], ddq[j]


def all_joints() -> tuple[int, ...]:
    """Indices of every joint of the robot (description order; the description is cached)."""
    from yori.robot.description import load_description

    return tuple(range(len(load_description().joint_names)))


RELOCATE_TOLERANCE = 0.01
"""How far (m) food about to be grasped may be seen from where the belief has it before the
grasp is planned afresh at where it is."""


def _relocate_food(rt: Runtime, node: PlanNode) -> bool:
    """Before grasping food, look where it is (in the simulation: the body's centre of mass;
    food poured or tossed slides and tumbles where the belief cannot follow it) and move the
    belief there when it is more than :data:`RELOCATE_TOLERANCE` off. True when it moved.
    Hardware has no such view: the belief stands."""
    cell = rt.cell
    name = node.params.picks_up() if isinstance(node, SkillCall) else None
    if cell is None or name is None:
        return False
    spec = rt.ctx.layout.objects().get(name)
    if spec is None or spec.type != "food" or name not in cell.objects:
        return False
    seen = cell.object_centre(name)
    if float(np.linalg.norm(seen - rt.ctx.centre(name))) <= RELOCATE_TOLERANCE:
        return False
    rt.ctx.relocate(name, seen)
    return True


def _starts_at(plan: SkillPlan, q: np.ndarray, joints: list[int], tol: float = 1e-6) -> bool:
    """Whether ``plan`` was planned from configuration ``q`` on the ``joints`` it moves (the
    other arm of a parallel block may be anywhere: its branch answers for it)."""
    first = next((s.trajectory for s in plan.segments if s.trajectory is not None), None)
    if first is None or not joints:
        return True
    return bool(np.max(np.abs(first.q[0][joints] - q[joints])) < tol)


def _arms(node: PlanNode) -> tuple[str, ...]:
    """The arms a node drives (a skill's own, or every arm below a sequence/parallel)."""
    if isinstance(node, SkillCall):
        return tuple(node.arms)
    return tuple(sorted(node.total_claims().arms))


def hold_all(rt: Runtime) -> None:
    """Reference = the measured configuration, at rest (cancel / safe hold)."""
    rt.q_ref[:] = rt.state.q
    rt.dq_ref[:] = np.zeros_like(rt.dq_ref)
    rt.ddq_ref[:] = np.zeros_like(rt.ddq_ref)
