"""Safe YAML loading that keeps the source position of every node.

:func:`load_source` reads a file into a tree of :class:`Node` values (mappings, lists and
scalars, each with its ``file:line:col``). It never constructs objects: only the core YAML tags
(``!!str !!int !!float !!bool !!null !!map !!seq``) are accepted, anything else (for example
``!!python/object``) is rejected with ``L006``. Limits: :data:`MAX_BYTES` of input, nesting depth
:data:`MAX_DEPTH`, :data:`MAX_NODES` nodes after alias expansion (an alias bomb fails cleanly).

Plain scalars resolve by the YAML 1.2 core schema (``true``/``false`` only; ``no``, ``on``,
``off`` stay strings); quoted and block scalars are always strings. Mapping keys are the key's
text. Duplicate keys are errors (``L009``), as are non-UTF-8 input, control characters,
empty files and multiple documents.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.nodes import MappingNode, ScalarNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import BaseResolver
from yaml.scanner import Scanner

from yori.schemas.diagnostics import Diagnostic, DiagnosticsError, Position

__all__ = [
    "MAX_BYTES",
    "MAX_DEPTH",
    "MAX_NODES",
    "Node",
    "SourceError",
    "load_source",
    "parse_text",
    "read_capped",
]

MAX_BYTES = 1_000_000
MAX_DEPTH = 64
MAX_NODES = 100_000

_TAG = "tag:yaml.org,2002:"
_INT = re.compile(r"^[-+]?[0-9]+$|^0o[0-7]+$|^0x[0-9a-fA-F]+$")
_FLOAT = re.compile(
    r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$"
)
_NON_PRINTABLE = re.compile(
    "[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]"
)
_HIDDEN = re.compile(
    "[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200b-\u200f\u202a-\u202e\u2060-\u2069\ufeff\ufff9-\ufffb]"
)
"""Characters a string must not hold even when written as an escape (``"\\e[31m"``): controls
a terminal obeys, and zero-width and bidi characters that make a name read as another."""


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


class _DepthError(Exception):
    def __init__(self, mark: Any) -> None:
        self.mark = mark


class _TooManyNodes(Exception):
    def __init__(self, mark: Any) -> None:
        self.mark = mark


class _Loader(Reader, Scanner, Parser, Composer, BaseResolver):
    """Reader + parser + composer with no implicit resolvers and a nesting-depth limit."""

    def __init__(self, text: str) -> None:
        Reader.__init__(self, text)
        Scanner.__init__(self)
        Parser.__init__(self)
        Composer.__init__(self)
        BaseResolver.__init__(self)
        self._depth = 0
        self._count = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        self._count += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _DepthError(self.peek_event().start_mark)
            if self._count > MAX_NODES:  # stop composing at once: a huge file, no aliases
                raise _TooManyNodes(self.peek_event().start_mark)
            return Composer.compose_node(self, parent, index)
        finally:
            self._depth -= 1


def _pos(file: str, mark: Any) -> Position:
    return Position(file, mark.line + 1, mark.column + 1)


def _text_position(file: str, text: str, index: int) -> Position:
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return Position(file, line, col)


def load_source(path: Path, display: str | None = None) -> Node:
    """Load ``path`` (shown as ``display`` in messages); raises :class:`SourceError`."""
    name = display or str(path)
    data = read_capped(path, name)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        where = _text_position(name, data[: exc.start].decode("utf-8", "replace"), exc.start)
        raise SourceError(
            "L003", f"not UTF-8 text (byte 0x{data[exc.start]:02x}); save the file as UTF-8", where
        ) from None
    return parse_text(text, name)


def read_capped(path: Path, name: str, limit: int = MAX_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes; raises :class:`SourceError`.

    A folder, FIFO or device is refused before it is opened (a FIFO would block, ``/dev/zero``
    never ends), and at most ``limit + 1`` bytes are read whatever ``st_size`` says.
    """
    import stat

    try:
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            what = "a folder" if stat.S_ISDIR(mode) else "a pipe, socket or device"
            raise SourceError("L001", f"is {what}, not a file; give a YAML file", Position(name))
        with open(path, "rb") as stream:
            data = stream.read(limit + 1)
    except OSError as exc:
        raise SourceError(
            "L001", f"cannot read file: {exc.strerror or exc}", Position(name)
        ) from None
    if len(data) > limit:
        raise SourceError(
            "L002", f"file is over {limit} bytes; the limit is {limit} bytes", Position(name)
        )
    return data


def parse_text(text: str, name: str) -> Node:
    """Parse YAML ``text`` (file shown as ``name``) into a :class:`Node` mapping."""
    bad = _NON_PRINTABLE.search(text)
    if bad is not None:
        raise SourceError(
            "L003",
            f"binary data: control character U+{ord(bad.group()):04X} is not allowed in a recipe",
            _text_position(name, text, bad.start()),
        )
    _precount(text, name)
    loader = _Loader(text)
    try:
        root = loader.get_single_node()
    except _DepthError as exc:
        raise SourceError(
            "L007", f"nesting deeper than {MAX_DEPTH} levels", _pos(name, exc.mark)
        ) from None
    except _TooManyNodes as exc:
        raise SourceError(
            "L008",
            f"the file holds more than {MAX_NODES} values (keys, items and scalars); "
            "a recipe needs far fewer: split it into motions",
            _pos(name, exc.mark),
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = _pos(name, mark) if mark is not None else Position(name)
        problem = exc.problem or "invalid YAML"
        context = f" ({exc.context})" if exc.context else ""
        raise SourceError("L005", f"YAML syntax error: {problem}{context}", where) from None
    except yaml.YAMLError as exc:
        raise SourceError("L005", f"YAML error: {exc}", Position(name)) from None
    finally:
        loader.dispose()
    if root is None:
        raise SourceError(
            "L004", "file is empty (expected a mapping with 'yori: 1')", Position(name, 1, 1)
        )
    _check_expansion(root, name)
    node = _Converter(name).convert(root, 0)
    if not isinstance(node.value, dict):
        raise SourceError(
            "L010",
            f"top level is a {_kind(node.value)}; expected a mapping with 'yori:' and 'kind:'",
            node.pos,
        )
    return node


PRECOUNT_BYTES = 100_000
"""Files at least this big are first counted with libyaml's C parser (when installed), so a
huge flat file is refused in well under a second instead of composing it in Python."""


def _precount(text: str, name: str) -> None:
    """L008 for more than :data:`MAX_NODES` values, counted from C parser events."""
    if len(text) < PRECOUNT_BYTES or not getattr(yaml, "__with_libyaml__", False):
        return
    nodes = (yaml.ScalarEvent, yaml.MappingStartEvent, yaml.SequenceStartEvent)
    count = 0
    try:
        for event in yaml.parse(text, Loader=yaml.CSafeLoader):
            if isinstance(event, nodes):
                count += 1
                if count > MAX_NODES:
                    raise SourceError(
                        "L008",
                        f"the file holds more than {MAX_NODES} values (keys, items and "
                        "scalars); a recipe needs far fewer: split it into motions",
                        _pos(name, event.start_mark),
                    )
    except yaml.YAMLError:
        return  # the positioned loader reports syntax errors precisely


def _check_expansion(root: Any, file: str) -> None:
    """Reject documents whose alias expansion exceeds :data:`MAX_NODES` (billion laughs).

    The error points at the smallest collection whose expansion alone is over the limit.
    """
    sizes: dict[int, int] = {}

    def size(node: Any, depth: int) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if depth > MAX_DEPTH:
            raise SourceError(
                "L007", f"nesting deeper than {MAX_DEPTH} levels", _pos(file, node.start_mark)
            )
        total = 1
        if isinstance(node, MappingNode):
            total += sum(size(k, depth + 1) + size(v, depth + 1) for k, v in node.value)
        elif isinstance(node, SequenceNode):
            total += sum(size(v, depth + 1) for v in node.value)
        sizes[key] = min(total, 10 * MAX_NODES)
        return sizes[key]

    if size(root, 0) <= MAX_NODES:
        return
    node = root
    while True:
        children = node.value if isinstance(node, SequenceNode) else []
        if isinstance(node, MappingNode):
            children = [v for _k, v in node.value]
        big = next((c for c in children if sizes.get(id(c), 0) > MAX_NODES), None)
        if big is None:
            break
        node = big
    raise SourceError(
        "L008",
        f"this value expands to more than {MAX_NODES} nodes through aliases (alias bomb?)",
        _pos(file, node.start_mark),
    )


def _kind(value: object) -> str:
    if isinstance(value, list):
        return "list"
    if isinstance(value, dict):
        return "mapping"
    return "scalar"


class _Converter:
    """yaml nodes -> :class:`Node`, with the tag whitelist, depth and expansion limits."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.count = 0

    def convert(self, node: Any, depth: int, key_pos: Position | None = None) -> Node:
        pos = _pos(self.file, node.start_mark)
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
                kpos = _pos(self.file, key_node.start_mark)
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
