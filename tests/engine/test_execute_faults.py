"""Execute over the BEAR hardware path (emulated) and under faults: safe stop, complete log."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.exceptions import EXIT_FAULT, EXIT_INTERRUPTED

ROOT = Path(__file__).resolve().parents[2]
WARMUP = ROOT / "recipes" / "warmup.yaml"


def _kinds(path: Path) -> list[str]:
    from yori.telemetry.reader import read_log

    return [e.kind for e in read_log(path).events]


@pytest.mark.slow
def test_emulated_bear_bus_runs_the_recipe_like_the_simulation(tmp_path: Path) -> None:
    from yori.telemetry.reader import read_log

    sim, bear = tmp_path / "sim.mcap", tmp_path / "bear.mcap"
    assert main(["execute", str(WARMUP), "--record", str(sim), "--quiet", "--no-fast-forward"]) == 0
    args = [
        "execute",
        str(WARMUP),
        "--backend",
        "bear",
        "--emulate",
        "--record",
        str(bear),
        "--quiet",
        "--no-fast-forward",  # tick for tick with the simulation's run
    ]
    assert main(args) == 0
    a, b = read_log(sim).joints, read_log(bear).joints
    n = min(len(a.t), len(b.t))
    assert n > 3000
    # the bus reports the state one tick late (a reply carries the state before its command
    # acts, as on hardware), so the closed loops differ slightly but not more
    err = np.abs(np.asarray(a.q)[:n] - np.asarray(b.q)[:n]).max()
    print(f"max |q_sim - q_bear| = {err:.2e} rad over {n} ticks")
    assert err < 0.02


@pytest.mark.slow
def test_injected_actuator_fault_ends_in_a_safe_stop_with_a_complete_log(tmp_path: Path) -> None:
    from yori.telemetry.reader import read_log

    log = tmp_path / "fault.mcap"
    args = ["execute", str(WARMUP), "--backend", "bear", "--emulate", "--inject", "silent:4@1.0"]
    code = main([*args, "--record", str(log), "--quiet"])
    assert code == EXIT_FAULT
    data = read_log(log)
    assert data.complete
    assert [f.joint for f in data.faults][:1] == ["left_elbow"]
    kinds = [e.kind for e in data.events]
    assert "fault" in kinds and "safe_stop" in kinds and kinds[-1] == "run_finished"
    assert kinds.index("fault") < kinds.index("safe_stop")
    assert "step_cancelled" in kinds  # the running steps are closed, not left open
    fault_t = data.faults[0].t
    assert 1.0 <= fault_t < 1.01  # detected within 10 ticks of the node going silent
    # the reason names the step that was running (a leaf), not the recipe's top-level sequence
    report = json.loads(log.with_suffix(".report.json").read_text())
    running = [s for s in report["steps"] if s["started"] <= fault_t and s["step"].count(".") >= 1]
    assert re.match(r"during step 1\.\d+(\.\d+)* '", report["reason"]), report["reason"]
    assert f"'{running[-1]['name']}'" in report["reason"]


def test_bad_injection_is_invalid_input(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["execute", str(WARMUP), "--backend", "bear", "--emulate", "--inject", "melt:4"])
    assert code == 2
    assert "expected silent:<bear id 1-11>@<seconds>" in capsys.readouterr().err


@pytest.mark.slow
def test_sigint_during_execute_stops_safely_and_closes_the_log(tmp_path: Path) -> None:
    recipe = tmp_path / "long.yaml"
    recipe.write_text(
        "yori: 1\nkind: recipe\nname: long\nkitchen: kitchens/yori_cell.yaml\nsteps:\n"
        "  - move: {arm: left, pose: ready}\n  - move: {arm: left, pose: home}\n"
        "  - move: {arm: left, pose: ready}\n  - move: {arm: left, pose: home}\n"
        "  - move: {arm: left, pose: ready}\n  - move: {arm: left, pose: home}\n",
        encoding="utf-8",
    )
    log = tmp_path / "long.mcap"
    cmd = [
        sys.executable,
        "-m",
        "yori.cli",
        "execute",
        str(recipe),
        "--record",
        str(log),
        "--realtime",
    ]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ)
    )
    deadline = time.time() + 60
    part = log.with_name(log.name + ".part")  # the run writes here until it closes
    while time.time() < deadline and not (
        part.exists() and part.stat().st_size > 0 and "move" in str(_kinds_safe(part))
    ):
        time.sleep(0.2)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _out, err = proc.communicate(timeout=60)
    assert proc.returncode == EXIT_INTERRUPTED, err.decode()
    assert b"Traceback" not in err
    kinds = _kinds(log)
    assert "interrupted" in kinds and "safe_stop" in kinds
    assert kinds[-1] == "run_finished"


def _kinds_safe(path: Path) -> list[str]:
    try:
        from yori.telemetry.reader import read_log

        return [e.step_name or "" for e in read_log(path).events]
    except Exception:
        return []
