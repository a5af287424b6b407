"""Every recipe shown in the README and docs/ validates: a new user copies them first.

Each fenced ``yaml`` block that is a whole recipe (``kind: recipe`` with ``steps:``) is
written to a file and validated at the dynamic level; it must have no error. (The README's
example once asked the right arm to pick from the shelf, which it cannot reach at any waist
angle the fry basket allows the left arm: refused by ``validate``.)
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from yori.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _recipes() -> list[tuple[str, str]]:
    out = []
    for doc in DOCS:
        blocks = re.findall(r"```yaml\n(.*?)```", doc.read_text(encoding="utf-8"), re.S)
        for i, block in enumerate(blocks):
            if re.search(r"^kind: recipe", block, re.M) and re.search(r"^steps:", block, re.M):
                out.append((f"{doc.name}#{i}", block))
    return out


RECIPES = _recipes()


def test_the_docs_show_recipes() -> None:
    names = [name for name, _ in RECIPES]
    assert any(n.startswith("README.md") for n in names)
    assert any(n.startswith("recipes.md") for n in names)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "text"), RECIPES, ids=[n for n, _ in RECIPES])
def test_a_recipe_of_the_docs_validates(
    name: str, text: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    recipe = tmp_path / (re.sub(r"\W", "_", name) + ".yaml")
    recipe.write_text(text, encoding="utf-8")
    code = main(["validate", str(recipe), "--level", "dynamic", "--jobs", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "error[" not in out
