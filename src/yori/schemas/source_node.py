"""The tree a source file loads into: :class:`Node` (a value with its ``file:line:col``),
:class:`SourceError` (a file that cannot be loaded) and the loader's limits."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from yori.schemas.diagnostics import Diagnostic, DiagnosticsError, Position

__all__ = ["MAX_BYTES", "MAX_DEPTH", "MAX_NODES", "Node", "SourceError", "mark_position"]

MAX_BYTES = 1_000_000
MAX_DEPTH = 64
MAX_NODES = 100_000


@dataclass(frozen=True, slots=True)
class Node:
    """A YAML node: ``value`` is ``dict[str, Node]``, ``list[Node]`` or a plain scalar.

    ``key_pos`` is where the key of this node sits when it is a mapping value (else None).
    """

    value: Any
    pos: Position
    key_pos: Position | None = None

    def to_python(self) -> Any:
        """Plain Python data (dicts, lists, scalars) for pydantic."""
        if isinstance(self.value, dict):
            return {k: v.to_python() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.to_python() for v in self.value]
        return self.value

    def get(self, key: str) -> Node | None:
        return self.value.get(key) if isinstance(self.value, dict) else None


class SourceError(DiagnosticsError):
    """A file that cannot be loaded at all (one diagnostic)."""

    def __init__(self, code: str, message: str, position: Position) -> None:
        super().__init__((Diagnostic(code, message, position),))


def mark_position(file: str, mark: Any) -> Position:
    """The position of a YAML parser mark (0-based line and column) in ``file``."""
    return Position(file, mark.line + 1, mark.column + 1)
