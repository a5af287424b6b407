"""What every skill is: cheap to construct, plans purely, runs as timed segments, reports values.

A skill follows the py_trees lifecycle through the executor's runner: ``__init__`` only stores
its validated parameters (no I/O, so recipes render and validate offline); :meth:`Skill.plan`
turns them into :class:`Segment` values against the robot model and the kitchen (what the
kinematic and dynamic checks inspect, and what the executor then runs); the runner ticks the
segments on a backend and reports an :class:`Outcome` (success or failure with a reason and
margins) instead of raising.

A segment is a minimum-jerk (or other) joint trajectory for the joints a step owns, the control
mode of each arm while it runs, actions at its start and end (attach/detach an object, an
appliance command, throw the receive box in simulation) and an optional condition that must
hold at its end (``check``) or that ends it early (``until``, with a timeout).
"""

from __future__ import annotations

import abc
import enum
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from yori.planning.trajectory import Trajectory

if TYPE_CHECKING:
    from yori.skills.context import PlanContext, Runtime
    from yori.skills.params.base import SkillParams
    from yori.world.state import WorldState

__all__ = [
    "Action",
    "ActionKind",
    "ControlKind",
    "ControlMode",
    "Outcome",
    "Segment",
    "Skill",
    "SkillPlan",
    "Status",
]

FloatArray = NDArray[np.float64]


class Status(enum.StrEnum):
    """py_trees-style status of a running node."""

    INVALID = "invalid"
    RUNNING = "running"
    SUCCESS = "success"
    FAILURE = "failure"


class ControlKind(enum.StrEnum):
    """How a segment controls an arm's joints."""

    STIFF = "stiff"
    """Inverse dynamics (computed torque), the waist torque split between the arms."""
    COMPLIANT = "compliant"
    """Task-space impedance with the synchronisation force (a press force fed forward)."""
    MPC = "mpc"
    """The jerk-optimised MPC (``yori.control.mpc``) over the segment's own trajectory, for
    dynamic skills (``controller: mpc`` in a step's params)."""


class ActionKind(enum.StrEnum):
    """A discrete effect at a segment boundary."""

    ATTACH = "attach"
    """Latch a body to the arm's tool point (weld in simulation; the tool changer on hardware)."""
    DETACH = "detach"
    APPLIANCE = "appliance"
    """Send a command to a kitchen module."""
    THROW = "throw"
    """Launch a free body (the receive experiment's thrower; simulation only)."""


@dataclass(frozen=True)
class ControlMode:
    """How an arm is controlled during a segment (seed 3.2: stiff transport, compliant grasp).

    ``stiff``: inverse dynamics (computed torque) with high joint gains. ``compliant``:
    impedance with the given Cartesian stiffness (N/m) at the tool point. ``mpc``: the
    jerk-optimised MPC, which looks ahead along ``preview`` (the segment's trajectory, time
    from the segment's start).
    """

    kind: ControlKind = ControlKind.STIFF
    stiffness: float = 3000.0
    press_force: float = 0.0
    """Constant downward force (N) at the tool point, e.g. the squeegee pressing on the pan."""
    against: str | None = None
    """The arm holding what the tool presses on (it takes the force at the tool point); None:
    a fixed surface. The dynamic level adds both arms' share of the press to their torques."""
    preload: float = 0.0
    """The spring's share of the contact force (N): the stiffness times how far the reference
    runs below the surface. The contact force is about ``press_force + preload``."""
    preview: Trajectory | None = field(default=None, compare=False, repr=False)
    """``mpc``: the reference the MPC's horizon looks ahead along (not part of equality)."""

    @classmethod
    def stiff(cls) -> ControlMode:
        return cls(ControlKind.STIFF)

    @classmethod
    def compliant(
        cls,
        stiffness: float = 400.0,
        press_force: float = 0.0,
        against: str | None = None,
        preload: float = 0.0,
    ) -> ControlMode:
        return cls(
            ControlKind.COMPLIANT, float(stiffness), float(press_force), against, float(preload)
        )

    @classmethod
    def mpc(cls, preview: Trajectory) -> ControlMode:
        return cls(ControlKind.MPC, preview=preview)


@dataclass(frozen=True)
class Action:
    """A discrete effect at a segment boundary."""

    kind: ActionKind
    arm: str | None = None
    target: str = ""
    command: str = ""
    args: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))


Condition = Callable[["Runtime"], bool]
Check = Callable[["Runtime"], "str | None"]


@dataclass(frozen=True)
class Segment:
    """One timed piece of a skill (see module docstring)."""

    label: str
    duration: float
    trajectory: Trajectory | None = None
    modes: Mapping[str, ControlMode] = field(default_factory=lambda: MappingProxyType({}))
    start: tuple[Action, ...] = ()
    end: tuple[Action, ...] = ()
    until: Condition | None = None
    idle: bool = False
    """Nothing moves on purpose (a wait): in simulation the executor may fast-forward it while
    every body is at rest (see :mod:`yori.engine.runtime.executor`)."""
    check: Check | None = None
    payloads: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    """Mass each arm carries during the segment (dynamic check, controller model)."""


@dataclass(frozen=True)
class SkillPlan:
    """The segments of one skill call and the configuration it ends in."""

    segments: tuple[Segment, ...]
    q_end: FloatArray
    margins: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))

    @property
    def duration(self) -> float:
        return float(sum(s.duration for s in self.segments))


@dataclass(frozen=True)
class Outcome:
    """What a node did: status, a reason on failure, margins and timings."""

    status: Status
    reason: str = ""
    started: float = 0.0
    finished: float = 0.0
    margins: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))

    @property
    def ok(self) -> bool:
        return self.status is Status.SUCCESS


class Skill(abc.ABC):
    """Base of every skill; subclasses implement :meth:`plan` only."""

    name: ClassVar[str] = ""

    def __init__(self, params: SkillParams) -> None:
        self.params = params
        self.feedback_message = ""

    @abc.abstractmethod
    def plan(self, ctx: PlanContext, q_start: FloatArray) -> SkillPlan:
        """Segments from ``q_start``; raise InfeasibleError subclasses when impossible."""

    def plan_from(self, ctx: PlanContext, world: WorldState) -> tuple[SkillPlan, WorldState]:
        """The call planned from ``world`` (its joints are where the call starts): the plan and
        the world after it. What the engine calls; ``ctx`` (the cell's geometry and the joint
        planner) is handed ``world`` while :meth:`plan` works and holds ``world`` again after,
        so a failed call leaves nothing behind."""
        ctx.state = world
        try:
            with ctx.timed(getattr(self.params, "timing", None)):  # the step's own law wins
                plan = self.plan(ctx, np.array(world.q))
            after = ctx.state.with_q(plan.q_end)
        finally:
            ctx.state = world
        return plan, after

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params.summary()})"
