"""Bad input never loses data, hangs, crashes or passes silently (issue classes 2, 5-11, 13-15).

Each test names its class. All run in-process through ``yori.cli.main`` or the loader and stop
before anything is simulated, except the fast-forward test (a short simulated wait).
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INVALID, EXIT_OK, EXIT_TERMINATED
from yori.schemas.source import MAX_NODES, SourceError, load_source

ROOT = Path(__file__).resolve().parents[2]
WARMUP = ROOT / "recipes" / "warmup.yaml"
HEADER = "yori: 1\nkind: recipe\nname: t\nkitchen: kitchens/yori_cell.yaml\n"


def _recipe(tmp_path: Path, body: str, name: str = "r.yaml") -> Path:
    path = tmp_path / name
    path.write_text(HEADER + body, encoding="utf-8")
    return path


# -- class 2: options are checked before any file is touched ------------------------------------


@pytest.mark.parametrize(
    "extra",
    [
        ["--inject", "melt:4"],
        ["--inject", "drop:0.1"],  # with the simulation
        ["--backend", "bear", "--inject", "drop:0.1"],  # without --emulate
        ["--record", "{recipe}"],  # the recipe itself
        ["--record", "{dir}/log.txt"],
    ],
)
def test_bad_options_leave_the_old_log_and_the_recipe_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]
) -> None:
    recipe = tmp_path / "warmup.yaml"
    recipe.write_bytes(WARMUP.read_bytes())
    log = tmp_path / "good.mcap"
    log.write_bytes(b"a good log")
    args = [a.format(recipe=recipe, dir=tmp_path) for a in extra]
    if "--record" not in args:
        args += ["--record", str(log)]
    assert main(["execute", str(recipe), "--quiet", *args]) == EXIT_INVALID
    assert log.read_bytes() == b"a good log"
    assert recipe.read_bytes() == WARMUP.read_bytes()
    assert not (tmp_path / "good.report.json").exists()
    assert "Traceback" not in capsys.readouterr().err


# -- class 5: FIFOs and devices never hang --------------------------------------------------------


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_or_device_is_refused_without_blocking(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    for path in (fifo, Path("/dev/zero")):
        with pytest.raises(SourceError, match="pipe, socket or device") as info:
            load_source(path)
        assert info.value.diagnostics[0].code == "L001"
        assert main(["log", "info", str(path)]) == EXIT_INVALID
        assert main(["execute", str(path)]) == EXIT_INVALID
    assert (
        time.monotonic() - t0 < 60.0
    )  # a hang guard (a blocking open never returns), not a speed test
    assert "pipe or device" in capsys.readouterr().err


# -- class 6: use: fan-out is capped --------------------------------------------------------------


def _motion(folder: Path, name: str, steps: str) -> None:
    (folder / f"{name}.yaml").write_text(
        f"yori: 1\nkind: motion\nname: {name}\nsteps:\n{steps}", encoding="utf-8"
    )


def test_use_fan_out_and_depth_are_capped(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    motions = tmp_path / "motions"
    motions.mkdir()
    _motion(motions, "m5", "  - move: {arm: left, pose: ready}\n")
    for i in range(4, -1, -1):  # each uses the next ten times: 10^5 moves
        _motion(motions, f"m{i}", f"  - use: motions/m{i + 1}.yaml\n" * 10)
    fan = _recipe(tmp_path, "steps:\n  - use: motions/m0.yaml\n", "fan.yaml")
    assert main(["validate", str(fan), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    out = capsys.readouterr().out
    assert "error[R015]" in out and "more than 10000 steps" in out
    for i in range(20):  # a chain 20 deep
        _motion(motions, f"d{i}", f"  - use: motions/d{i + 1}.yaml\n")
    _motion(motions, "d20", "  - move: {arm: left, pose: ready}\n")
    deep = _recipe(tmp_path, "steps:\n  - use: motions/d0.yaml\n", "deep.yaml")
    assert main(["validate", str(deep), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    assert "use: nested deeper than 16 levels" in capsys.readouterr().out


# -- class 7: a wait nothing can satisfy is an error; steady waits cost O(1) --------------------


@pytest.mark.parametrize(
    ("steps", "bad"),
    [
        ("  - wait: {until: deep_fryer.at_temperature, timeout: 20 min}\n", True),
        (
            "  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}\n"
            "  - appliance: {device: deep_fryer, command: off}\n"
            "  - wait: {until: deep_fryer.at_temperature, timeout: 20 min}\n",
            True,
        ),
        ("  - wait: {until: deep_fryer.timer_done, timeout: 1 min}\n", True),
        (
            "  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}\n"
            "  - wait: {until: deep_fryer.at_temperature, timeout: 20 min}\n",
            False,
        ),
    ],
)
def test_unmakeable_wait_is_c004(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], steps: str, bad: bool
) -> None:
    recipe = _recipe(tmp_path, "steps:\n" + steps)
    code = main(["validate", str(recipe), "--level", "static", "--jobs", "1"])
    out = capsys.readouterr().out
    assert (code, "error[C004]" in out) == ((EXIT_INVALID, True) if bad else (EXIT_OK, False))
    if bad:
        line = len(HEADER.splitlines()) + 1 + steps.count("\n")
        assert re.search(rf"r\.yaml:{line}:\d+: error\[C004\]", out)
        assert main(["execute", str(recipe), "--quiet"]) == EXIT_INVALID  # before moving


@pytest.mark.slow
def test_a_steady_wait_jumps_to_its_timeout(tmp_path: Path) -> None:
    """Nothing heats, so the condition can never come true: the skip ends in one jump."""
    from yori.engine.cell import Cell
    from yori.telemetry import RunLog, read_log

    recipe = _recipe(
        tmp_path, "steps:\n  - wait: {until: deep_fryer.at_temperature, timeout: 60 s}\n"
    )
    cell = Cell.from_recipe(recipe)  # the static check is the CLI's gate; the executor alone here
    log_path = tmp_path / "w.mcap"
    with RunLog(log_path, cell.robot.joint_names) as log:
        result = cell.execute(log=log)
    assert result.status == "failed" and "not reached within 60 s" in result.reason
    assert result.duration == pytest.approx(60.0, abs=0.1)
    assert result.fast_forwarded > 58.0
    # 20 ms strides logged at 10 Hz per appliance until 1 s of steady statuses, then the jump:
    # a few seconds' worth of appliance messages, not 60 s of them
    per_second = len(cell.layout.appliances()) * 10
    assert read_log(log_path).counts["/appliances"] < 5 * per_second


# -- class 8 and 9: numbers ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["robot", "fk", "--arm", "left", "--q", "inf,0,0,0,0,0"], "finite"),
        (["robot", "fk", "--arm", "left", "--q", "nan,0,0,0,0,0"], "finite"),
        (["robot", "ik", "--arm", "left", "--position", "nan,0.3,-0.2"], "finite"),
        (["bear", "write", "--emulate", "--ids", "2", "p_gain_force", "1e40"], "float32"),
        (["bear", "write", "--emulate", "--ids", "2", "p_gain_force", "nan"], "finite"),
        (["bear", "write", "--emulate", "--ids", "2", "mode", "1.5"], "whole number"),
        (["bear", "monitor", "--emulate", "--ids", "2", "--period", "-1"], "within [0, 3600]"),
        (["execute", str(WARMUP), "--record", "/dev/null/x.mcap"], "is not a folder"),
        (["execute", str(WARMUP), "--record", str(ROOT / "recipes")], "ending in .mcap"),
    ],
)
def test_bad_numbers_and_paths_exit_2_with_a_message(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse refused the value (usage error)
        code = int(exc.code or 0)
    assert code == EXIT_INVALID
    err = capsys.readouterr().err
    assert message in err and "internal error" not in err and "Traceback" not in err


def test_a_leading_minus_is_a_value(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "fk", "--arm", "left", "--q", "-0.1,0.2,0.3,0.4,0.5,0.6", "--json"]) == 0
    spaced = capsys.readouterr().out
    assert main(["robot", "fk", "--arm", "left", "--q=-0.1,0.2,0.3,0.4,0.5,0.6", "--json"]) == 0
    assert capsys.readouterr().out == spaced
    code = main(["robot", "ik", "--arm", "left", "--position", "-0.1,0.3,-0.2", "--json"])
    assert code in (0, 3)  # a solution or "unreachable", never a usage error
    assert "expected one argument" not in capsys.readouterr().err


# -- class 10: drills that could never fire ------------------------------------------------------


@pytest.mark.parametrize(
    "drills",
    [
        ["drop:-1"],
        ["drop:nan"],
        ["drop:2"],
        ["drop:0"],
        ["silent:4@nan"],
        ["silent:4@-1"],
        ["silent:99@1"],
        ["busoff@0"],
        ["busoff@-5"],
        ["drop:0.1", "drop:0.2"],
        ["busoff@3", "busoff@5"],
        ["silent:4@1", "silent:4@2"],
    ],
)
def test_drills_that_cannot_fire_or_collide_are_usage_errors(
    capsys: pytest.CaptureFixture[str], drills: list[str]
) -> None:
    args = ["execute", str(WARMUP), "--backend", "bear", "--emulate", "--quiet"]
    for d in drills:
        args += ["--inject", d]
    assert main(args) == EXIT_INVALID
    assert "--inject" in capsys.readouterr().err


def test_a_drill_that_did_not_fire_says_why() -> None:
    from yori.commands._execute_backends import _injectors, drill_report, parse_drills

    drills = parse_drills(["silent:4@10", "silent:8@1", "drop:1"])
    injectors = _injectors(drills)
    assert sorted(injectors) == ["left", "right", "waist"]
    assert injectors["right"].silent == {8: (1.0, 1.05)}  # two drills on two buses combine
    injectors["waist"].lost()  # one frame through the waist bus: dropped (p = 1)
    report = drill_report(drills, duration=4.41)
    assert [r["fired"] for r in report] == [False, True, True]
    assert report[0]["reason"] == "the run ended at 4.410 s, before t = 10 s"
    assert report[2]["reason"] == "1 frame(s) dropped"


# -- class 11: a motion is not a recipe ---------------------------------------------------------


def test_executing_a_motion_file_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    motion = ROOT / "src" / "yori" / "data" / "motions" / "pick.yaml"
    assert main(["execute", str(motion), "--quiet", "--skip-check"]) == EXIT_INVALID
    assert "is a motion file, not a recipe" in capsys.readouterr().err


# -- class 13: control and invisible characters ---------------------------------------------------


@pytest.mark.parametrize("escape", ["\\e[31m", "\\a", "\\u200b", "\\u202e", "\\x9b"])
def test_control_and_invisible_characters_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], escape: str
) -> None:
    recipe = _recipe(
        tmp_path, f'steps:\n  - move: {{arm: left, pose: ready}}\n    name: "a{escape}b"\n'
    )
    assert main(["plan", str(recipe), "--no-estimate"]) == EXIT_INVALID
    err = capsys.readouterr().err
    assert f"{recipe}:7:11: error[L003]" in err
    assert not re.search("[\x00-\x08\x0b-\x1f\x7f-\x9f\u200b\u202e]", err)


# -- class 14: messages ---------------------------------------------------------------------------


def test_a_huge_flat_file_is_refused_fast_without_blaming_aliases(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_text(HEADER + "steps: [" + ",".join(["1"] * (MAX_NODES + 10)) + "]\n")
    t0 = time.monotonic()
    with pytest.raises(SourceError) as info:
        load_source(big)
    assert time.monotonic() - t0 < 30.0  # a guard against a blow-up in the loader, not a speed test
    d = info.value.diagnostics[0]
    assert d.code == "L008" and "alias" not in d.message and "more than 100000 values" in d.message


def test_errors_are_capped_and_values_traced_to_where_they_were_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    many = _recipe(tmp_path, "steps:\n" + "  - move: {arm: left, pose: nowhere}\n" * 500, "m.yaml")
    assert main(["validate", str(many), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    out = capsys.readouterr().out
    assert out.count("error[S004]") == 50 and "... and 450 more (450 S004)" in out
    params = _recipe(
        tmp_path,
        "params:\n  amount: -2 g\nsteps:\n"
        '  - dispense: {dispenser: spice_dispenser, spice: salt, amount: "${amount}"}\n',
        "p.yaml",
    )
    assert main(["validate", str(params), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    out = capsys.readouterr().out
    assert "got '-2 g'" in out and "-0.002" not in out
    assert f"(the value of ${{amount}}, written at {params}:6:11)" in out


def test_missing_use_file_and_kitchen_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    recipe = _recipe(tmp_path, "steps:\n  - use: motions/pick_with_tol.yaml\n")
    assert main(["validate", str(recipe), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    out = capsys.readouterr().out
    assert "(did you mean 'motions/pick_with_tool.yaml'?)" in out and "motions/place.yaml" in out
    (tmp_path / "kitchens").mkdir()
    (tmp_path / "kitchens" / "yori_cell.yaml").mkdir()
    recipe = _recipe(tmp_path, "steps:\n  - move: {arm: left, pose: ready}\n", "k.yaml")
    assert main(["validate", str(recipe), "--level", "static", "--jobs", "1"]) == EXIT_INVALID
    assert "is a folder" in capsys.readouterr().out


# -- class 15: the docs say what the code does ----------------------------------------------------


def test_docs_match_the_code() -> None:
    from yori.commands._execute_backends import SILENT_SPAN
    from yori.exceptions import EXIT_FAULT, EXIT_INFEASIBLE, EXIT_MISSING_EXTRA, EXIT_RUNTIME
    from yori.hardware.bear.faults import FaultLimits

    cli = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    table = cli[cli.index("## Exit codes") : cli.index("## validate")]
    for code in (0, EXIT_RUNTIME, 2, EXIT_INFEASIBLE, EXIT_FAULT, EXIT_MISSING_EXTRA, 130):
        row = re.search(rf"^\| {code} \| [^|]+ \| (.+) \|$", table, re.M)
        assert row is not None and "`" in row.group(1), f"exit code {code} has no example"
    assert re.search(rf"^\| {EXIT_TERMINATED} \|.*SIGHUP.*\| `kill -TERM", table, re.M)
    assert f"for {SILENT_SPAN * 1000:.0f} ms from t s" in cli
    hw = (ROOT / "docs" / "hardware.md").read_text(encoding="utf-8")
    fl = FaultLimits()
    assert (
        f"> {fl.max_window_misses} missing replies on one bus within {fl.miss_window} ticks" in hw
    )
    assert "5 % frame loss" not in hw
    tele = (ROOT / "docs" / "telemetry.md").read_text(encoding="utf-8")
    assert "| `/plan` | `yori.Plan` | once, optional |" in tele
