"""The one skill registry: name -> parameter model, docs, claims, lazy implementation.

The validator, the JSON Schema export and the executor all read :data:`REGISTRY`::

    >>> from yori.skills.registry import REGISTRY
    >>> REGISTRY.get("toss").params.__name__
    'TossParams'

A :class:`SkillSpec` names its implementation as ``"module:Class"``; it is imported only when
:meth:`SkillRegistry.implementation` asks (the schema layer never imports planning or control).
Third-party skills register through the entry-point group ``yori.skills``: each entry point
loads a :class:`SkillSpec` (or a zero-argument callable returning one)::

    [project.entry-points."yori.skills"]
    flip = "my_pkg.flip:SPEC"
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import metadata

from yori.exceptions import InvalidInputError, UnknownNameError, YoriError
from yori.skills import params as p

__all__ = [
    "CONTROL_KEYS",
    "ENTRY_POINT_GROUP",
    "REGISTRY",
    "SkillImplementationError",
    "SkillRegistry",
    "SkillSpec",
]

ENTRY_POINT_GROUP = "yori.skills"
CONTROL_KEYS: tuple[str, ...] = ("sequence", "parallel", "use")
"""Step keys that are composition, not skills (a skill may not take these names)."""


class SkillImplementationError(YoriError):
    """A skill's implementation ``module:Class`` cannot be imported."""


@dataclass(frozen=True)
class SkillSpec:
    """One registered skill.

    ``params``: the pydantic model of its YAML mapping; ``summary``: one line for docs and
    ``--help``; ``implementation``: ``"module:Class"`` of the runtime skill (lazy);
    ``two_arm``: the call drives both arms (``sweep``).
    """

    name: str
    params: type[p.SkillParams]
    summary: str
    implementation: str | None = None
    two_arm: bool = False


class SkillRegistry:
    """Name -> :class:`SkillSpec`; built-ins first, then entry points (loaded on first use)."""

    def __init__(self, specs: tuple[SkillSpec, ...] = (), *, entry_points: bool = True) -> None:
        self._specs: dict[str, SkillSpec] = {}
        self._entry_points_loaded = not entry_points
        for spec in specs:
            self.register(spec)

    def register(self, spec: SkillSpec) -> None:
        """Add ``spec``; a name that clashes with a control key or an existing skill is refused."""
        if spec.name in CONTROL_KEYS or spec.name in self._specs:
            raise InvalidInputError(f"skill name {spec.name!r} is already taken")
        if not spec.name.isidentifier():
            raise InvalidInputError(f"skill name {spec.name!r} is not an identifier")
        self._specs[spec.name] = spec

    def _load_entry_points(self) -> None:
        if self._entry_points_loaded:
            return
        self._entry_points_loaded = True
        for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
            try:
                loaded = entry.load()
                spec = (
                    loaded() if callable(loaded) and not isinstance(loaded, SkillSpec) else loaded
                )
            except Exception as exc:  # a broken plugin must not break validation of the rest
                raise SkillImplementationError(
                    f"skill plugin {entry.name!r} ({entry.value}) failed to load: {exc}"
                ) from exc
            if not isinstance(spec, SkillSpec):
                raise SkillImplementationError(
                    f"skill plugin {entry.name!r} ({entry.value}) is not a SkillSpec"
                )
            self.register(spec)

    def get(self, name: str) -> SkillSpec:
        """The spec of ``name`` or :class:`UnknownNameError` with a did-you-mean."""
        self._load_entry_points()
        try:
            return self._specs[name]
        except KeyError:
            raise UnknownNameError("skill", name, self._specs) from None

    def __contains__(self, name: object) -> bool:
        self._load_entry_points()
        return name in self._specs

    def names(self) -> tuple[str, ...]:
        self._load_entry_points()
        return tuple(self._specs)

    def __iter__(self) -> Iterator[SkillSpec]:
        self._load_entry_points()
        return iter(tuple(self._specs.values()))

    def implementation(self, name: str) -> type:
        """Import and return the runtime class of skill ``name``."""
        spec = self.get(name)
        if spec.implementation is None:
            raise SkillImplementationError(f"skill {name!r} has no implementation registered")
        module_name, _, attr = spec.implementation.partition(":")
        try:
            module = importlib.import_module(module_name)
            return getattr(module, attr)  # type: ignore[no-any-return]
        except (ImportError, AttributeError) as exc:
            raise SkillImplementationError(
                f"skill {name!r}: cannot import {spec.implementation} ({exc})"
            ) from exc


def _builtin(
    name: str, model: type[p.SkillParams], cls: str, *, two_arm: bool = False
) -> SkillSpec:
    summary = (model.__doc__ or "").strip().splitlines()[0]
    return SkillSpec(name, model, summary, f"yori.skills.builtin.{name}:{cls}", two_arm)


BUILTINS: tuple[SkillSpec, ...] = (
    _builtin("transport", p.TransportParams, "Transport"),
    _builtin("grasp", p.GraspParams, "Grasp"),
    _builtin("release", p.ReleaseParams, "Release"),
    _builtin("toss", p.TossParams, "Toss"),
    _builtin("receive", p.ReceiveParams, "Receive"),
    _builtin("tool_change", p.ToolChangeParams, "ToolChange"),
    _builtin("appliance", p.ApplianceParams, "ApplianceSkill"),
    _builtin("wait", p.WaitParams, "Wait"),
    _builtin("sweep", p.SweepParams, "Sweep", two_arm=True),
    _builtin("pour", p.PourParams, "Pour"),
    _builtin("dispense", p.DispenseParams, "Dispense"),
    _builtin("move", p.MoveParams, "Move"),
)

REGISTRY = SkillRegistry(BUILTINS)
"""The process-wide registry (built-ins + ``yori.skills`` entry points)."""
