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


@pytest.mark.slow
def test_a_move_under_mpc_runs_every_tick_of_the_arm_on_the_mpc(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``move`` takes ``controller: mpc`` too: both of its motions run under the MPC on the
    moving arm only, the other arm stays on inverse dynamics, and the MPC keeps the arm on
    its plan (15 mrad measured, inside the guard's 20 mrad) on the quintic (the recipe says
    ``timing: min_jerk``; on the default TOPP-RA motions it is ~31 mrad, limitations.md 15)."""
    from yori.telemetry.reader import read_log

    log = tmp_path / "mpc_move.mcap"
    code = main(
        [
            "execute",
            str(ROOT / "tests/engine/recipes/mpc_move.yaml"),
            "--record",
            str(log),
            "--quiet",
        ]
    )
    assert code == 0, capsys.readouterr().out
    data = read_log(log)
    assert not [e for e in data.events if e.kind in ("step_failed", "fault", "safe_stop")]
    (finished,) = [e for e in data.events if e.kind == "run_finished"]
    ticks = finished.details["controllers"]["ticks"]
    assert set(ticks["right"]) == {"mpc"} and set(ticks["left"]) == {"stiff"}
    assert ticks["right"]["mpc"] == ticks["left"]["stiff"] > 1000
    mpc = finished.details["controllers"]["mpc"]["right"]
    assert mpc["failed_solves"] == 0 and mpc["solves"] >= mpc["ticks"] // 10
    assert mpc["max_joint_error_rad"] < 0.02


def test_move_refuses_a_controller_it_does_not_have(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``controller: pd`` was once accepted and silently run as inverse dynamics: now it is
    refused with the valid choices."""
    recipe = tmp_path / "pd.yaml"
    recipe.write_text(
        "yori: 1\nkind: recipe\nname: pd\nkitchen: kitchens/yori_cell.yaml\nsteps:\n"
        "  - move: {arm: right, pose: ready, controller: pd}\n"
    )
    from yori.exceptions import EXIT_INVALID

    assert main(["validate", str(recipe), "--level", "static"]) == EXIT_INVALID
    out = capsys.readouterr().out
    assert f"{recipe}:6:" in out and "mpc" in out and "impedance" in out


@pytest.mark.slow
def test_a_receive_intercepts_under_mpc_and_catches(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``receive`` with ``controller: mpc``: the intercept approach (and only it) runs under the
    MPC, the compliant catch and hold follow, and the box is caught and held."""
    from yori.telemetry.reader import read_log

    log = tmp_path / "mpc_receive.mcap"
    recipe = ROOT / "tests/engine/recipes/mpc_receive.yaml"
    assert main(["execute", str(recipe), "--record", str(log), "--quiet"]) == 0, (
        capsys.readouterr().out
    )
    data = read_log(log)
    assert not [e for e in data.events if e.kind in ("step_failed", "fault", "safe_stop")]
    assert {e.step_id for e in data.events if e.kind == "step_succeeded"} >= {"1"}
    (finished,) = [e for e in data.events if e.kind == "run_finished"]
    ticks = finished.details["controllers"]["ticks"]["right"]
    assert ticks["mpc"] > 100 and ticks["compliant"] > ticks["mpc"]  # approach, then the catch
    mpc = finished.details["controllers"]["mpc"]["right"]
    assert mpc["segments"] == 1 and mpc["failed_solves"] == 0
    assert mpc["max_joint_error_rad"] < 0.02  # 14 mrad measured, inside the guard's 20 mrad
