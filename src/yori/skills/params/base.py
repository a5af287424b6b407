"""The base of every skill's parameter model: :class:`SkillParams`, references and claims.

A parameter model is a frozen pydantic model (``extra="forbid"``). Fields that name something in
the kitchen are annotated with :class:`Ref` (``FrameRef``, ``ObjectRef``, ``ToolRef``,
``HoldableRef``, ``ApplianceRef``), so reference checks and resource claims are generic: a
third-party skill gets them for free. Three hooks, all pure:

* :meth:`SkillParams.arms` -- the arms the call drives (default: the ``arm`` field),
* :meth:`SkillParams.claims` -- the resources it holds while it runs (arms, tools, appliances,
  objects), used to reject conflicting parallel branches,
* :meth:`SkillParams.bind` -- check the references against a :class:`WorldIndex` and return the
  params with world-derived defaults filled in (SI appliance args, payload masses),
* :meth:`SkillParams.apply` -- what the call does to what each arm holds (tool-state checks).
"""

from __future__ import annotations

import typing
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

from yori.exceptions import closest
from yori.schemas.timing import TIMING_DESCRIPTION, TimingLaw
from yori.schemas.world import WorldIndex
from yori.skills.params.hands import Hands

__all__ = [
    "PLACE_FIELDS",
    "ApplianceRef",
    "Arm",
    "Claims",
    "FrameRef",
    "HoldableRef",
    "ObjectRef",
    "Placement",
    "Problem",
    "Ref",
    "SkillParams",
    "StateError",
    "TargetRef",
    "TimedParams",
    "ToolRef",
]

Arm = Literal["left", "right"]


@dataclass(frozen=True)
class Ref:
    """Field metadata: the value names a ``kind`` of kitchen thing."""

    kind: Literal["frame", "object", "tool", "holdable", "appliance", "target"]


FrameRef = Annotated[str, Ref("frame")]
ObjectRef = Annotated[str, Ref("object")]
ToolRef = Annotated[str, Ref("tool")]
HoldableRef = Annotated[str, Ref("holdable")]
ApplianceRef = Annotated[str, Ref("appliance")]
TargetRef = Annotated[str, Ref("target")]
"""A frame, or an object/tool (meaning: above where it is now)."""

_REF_CODES = {
    "frame": "R001",
    "object": "R002",
    "holdable": "R002",
    "tool": "R003",
    "appliance": "R004",
    "target": "R001",
}
_REF_WORDS = {"holdable": "object or tool", "target": "frame, object or tool"}


@dataclass(frozen=True)
class Placement:
    """Where a call leaves an object, for the physics check (``let_go``: released there, so
    food may settle into a container; otherwise carried there and still held)."""

    object: str
    target: str | None
    let_go: bool


PLACE_FIELDS: tuple[str, ...] = (
    "at",
    "to",
    "into",
    "catch_zone",
    "pan",
    "dispenser",
    "object",
    "tool",
)
"""Default order in which :meth:`SkillParams.places` reads a call's reference fields: where it
goes before what it handles."""


@dataclass(frozen=True)
class Problem:
    """A problem inside a params model: ``field`` is the key path below the skill key."""

    field: tuple[str | int, ...]
    code: str
    message: str


@dataclass(frozen=True)
class Claims:
    """Resources a skill call holds exclusively while it runs."""

    arms: frozenset[str] = frozenset()
    tools: frozenset[str] = frozenset()
    appliances: frozenset[str] = frozenset()
    objects: frozenset[str] = frozenset()

    def items(self) -> Iterator[tuple[str, str]]:
        """``(kind, name)`` for every claimed resource."""
        for kind in ("arms", "tools", "appliances", "objects"):
            for name in sorted(getattr(self, kind)):
                yield kind[:-1], name


class StateError(Exception):
    """Raised by :meth:`SkillParams.apply` when the call does not fit what the arms hold."""

    def __init__(self, message: str, field: tuple[str | int, ...] = ()) -> None:
        super().__init__(message)
        self.field = field


def _ref_kind(annotation: Any) -> tuple[str | None, bool]:
    """``(ref kind, is_list)`` of a field annotation."""
    for meta in getattr(annotation, "__metadata__", ()):
        if isinstance(meta, Ref):
            return meta.kind, False
    for arg in typing.get_args(annotation):
        kind, is_list = _ref_kind(arg)
        if kind is not None:
            origin = typing.get_origin(annotation)
            return kind, is_list or origin in (list, tuple)
    return None, False


class SkillParams(BaseModel):
    """Base of every skill parameter model (frozen, ``extra="forbid"``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    skill_name: ClassVar[str] = ""

    @classmethod
    def ref_fields(cls) -> dict[str, tuple[str, bool]]:
        """``field name -> (ref kind, is_list)`` for every reference field."""
        out: dict[str, tuple[str, bool]] = {}
        for name, info in cls.model_fields.items():
            for meta in info.metadata:
                if isinstance(meta, Ref):
                    out[name] = (meta.kind, False)
            if name not in out:
                kind, is_list = _ref_kind(info.annotation)
                if kind is not None:
                    out[name] = (kind, is_list)
        return out

    def references(self) -> Iterator[tuple[tuple[str | int, ...], str, str]]:
        """``(field path, kind, name)`` for every name this call refers to."""
        for name, (kind, is_list) in self.ref_fields().items():
            value = getattr(self, name)
            if value is None or (kind == "tool" and value == "none"):
                continue
            if is_list:
                for index, item in enumerate(value):
                    yield (name, index), kind, item
            else:
                yield (name,), kind, value

    def arms(self) -> tuple[str, ...]:
        """The arms this call drives (default: the ``arm`` field when set)."""
        arm = getattr(self, "arm", None)
        return (arm,) if arm else ()

    def claims(self) -> Claims:
        """Exclusive resources: the arms plus every tool, appliance and object referred to."""
        groups: dict[str, set[str]] = {"tool": set(), "appliance": set(), "object": set()}
        for _path, kind, name in self.references():
            if kind in ("frame", "target"):
                continue
            groups["object" if kind == "holdable" else kind].add(name)
        return Claims(
            arms=frozenset(self.arms()),
            tools=frozenset(groups["tool"]),
            appliances=frozenset(groups["appliance"]),
            objects=frozenset(groups["object"]),
        )

    def bind(self, world: WorldIndex) -> tuple[SkillParams, list[Problem]]:
        """Check references against ``world``; return (params with defaults filled, problems)."""
        problems: list[Problem] = []
        for path, kind, name in self.references():
            valid = world.names(kind)
            if name not in valid:
                hint = closest(name, valid)
                did = f" (did you mean {hint!r}?)" if hint else ""
                shown = sorted(valid)
                listing = ", ".join(shown[:12]) + (", ..." if len(shown) > 12 else "")
                problems.append(
                    Problem(
                        path,
                        _REF_CODES[kind],
                        f"unknown {_REF_WORDS.get(kind, kind)} {name!r}{did}; "
                        f"valid: {listing or '(none in this kitchen)'}",
                    )
                )
        return self, problems

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        """What each arm holds after this call; raise :class:`StateError` if it cannot run."""
        del world
        return hands

    # -- facts the engine asks of a call (hooks with defaults; a skill overrides what differs) --

    def places(self) -> tuple[str, ...]:
        """Frames, objects, tools or appliances the call works at, first the one it goes to
        first (the waist turn faces it). Default: the values of the fields named in
        :data:`PLACE_FIELDS`, in that order; a skill whose places live in other fields
        overrides this."""
        out: list[str] = []
        for field in PLACE_FIELDS:
            value = getattr(self, field, None)
            if isinstance(value, str) and value != "none":
                out.append(value)
        return tuple(out)

    def picks_up(self) -> str | None:
        """The object the call closes the gripper on (looked at before the call plans, and
        its pose checked when the waist is chosen for it). Default: none."""
        return None

    def placement(self) -> Placement | None:
        """Where the call leaves an object, judged by the physics level. Default: nowhere."""
        return None

    def appliance_command(self) -> tuple[str, str, dict[str, Any]] | None:
        """``(device, command, args)`` when the call commands an appliance (its final state is
        judged by the physics level). Default: none."""
        return None

    def summary(self) -> str:
        """One line for plan displays, e.g. ``transport left fry_basket -> deep_fryer.mount``."""
        fields = ", ".join(f"{k}={v}" for k, v in self.model_dump(exclude_none=True).items())
        return f"{self.skill_name}({fields})"


class TimedParams(SkillParams):
    """The params of a skill that moves an arm: they may choose the timing law of its motions
    (``timing:``; unset: the recipe's, else minimum jerk)."""

    timing: TimingLaw | None = Field(
        default=None, description=TIMING_DESCRIPTION + " Unset: the recipe's timing."
    )
