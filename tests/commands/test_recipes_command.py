"""``yori-cli recipes list|copy``: the shipped dishes are package data, a copy validates anywhere."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main
from yori.commands.recipes import dish_files
from yori.exceptions import EXIT_INVALID

ROOT = Path(__file__).resolve().parents[2]


def test_every_dish_of_the_repository_ships() -> None:
    shipped = dish_files()
    assert set(shipped) == {p.stem for p in (ROOT / "recipes").glob("*.yaml")}
    for name, path in shipped.items():
        assert path.read_bytes() == (ROOT / "recipes" / f"{name}.yaml").read_bytes()


def test_list_and_copy(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["recipes", "list"]) == 0
    rows = capsys.readouterr().out.splitlines()
    assert len(rows) == len(dish_files())
    warm = next(r for r in rows if r.startswith("warmup "))
    assert " 5 steps  Preheat the fryer" in warm
    out = tmp_path / "mine"
    assert main(["recipes", "copy", "warmup", str(out)]) == 0
    assert (out / "warmup.yaml").read_bytes() == dish_files()["warmup"].read_bytes()
    capsys.readouterr()
    assert main(["recipes", "copy", "warmup", str(out)]) == EXIT_INVALID  # never overwrites
    assert "exists" in capsys.readouterr().err
    assert main(["recipes", "copy", "warmpu", str(out)]) == EXIT_INVALID
    assert "did you mean 'warmup'" in capsys.readouterr().err
    # the copy, outside the repository, validates against the packaged kitchen and motions
    assert main(["validate", str(out / "warmup.yaml"), "--level", "static", "--jobs", "1"]) == 0
