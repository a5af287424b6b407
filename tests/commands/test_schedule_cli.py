"""``yori-cli schedule``: prints a checked schedule; bad input is exit 2 with a clear message."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")
pytest.importorskip("mujoco", reason="plan-time collision checks need the 'sim' extra")

from yori.cli import main

WARMUP = Path(__file__).resolve().parents[2] / "recipes" / "warmup.yaml"


def test_two_warmups_share_the_preheat(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schedule", str(WARMUP), "--count", "2", "--json", "--time-limit", "3"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["orders"] == {"o1": "warmup", "o2": "warmup"}
    assert out["status"] in ("optimal", "feasible")
    ids = [t["id"] for t in out["tasks"]]
    assert ids.count("service/deep_fryer.heat") == 1
    assert {t["order"] for t in out["tasks"]} == {None, "o1", "o2"}
    # the arms cannot run both orders' moves at once: at least every arm task's time
    arm_time = sum(t["end"] - t["start"] for t in out["tasks"] if t["arms"] == ["left"])
    assert out["makespan"] >= arm_time / 2 - 1e-6
    assert out["makespan"] <= out["file_order_time"] + 1.0


def test_text_output_names_the_figures(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schedule", str(WARMUP), "--time-limit", "3", "--arms"]) == 0
    text = capsys.readouterr().out
    assert "makespan" in text and "in file order" in text and "swap arms" in text
    assert "preheat fryer" not in text  # --arms: no appliance tasks


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--count", "0"], "--count 0"),
        (["--hold-max", "nonsense"], "STEP=SECONDS"),
        (["--hold-max", "no such step=5"], "no recipe given has a step named"),
        (["--time-limit", "-1"], "--time-limit"),
    ],
)
def test_bad_input_is_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["schedule", str(WARMUP), *argv]) == 2
    assert message in capsys.readouterr().err


def test_a_missing_recipe_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schedule", str(tmp_path / "nope.yaml")]) == 2
    assert "no such recipe file" in capsys.readouterr().err
