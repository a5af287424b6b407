"""Validation predicts the guard: a load too heavy for the left wrist fails ``validate`` at the
dynamic level with the joint and the step named, and executed over the emulated BEAR buses
the guard trips on that joint in that step."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.commands._execute_backends import make_backend
from yori.control.guard_prediction import guard_torque_trips
from yori.control.profile import TRACKING_ALLOWANCE, ControlProfile
from yori.engine.cell import Cell
from yori.robot.model import RobotModel

RECIPE = Path(__file__).parent / "recipes" / "too_heavy.yaml"


def _line(text: str) -> int:
    return next(i for i, t in enumerate(RECIPE.read_text().splitlines(), 1) if text in t)


def test_validate_names_the_joint_and_the_step(capsys) -> None:  # type: ignore[no-untyped-def]
    code = main(["validate", str(RECIPE), "--level", "dynamic", "--jobs", "1"])
    out = capsys.readouterr().out
    assert code == 3
    line = _line("transport:")
    hits = [t for t in out.splitlines() if f"too_heavy.yaml:{line}:" in t and "D001" in t]
    assert hits and all("step 'transport'" in t for t in hits)
    assert any("torque of left_wrist_pitch" in t and "limit 10.5" in t for t in hits)
    assert not any("left_shoulder" in t or "left_elbow" in t for t in hits)  # the wrist alone


def test_executed_the_guard_trips_on_that_joint() -> None:
    cell = Cell.from_recipe(RECIPE)
    args = argparse.Namespace(backend="bear", emulate=True, inject=None)
    result = cell.execute(make_backend(args, cell), predicted=cell.predict())
    assert result.status == "faulted"
    assert result.fault is not None and result.fault.joint == "left_wrist_pitch"
    assert "torque" in result.reason and abs(result.fault.value) > 10.5
    failed = [node.label for _id, node, o in result.outcomes if "faulted" in o.reason]
    assert "transport" in failed


def test_allowance_decides_a_trip_near_the_limit() -> None:
    """Planned torque within the limit but not by the feedback allowance: a predicted trip."""
    model = RobotModel.load()
    profile = ControlProfile.for_robot(model.description)
    names = model.description.chain_joint_names("left")
    q = np.zeros((2, len(names)))
    j = names.index("left_wrist_pitch")
    idx = model.description.joint_index("left_wrist_pitch")
    m_jj = float(model.mass_matrix(np.zeros(model.nq))[idx, idx])
    allowance = float(profile.kp[idx]) * TRACKING_ALLOWANCE * m_jj
    assert allowance > 0.0
    for margin, trips in ((0.5 * allowance, True), (2.0 * allowance, False)):
        tau = np.zeros((2, len(names)))
        tau[1, j] = -(10.5 - margin)
        found = list(guard_torque_trips(model, q, tau, profile, names))
        assert [t.joint for t in found] == (["left_wrist_pitch"] if trips else [])
        if trips:
            assert found[0].index == 1 and found[0].allowance == pytest.approx(allowance, rel=1e-9)
            assert found[0].predicted < -10.5
