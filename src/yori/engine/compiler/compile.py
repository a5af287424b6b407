"""Compile a YORI file into a :class:`~yori.engine.compiler.plan.Plan`, collecting every diagnostic.

::

    result = compile_file(Path("recipes/steak_frites.yaml"))
    if result.ok:
        for call in result.plan.skill_calls():
            print(call.pos, call.skill, call.arms, call.params)
    else:
        for d in result.diagnostics:
            print(d.format())

Pipeline: load (positions) -> header model per ``kind`` -> ``${}`` substitution -> ``use:``
expansion (search path, cycle detection) -> per-step params models -> references bound to the
kitchen (:class:`~yori.schemas.world.WorldIndex`). Resource and tool-state checks run on the
plan afterwards (:mod:`yori.engine.validation.static_checks`). A motion file validated on its own is
compiled *leniently*: its parameters keep their defaults, and fields still holding a
``${name}`` are checked only when a recipe uses the motion.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from yori.engine.compiler.errors_map import validation_diagnostics
from yori.engine.compiler.plan import Plan
from yori.engine.compiler.steps import StepCompiler
from yori.engine.compiler.substitute import Scope
from yori.engine.compiler.use_expand import (
    PlanTooLarge,
    UseExpansion,
)
from yori.exceptions import UnknownNameError, YoriError
from yori.schemas.diagnostics import Diagnostic, DiagnosticsError, Position, Severity
from yori.schemas.files import MotionFile, RecipeFile, RobotFile
from yori.schemas.search_path import ReferenceError_, SearchPath
from yori.schemas.source import Node, SourceError, load_source
from yori.schemas.world import WorldIndex
from yori.skills.registry import REGISTRY, SkillRegistry

__all__ = [
    "FILE_KINDS",
    "CompileResult",
    "Compiler",
    "compile_file",
    "compile_or_raise",
    "load_world",
]

FILE_KINDS: tuple[str, ...] = ("recipe", "motion", "kitchen", "robot")
DEFAULT_KITCHEN = "kitchens/yori_cell.yaml"
_WORLD_CACHE: dict[tuple[str, int], WorldIndex] = {}


@dataclass(frozen=True)
class CompileResult:
    """The plan (None when a file could not be compiled) and every diagnostic found."""

    path: str
    kind: str | None
    plan: Plan | None
    diagnostics: tuple[Diagnostic, ...]
    files: tuple[str, ...] = ()

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity is Severity.ERROR)

    @property
    def ok(self) -> bool:
        return not self.errors


def load_world(path: Path, display: str | None = None) -> WorldIndex:
    """The :class:`WorldIndex` of a kitchen layout file (cached by path and mtime)."""
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key not in _WORLD_CACHE:
        try:
            from yori.kitchen import load_layout
        except ImportError as exc:
            raise YoriError(
                f"kitchen layout support (yori.kitchen) is not available: {exc}"
            ) from exc
        from yori.schemas.world import index_layout

        _WORLD_CACHE[key] = index_layout(load_layout(path), source=display or str(path))
    return _WORLD_CACHE[key]


@dataclass
class Compiler(UseExpansion):
    """Compiles one top-level file (and everything it references); ``use:`` expansion is
    :class:`~yori.engine.compiler.use_expand.UseExpansion`'s."""

    top: Path
    search: SearchPath
    registry: SkillRegistry = REGISTRY
    world: WorldIndex | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    files: list[str] = field(default_factory=list)
    _stack: list[Path] = field(default_factory=list)
    _motions: dict[Path, tuple[Node, MotionFile | None]] = field(default_factory=dict)
    step_count: int = 0
    trail: dict[Position, tuple[str, Position]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._world_given = self.world is not None
        self.steps = StepCompiler(self)

    # -- files ---------------------------------------------------------------------------------

    def run(self) -> CompileResult:
        shown = self.search.display(self.top)
        try:
            node = self._load(self.top.resolve())
        except SourceError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return self._result(shown, None, None)
        kind = self._kind(node)
        plan: Plan | None = None
        try:
            if kind == "recipe":
                plan = self._recipe(node, shown)
            elif kind == "motion":
                plan = self._motion(node, shown)
        except PlanTooLarge as exc:
            self.diagnostics.append(exc.diagnostic)
            return self._result(shown, kind, None)
        if kind == "robot":
            self._header(node, RobotFile)
        elif kind == "kitchen":
            self._kitchen_file(node)
        return self._result(shown, kind, plan)

    def _result(self, shown: str, kind: str | None, plan: Plan | None) -> CompileResult:
        errors = any(d.severity is Severity.ERROR for d in self.diagnostics)
        found = tuple(self._with_origin(d) for d in self.diagnostics)
        return CompileResult(shown, kind, None if errors else plan, found, tuple(self.files))

    def _with_origin(self, d: Diagnostic) -> Diagnostic:
        """A diagnostic at a substituted ``${name}`` also says where the value was written."""
        origin = self.trail.get(d.position)
        if origin is None:
            return d
        name, where = origin
        return replace(d, message=f"{d.message} (the value of ${{{name}}}, written at {where})")

    def _load(self, path: Path) -> Node:
        self.files.append(self.search.display(path))
        return load_source(path, self.search.display(path))

    def _kind(self, node: Node) -> str | None:
        version, kind = node.get("yori"), node.get("kind")
        if version is None:
            self.diagnostics.append(
                Diagnostic("S002", "missing 'yori: 1' (file-format version)", node.pos)
            )
            return None
        if version.value != 1 or isinstance(version.value, bool):
            self.diagnostics.append(
                Diagnostic(
                    "S006",
                    f"unsupported file-format version {version.value!r}; this YORI reads 'yori: 1'",
                    version.pos,
                )
            )
            return None
        if kind is None:
            self.diagnostics.append(
                Diagnostic("S002", f"missing 'kind:' (one of {', '.join(FILE_KINDS)})", node.pos)
            )
            return None
        if kind.value not in FILE_KINDS:
            exc = UnknownNameError("file kind", str(kind.value), FILE_KINDS)
            self.diagnostics.append(Diagnostic("S006", str(exc), kind.pos))
            return None
        return str(kind.value)

    def _header(self, node: Node, model: type[BaseModel], via: tuple[Position, ...] = ()) -> Any:
        try:
            return model.model_validate(node.to_python())
        except ValidationError as exc:
            self.diagnostics.extend(validation_diagnostics(exc, node, model, via))
            return None

    def _resolve(self, ref: Node, scope_via: tuple[Position, ...] = ()) -> Path | None:
        try:
            return self.search.resolve(str(ref.value))
        except ReferenceError_ as exc:
            self.diagnostics.append(Diagnostic(exc.code, str(exc), ref.pos, via=scope_via))
            return None

    def _bind_world(self, ref: Node | None) -> None:
        if self._world_given:
            return
        where = ref.pos if ref is not None else Position(self.search.display(self.top), 1, 1)
        target = ref if ref is not None else Node(DEFAULT_KITCHEN, where)
        path = self._resolve(target)
        if path is None:
            return
        try:
            self.world = load_world(path, self.search.display(path))
        except DiagnosticsError as exc:
            self.diagnostics.extend(exc.diagnostics)
        except (YoriError, OSError) as exc:
            source, line = getattr(exc, "source", None), getattr(exc, "line", None)
            if source is not None:
                pos = Position(
                    self.search.display(Path(source)), line or 0, getattr(exc, "column", 0) or 0
                )
                text = str(exc).removeprefix(f"{source}:{line}:{getattr(exc, 'column', 0) or 1}: ")
                text = text.removeprefix(f"{source}: ")
                self.diagnostics.append(Diagnostic("R014", text, pos, via=(where,)))
            else:
                self.diagnostics.append(
                    Diagnostic("R014", f"kitchen {target.value!r}: {exc}", where)
                )

    def _recipe(self, node: Node, shown: str) -> Plan | None:
        header = self._header(node, RecipeFile)
        self._bind_world(node.get("kitchen"))
        robot = node.get("robot")
        if robot is not None and isinstance(robot.value, str):
            path = self._resolve(robot)
            if path is not None:
                self._sub_file(path, "robot", RobotFile, robot.pos)
        params = header.params if header is not None else {}
        steps = node.get("steps")
        if steps is None:
            return None
        written = node.get("params")
        origins = (
            {k: v.pos for k, v in written.value.items()}
            if written is not None and isinstance(written.value, dict)
            else {}
        )
        scope = Scope(dict(params), origins=origins, trail=self.trail)
        root = self.steps.sequence(steps, scope, "steps")
        from yori.engine.compiler.step_order import order_diagnostics

        self.diagnostics.extend(order_diagnostics(root))
        if header is None or self.world is None:
            return None
        return Plan(
            name=header.name,
            kind="recipe",
            source=shown,
            root=root,
            world=self.world,
            kitchen=header.kitchen,
            robot=header.robot,
            params=dict(params),
            files=tuple(self.files),
            timing=header.timing,
        )

    def _motion(self, node: Node, shown: str) -> Plan | None:
        header = self._header(node, MotionFile)
        self._bind_world(None)
        steps = node.get("steps")
        if header is None or steps is None:
            return None
        values = {k: p.default for k, p in header.params.items() if p.default is not None}
        root = self.steps.sequence(steps, Scope(values, lenient=True), "steps")
        if self.world is None:
            return None
        return Plan(
            name=header.name,
            kind="motion",
            source=shown,
            root=root,
            world=self.world,
            params=values,
            files=tuple(self.files),
        )

    def _kitchen_file(self, node: Node) -> None:
        self._world_given = False
        self._bind_world(Node(str(self.top.name), node.pos))

    def _sub_file(self, path: Path, kind: str, model: type[BaseModel], pos: Position) -> None:
        try:
            node = self._load(path)
        except SourceError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return
        found = node.get("kind")
        if found is None or found.value != kind:
            self.diagnostics.append(
                Diagnostic("S006", f"{self.search.display(path)} is not a {kind} file", pos)
            )
            return
        self._header(node, model)


def compile_file(
    path: Path | str,
    *,
    world: WorldIndex | None = None,
    search: SearchPath | None = None,
    registry: SkillRegistry = REGISTRY,
) -> CompileResult:
    """Compile ``path``; never raises for bad input (everything is a diagnostic)."""
    top = Path(path)
    compiler = Compiler(top, search or SearchPath.for_file(top), registry, world)
    return compiler.run()


def compile_or_raise(path: Path | str, **kwargs: Any) -> Plan:
    """The plan of ``path`` or :class:`DiagnosticsError` (exit code 2) listing every problem."""
    result = compile_file(path, **kwargs)
    if result.plan is None:
        errors = result.errors or (
            Diagnostic("S004", "file kind has no plan", Position(result.path)),
        )
        raise DiagnosticsError(errors)
    return result.plan
