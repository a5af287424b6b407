"""``yori-cli robot``: info, fk (against the pinocchio model), ik (round trip), bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from yori.cli import main
from yori.robot import dh
from yori.robot.model import RobotModel


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> object:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_info_lists_joints_limits_actuators_and_masses(capsys: pytest.CaptureFixture[str]) -> None:
    info = _json(capsys, ["robot", "info", "--json"])
    assert isinstance(info, dict)
    names = [j["name"] for j in info["joints"]]
    assert names[0] == "waist" and len(names) == 11
    assert [j["bear_id"] for j in info["joints"]] == list(range(1, 12))
    wrist = next(j for j in info["joints"] if j["name"] == "left_wrist_pitch")
    assert wrist["actuator"] == "koala_bear" and wrist["peak_torque"] == 10.5
    assert 9.0 < info["total_mass"] < 12.0


@pytest.mark.parametrize("arm", ["left", "right"])
def test_fk_matches_the_pinocchio_model(
    capsys: pytest.CaptureFixture[str], robot: RobotModel, arm: str
) -> None:
    q6 = [0.3, -0.2, -0.5, 0.7, 0.4, -1.1]
    pose = _json(capsys, ["robot", "fk", "--arm", arm, "--q", ",".join(map(str, q6)), "--json"])
    q = np.zeros(11)
    q[list(robot.description.chain_indices(arm))] = q6
    T = robot.fk(q, f"{arm}_ee")
    assert isinstance(pose, dict)
    np.testing.assert_allclose(pose["position"], T[:3, 3], atol=1e-9)
    np.testing.assert_allclose(pose["rotation"], T[:3, :3], atol=1e-9)


def test_fk_dh_convention_at_zero_is_the_seed_reference(capsys: pytest.CaptureFixture[str]) -> None:
    pose = _json(
        capsys,
        ["robot", "fk", "--arm", "left", "--q", "0,0,0,0,0,0", "--convention", "dh", "--json"],
    )
    assert isinstance(pose, dict)
    np.testing.assert_allclose(pose["position"], [0.8436, 0.2980, 0.0], atol=5e-5)


def test_ik_all_branches_reproduce_the_pose(capsys: pytest.CaptureFixture[str]) -> None:
    q6 = np.array([0.2, 0.3, -0.6, 0.8, 0.5, 0.4])
    T = dh.fk_dh("left", dh.model_to_dh(q6))
    rot = ",".join(f"{v:.17g}" for v in T[:3, :3].ravel())
    pos = ",".join(f"{v:.17g}" for v in T[:3, 3])
    branches = _json(
        capsys,
        ["robot", "ik", "--arm", "left", "--position", pos, "--rotation", rot, "--all", "--json"],
    )
    assert isinstance(branches, list) and len(branches) >= 2
    for b in branches:
        np.testing.assert_allclose(dh.fk_dh("left", dh.model_to_dh(b["q"])), T, atol=1e-9)
    assert any(np.allclose(b["q"], q6, atol=1e-9) for b in branches)


def test_bad_joint_vector_is_invalid_input(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "fk", "--arm", "left", "--q", "0,0,x", "--json"]) == 2
    err = capsys.readouterr().err
    assert "expected 6 comma-separated numbers" in err and "Traceback" not in err
