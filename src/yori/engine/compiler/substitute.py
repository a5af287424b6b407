"""``${name}`` parameter substitution on :class:`Node` trees.

A scalar that is exactly ``${name}`` is replaced by the parameter's value with its type (a
number stays a number, ``"240 s"`` stays a quantity string); ``${name}`` inside a longer string
is interpolated as text. ``$${`` writes a literal ``${``. Positions stay at the use site.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

from yori.exceptions import closest
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.source import Node

__all__ = ["PLACEHOLDER", "Scope", "substitute"]

PLACEHOLDER = re.compile(r"(?<!\$)\$\{([^}]*)\}")
_WHOLE = re.compile(r"^\$\{([A-Za-z_][A-Za-z0-9_]*)\}$")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class Scope:
    """Parameter values visible to a step. ``lenient`` leaves unknown names in place."""

    values: Mapping[str, object]
    lenient: bool = False
    via: tuple[Position, ...] = ()
    origins: Mapping[str, Position] = field(default_factory=dict)
    """Where each value was written (a recipe's ``params:``, a ``with:``)."""
    trail: dict[Position, tuple[str, Position]] | None = None
    """Filled with use site -> (name, where written) for every whole ``${name}`` replaced, so
    a diagnostic at the use site can also name where the value came from."""


def substitute(node: Node, scope: Scope, out: list[Diagnostic]) -> Node:
    """``node`` with every ``${name}`` replaced; unknown names are reported in ``out`` (R008)."""
    value = node.value
    if isinstance(value, dict):
        return Node(
            {k: substitute(v, scope, out) for k, v in value.items()}, node.pos, node.key_pos
        )
    if isinstance(value, list):
        return Node([substitute(v, scope, out) for v in value], node.pos, node.key_pos)
    if not isinstance(value, str) or "${" not in value:
        return node
    whole = _WHOLE.match(value)
    if whole and whole.group(1) in scope.values:
        name = whole.group(1)
        if scope.trail is not None and name in scope.origins:
            scope.trail[node.pos] = (name, scope.origins[name])
        return Node(scope.values[name], node.pos, node.key_pos)

    def _replace(match: re.Match[str]) -> str:
        name = match.group(1)
        if name in scope.values:
            return str(scope.values[name])
        if not scope.lenient or not _NAME.match(name):
            hint = closest(name, scope.values)
            did = f" (did you mean {hint!r}?)" if hint else ""
            known = ", ".join(sorted(scope.values)) or "none declared"
            out.append(
                Diagnostic(
                    "R008",
                    f"unknown parameter ${{{name}}}{did}; parameters: {known}",
                    node.pos,
                    via=scope.via,
                )
            )
        return match.group(0)

    text = PLACEHOLDER.sub(_replace, value)
    if not scope.lenient or not PLACEHOLDER.search(text):
        text = text.replace("$${", "${")
    return Node(text, node.pos, node.key_pos)
