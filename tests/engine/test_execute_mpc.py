"""``controller: mpc``: a step's segment runs under the jerk-optimised MPC, and the log says so."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main

ROOT = Path(__file__).resolve().parents[2]
RECIPE = ROOT / "tests" / "engine" / "recipes" / "mpc_toss.yaml"


@pytest.mark.slow
def test_a_toss_under_mpc_tracks_and_the_log_names_the_controller(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.telemetry.reader import read_log

    log = tmp_path / "mpc_toss.mcap"
    code = main(["execute", str(RECIPE), "--record", str(log), "--quiet"])
    out = capsys.readouterr().out
    assert code == 0, out
    data = read_log(log)
    assert not [e for e in data.events if e.kind in ("step_failed", "fault", "safe_stop")]
    (finished,) = [e for e in data.events if e.kind == "run_finished"]
    controllers = finished.details["controllers"]
    # the toss (3 cycles + 2 ramp periods at 1.5 Hz: 3.335 s on its 5 ms grid) ran under the
    # MPC on the left arm
    ticks = controllers["ticks"]
    assert ticks["left"]["mpc"] == pytest.approx(3335, abs=2)
    assert "mpc" not in ticks["right"]
    mpc = controllers["mpc"]["left"]
    assert mpc["segments"] == 1
    assert mpc["solves"] == pytest.approx(mpc["ticks"] / 10, abs=1)  # re-solved every 10 ms
    assert mpc["failed_solves"] == 0
    # it tracks: within 10 mrad of the 2 cm, 1.5 Hz stroke on every left-arm joint (5.2 mrad
    # measured), from a start a little off the plan (the grasp before it was compliant)
    assert mpc["max_joint_error_rad"] < 0.01
