"""``yori-cli validate``'s progress: JSON lines (``--json``), the bar's fractions, and the
plain report unchanged when piped. In-process through ``yori.cli.main``; small recipes that
plan in a few seconds (no friction estimate: nothing is grasped)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from yori.cli import main
from yori.commands._validate_progress import ValidateProgress
from yori.engine.validation.progress import Stage, file_fraction
from yori.exceptions import EXIT_INVALID, EXIT_OK

RECIPE = """yori: 1
kind: recipe
name: {name}
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {{device: deep_fryer, command: heat, setpoint: 180 degC}}
    name: preheat
  - move: {{arm: left, pose: ready}}
  - wait: {{duration: 1 s}}
"""


def _recipe(tmp_path: Path, name: str = "small") -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(RECIPE.format(name=name), encoding="utf-8")
    return path


def _json_lines(text: str) -> list[dict[str, object]]:
    return [json.loads(line) for line in text.splitlines() if line.strip()]


def test_json_lines_name_every_level_and_step_then_the_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _recipe(tmp_path)
    code = main(["validate", str(path), "--level", "kinematic", "--jobs", "1", "--json"])
    assert code == EXIT_OK
    lines = _json_lines(capsys.readouterr().out)
    assert [line["kind"] for line in lines] == [
        "level", "level", "step", "step", "step", "file", "summary",
    ]  # fmt: skip
    assert [line.get("level") for line in lines[:2]] == ["static", "kinematic"]
    steps = lines[2:5]
    assert [s["step"] for s in steps] == ["preheat", "move", "wait"]
    assert [s["done"] for s in steps] == [0.0, 0.3333, 0.6667]
    assert {s["level"] for s in steps} == {"kinematic"} and {s["file"] for s in lines[:6]} == {
        str(path)
    }
    assert lines[5] == {"kind": "file", "file": str(path), "ok": True}
    summary = lines[6]
    assert summary["ok"] is True and summary["exit_code"] == 0 and summary["level"] == "kinematic"
    (file,) = summary["files"]  # type: ignore[misc]
    assert file["levels_run"] == ["static", "kinematic"]


def test_json_lines_come_back_from_the_worker_processes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    paths = [_recipe(tmp_path, "first"), _recipe(tmp_path, "second")]
    code = main(["validate", *map(str, paths), "--level", "static", "--jobs", "2", "--json"])
    assert code == EXIT_OK
    lines = _json_lines(capsys.readouterr().out)
    assert lines[-1]["kind"] == "summary" and len(lines) == 5
    for path in paths:  # each file: its static level, then done (order across files: any)
        mine = [line["kind"] for line in lines[:-1] if line["file"] == str(path)]
        assert mine == ["level", "file"]


def test_piped_output_is_the_plain_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _recipe(tmp_path)
    assert main(["validate", str(path), "--level", "kinematic", "--jobs", "1"]) == EXIT_OK
    out = capsys.readouterr()
    assert out.out.splitlines() == [
        f"{path}: ok (recipe; levels: static, kinematic)",
        "1 file checked: 1 ok, 0 invalid (0 errors, 0 warnings)",
    ]
    assert out.err == ""
    assert main(["validate", str(path), "--level", "static", "--quiet"]) == EXIT_OK
    assert capsys.readouterr().out.splitlines()[-1].startswith("1 file checked: 1 ok")


def test_json_with_another_format_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _recipe(tmp_path)
    assert main(["validate", str(path), "--json", "--format", "junit"]) == EXIT_INVALID
    assert "drop --format junit" in capsys.readouterr().err


def test_the_bar_advances_by_the_levels_weights(tmp_path: Path) -> None:
    levels = ("static", "kinematic")  # weights 0.05 and 0.4
    kinematic_half = Stage("a.yaml", "step", "kinematic", "move", 0.5)
    assert file_fraction(Stage("a.yaml", "level", "static"), levels) == 0.0
    assert file_fraction(kinematic_half, levels) == pytest.approx(0.25 / 0.45)
    assert file_fraction(Stage("a.yaml", "file", ok=False), levels) == 1.0
    bar = ValidateProgress("bar", [Path("a.yaml"), Path("b.yaml")], levels)
    try:
        bar.stage(kinematic_half)
        bar.stage(Stage("b.yaml", "file"))
        (task,) = bar._bar.tasks
        assert task.completed == pytest.approx(1 + 0.25 / 0.45)
        assert task.fields["now"] == "a.yaml kinematic move" or task.fields["now"] == "b.yaml"
        assert task.fields["files"] == "1/2 files"
    finally:
        bar.close()
