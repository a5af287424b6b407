"""Seed eq. 2.1-2.5 in spirit: gravity torques with 3 kg at full horizontal extension."""

from __future__ import annotations

import re

import numpy as np

from yori.robot.model import RobotModel
from yori.robot.paths import model_dir

#: Seed values (eq. 2.1, 2.4, 2.5) for 3 kg: wrist 4.5, elbow 18.2, shoulder pitch 33.9 N m.
SEED = {"left_wrist_pitch": 4.5, "left_elbow": 18.2, "left_shoulder_pitch": 33.9}


def horizontal_extension() -> np.ndarray:
    """Left arm stretched forward, horizontal (DH zero for the arm), tool axis horizontal."""
    q = np.zeros(11)
    q[2], q[3] = -np.pi / 2, np.pi / 2  # model -> DH: shoulder pitch +90, elbow -90
    return q


def static_torques(robot: RobotModel) -> dict[str, float]:
    q = horizontal_extension()
    g = robot.with_payload("left", 3.0).gravity(q)
    return {name: abs(float(g[robot.description.joint_index(name)])) for name in SEED}


def test_static_torques_match_seed_and_ratings(robot: RobotModel) -> None:
    torques = static_torques(robot)
    tcp = robot.fk(horizontal_extension(), "left_tcp")
    assert abs(tcp[2, 3]) < 1e-9  # really horizontal
    print("\njoint                 model [N m]  seed [N m]  continuous  peak")
    for name, tau in torques.items():
        act = robot.description.joint(name).actuator
        print(
            f"{name:20s}  {tau:10.2f}  {SEED[name]:10.1f}  {act.continuous_torque:10.1f}  {act.peak_torque:5.1f}"
        )
        # our link masses are assumptions: the static torque must land within 15 % of the seed's
        assert abs(tau - SEED[name]) / SEED[name] < 0.15, name
        assert tau < act.peak_torque, f"{name}: {tau:.1f} N m exceeds the actuator's peak rating"


def test_readme_table_states_the_model_numbers(robot: RobotModel) -> None:
    readme = (model_dir() / "README.md").read_text(encoding="utf-8")
    for name, tau in static_torques(robot).items():
        row = re.search(rf"^\|\s*{name}\s*\|\s*([0-9.]+)", readme, re.MULTILINE)
        assert row, f"README static-torque table lacks {name}"
        assert abs(float(row.group(1)) - tau) < 0.05, name
