"""The worked two-arm example of docs/recipes.md is the test recipe, and it plans.

The dish (``tests/engine/recipes/two_arm_sweep.yaml``) has the shipped dishes' structure: one
``parallel`` block per place, a two-branch block where the left arm takes the pan while the
right arm brings the squeegee over it, the two-arm ``sweep`` between blocks, ``waist: keep``
blocks while the pan is held (each with one branch: the other arm an obstacle).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from yori.cli import main
from yori.engine.compiler.compile import compile_or_raise
from yori.engine.compiler.plan import Parallel

ROOT = Path(__file__).resolve().parents[2]
RECIPE = ROOT / "tests" / "engine" / "recipes" / "two_arm_sweep.yaml"


def test_the_doc_shows_the_test_recipe() -> None:
    doc = (ROOT / "docs" / "recipes.md").read_text(encoding="utf-8")
    section = doc.split("## Writing a two-arm dish", 1)[1]
    (block,) = re.findall(r"```yaml\n(.*?)```", section.split("Step by step", 1)[0], re.S)
    text = RECIPE.read_text(encoding="utf-8")
    assert block == text[text.index("yori: 1") :]


def test_the_example_has_a_two_branch_block_and_a_two_arm_step() -> None:
    plan = compile_or_raise(RECIPE)
    blocks = [n for n in plan.root.walk() if isinstance(n, Parallel)]
    assert [dict(b.branches).keys() >= {"left", "right"} for b in blocks].count(True) == 1
    assert [c.skill for c in plan.skill_calls() if set(c.arms) == {"left", "right"}] == ["sweep"]


def test_the_example_passes_static_kinematic_dynamic(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(RECIPE), "--level", "dynamic", "--format", "json"]) == 0
    (report,) = json.loads(capsys.readouterr().out)["files"]
    assert report["levels_run"] == ["static", "kinematic", "dynamic"]
    assert [d for d in report["diagnostics"] if d["severity"] == "error"] == []
    # the warnings: in the two-branch block the right arm waits at ready in the left arm's way
    # to the pan's handle (docs/limitations.md item 4: the planner does not move a waiting arm
    # out of the way yet); the one-branch blocks after the sweep plan around the idle arm, so
    # the contacts there are gone
    assert [(d["code"], d["line"]) for d in report["diagnostics"]] == [
        ("K003", 35),
        # the pan wrist holds the level pan at 4.17 N m of its 4.2 N m 15-s rating; the
        # squeegee's 2 N press on the pan takes the 15 s RMS to 4.43 (docs/limitations.md 18)
        ("D004", 41),
    ]
    assert "right_forearm into left_tool_changer" in report["diagnostics"][0]["message"]
