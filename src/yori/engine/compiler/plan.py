"""The compiled plan: a frozen tree of skill calls the checks and the executor consume.

::

    Plan
     └── root: Sequence
          ├── SkillCall(skill="appliance", params=ApplianceParams(...), pos=recipe.yaml:12:5)
          ├── Parallel(branches=(("left", Sequence(...)), ("right", Sequence(...))))
          └── Sequence(origin="fetch_basket")      # a ``use:`` expanded in place

Semantics (documented in docs/recipes.md):

* ``Sequence``: children in order; fails at the first failing child.
* ``Parallel``: one branch per arm, started together; succeeds when every branch succeeds.
  The first failure cancels the sibling branches (their arms go to a safe state) and fails
  the parallel step.
* ``StepPolicy`` on any node: ``timeout`` per attempt, ``retry`` extra attempts, then
  ``on_failure`` recovery steps; after recovery the failure still propagates.

Every node keeps ``pos`` (file:line:col of its step) and ``via`` (the ``use:`` sites it was
expanded from, outermost first), so any later check can point at the source.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from yori.schemas.diagnostics import Position
from yori.schemas.world import WorldIndex
from yori.skills.params.base import Claims, SkillParams

__all__ = ["Parallel", "Plan", "PlanNode", "Policy", "Sequence", "SkillCall"]


def _empty() -> Mapping[str, Any]:
    return MappingProxyType({})


@dataclass(frozen=True, kw_only=True)
class Policy:
    """Retry / timeout / on_failure of one node (SI seconds)."""

    retry: int = 0
    timeout: float | None = None
    on_failure: Sequence | None = None
    after: tuple[str, ...] = ()
    """Names of earlier top-level steps whose result this top-level step needs (scheduling)."""
    hold_max: float | None = None
    """Most seconds this top-level step's result may wait for the dish's next step (scheduling)."""


@dataclass(frozen=True, kw_only=True)
class PlanNode:
    """Common fields of every plan node."""

    label: str
    pos: Position
    via: tuple[Position, ...] = ()
    policy: Policy = field(default_factory=Policy)

    def children(self) -> tuple[PlanNode, ...]:
        return ()

    def walk(self) -> Iterator[PlanNode]:
        """This node and every node below it (depth first, including on_failure steps)."""
        yield self
        for child in self.children():
            yield from child.walk()
        if self.policy.on_failure is not None:
            yield from self.policy.on_failure.walk()

    def skill_calls(self) -> Iterator[SkillCall]:
        for node in self.walk():
            if isinstance(node, SkillCall):
                yield node

    def first_call(self) -> SkillCall | None:
        """The first skill call this node runs."""
        return next(self.skill_calls(), None)

    def total_claims(self) -> Claims:
        """Union of the claims of every skill call below (on_failure included)."""
        parts = [c.claims for c in self.skill_calls()]
        return Claims(
            arms=frozenset().union(*(c.arms for c in parts)),
            tools=frozenset().union(*(c.tools for c in parts)),
            appliances=frozenset().union(*(c.appliances for c in parts)),
            objects=frozenset().union(*(c.objects for c in parts)),
        )


@dataclass(frozen=True, kw_only=True)
class SkillCall(PlanNode):
    """One skill invocation with validated, world-bound parameters.

    ``field_pos`` maps each parameter key written in the file to its position.
    """

    skill: str
    params: SkillParams
    arms: tuple[str, ...]
    claims: Claims
    field_pos: Mapping[str, Position] = field(default_factory=_empty)

    def position_of(self, key: str | int | None) -> Position:
        """Where parameter ``key`` is written (the step itself if unknown)."""
        if key is None:
            return self.pos
        return self.field_pos.get(str(key), self.pos)


@dataclass(frozen=True, kw_only=True)
class Sequence(PlanNode):
    """Children run in order. ``origin`` names the motion a ``use:`` expanded."""

    steps: tuple[PlanNode, ...] = ()
    origin: str | None = None
    args: Mapping[str, Any] = field(default_factory=_empty)

    def children(self) -> tuple[PlanNode, ...]:
        return self.steps


@dataclass(frozen=True, kw_only=True)
class Parallel(PlanNode):
    """One :class:`Sequence` per arm, run at the same time; all must succeed."""

    branches: tuple[tuple[str, Sequence], ...] = ()
    keep_waist: bool = False
    """``waist: keep``: the block works from the waist angle it starts at (no turn to face the
    branches' first places)."""
    waist_angle: float | None = None
    """``waist: <angle>`` (rad): the block turns the waist to this angle; None: the planner
    chooses it (or keeps it, with ``keep_waist``)."""

    def children(self) -> tuple[PlanNode, ...]:
        return tuple(seq for _arm, seq in self.branches)


@dataclass(frozen=True)
class Plan:
    """A compiled recipe (or motion, when validated on its own)."""

    name: str
    kind: str
    source: str
    root: Sequence
    world: WorldIndex
    kitchen: str | None = None
    robot: str | None = None
    params: Mapping[str, Any] = field(default_factory=_empty)
    files: tuple[str, ...] = ()
    timing: str | None = None
    """The recipe's ``timing:`` (the default law of its steps; None: minimum jerk)."""

    def skill_calls(self) -> Iterator[SkillCall]:
        return self.root.skill_calls()
