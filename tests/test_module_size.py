"""Modules and functions stay small enough to read (docs/architecture.md, "Sizes").

A module in ``src/yori`` holds at most :data:`MAX_MODULE_LINES` lines; a function (or method)
at most :data:`MAX_FUNCTION_LINES`, unless its docstring says why it reads best whole in a
sentence with :data:`MARKER` ("Long because it writes one MJCF document top to bottom.").
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "yori"
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60
MARKER = "Long because"

OVERSIZED_MODULES: dict[str, str] = {
    # Modules still over the limit whose split is under way (issue 14, "No module over ~400
    # lines"). Each entry must still be over the limit: once its split lands, the test asks
    # for it to be taken off this list.
}
"""Path (under ``src/yori``) -> why it is still allowed to be over :data:`MAX_MODULE_LINES`."""


def _modules(root: Path = SRC) -> list[Path]:
    return sorted(root.rglob("*.py"))


def _lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def long_functions(path: Path, limit: int = MAX_FUNCTION_LINES) -> list[str]:
    """``file:line name (N lines)`` of each function in ``path`` over ``limit`` lines whose
    docstring does not give the reason (:data:`MARKER`)."""
    out = []
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        assert node.end_lineno is not None
        length = node.end_lineno - node.lineno + 1
        doc = ast.get_docstring(node) or ""
        if length > limit and not _gives_reason(doc):
            out.append(f"{path}:{node.lineno} {node.name} ({length} lines)")
    return out


def _gives_reason(doc: str) -> bool:
    """Whether a docstring holds the marker followed by a reason (a few words, not nothing)."""
    at = doc.find(MARKER)
    return at >= 0 and len(doc[at + len(MARKER) :].split()) >= 3


def test_no_module_is_over_the_limit() -> None:
    over = [
        f"{p.relative_to(SRC)} ({n} lines)"
        for p in _modules()
        if (n := _lines(p)) > MAX_MODULE_LINES and str(p.relative_to(SRC)) not in OVERSIZED_MODULES
    ]
    assert not over, (
        f"modules over {MAX_MODULE_LINES} lines (split them into modules named for what they "
        "hold): " + ", ".join(over)
    )


def test_the_allow_list_holds_only_modules_still_over_the_limit() -> None:
    stale = [
        f"{name} ({_lines(SRC / name) if (SRC / name).exists() else 'gone'})"
        for name in OVERSIZED_MODULES
        if not (SRC / name).exists() or _lines(SRC / name) <= MAX_MODULE_LINES
    ]
    assert not stale, "take these off OVERSIZED_MODULES: " + ", ".join(stale)


def test_no_function_is_over_the_limit_without_a_reason() -> None:
    found = [entry for p in _modules() for entry in long_functions(p)]
    assert not found, (
        f"functions over {MAX_FUNCTION_LINES} lines: split them into named helpers, or say "
        f"why one reads best whole in its docstring ({MARKER!r} ...): " + "; ".join(found)
    )


@pytest.mark.parametrize(
    ("doc", "ok"),
    [
        ("Do it.\n\nLong because it writes one MJCF document top to bottom.", True),
        ("Do it.", False),
        ("Do it. Long because.", False),
    ],
)
def test_a_long_function_passes_only_with_a_reason(tmp_path: Path, doc: str, ok: bool) -> None:
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_FUNCTION_LINES))
    path = tmp_path / "m.py"
    path.write_text(f'def f() -> None:\n    """{doc}"""\n{body}\n', encoding="utf-8")
    assert (long_functions(path) == []) is ok
    short = tmp_path / "s.py"
    short.write_text('def g() -> None:\n    """Do it."""\n    return None\n', encoding="utf-8")
    assert long_functions(short) == []
