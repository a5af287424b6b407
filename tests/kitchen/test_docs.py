"""docs/kitchen.md's frame table: every frame the shipped dishes name, with the arms the IK finds."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from yori.commands.kitchen import arm_reach
from yori.engine.compiler.compile import compile_or_raise
from yori.kitchen import KitchenLayout

ROOT = Path(__file__).resolve().parents[2]
ROW = re.compile(r"^\| `(?P<name>[\w.]+)` \| (?P<kind>\w+) \| [^|]+ \| (?P<arms>[^|]+) \|")


def _strings(value: Any) -> list[str]:
    if isinstance(value, str):
        return [value]
    if isinstance(value, list | tuple):
        return [s for v in value for s in _strings(v)]
    if isinstance(value, dict):
        return [s for v in value.values() for s in _strings(v)]
    return []


def _table() -> dict[str, tuple[str, str]]:
    text = (ROOT / "docs" / "kitchen.md").read_text(encoding="utf-8")
    section = text.split("## Frames of the default cell", 1)[1]
    rows = (ROW.match(line) for line in section.splitlines())
    return {m["name"]: (m["kind"], m["arms"].strip()) for m in rows if m}


def test_the_table_lists_every_frame_the_dishes_name(layout: KitchenLayout) -> None:
    frames = layout.frames()
    named = {
        s
        for recipe in sorted((ROOT / "recipes").glob("*.yaml"))
        for call in compile_or_raise(recipe).skill_calls()
        for s in _strings(call.params.model_dump())
        if s in frames
    }
    assert len(named) > 30  # the walk finds the frames: the dishes name about 34
    table = _table()
    assert sorted(named - set(table)) == []
    assert set(table) == set(frames)  # and nothing that is not a frame of the cell


def test_the_arms_column_is_what_the_ik_finds(layout: KitchenLayout) -> None:
    for name, (kind, arms) in _table().items():
        frame = layout.frame(name)
        assert kind == str(frame.kind), name
        ik = {arm: arm_reach(layout, frame, arm) for arm in ("left", "right")}
        exact = "+".join(a for a, r in ik.items() if r["exact_waist_deg"]) or "-"
        relaxed = "+".join(a for a, r in ik.items() if r["waist_deg"] and not r["exact_waist_deg"])
        assert arms == exact + (f" ({relaxed})" if relaxed else ""), name
