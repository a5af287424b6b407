"""What skills see: :class:`PlanContext` (pure planning) and :class:`Runtime` (a running cell).

``PlanContext`` binds the joint planner to the cell's geometry (:mod:`yori.world.geometry`), the
food model (:mod:`yori.world.food`), the carried loads (:mod:`yori.world.loads`) and the belief
(:class:`yori.world.state.WorldState`), and adds IK reaches in world coordinates.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import NoSolutionFound
from yori.planning.joint_planner import JointPlanner, ToolTarget
from yori.planning.timing_law import DEFAULT_LAW, check_law
from yori.world.food import FoodModel
from yori.world.geometry import tool_rotation
from yori.world.loads import CarriedLoads
from yori.world.state import Held, WorldState

if TYPE_CHECKING:
    from yori.hardware.backend import Backend, JointState, SimulatedCell
    from yori.kitchen.layout import KitchenLayout
    from yori.planning.clear_goal import GoalCheck
    from yori.skills.base import Action, ControlMode, SkillPlan
    from yori.world.loads import Payload

__all__ = ["Held", "PlanContext", "Runtime", "WorldState", "tool_rotation"]

FloatArray = NDArray[np.float64]
APPROACH_CLEARANCE = 0.10
"""Pre-grasp / retreat distance along the approach direction, m."""
LIFT = 0.06
"""Lift after a grasp and descent before a release, m."""
RECENTRE_STEPS = 3
RECENTRE_TOLERANCE = 0.005
"""How far (m) a held load's centre may end from where it was asked for (relaxed poses)."""
CLEAR_OF = (None, "all", "robot")
"""What a reach's goal must be clear of (:meth:`PlanContext.reach`)."""
AXIS_HOPELESS = np.radians(5.0)
"""Tool-axis error (rad) of the best position-exact IK past which the exact tool axis is not
tried (it needs 0.6 deg)."""


@dataclass
class PlanContext(FoodModel, CarriedLoads):
    """Everything a skill needs to plan (pure: no backend)."""

    planner: JointPlanner
    layout: KitchenLayout
    state: WorldState
    with_waist: bool = True
    other_idle: bool = True
    """Whether the other arm holds still while this step moves (a step outside a ``parallel``
    block, or in a block with one branch): its motions then count against that arm too; in a
    block with two branches each branch answers for its own arm, and the two are checked
    against each other in time (the kinematic level's K003)."""
    speed: float = 0.5
    collisions: Any = None
    """A :class:`~yori.world.collision.CollisionChecker` (None: no collision checks)."""
    timing: str = DEFAULT_LAW
    """The recipe's timing law (``timing:`` at its top level): what a step without its own
    ``timing:`` is timed by (:mod:`yori.planning.timing_law`)."""
    _models: dict[tuple[Any, ...], Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # this context's own view of the planner (shared IK memo): its law, its loads; a copy
        # of a context (a skill's trial, ``dataclasses.replace``) keeps the law in effect
        law = self.timing if self.planner.dynamics is None else self.planner.law
        self.planner = self.planner.bind(law, self.loaded_model, self.loose_load)

    def loaded_model(self) -> Any:
        """The robot model carrying what the arms hold now (full mass properties), for the
        torque limits of the timing laws."""
        from yori.world.loads import Loads, loaded_model, payload

        loads = {arm: payload(self.load_properties(arm)) for arm in self.state.held}
        key = tuple(sorted(loads.items()))
        if key not in self._models:
            self._models[key] = loaded_model(self.planner.robot, Loads(loads))
        return self._models[key]

    def loose_load(self) -> Any:
        """The food lying loose on what the arms hold now (:meth:`loose`) as points fixed at
        the tool points, with the acceleration each may be given (None: none)."""
        from yori.planning.toppra_grid import LooseLoad

        loose = self.loose()
        found = [
            (f"{arm}_tcp", (h.tcp_T_object @ self.state.inside[name][1])[:3, 3], loose[name])
            for arm, h in sorted(self.state.held.items())
            for name in self.state.contents(h.name)
            if name in loose
        ]
        if not found:
            return None
        frames, points, allowed = zip(*found, strict=True)
        return LooseLoad(tuple(frames), np.array(points), np.array(allowed, dtype=float))

    @contextmanager
    def timed(self, law: str | None) -> Iterator[None]:
        """Plan with ``law`` (a step's ``timing:``; None: the recipe's) inside the block."""
        before = self.planner.law
        self.planner.law = check_law(law or self.timing)
        try:
            yield
        finally:
            self.planner.law = before

    @property
    def robot(self) -> Any:
        return self.planner.robot

    def target(
        self, world_T_tcp: FloatArray, label: str, full_pose: bool = True, axis_weight: float = 1.0
    ) -> ToolTarget:
        """A planner target (body frame) from a world tool-point pose."""
        T = self.to_body(world_T_tcp)
        rotation = T[:3, :3].copy() if full_pose else None
        return ToolTarget(T[:3, 3].copy(), T[:3, 2].copy(), label, rotation, axis_weight)

    def reach(
        self,
        arm: str,
        world_T_tcp: FloatArray,
        label: str,
        q_from: FloatArray,
        recentre: bool = False,
        ignore: tuple[str, ...] = (),
        clear_of: str | None = None,
    ) -> FloatArray:
        """IK for a world tool-point pose, relaxing orientation only as far as needed.

        Full pose first (6 constraints: needs the waist), then position + tool axis (what a 5-DoF
        arm can honour when the axis lies in its plane), then the position exactly with the tool
        axis turned as close to the requested one as the arm allows (task priority).
        ``recentre``: a relaxed pose puts the held load's centre (not the tool point) where the
        full pose would have (see :meth:`_recentre`): pouring over a plate, say.

        ``clear_of``: the goal must be clear of collisions for a motion from ``self.state``
        (:func:`~yori.skills.goal_clearance.goal_check`): ``"all"`` (a stiff motion: the robot
        and the cell but the ``ignore`` bodies it is meant to come close to) or ``"robot"`` (a
        compliant one: the robot's own pairs); a goal in contact gives way to the next
        candidate, and to the next relaxation when none is clear. None: not checked (a goal
        asked for its own sake, a grasp pose say).
        """
        return self.reach_relaxed(
            arm, world_T_tcp, label, q_from, recentre, ignore=ignore, clear_of=clear_of
        )[0]

    def reach_relaxed(
        self,
        arm: str,
        world_T_tcp: FloatArray,
        label: str,
        q_from: FloatArray,
        recentre: bool = False,
        relaxed: int = 0,
        ignore: tuple[str, ...] = (),
        clear_of: str | None = None,
    ) -> tuple[FloatArray, int]:
        """:meth:`reach`, and how far it relaxed the orientation (0: full pose, 1: position +
        tool axis, 2: the axis as close as the arm allows). ``relaxed``: start there (a
        sequence of nearby targets, as a pour's aiming steps, skips the attempts that failed
        for the first of them: each failing IK burns all its restarts). When every attempt
        fails and one of them found only goals in collision, that is the error raised."""
        from yori.exceptions import NoSolutionFound
        from yori.planning.clear_goal import BlockedGoal
        from yori.skills.goal_clearance import goal_check

        attempts = [(True, 1.0), (False, 1.0), (False, 0.5)]
        first = 0 if self.with_waist else 1
        error: NoSolutionFound | None = None
        if clear_of not in CLEAR_OF:
            raise ValueError(f"clear_of must be one of {CLEAR_OF}, got {clear_of!r}")
        clear = None if clear_of is None else goal_check(self, arm, ignore, clear_of == "robot")
        for level in range(max(first, relaxed), len(attempts)):
            full, weight = attempts[level]
            try:
                if level == 1 and self._axis_hopeless(arm, world_T_tcp, label, q_from):
                    continue
                target = self.target(world_T_tcp, label, full, weight)
                q = self.planner.reach(arm, target, q_from, self.with_waist, clear=clear).q
                if full or not recentre:
                    return q, level
                return self._recentre(arm, world_T_tcp, label, q, weight, clear), level
            except NoSolutionFound as exc:
                if isinstance(exc, BlockedGoal) and clear is not None:
                    clear = replace(clear, thorough=True)  # the relaxed target, anywhere
                if not isinstance(error, BlockedGoal):
                    error = exc
        if error is None:  # pragma: no cover - attempts is never empty
            raise NoSolutionFound(f"{arm} arm: no IK attempt for {label}")
        raise error

    def _axis_hopeless(
        self, arm: str, world_T_tcp: FloatArray, label: str, q_from: FloatArray
    ) -> bool:
        """Whether the tool axis is out of the question at this position: the best axis the
        arm takes with the position met (the next attempt's IK, remembered by the planner) is
        off by more than :data:`AXIS_HOPELESS`. Most targets of a 5-DoF arm are such, and an
        IK that fails burns all its restarts."""
        from yori.exceptions import NoSolutionFound

        try:
            target = self.target(world_T_tcp, label, False, 0.5)
            best = self.planner.reach(arm, target, q_from, self.with_waist)
        except NoSolutionFound:
            return False  # its refinement lost the position: the exact axis may still do
        return best.axis_error > AXIS_HOPELESS

    def _recentre(
        self,
        arm: str,
        world_T_tcp: FloatArray,
        label: str,
        q: FloatArray,
        weight: float,
        clear: GoalCheck | None = None,
    ) -> FloatArray:
        """With the orientation relaxed, the tool point is where asked but a held load (0.2 m
        out for a basket) swings with the orientation the arm could take: move the tool point
        so the load's centre is where the full pose would have put it (a few fixed-point steps)."""
        from yori.exceptions import NoSolutionFound

        held = self.state.held.get(arm)
        if held is None:
            return q
        spec = self.layout.body(held.name)
        height = float(spec.size[2]) if spec is not None else 0.0
        centre = held.tcp_T_object @ np.array([0.0, 0.0, height / 2.0, 1.0])
        goal = (world_T_tcp @ centre)[:3]
        best = q
        for _ in range(RECENTRE_STEPS):
            T = self.tcp(arm, best)
            miss = goal - (T @ centre)[:3]
            if float(np.linalg.norm(miss)) < RECENTRE_TOLERANCE:
                break
            aim = world_T_tcp.copy()
            aim[:3, 3] = T[:3, 3] + miss
            try:
                target = self.target(aim, label, False, weight)
                best = self.planner.reach(arm, target, best, self.with_waist, clear=clear).q
            except NoSolutionFound:
                break
        return best


@dataclass
class Runtime:
    """A running cell: the backend, the belief, the per-tick reference and control modes."""

    backend: Backend
    ctx: PlanContext
    state: JointState
    q_ref: FloatArray
    dq_ref: FloatArray
    ddq_ref: FloatArray
    modes: dict[str, ControlMode]
    appliances: Any = None
    events: Callable[..., None] | None = None
    t: float = 0.0
    act: Callable[[Action], None] | None = None
    """Carries out a segment action (set by the executor)."""
    validated: dict[Any, tuple[SkillPlan, WorldState, WorldState | None]] = field(
        default_factory=dict
    )
    """Plans the checks validated, by call, with the belief after and before each (the
    executor runs a validated plan as it is when the robot is where it was planned from, and
    applies its effect, ``before -> after``, to the belief it has then)."""
    payloads: dict[str, Payload] = field(default_factory=dict)
    """What each arm carries now (the controller's model)."""
    stop: str | None = None
    """Why the run must stop at the end of this tick (an appliance fault, a throw without a
    simulation); None while all is well."""
    tracked: FloatArray | None = None
    """The reference the stiff controller tracked this tick (compliant joints excluded)."""
    catch_closest: dict[str, float] = field(default_factory=dict)
    """Closest approach (m) of each thrown body to the catching gripper so far."""
    caught: list[str] = field(default_factory=list)
    """Bodies caught and still held."""

    @property
    def cell(self) -> SimulatedCell | None:
        """The simulated cell behind the backend (MuJoCo, or an emulated BEAR backend's
        plant); None on real hardware."""
        return self.backend.cell()

    def perform(self, action: Action) -> None:
        """Carry out a segment action through the executor."""
        if self.act is None:
            raise RuntimeError("Runtime.act is not set: only an executor performs actions")
        self.act(action)

    def emit(self, kind: str, **fields: Any) -> None:
        if self.events is not None:
            self.events(kind, t=self.t, **fields)
