"""The engine limits of docs/limitations.md that a test can show, one strict xfail each.

Each test asserts what an author would want and fails today because of the limit (its message
or its geometry, not any failure). When a change lifts a limit the test passes, the strict xfail
turns that into a failure, and whoever lifted it removes the marker and updates the list.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main

ROOT = Path(__file__).resolve().parents[1]
CELL_XML = ROOT / "src" / "yori" / "models" / "yori_kitchen" / "cell.xml"


def _validate(tmp_path: Path, steps: str, level: str, capsys: pytest.CaptureFixture[str]) -> str:
    recipe = tmp_path / "limit.yaml"
    recipe.write_text(f"yori: 1\nkind: recipe\nname: limit\nsteps:\n{steps}", encoding="utf-8")
    main(["validate", str(recipe), "--level", level])
    captured = capsys.readouterr()
    return captured.out + captured.err


def test_1_a_block_names_its_waist_angle(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Lifted: ``waist: 60 deg`` beside the branches turns the waist there before the block."""
    from yori.engine.cell import Cell

    steps = (
        "  - parallel:\n"
        "      waist: 60 deg\n"
        "      left:\n"
        "        - move: {arm: left, to: spice_dispenser.outlet}\n"
    )
    out = _validate(tmp_path, steps, "kinematic", capsys)
    assert "1 ok, 0 invalid" in out, out
    predicted = Cell.from_recipe(tmp_path / "limit.yaml").predict()
    (turn,) = [p for p in predicted if p.call.skill == "waist_turn"]
    assert turn.plan is not None
    assert abs(float(turn.plan.q_end[0]) - np.radians(60.0)) < 1e-9


@pytest.mark.slow
def test_2_a_blocked_waist_turn_with_a_held_pot_is_planned_around_the_modules(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    steps = (
        "  - parallel:\n"
        "      left:\n"
        "        - tool_change: {arm: left, tool: pot}\n"
        "        - move: {arm: left, pose: ready}\n"
        "  - parallel:\n"
        "      left:\n"
        "        - transport: {arm: left, object: pot, to: spice_dispenser.pot_approach}\n"
    )
    pytest.importorskip("ompl")
    out = _validate(tmp_path, steps, "dynamic", capsys)
    assert "1 ok, 0 invalid" in out, out  # a tucked turn alone still hits the dispenser


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="docs/limitations.md item 5")
def test_5_a_worn_tool_cannot_grasp(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    steps = (
        "  - parallel:\n"
        "      left:\n"
        "        - tool_change: {arm: left, tool: tongs}\n"
        "  - parallel:\n"
        "      left:\n"
        "        - grasp: {arm: left, object: steak, tool: tongs}\n"
    )
    out = _validate(tmp_path, steps, "kinematic", capsys)
    assert "grasping with a worn tool such as the tongs is not modelled" not in out, out


def _top_at_centre(body: ET.Element) -> float:
    """Highest point (body frame, m) of the body's geoms over its own axis (x = y = 0)."""
    top = -1.0
    for geom in body.iter("geom"):
        x, y, z = (float(v) for v in geom.get("pos", "0 0 0").split())
        size = [float(v) for v in geom.get("size", "0").split()]
        kind = geom.get("type", "sphere")
        if kind == "cylinder" and x * x + y * y <= size[0] ** 2:
            top = max(top, z + size[1])
        elif kind == "box" and abs(x) <= size[0] and abs(y) <= size[1]:
            top = max(top, z + size[2])
    return top


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="docs/limitations.md item 7")
def test_7_the_simulated_pan_is_hollow() -> None:
    """Food in the pan should rest on its floor (a few mm up), as the plan's belief has it."""
    root = ET.parse(CELL_XML).getroot()
    (pan,) = [b for b in root.iter("body") if b.get("name") == "induction_pan"]
    top = _top_at_centre(pan)
    assert top <= 0.01, f"the pan's geometry over its centre reaches {top:.3f} m (a solid disc)"
