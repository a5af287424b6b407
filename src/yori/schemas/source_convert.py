"""YAML nodes -> :class:`~yori.schemas.source_node.Node`: the core-tag whitelist, the YAML 1.2
core-schema resolution of plain scalars, duplicate keys, the depth and expansion limits, and
the characters a string must not hold."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from yori.schemas.diagnostics import Position
from yori.schemas.source_node import MAX_DEPTH, MAX_NODES, Node, SourceError, mark_position

__all__ = ["Converter", "kind_of"]

_TAG = "tag:yaml.org,2002:"
_INT = re.compile(r"^[-+]?[0-9]+$|^0o[0-7]+$|^0x[0-9a-fA-F]+$")
_FLOAT = re.compile(
    r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$"
)
_HIDDEN = re.compile(
    "[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200b-\u200f\u202a-\u202e\u2060-\u2069\ufeff\ufff9-\ufffb]"
)
"""Characters a string must not hold even when written as an escape (``"\\e[31m"``): controls
a terminal obeys, and zero-width and bidi characters that make a name read as another."""


def kind_of(value: object) -> str:
    """``list``, ``mapping`` or ``scalar``: what a node's value is, for messages."""
    if isinstance(value, list):
        return "list"
    if isinstance(value, dict):
        return "mapping"
    return "scalar"


class Converter:
    """yaml nodes -> :class:`Node`, with the tag whitelist, depth and expansion limits."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.count = 0

    def convert(self, node: Any, depth: int, key_pos: Position | None = None) -> Node:
        pos = mark_position(self.file, node.start_mark)
        self.count += 1
        if self.count > MAX_NODES:
            raise SourceError(
                "L008", f"more than {MAX_NODES} nodes after alias expansion (alias bomb?)", pos
            )
        if depth > MAX_DEPTH:
            raise SourceError("L007", f"nesting deeper than {MAX_DEPTH} levels", pos)
        if isinstance(node, MappingNode):
            self._check_tag(node, "map", pos)
            items: dict[str, Node] = {}
            for key_node, value_node in node.value:
                kpos = mark_position(self.file, key_node.start_mark)
                if not isinstance(key_node, ScalarNode):
                    raise SourceError("S003", "mapping keys must be plain names", kpos)
                if key_node.value == "<<" and not key_node.style:
                    raise SourceError("L006", "merge keys ('<<') are not supported", kpos)
                self._check_tag(key_node, "str", kpos)
                key = str(key_node.value)
                _check_hidden(key, kpos)
                if key in items:
                    first = items[key].key_pos
                    raise SourceError(
                        "L009",
                        f"duplicate key {key!r} (first at line {first.line if first else '?'})",
                        kpos,
                    )
                items[key] = self.convert(value_node, depth + 1, kpos)
            return Node(items, pos, key_pos)
        if isinstance(node, SequenceNode):
            self._check_tag(node, "seq", pos)
            return Node([self.convert(v, depth + 1) for v in node.value], pos, key_pos)
        return Node(self._scalar(node, pos), pos, key_pos)

    def _check_tag(self, node: Any, expected: str, pos: Position) -> None:
        if node.tag != _TAG + expected:
            raise SourceError(
                "L006",
                f"tag {_short(node.tag)!r} is not allowed here; recipes hold plain data only",
                pos,
            )

    def _scalar(self, node: ScalarNode, pos: Position) -> object:
        text = str(node.value)
        tag = node.tag
        _check_hidden(text, pos)
        if tag == _TAG + "str":
            return _resolve_plain(text) if node.style is None else text
        kind = tag[len(_TAG) :] if tag.startswith(_TAG) else ""
        converters: dict[str, Callable[[str], object]] = {
            "int": _to_int,
            "float": float,
            "bool": _to_bool,
            "null": lambda _t: None,
        }
        if kind not in converters:
            raise SourceError(
                "L006", f"tag {_short(tag)!r} is not allowed; recipes hold plain data only", pos
            )
        try:
            return converters[kind](text)
        except ValueError:
            raise SourceError("S003", f"{text!r} is not a valid {kind}", pos) from None


def _check_hidden(text: str, pos: Position) -> None:
    bad = _HIDDEN.search(text)
    if bad is not None:
        code = ord(bad.group())
        kind = "control" if code < 0xA0 else "invisible (zero-width or direction)"
        raise SourceError(
            "L003",
            f"{kind} character U+{code:04X} in a string (escapes such as \\e or \\u200b "
            "are not allowed either): text is printed on terminals and in logs",
            pos,
        )


def _short(tag: str) -> str:
    return "!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag


def _to_int(text: str) -> int:
    return int(text, 0) if text[:2].lower() in ("0x", "0o") else int(text)


def _to_bool(text: str) -> bool:
    if text in ("true", "True", "TRUE"):
        return True
    if text in ("false", "False", "FALSE"):
        return False
    raise ValueError(text)


def _resolve_plain(text: str) -> object:
    """YAML 1.2 core schema resolution of a plain scalar."""
    if text in ("", "~", "null", "Null", "NULL"):
        return None
    if text in ("true", "True", "TRUE", "false", "False", "FALSE"):
        return _to_bool(text)
    if _INT.match(text):
        return _to_int(text)
    if _FLOAT.match(text):
        lowered = text.lower()
        return float(lowered.replace(".inf", "inf").replace(".nan", "nan"))
    return text
