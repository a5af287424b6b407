"""Pydantic validation errors -> :class:`Diagnostic` values at the right ``file:line:col``.

A pydantic ``loc`` is walked down the :class:`~yori.schemas.source.Node` tree the data came
from; elements that are not keys of the data (union member tags, gathered ``args``) are
skipped. Error types map to stable codes: unknown key S001 (with did-you-mean), missing key
S002, wrong type S003, invalid value S004, units U001/U002, ranges U003.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ValidationError

from yori.exceptions import closest
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.source import Node

__all__ = ["locate", "validation_diagnostics"]

_RANGE = {
    "greater_than",
    "greater_than_equal",
    "less_than",
    "less_than_equal",
    "too_long",
    "too_short",
}
_VALUE = {"literal_error", "enum", "string_pattern_mismatch", "value_error", "assertion_error"}


def locate(node: Node, loc: tuple[Any, ...]) -> tuple[Node, Node | None, bool]:
    """``(deepest node reached, parent mapping, reached the end of loc)``."""
    current, parent = node, None
    for index, part in enumerate(loc):
        value = current.value
        in_map = isinstance(value, dict) and isinstance(part, str) and part in value
        in_list = isinstance(value, list) and isinstance(part, int) and 0 <= part < len(value)
        if in_map or in_list:
            parent, current = current, value[part]
        elif index == len(loc) - 1:
            return current, parent, False
    return current, parent, True


def _field_names(model: type[BaseModel] | None) -> list[str]:
    return list(model.model_fields) if model is not None else []


def validation_diagnostics(
    exc: ValidationError,
    node: Node,
    model: type[BaseModel] | None = None,
    via: tuple[Position, ...] = (),
    prefix: str = "",
) -> list[Diagnostic]:
    """One diagnostic per offending place (union alternatives merged)."""
    grouped: dict[tuple[Any, ...], list[Any]] = {}
    for err in exc.errors(include_url=False):
        key = tuple(p for p in err["loc"] if not (isinstance(p, str) and ("[" in p or p == "args")))
        grouped.setdefault(key, []).append(dict(err))
    # a typo'd key is one problem, not "unknown key" plus "missing key": keep the first only
    typos = {
        (key[:-1], closest(str(key[-1]), _field_names(model)))
        for key, errors in grouped.items()
        if key and any(e["type"] == "extra_forbidden" for e in errors) and len(key) == 1
    }
    out: list[Diagnostic] = []
    for key, errors in grouped.items():
        chosen = _pick(errors)
        if chosen["type"] == "missing" and key and (key[:-1], key[-1]) in typos:
            continue
        out.append(_one(chosen, key, node, model, via, prefix))
    return out


def _pick(errors: list[dict[str, Any]]) -> dict[str, Any]:
    if len(errors) == 1:
        return errors[0]
    text = errors[0].get("input")
    wordy = isinstance(text, str) and not text[:1].isdigit() and text[:1] not in "+-."
    for err in errors:
        if wordy and err["type"] == "literal_error":
            return err
    for err in errors:
        if err["type"] in ("unit_dimension", "unit_syntax") and not wordy:
            return err
    return errors[0]


def _label(loc: tuple[Any, ...], prefix: str) -> str:
    parts = [prefix] if prefix else []
    parts += [f"[{p}]" if isinstance(p, int) else str(p) for p in loc]
    return ".".join(parts).replace(".[", "[")


def _one(
    err: dict[str, Any],
    loc: tuple[Any, ...],
    node: Node,
    model: type[BaseModel] | None,
    via: tuple[Position, ...],
    prefix: str,
) -> Diagnostic:
    kind = err["type"]
    target, parent, complete = locate(node, loc)
    where = _label(loc, prefix)
    if kind == "extra_forbidden":
        name = str(loc[-1]) if loc else "?"
        choices = _field_names(model) if len(loc) == 1 else []
        hint = closest(name, choices)
        did = f" (did you mean {hint!r}?)" if hint else ""
        listing = f"; valid: {', '.join(choices)}" if choices else ""
        pos = target.key_pos or target.pos
        scope = f" in {_label(loc[:-1], prefix)}" if _label(loc[:-1], prefix) else ""
        return Diagnostic("S001", f"unknown key {name!r}{scope}{did}{listing}", pos, via=via)
    if kind == "missing":
        name = str(loc[-1]) if loc else "?"
        pos = target.pos if not complete else (parent.pos if parent else target.pos)
        owner = _label(loc[:-1], prefix) or "this mapping"
        return Diagnostic("S002", f"{owner}: missing required key {name!r}", pos, via=via)
    msg = err["msg"]
    if kind == "unit_syntax":
        return Diagnostic("U001", f"{where}: {msg}", target.pos, via=via)
    if kind == "unit_dimension":
        return Diagnostic("U002", f"{where}: {msg}", target.pos, via=via)
    if kind in _RANGE:  # echo the value as written ("-2 g"), not its SI conversion
        written = target.value if isinstance(target.value, str | int | float) else None
        got = written if isinstance(written, str) else err.get("input")
        if isinstance(written, int | float) and not isinstance(written, bool):
            got = written
        return Diagnostic("U003", f"{where}: {msg.lower()}, got {got!r}", target.pos, via=via)
    if kind in _VALUE:
        if kind == "value_error":
            msg = msg.removeprefix("Value error, ")
        if kind == "literal_error":
            expected = err.get("ctx", {}).get("expected", "")
            choices = [c.strip().strip("'") for c in expected.replace(" or ", ",").split(",")]
            hint = closest(str(err.get("input")), [c for c in choices if c])
            did = f" (did you mean {hint!r}?)" if hint else ""
            valid = ", ".join(c for c in choices if c)
            msg = f"{err.get('input')!r} is not valid{did}; valid: {valid}"
        label = f"{where}: " if where else ""
        return Diagnostic("S004", f"{label}{msg}", target.pos, via=via)
    label = f"{where}: " if where else ""
    return Diagnostic(
        "S003", f"{label}{msg.lower()}, got {_show(err.get('input'))}", target.pos, via=via
    )


def _show(value: object) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return repr(value)
