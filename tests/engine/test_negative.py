"""Issue 7's negative tests: infeasible recipes exit 3 and name the step (file:line:col) and arm."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INFEASIBLE

RECIPES = Path(__file__).resolve().parent / "recipes"


def _validate(name: str, capsys: pytest.CaptureFixture[str], level: str) -> str:
    path = RECIPES / name
    code = main(["validate", str(path), "--level", level])
    out = capsys.readouterr()
    text = out.out + out.err
    assert code == EXIT_INFEASIBLE, text
    return text


def _line_of(name: str, needle: str) -> int:
    lines = (RECIPES / name).read_text().splitlines()
    return next(i for i, line in enumerate(lines, 1) if needle in line)


def test_unreachable_frame_names_step_and_arm(capsys: pytest.CaptureFixture[str]) -> None:
    text = _validate("unreachable_frame.yaml", capsys, "kinematic")
    line = _line_of("unreachable_frame.yaml", "cooktop.out_of_reach")
    assert re.search(rf"unreachable_frame\.yaml:{line}:\d+: error\[K001\]", text), text
    assert "arm right" in text and "cannot reach" in text and "out_of_reach" in text


def test_toss_too_fast_for_the_wrist(capsys: pytest.CaptureFixture[str]) -> None:
    text = _validate("fast_toss.yaml", capsys, "dynamic")
    line = _line_of("fast_toss.yaml", "toss:")
    toss = [t for t in text.splitlines() if f"fast_toss.yaml:{line}:" in t]
    # peak limits (D001) and, held up to 3.5 s, the wrist's continuous rating (D002)
    assert toss and all(re.search(r"error\[D00[12]\]", t) for t in toss), text
    assert any("error[D001]" in t and "left_wrist" in t for t in toss), text
    assert any(re.search(r"(velocity|torque) of left_", t) for t in toss), text


def test_receive_out_of_reach_names_step_and_arm(capsys: pytest.CaptureFixture[str]) -> None:
    text = _validate("receive_out_of_reach.yaml", capsys, "kinematic")
    line = _line_of("receive_out_of_reach.yaml", "receive:")
    assert re.search(rf"receive_out_of_reach\.yaml:{line}:\d+: error\[K001\]", text), text
    assert "arm right" in text and "no intercept in reach of the right arm" in text


@pytest.mark.slow
def test_execute_refuses_an_out_of_reach_receive_before_motion(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "far.mcap"
    code = main(["execute", str(RECIPES / "receive_out_of_reach.yaml"), "--record", str(log)])
    err = capsys.readouterr().err
    assert code == EXIT_INFEASIBLE, err
    assert "receive_out_of_reach.yaml:" in err and "right arm" in err and "nothing moved" in err
    assert not log.exists()


def test_six_kilogram_transport_is_over_the_torque_rating(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    text = _validate("heavy_transport.yaml", capsys, "dynamic")
    line = _line_of("heavy_transport.yaml", "transport:")
    hits = [t for t in text.splitlines() if f"heavy_transport.yaml:{line}:" in t]
    assert hits and all("error[D00" in t for t in hits), text
    assert any(
        "arm left" in t and "left_wrist_pitch" in t and "continuous rating" in t for t in hits
    )
    # the same transport with the steak's own 0.25 kg is fine: the check is about the load
    light = tmp_path / "light.yaml"
    light.write_text(
        (RECIPES / "heavy_transport.yaml").read_text().replace("payload: 6 kg", "payload: 0.25 kg"),
        encoding="utf-8",
    )
    assert main(["validate", str(light), "--level", "dynamic"]) == 0


def test_planner_refuses_a_motion_through_the_cell(capsys: pytest.CaptureFixture[str]) -> None:
    """Driving the tool point straight into the fryer vat: the plan-time collision check
    (robot geoms vs the kitchen scene) finds the contact and no detour clears it."""
    text = _validate("forearm_contact.yaml", capsys, "kinematic")
    assert re.search(r"forearm_contact\.yaml:8:5: error\[K001\]", text), text
    assert "left arm" in text and ("collides" in text or "cannot reach" in text)
