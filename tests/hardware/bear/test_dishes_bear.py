"""The warm-up and a whole shipped dish over the emulated BEAR buses (firmware models, frames,
driver checks; the kitchen's MuJoCo scene behind them) complete, their logs read back with no
fault or safe stop, and every joint stays within its limits. The dish run here is Spicy Fried
Chicken (the quickest over the buses, about 2 minutes); all four dishes and the warm-up run in
``benchmarks/bear_dishes.py`` (wall times and real-time factors in docs/performance.md)."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_OK

RECIPES = Path(__file__).resolve().parents[3] / "recipes"
DISHES = [
    "steak_frites.yaml",
    "tomato_penne_pasta.yaml",
    "spicy_fried_chicken.yaml",
    "brownie.yaml",
]


def _executes(recipe: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from yori.robot.description import load_description
    from yori.telemetry.limits import check_joint_limits
    from yori.telemetry.reader import read_log

    log = tmp_path / f"{recipe}.mcap"
    args = ["execute", str(RECIPES / recipe), "--backend", "bear", "--emulate"]
    code = main([*args, "--record", str(log), "--quiet"])
    out = capsys.readouterr()
    assert code == EXIT_OK, out.out + out.err
    data = read_log(log)
    assert data.complete
    started = {e.step_id for e in data.events if e.kind == "step_started"}
    succeeded = {e.step_id for e in data.events if e.kind == "step_succeeded"}
    assert started and started == succeeded
    bad = ("step_failed", "step_cancelled", "fault", "safe_stop")
    assert not [e for e in data.events if e.kind in bad]
    assert check_joint_limits(data, load_description(), tolerance={"position": 0.005}) == []


def test_warmup_over_the_bear_buses(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _executes("warmup.yaml", tmp_path, capsys)


@pytest.mark.slow
def test_a_whole_dish_over_the_bear_buses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _executes("spicy_fried_chicken.yaml", tmp_path, capsys)
