"""Exported JSON Schemas: in sync with the shipped copies, and they check real files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from jsonschema import Draft202012Validator

from yori.cli import main
from yori.engine.compiler.json_schema import SCHEMA_KINDS, schema_text

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "src" / "yori" / "schemas" / "json"
FILES = {
    "recipe": sorted((ROOT / "recipes").glob("*.yaml")),
    "motion": sorted((ROOT / "src" / "yori" / "data" / "motions").glob("*.yaml")),
    "kitchen": sorted((ROOT / "src" / "yori" / "data" / "kitchens").glob("*.yaml")),
}


def _validator(kind: str) -> Draft202012Validator:
    schema = json.loads((SHIPPED / f"{kind}.schema.json").read_text(encoding="utf-8"))
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_shipped_schema_in_sync(kind: str) -> None:
    shipped = (SHIPPED / f"{kind}.schema.json").read_text(encoding="utf-8")
    assert shipped == schema_text(kind), "run: yori-cli schema export src/yori/schemas/json"


def test_export_command_writes_every_kind(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["schema", "export", str(tmp_path / "out")]) == 0
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == sorted(f"{k}.schema.json" for k in SCHEMA_KINDS)
    assert len(capsys.readouterr().out.splitlines()) == len(SCHEMA_KINDS)


@pytest.mark.parametrize(
    ("kind", "path"),
    [(k, p) for k, paths in FILES.items() for p in paths],
    ids=lambda v: getattr(v, "name", v),
)
def test_schema_accepts_shipped_file(kind: str, path: Path) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    errors = [e.message for e in _validator(kind).iter_errors(data)]
    assert errors == []
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    target = (path.parent / first.split("$schema=")[1]).resolve()
    assert target == (SHIPPED / f"{kind}.schema.json").resolve()


@pytest.mark.parametrize(
    "step",
    [
        {"trasnport": {"arm": "left"}},
        {"move": {"arm": "left", "pose": "home", "speeed": 1}},
        {"move": {"arm": "left", "pose": "home"}, "retyr": 1},
        {"toss": {"arm": "left", "object": "x", "amplitude": "four", "frequency": 2}},
        {"parallel": {"middle": []}},
    ],
)
def test_schema_rejects_bad_steps(step: dict) -> None:
    recipe = {"yori": 1, "kind": "recipe", "name": "t", "steps": [step]}
    assert list(_validator("recipe").iter_errors(recipe))


def test_schema_accepts_placeholders() -> None:
    step = {"toss": {"arm": "${arm}", "object": "x", "amplitude": "${a}", "frequency": 2}}
    recipe = {"yori": 1, "kind": "recipe", "name": "t", "steps": [step]}
    assert list(_validator("recipe").iter_errors(recipe)) == []


def test_recipes_doc_generated_parts_up_to_date() -> None:
    from yori.engine.compiler.reference_doc import refresh

    doc = (ROOT / "docs" / "recipes.md").read_text(encoding="utf-8")
    assert refresh(doc) == doc, "run: python -m yori.engine.compiler.reference_doc docs/recipes.md"
    assert "### `transport`" in doc and "| `C002` |" in doc
