"""Build a runnable cell from a recipe: plan, kitchen, robot, planner, backend, appliances.

``Cell.from_recipe(path)`` compiles the recipe (exit 2 on invalid input), loads its kitchen
layout, and prepares the joint planner and the initial world. ``predict()`` plans every skill
in order against that belief without a backend (what the kinematic and dynamic checks need);
``execute()`` runs the plan on the MuJoCo kitchen (or any backend).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from yori.engine.compiler.plan import Parallel, Plan, PlanNode, Sequence, SkillCall
from yori.exceptions import InfeasibleError, InternalError, YoriError
from yori.planning.joint_planner import JointPlanner
from yori.planning.limits import JointLimits
from yori.planning.timing_law import DEFAULT_LAW
from yori.robot.model import RobotModel
from yori.skills.base import Skill, SkillPlan
from yori.skills.context import PlanContext, WorldState

__all__ = ["Cell", "PredictedStep", "SkippedStep", "make_skill"]


def make_skill(call: SkillCall) -> Skill:
    """The skill object of a plan node, from the one skill registry (built-ins and plugins)."""
    from yori.skills.registry import REGISTRY

    cls = REGISTRY.implementation(call.skill)
    return cls(call.params)  # type: ignore[no-any-return]


class SkippedStep(InfeasibleError):
    """A step not planned because an earlier step it depends on failed."""

    def __init__(self, cause: SkillCall) -> None:
        self.cause = cause
        super().__init__(
            f"skipped: follows the failure of step {cause.label!r} ({cause.pos}), "
            "whose result it needs"
        )


def _resources(call: SkillCall) -> tuple[str, ...]:
    """What a call needs from the steps before it: its arms, tools and objects."""
    return tuple(f"{kind}:{name}" for kind, name in call.claims.items() if kind != "appliance")


@dataclass(frozen=True)
class PredictedStep:
    """One skill call planned against the predicted belief."""

    call: SkillCall
    plan: SkillPlan | None
    error: YoriError | None
    key: Any = None
    """Identifies the call for the executor (the same node at run time)."""
    after: WorldState | None = None
    """The belief after this call (what the executor adopts when it runs this very plan)."""
    before: WorldState | None = None
    """The belief the call was planned from: ``before -> after`` is the call's own effect,
    which the executor applies to the belief it has when the call runs (in a ``parallel``
    block the other branch's steps have run meanwhile, or not yet)."""


class Cell:
    """A recipe bound to its kitchen and the robot (cheap to plan with, no backend)."""

    def __init__(self, plan: Plan, layout: Any, recipe: Path) -> None:
        self.plan = plan
        self.layout = layout
        self.recipe = recipe
        self.robot = RobotModel.load()
        self.limits = JointLimits.from_description()
        self.planner = JointPlanner(self.robot, self.limits)
        self._collisions: Any = None

    @classmethod
    def from_recipe(cls, path: str | Path) -> Cell:
        from yori.engine.compiler.compile import compile_or_raise

        return cls.from_plan(compile_or_raise(Path(path)), path)

    @classmethod
    def from_plan(cls, plan: Plan, path: str | Path) -> Cell:
        """The cell of an already compiled recipe ``plan`` (read from ``path``)."""
        from yori.schemas.search_path import SearchPath

        recipe = Path(path)
        kitchen = SearchPath.for_file(recipe).resolve(plan.kitchen or "kitchens/yori_cell.yaml")
        return cls(plan, _layout(Path(kitchen)), recipe)

    # belief ----------------------------------------------------------------------------------
    def initial_state(self) -> WorldState:
        poses = {
            name: self.layout.body_pose(name)
            for name in (*self.layout.tools(), *self.layout.objects())
        }
        return WorldState(q=np.zeros(self.robot.nq), poses=poses)

    def context(self, state: WorldState | None = None) -> PlanContext:
        return PlanContext(
            self.planner,
            self.layout,
            state or self.initial_state(),
            collisions=self.collisions(),
            timing=self.plan.timing or DEFAULT_LAW,
        )

    def collisions(self) -> Any:
        """The plan-time collision checker of this kitchen (built once; None without MuJoCo)."""
        if self._collisions is None:
            from yori.exceptions import MissingExtraError

            try:
                self._collisions = _checker(self.scene(), self.robot.joint_names)
            except MissingExtraError:
                return None
        return self._collisions

    # prediction ------------------------------------------------------------------------------
    def predict(
        self, on_step: Callable[[int, int, str], None] | None = None
    ) -> list[PredictedStep]:
        """Plan every skill in order (parallel branches one after the other: their joints are
        disjoint, so the result is the same as planning them together).

        A step that fails leaves the belief as it was before it; a later step that needs what
        the failed one would have done (it shares an arm, tool or object with it) is not planned
        but reported as :class:`SkippedStep` naming the failed step -- its own failure would be a
        knock-on effect, not a new problem. An exception that is not a :class:`YoriError` is a
        bug: it becomes an :class:`~yori.exceptions.InternalError` (exit 1), never "infeasible".
        ``on_step(index, count, label)``: called before each step is planned (progress)."""
        ctx = self.context()
        out: list[PredictedStep] = []
        blocked: dict[str, SkillCall] = {}
        """Resource (``kind:name``) -> the failed call whose result it was waiting for."""
        calls = list(_calls(self.plan.root, False))
        for index, (call, in_parallel, given, alone) in enumerate(calls):
            if on_step is not None:
                on_step(index, len(calls), call.label)
            needs = _resources(call)
            cause = next((blocked[r] for r in needs if r in blocked), None)
            if cause is not None:
                out.append(PredictedStep(call, None, SkippedStep(cause)))
                blocked.update(dict.fromkeys(needs, cause))
                continue
            ctx.with_waist, ctx.other_idle = not in_parallel, alone
            try:
                skill = given or make_skill(call)
                before = ctx.state
                plan, ctx.state = skill.plan_from(ctx, ctx.state)
                key = ("turn", id(given.block)) if given is not None else id(call)  # type: ignore[attr-defined]
                out.append(PredictedStep(call, plan, None, key, ctx.state, before))
                continue
            except YoriError as exc:
                error: YoriError = exc
            except Exception as exc:  # a bug: surface it as one (exit 1), not as infeasible
                error = InternalError(f"planning step {call.label!r} ({call.skill})", exc)
            out.append(PredictedStep(call, None, error))
            blocked.update(dict.fromkeys(needs, call))
        return out

    # execution -------------------------------------------------------------------------------
    def scene(self) -> Path:
        """The MJCF scene of this kitchen (the shipped one for the default layout)."""
        from yori.kitchen import paths
        from yori.kitchen.mjcf import write_scene
        from yori.robot.paths import model_dir

        if self.layout.name == "yori_cell":
            return paths.scene_path()
        out = Path(tempfile.mkdtemp(prefix="yori-scene-"))
        return write_scene(self.layout, out, model_dir() / "robot.xml")[1]

    def execute(
        self,
        backend: Any = None,
        *,
        log: Any = None,
        realtime: bool = False,
        fast_forward: bool = True,
        observers: tuple[Callable[[Any], None], ...] = (),
        estimate: float | None = None,
        progress: Callable[[str], None] | None = None,
        predicted: list[PredictedStep] | None = None,
    ) -> Any:
        """Run the plan; returns :class:`~yori.engine.runtime.executor.ExecutionResult`."""
        from yori.engine.runtime.executor import ExecutionOptions, Executor
        from yori.world.appliances import CellAppliances

        if backend is None:
            from yori.hardware.sim import MujocoBackend, SimOptions

            backend = MujocoBackend(SimOptions(scene=self.scene()))
        backend.connect()
        try:
            # run exactly the plans the checks validated (each is used when the run reaches its
            # step from the configuration it was planned from; otherwise -- a retry, a recovery
            # -- the step plans afresh from where the robot is)
            validated = {
                s.key: (s.plan, s.after, s.before) for s in (predicted or ()) if s.plan is not None
            }
            options = ExecutionOptions(
                realtime=realtime,
                fast_forward=fast_forward,
                estimate=estimate,
                progress=progress,
                observers=observers,
            )
            executor = Executor(
                self.plan.root,
                self.context(),
                backend,
                make_skill,
                options,
                appliances=CellAppliances(self.layout),
                log=log,
                validated=validated,
            )
            return executor.run()
        finally:
            backend.close()


_LAYOUTS: dict[tuple[str, int], Any] = {}
_CHECKERS: dict[tuple[str, int, tuple[str, ...]], Any] = {}


def _layout(path: Path) -> Any:
    """The kitchen layout at ``path``, parsed once per process and file version (layouts are
    immutable): validating several recipes of one kitchen reads it once."""
    from yori.kitchen import load_layout

    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key not in _LAYOUTS:
        if len(_LAYOUTS) >= 8:
            _LAYOUTS.clear()
        _LAYOUTS[key] = load_layout(path)
    return _LAYOUTS[key]


def _checker(scene: Path, joints: tuple[str, ...]) -> Any:
    """A collision checker of ``scene``, loaded once per process and file version and shared by
    the cells of that kitchen: each cell gets it reset to the scene's initial state, exactly as
    a fresh one (loading the MuJoCo model is most of its cost)."""
    from yori.world.collision import CollisionChecker

    key = (str(scene.resolve()), scene.stat().st_mtime_ns, tuple(joints))
    checker = _CHECKERS.get(key)
    if checker is None:
        if len(_CHECKERS) >= 4:
            _CHECKERS.clear()
        checker = _CHECKERS[key] = CollisionChecker(scene, joints)
    else:
        checker.reset()
    return checker


def _calls(
    node: PlanNode, in_parallel: bool, alone: bool = True
) -> Iterator[tuple[SkillCall, bool, Skill | None, bool]]:
    """Every skill call in execution order, with the waist turn the executor adds before each
    parallel block (its skill object given; ``None`` = build from the call), and whether the
    other arm holds still meanwhile (``alone``: outside a block, or a block's one branch)."""
    if isinstance(node, SkillCall):
        yield node, in_parallel, None, alone
    elif isinstance(node, Parallel):
        from yori.engine.runtime.composites import turn_call
        from yori.engine.runtime.waist_turn import WaistTurn

        yield turn_call(node), False, WaistTurn(node), True
        for _arm, seq in node.branches:
            yield from _calls(seq, True, len(node.branches) == 1)
    elif isinstance(node, Sequence):
        for child in node.steps:
            yield from _calls(child, in_parallel, alone)
