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
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.nodes import MappingNode, SequenceNode
from yaml.parser import Parser
from yaml.reader import Reader
from yaml.resolver import BaseResolver
from yaml.scanner import Scanner

from yori.schemas.diagnostics import Position
from yori.schemas.source_convert import Converter, kind_of
from yori.schemas.source_node import (
    MAX_BYTES,
    MAX_DEPTH,
    MAX_NODES,
    Node,
    SourceError,
    mark_position,
)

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

_NON_PRINTABLE = re.compile(
    "[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]"
)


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
            "L007", f"nesting deeper than {MAX_DEPTH} levels", mark_position(name, exc.mark)
        ) from None
    except _TooManyNodes as exc:
        raise SourceError(
            "L008",
            f"the file holds more than {MAX_NODES} values (keys, items and scalars); "
            "a recipe needs far fewer: split it into motions",
            mark_position(name, exc.mark),
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = mark_position(name, mark) if mark is not None else Position(name)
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
    node = Converter(name).convert(root, 0)
    if not isinstance(node.value, dict):
        raise SourceError(
            "L010",
            f"top level is a {kind_of(node.value)}; expected a mapping with 'yori:' and 'kind:'",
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
                        mark_position(name, event.start_mark),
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
                "L007",
                f"nesting deeper than {MAX_DEPTH} levels",
                mark_position(file, node.start_mark),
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
        mark_position(file, node.start_mark),
    )
