"""``parallel: {waist: keep, ...}``: a block that works from the waist angle it starts at."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from yori.cli import main
from yori.engine.cell import Cell
from yori.engine.compiler.compile import compile_file, compile_or_raise
from yori.engine.compiler.plan import Parallel

RECIPE = """yori: 1
kind: recipe
name: keep
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.pan_face}
    name: face the dispenser
  - parallel:
      WAIST
      right:
        - move: {arm: right, to: cooktop.squeegee_wait}
    name: right arm over the pan
"""


def _cell(tmp_path: Path, waist: str) -> Cell:
    path = tmp_path / "keep.yaml"
    path.write_text(RECIPE.replace("WAIST", waist), encoding="utf-8")
    return Cell.from_recipe(path)


def test_keep_compiles_to_a_block_that_keeps_the_waist(tmp_path: Path) -> None:
    path = tmp_path / "keep.yaml"
    path.write_text(RECIPE.replace("WAIST", "waist: keep"), encoding="utf-8")
    blocks = [n for n in compile_or_raise(path).root.steps if isinstance(n, Parallel)]
    assert [b.keep_waist for b in blocks] == [False, True]
    assert [arm for arm, _ in blocks[1].branches] == ["right"]


def test_waist_other_than_keep_is_an_error_at_its_line(tmp_path: Path) -> None:
    path = tmp_path / "keep.yaml"
    path.write_text(RECIPE.replace("WAIST", "waist: turn"), encoding="utf-8")
    errors = compile_file(path).errors
    assert [e.code for e in errors] == ["S003"]
    assert errors[0].position.line == 11 and "'keep'" in errors[0].message


def test_the_kept_block_does_not_turn_the_waist_a_default_block_does(tmp_path: Path) -> None:
    waists = {}
    for waist in ("waist: keep", ""):
        predicted = _cell(tmp_path, waist).predict()
        assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
        turns = [p for p in predicted if p.call.skill == "waist_turn"]
        facing = float(turns[0].plan.q_end[0])  # type: ignore[union-attr]
        second = turns[1].plan
        assert second is not None
        waists[waist] = (facing, float(predicted[-1].plan.q_end[0]), second.segments)  # type: ignore[union-attr]
    facing, end, segments = waists["waist: keep"]
    assert segments == () and end == facing  # no turn: the right arm reaches from there
    facing, end, segments = waists[""]
    assert segments and abs(end - facing) > np.radians(10.0)  # turned to face the cooktop


def test_plan_tree_says_the_block_keeps_the_waist(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "keep.yaml"
    path.write_text(RECIPE.replace("WAIST", "waist: keep"), encoding="utf-8")
    assert main(["plan", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    kept = [line for line in lines if "right arm over the pan  parallel" in line]
    turned = [line for line in lines if "face the dispenser  parallel" in line]
    assert len(kept) == 1 and kept[0].endswith("(waist kept)"), lines
    assert len(turned) == 1 and "(waist " in turned[0] and "kept" not in turned[0]


def test_a_written_angle_compiles_to_radians_and_the_turn_ends_there(tmp_path: Path) -> None:
    path = tmp_path / "keep.yaml"
    path.write_text(RECIPE.replace("WAIST", "waist: 10 deg"), encoding="utf-8")
    blocks = [n for n in compile_or_raise(path).root.steps if isinstance(n, Parallel)]
    assert [b.waist_angle for b in blocks] == [None, np.radians(10.0)]
    assert not blocks[1].keep_waist
    predicted = Cell.from_recipe(path).predict()
    assert all(p.error is None for p in predicted), [str(p.error) for p in predicted]
    turns = [p.plan for p in predicted if p.call.skill == "waist_turn"]
    assert abs(float(turns[1].q_end[0]) - np.radians(10.0)) < 1e-9  # type: ignore[union-attr]


def test_an_angle_outside_the_waist_range_is_an_error_at_its_line(tmp_path: Path) -> None:
    for bad, why in (("waist: 170 deg", "outside the waist's range"), ("waist: 2 m", "angle")):
        path = tmp_path / "keep.yaml"
        path.write_text(RECIPE.replace("WAIST", bad), encoding="utf-8")
        errors = compile_file(path).errors
        assert [e.code for e in errors] == ["S003"], errors
        assert errors[0].position.line == 11 and why in errors[0].message, errors[0].message
        assert "-150 deg to 150 deg" in errors[0].message
