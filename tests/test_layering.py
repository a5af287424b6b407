"""The package layers import one way (docs/architecture.md).

Every ``import`` in ``src/yori`` is read from the source (lazy imports inside functions and
``TYPE_CHECKING`` blocks included) and checked against the layer table: a package may import
its own modules and packages of a lower layer, never a peer or a higher one. The engine never
imports a concrete skill (``yori.skills.builtin``): it reaches skills through the registry.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "yori"

LAYERS: dict[str, int] = {
    "exceptions": 0,
    "models": 0,
    "_optional": 1,
    "robot": 2,
    "planning": 3,
    "hardware": 3,
    "kitchen": 3,
    "learning": 4,
    "control": 4,
    "telemetry": 4,
    "schemas": 4,
    "grasping": 5,
    "world": 5,
    "skills": 6,
    "engine.compiler": 7,
    "engine.runtime": 8,
    "engine": 9,
    "engine.validation": 10,
    "scheduling": 10,
    "commands": 11,
    "cli": 12,
}
"""Layer of each package (``engine`` is ``engine/cell.py``: the recipe bound to its cell)."""

FORBIDDEN = {"engine": ("yori.skills.builtin",)}
"""Import prefixes a package (and its subpackages) may not use at all."""


def _package(module: str) -> str:
    """``yori.engine.runtime.executor`` -> ``engine.runtime``; ``yori.robot.model`` -> ``robot``."""
    parts = module.split(".")[1:]
    if parts[:1] == ["engine"] and len(parts) > 2:
        return f"engine.{parts[1]}"
    return parts[0] if parts else ""


def _module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    return ".".join(rel.parts).removesuffix(".__init__")


def _imports(path: Path) -> list[tuple[int, str]]:
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
            found += [(node.lineno, f"{node.module}.{a.name}") for a in node.names]
    return [(line, name) for line, name in found if name.startswith("yori.")]


def violations(root: Path = SRC) -> list[str]:
    """Every import that breaks the layer table, as ``file:line: a -> b``."""
    out: list[str] = []
    for path in sorted(root.rglob("*.py")):
        module = _module_name(path, root)
        if module == "yori":
            continue
        own = _package(module)
        if own not in LAYERS:
            out.append(f"{path.relative_to(root)}: package {own!r} has no layer in LAYERS")
            continue
        for line, name in _imports(path):
            target = _package(name)
            where = f"{path.relative_to(root)}:{line}"
            for prefix in FORBIDDEN.get(own.split(".")[0], ()):
                if name.startswith(prefix):
                    out.append(f"{where}: {own} imports the concrete skill module {name}")
            if target == own or target not in LAYERS:
                continue
            if LAYERS[target] >= LAYERS[own]:
                out.append(
                    f"{where}: {own} (layer {LAYERS[own]}) imports {name} ({target}, layer {LAYERS[target]})"
                )
    return sorted(set(out))


def test_imports_follow_the_layers() -> None:
    found = violations()
    assert not found, "imports against the layers:\n" + "\n".join(found)


def test_a_wrong_way_import_is_caught(tmp_path: Path) -> None:
    """The checker itself: a world module importing the engine, lazily, is reported."""
    pkg = tmp_path / "yori" / "world"
    pkg.mkdir(parents=True)
    (pkg / "state.py").write_text("def f():\n    from yori.engine.cell import Cell\n")
    eng = tmp_path / "yori" / "engine" / "runtime"
    eng.mkdir(parents=True)
    (eng / "x.py").write_text("from yori.skills.builtin.toss import Toss\n")
    found = violations(tmp_path / "yori")
    assert any("world/state.py:2" in v and "yori.engine.cell" in v for v in found)
    assert any("concrete skill" in v for v in found)


@pytest.mark.parametrize("package", sorted({p.split(".")[0] for p in LAYERS}))
def test_every_layer_exists(package: str) -> None:
    assert (SRC / package).exists() or (SRC / f"{package}.py").exists()
