"""``with:`` arguments of a ``use:`` step, checked against the motion's declared parameters."""

from __future__ import annotations

from yori.engine.compiler.substitute import Scope, substitute
from yori.exceptions import closest
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.files import MotionFile
from yori.schemas.source import Node

__all__ = ["bind_arguments"]


def bind_arguments(
    motion: MotionFile,
    with_: Node | None,
    scope: Scope,
    pos: Position,
    diagnostics: list[Diagnostic],
) -> dict[str, object] | None:
    """The parameter values of a ``use:`` (defaults + ``with:``), or None after reporting
    unknown (R010) or missing (R009) parameters into ``diagnostics``."""
    given: dict[str, Node] = {}
    ok = True
    if with_ is not None:
        if not isinstance(with_.value, dict):
            diagnostics.append(
                Diagnostic(
                    "S003",
                    "with: takes a mapping of motion parameters",
                    with_.pos,
                    via=scope.via,
                )
            )
            return None
        given = {k: substitute(v, scope, diagnostics) for k, v in with_.value.items()}
    for key, value in given.items():
        if key not in motion.params:
            hint = closest(key, motion.params)
            did = f" (did you mean {hint!r}?)" if hint else ""
            diagnostics.append(
                Diagnostic(
                    "R010",
                    f"motion {motion.name!r} has no parameter {key!r}{did}; "
                    f"parameters: {', '.join(motion.params) or 'none'}",
                    value.key_pos or value.pos,
                    via=scope.via,
                )
            )
            ok = False
    for key, param in motion.params.items():
        if key not in given and param.default is None:
            diagnostics.append(
                Diagnostic(
                    "R009",
                    f"motion {motion.name!r} needs parameter {key!r} in with:"
                    f"{f' ({param.description})' if param.description else ''}",
                    pos,
                    via=scope.via,
                )
            )
            ok = False
    if not ok:
        return None
    values: dict[str, object] = {
        k: p.default for k, p in motion.params.items() if p.default is not None
    }
    values.update({k: v.to_python() for k, v in given.items()})
    return values
