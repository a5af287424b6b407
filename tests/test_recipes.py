"""Every shipped recipe and motion passes static validation against the default kitchen."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from yori.engine.compiler.compile import compile_or_raise
from yori.engine.compiler.plan import Parallel
from yori.engine.validation.checks import validate_files

ROOT = Path(__file__).resolve().parents[1]
RECIPES = sorted((ROOT / "recipes").rglob("*.yaml"))
MOTIONS = sorted((ROOT / "src" / "yori" / "data" / "motions").glob("*.yaml"))
DISHES = ("steak_frites", "tomato_penne_pasta", "spicy_fried_chicken", "brownie")


def test_the_four_dishes_ship() -> None:
    assert {p.stem for p in RECIPES} >= set(DISHES)


@pytest.mark.parametrize("path", RECIPES + MOTIONS, ids=lambda p: p.stem)
def test_static_validation_passes(path: Path) -> None:
    report = validate_files([path], level="static")
    assert [d.format() for d in report.files[0].diagnostics] == []
    assert report.exit_code == 0


def test_steak_frites_in_full_detail() -> None:
    plan = compile_or_raise(ROOT / "recipes" / "steak_frites.yaml")
    calls = list(plan.skill_calls())
    skills = Counter(c.skill for c in calls)
    for needed in ("pour", "transport", "toss", "dispense", "sweep", "tool_change", "appliance"):
        assert skills[needed] >= 1, needed
    devices = {c.params.device for c in calls if c.skill == "appliance"}  # type: ignore[attr-defined]
    assert {"deep_fryer", "cooktop", "trolley"} <= devices
    sweep = next(c for c in calls if c.skill == "sweep")
    assert set(sweep.arms) == {"left", "right"}
    toss = next(c for c in calls if c.skill == "toss" and c.label.startswith("toss"))
    assert toss.params.stiffness == "soft"  # type: ignore[attr-defined]
    assert any(isinstance(n, Parallel) for n in plan.root.walk())
    assert all(c.pos.line > 0 for c in calls)
