"""``yori-cli execute`` progress: JSON lines with --json, nothing with --quiet, plain lines piped."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from yori.cli import main
from yori.commands._progress import Progress, choose_mode

ROOT = Path(__file__).resolve().parents[2]


def test_modes() -> None:
    assert choose_mode(quiet=False, as_json=True, tty=True) == "json"
    assert choose_mode(quiet=True, as_json=False, tty=True) == "quiet"
    assert choose_mode(quiet=False, as_json=False, tty=True) == "bar"
    assert choose_mode(quiet=False, as_json=False, tty=False) == "lines"


def test_bar_follows_the_steps(capsys: pytest.CaptureFixture[str]) -> None:
    p = Progress("bar", estimate=10.0, steps=3)
    p.event("step_started", 2.5, {"step_id": "1.2", "step_name": "move"})
    task = p._bar.tasks[0]
    assert task.completed == 2.5 and task.total == 10.0
    assert task.fields["step"] == "1.2 move" and task.fields["left"] == "~8 s left"
    p.close()


@pytest.mark.slow
def test_execute_json_quiet_and_piped(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    recipe = str(ROOT / "recipes" / "warmup.yaml")
    assert main(["execute", recipe, "--record", str(tmp_path / "a.mcap"), "--json"]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    kinds = [r["kind"] for r in lines]
    assert kinds[0] == "run_started" and kinds[-2:] == ["run_finished", "summary"]
    started = [r for r in lines if r["kind"] == "step_started"]
    assert len(started) >= 6 and all(0 <= r["t"] <= lines[-1]["simulated_s"] for r in started)
    assert [r["t"] for r in lines[:-1]] == sorted(r["t"] for r in lines[:-1])
    assert lines[-1]["status"] == "completed" and lines[-1]["log"].endswith("a.mcap")

    assert main(["execute", recipe, "--record", str(tmp_path / "b.mcap"), "--quiet"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("warmup: completed after") and not any(
        "step_started" in x for x in out
    )

    assert main(["execute", recipe, "--record", str(tmp_path / "c.mcap")]) == 0  # piped
    out = capsys.readouterr().out.splitlines()
    steps = [x for x in out if "step_started" in x]
    assert len(steps) == len(started) and all(x.startswith("[") and "s left)" in x for x in steps)
