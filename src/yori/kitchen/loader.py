"""Loading kitchen layout files: safe YAML, size limit, errors with file, key, line and column.

The default layout ships as package data (``yori/data/kitchens/yori_cell.yaml``) so that it is
found after a plain ``pip install``::

    >>> from yori.kitchen import load_default_layout
    >>> load_default_layout().frame("deep_fryer.basket_mount").kind
    <FrameKind.MOUNT: 'mount'>
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from yori.kitchen.errors import KitchenLayoutError
from yori.kitchen.layout import KitchenLayout

__all__ = [
    "DEFAULT_LAYOUT",
    "MAX_LAYOUT_BYTES",
    "default_layout_path",
    "load_default_layout",
    "load_layout",
    "parse_layout",
]

MAX_LAYOUT_BYTES = 1_000_000
DEFAULT_LAYOUT = "yori_cell"


def default_layout_path(name: str = DEFAULT_LAYOUT) -> Path:
    """Path of a shipped layout (package data ``yori/data/kitchens/<name>.yaml``)."""
    path = Path(str(resources.files("yori") / "data" / "kitchens" / f"{name}.yaml"))
    if not path.is_file():
        from yori.exceptions import UnknownNameError

        shipped = [p.stem for p in path.parent.glob("*.yaml")]
        raise UnknownNameError("kitchen layout", name, shipped)
    return path


@functools.lru_cache(maxsize=4)
def load_default_layout(name: str = DEFAULT_LAYOUT) -> KitchenLayout:
    """The shipped layout ``name`` (cached; layouts are immutable)."""
    return load_layout(default_layout_path(name))


def load_layout(path: str | Path) -> KitchenLayout:
    """Read and validate a kitchen layout file (a file read before, unchanged since, is not
    parsed again: layouts are immutable, and every recipe of a batch names the same kitchen)."""
    p = Path(path)
    try:
        stat = p.stat()
        key = (str(p.resolve()), stat.st_mtime_ns, stat.st_size)
        hit = _LOADED.get(key)
        if hit is not None:
            return hit
        raw = p.read_bytes()
    except OSError as exc:
        raise KitchenLayoutError(str(p), f"cannot read the file: {exc.strerror or exc}") from None
    if len(raw) > MAX_LAYOUT_BYTES:
        raise KitchenLayoutError(str(p), f"file is larger than {MAX_LAYOUT_BYTES} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise KitchenLayoutError(str(p), f"not UTF-8 text (byte {exc.start})") from None
    layout = parse_layout(text, source=str(p))
    if len(_LOADED) >= 8:
        _LOADED.pop(next(iter(_LOADED)))
    _LOADED[key] = layout
    return layout


_LOADED: dict[tuple[str, int, int], KitchenLayout] = {}
"""Layouts by (resolved path, mtime, size): :func:`load_layout`'s memory, the 8 latest."""
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader where PyYAML was built with it (~20x faster than the pure Python one)."""


def parse_layout(text: str, source: str = "<string>") -> KitchenLayout:
    """Validate layout YAML ``text``; ``source`` names it in errors."""
    try:
        data = yaml.load(text, Loader=_LOADER)  # a safe loader (no arbitrary objects)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        line = mark.line + 1 if mark else None
        col = mark.column + 1 if mark else None
        raise KitchenLayoutError(source, f"YAML error: {exc.problem}", "", line, col) from None
    except yaml.YAMLError as exc:
        raise KitchenLayoutError(source, f"YAML error: {exc}") from None
    if not isinstance(data, dict):
        kind = "empty" if data is None else type(data).__name__
        raise KitchenLayoutError(
            source, f"a kitchen layout must be a mapping, got {kind}", "", 1, 1
        )
    try:
        return KitchenLayout.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        cause = (err.get("ctx") or {}).get("error")
        loc = tuple(err["loc"]) + tuple(getattr(cause, "loc", ()))
        key = ".".join(str(k) for k in loc) or "(file)"
        line, col = _position(yaml.compose(text, Loader=_LOADER), loc)
        more = len(exc.errors()) - 1
        tail = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
        msg = err["msg"].removeprefix("Value error, ")
        raise KitchenLayoutError(source, msg + tail, key, line, col) from None


def _position(node: Any, loc: tuple[Any, ...]) -> tuple[int | None, int | None]:
    """Line and column (1-based) of the YAML node at pydantic location ``loc`` (deepest found)."""
    if node is None:
        return None, None
    best = node
    for key in loc:
        child = None
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                if getattr(k, "value", None) == str(key):
                    child = k if v is None else v
                    break
        elif (
            isinstance(node, yaml.SequenceNode)
            and isinstance(key, int)
            and 0 <= key < len(node.value)
        ):
            child = node.value[key]
        if child is None:
            break
        node = best = child
    return best.start_mark.line + 1, best.start_mark.column + 1
