"""``use:`` expansion for the compiler: a motion file used with ``with:`` arguments becomes a
:class:`~yori.engine.compiler.plan.Sequence` of its steps (search path, include cycles, nesting
and plan-size limits). :class:`UseExpansion` is a base of
:class:`~yori.engine.compiler.compile.Compiler`, whose state it works on.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yori.engine.compiler.plan import Policy, Sequence
from yori.engine.compiler.substitute import Scope, substitute
from yori.engine.compiler.use_args import bind_arguments
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.files import MotionFile
from yori.schemas.source import Node, SourceError

if TYPE_CHECKING:
    from yori.engine.compiler.steps import StepCompiler
    from yori.schemas.search_path import SearchPath

__all__ = ["MAX_PLAN_STEPS", "MAX_USE_DEPTH", "PlanTooLarge", "UseExpansion"]

MAX_PLAN_STEPS = 10_000
"""Most steps a plan may hold after every ``use:`` is expanded (a handful of small files that
each use the next several times would otherwise expand to millions)."""
MAX_USE_DEPTH = 16
"""Most ``use:`` levels nested inside each other."""


class PlanTooLarge(Exception):
    """Raised through the step compiler once the plan is over :data:`MAX_PLAN_STEPS`."""

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(diagnostic.message)
        self.diagnostic = diagnostic


class UseExpansion:
    """``use:`` steps expanded against the compiler's search path, include stack and caches."""

    search: SearchPath
    diagnostics: list[Diagnostic]
    step_count: int
    trail: dict[Position, tuple[str, Position]]
    steps: StepCompiler
    _stack: list[Path]
    _motions: dict[Path, tuple[Node, MotionFile | None]]

    _load: Callable[[Path], Node]
    _header: Callable[[Node, type[MotionFile]], Any]
    _resolve: Callable[[Node, tuple[Position, ...]], Path | None]

    def count_step(self, pos: Position, via: tuple[Position, ...]) -> None:
        """Count one expanded step; past :data:`MAX_PLAN_STEPS` compiling stops (R015)."""
        self.step_count += 1
        if self.step_count > MAX_PLAN_STEPS:
            raise PlanTooLarge(
                Diagnostic(
                    "R015",
                    f"the plan expands to more than {MAX_PLAN_STEPS} steps through use: "
                    "(a motion used many times by a motion used many times?); "
                    "flatten the repetition or split the recipe",
                    pos,
                    via=via,
                )
            )

    def _motion_file(
        self, path: Path, pos: Position, via: tuple[Position, ...]
    ) -> tuple[Node, MotionFile | None] | None:
        if path not in self._motions:
            try:
                node = self._load(path)
            except SourceError as exc:
                self.diagnostics.extend(exc.diagnostics)
                return None
            kind = node.get("kind")
            if kind is None or kind.value != "motion":
                got = kind.value if kind is not None else "no kind"
                self.diagnostics.append(
                    Diagnostic(
                        "S006",
                        f"use: {self.search.display(path)} is a {got!r} file, not a motion",
                        pos,
                        via=via,
                    )
                )
                return None
            self._motions[path] = (node, self._header(node, MotionFile))
        return self._motions[path]

    def expand_use(
        self, step: Node, ref: Node, with_: Node | None, scope: Scope, label: str, policy: Policy
    ) -> Sequence | None:
        """Expand ``use: motions/x.yaml`` with ``with:`` arguments into a :class:`Sequence`."""
        ref = substitute(ref, scope, self.diagnostics)
        if not isinstance(ref.value, str):
            self.diagnostics.append(
                Diagnostic("S003", "use: takes a motion file path", ref.pos, via=scope.via)
            )
            return None
        path = self._resolve(ref, scope.via)
        if path is None:
            return None
        if len(self._stack) >= MAX_USE_DEPTH:
            chain = " -> ".join(self.search.display(p) for p in [*self._stack, path])
            self.diagnostics.append(
                Diagnostic(
                    "R015",
                    f"use: nested deeper than {MAX_USE_DEPTH} levels: {chain}",
                    ref.pos,
                    via=scope.via,
                )
            )
            return None
        if path in self._stack:
            chain = " -> ".join(self.search.display(p) for p in [*self._stack, path])
            self.diagnostics.append(
                Diagnostic("R007", f"include cycle: {chain}", ref.pos, via=scope.via)
            )
            return None
        loaded = self._motion_file(path, ref.pos, scope.via)
        if loaded is None or loaded[1] is None:
            return None
        node, motion = loaded[0], loaded[1]
        values = bind_arguments(motion, with_, scope, ref.pos, self.diagnostics)
        if values is None:
            return None
        origins: dict[str, Position] = {}
        if with_ is not None and isinstance(with_.value, dict):
            origins = {k: v.pos for k, v in with_.value.items()}
        inner = Scope(
            values, lenient=False, via=(*scope.via, step.pos), origins=origins, trail=self.trail
        )
        self._stack.append(path)
        try:
            body = self.steps.sequence(node.value["steps"], inner, motion.name)
        finally:
            self._stack.pop()
        return Sequence(
            label=label if label != "use" else motion.name,
            pos=step.pos,
            via=scope.via,
            policy=policy,
            steps=body.steps,
            origin=motion.name,
            args=values,
        )
