"""Every pair that can touch is checked at plan time: an arm against itself and the torso, and
(in time) the two branches of a ``parallel`` block against each other."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.engine.cell import Cell

CROSSING = """yori: 1
kind: recipe
name: crossing
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      waist: 0 deg
      left:
        - move: {arm: left, to: cooktop.pan_lift}
        - move: {arm: left, pose: ready}
      right:
        - wait: {duration: WAIT}
        - move: {arm: right, to: cooktop.pan_lift}
    name: both arms to one point
"""


def _diagnostics(tmp_path: Path, wait: str, capsys: pytest.CaptureFixture[str]) -> list[dict]:  # type: ignore[type-arg]
    path = tmp_path / "crossing.yaml"
    path.write_text(CROSSING.replace("WAIT", wait), encoding="utf-8")
    main(["validate", str(path), "--level", "kinematic", "--format", "json"])
    (report,) = json.loads(capsys.readouterr().out)["files"]
    return report["diagnostics"]  # type: ignore[no-any-return]


def test_two_branches_crossing_at_the_same_moment_are_refused_naming_both_links(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # each branch alone is clear (the left arm ends at ready, away from the point); together
    # the right arm reaches the point while the left one is still there
    (diag,) = _diagnostics(tmp_path, "0 s", capsys)
    assert (diag["code"], diag["severity"]) == ("K003", "warning"), diag
    message = diag["message"]
    assert "left_tool_changer" in message and "right_tool_changer" in message, message
    t = float(message.split("collide ")[1].split(" s")[0])
    assert 0.3 < t < 1.5, message  # while both are on their way to the point
    assert diag["line"] == 6  # the block


def test_the_same_motions_one_after_the_other_pass(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _diagnostics(tmp_path, "3 s", capsys) == []


@pytest.fixture(scope="module")
def checker(tmp_path_factory: pytest.TempPathFactory) -> tuple[object, object]:
    path = tmp_path_factory.mktemp("pairs") / "crossing.yaml"
    path.write_text(CROSSING.replace("WAIT", "0 s"), encoding="utf-8")
    cell = Cell.from_recipe(path)
    return cell, cell.collisions()


def test_an_arm_folded_onto_the_pedestal_is_a_self_contact(checker: tuple) -> None:  # type: ignore[type-arg]
    cell, ch = checker
    q = np.zeros(11)
    query = ch.state_query(q, {}, {})
    assert ch.robot_contacts(q, query, "robot") == []  # home: nothing touches
    left = list(cell.robot.description.chain_indices("left"))[1:]
    q[left] = [
        -1.5,
        0.0,
        0.5,
        0.0,
        0.0,
    ]  # shoulder yawed inwards, elbow bent: wrist at the pedestal
    hits = ch.robot_contacts(q, query, "left")
    assert {"pedestal"} <= {c.robot_geom for c in hits} | {c.other_geom for c in hits}
    assert max(c.depth for c in hits) > 0.01
    assert ch.robot_contacts(q, query, "right") == []  # not the right arm's
    assert ch.robot_contacts(q, query, "arms") == []  # nor arm against arm
    with pytest.raises(ValueError, match="between must be one of"):
        ch.robot_contacts(q, query, "elbows")


def test_a_segment_through_the_pedestal_is_a_collision(checker: tuple) -> None:  # type: ignore[type-arg]
    from yori.skills.primitives import collision

    cell, _ = checker
    ctx = cell.context()
    left = list(cell.robot.description.chain_indices("left"))[1:]
    q1 = np.zeros(11)
    q1[left] = [-1.5, 0.0, 0.5, 0.0, 0.0]
    hit = collision(ctx, ctx.planner.segment(np.zeros(11), q1, 2.0), arm="left")
    assert hit is not None and "pedestal" in (hit.robot_geom, hit.other_geom), hit
    assert collision(ctx, ctx.planner.segment(np.zeros(11), np.zeros(11), 1.0)) is None


IDLE = """yori: 1
kind: recipe
name: idle
kitchen: kitchens/yori_cell.yaml
steps:
  - parallel:
      waist: 0 deg
      left:
        - move: {arm: left, to: cooktop.pan_lift}
    name: left arm over the cooktop
  - parallel:
      waist: keep
      right:
        - move: {arm: right, to: cooktop.pan_lift}
    name: right arm to the same point
"""


def test_a_branch_moving_into_the_idle_arm_is_refused_at_plan_time(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # a block with one branch: the other arm holds still, so it is an obstacle of every motion
    # and goal of the branch (not left to the in-time check, which only warns)
    path = tmp_path / "idle.yaml"
    path.write_text(IDLE, encoding="utf-8")
    main(["validate", str(path), "--level", "kinematic", "--format", "json"])
    (report,) = json.loads(capsys.readouterr().out)["files"]
    (diag,) = report["diagnostics"]
    assert (diag["code"], diag["severity"], diag["line"]) == ("K001", "error", 14), diag
    assert "left_tool_changer into right_tool_changer" in diag["message"], diag["message"]


def test_the_idle_arm_is_no_obstacle_of_a_branch_beside_another(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # with two branches the other arm moves meanwhile: each branch answers for its own arm,
    # the pair is judged in time (K003) -- the same goal, the left arm leaving it first
    two = IDLE.replace(
        "      right:\n        - move: {arm: right, to: cooktop.pan_lift}",
        "      left:\n        - move: {arm: left, pose: ready}\n"
        "      right:\n        - wait: {duration: 3 s}\n"
        "        - move: {arm: right, to: cooktop.pan_lift}",
    )
    assert two != IDLE
    path = tmp_path / "two.yaml"
    path.write_text(two, encoding="utf-8")
    main(["validate", str(path), "--level", "kinematic", "--format", "json"])
    (report,) = json.loads(capsys.readouterr().out)["files"]
    assert report["diagnostics"] == [], report["diagnostics"]
