"""Validation predicts the guard: a load too heavy for the left wrist fails ``validate`` with
the joint and the step named, and executed over the emulated BEAR buses the guard trips on that
joint in that step.

Timed by TOPP-RA (the default, torque-bounded) the load is refused at planning: gravity alone
needs more than the wrist may give, so no timing exists, and ``execute`` refuses before anything
moves. Timed by minimum jerk (a law that does not bound torque) the plan is made, the dynamic
level predicts the trip, and the executed run faults on that joint."""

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

HEAVY = Path(__file__).parent / "recipes" / "too_heavy.yaml"
RECIPE = Path(__file__).parent / "recipes" / "too_heavy_min_jerk.yaml"


def _line(text: str, recipe: Path = RECIPE) -> int:
    return next(i for i, t in enumerate(recipe.read_text().splitlines(), 1) if text in t)


def test_toppra_finds_no_timing_naming_the_joint(capsys) -> None:  # type: ignore[no-untyped-def]
    code = main(["validate", str(HEAVY), "--level", "dynamic", "--jobs", "1"])
    out = capsys.readouterr().out
    assert code == 3
    line = _line("transport:", HEAVY)
    hits = [t for t in out.splitlines() if f"too_heavy.yaml:{line}:" in t and "K001" in t]
    assert len(hits) == 1 and "step 'transport'" in hits[0], out
    assert "no timing can carry this: torque of left_wrist_pitch" in hits[0]
    assert "limit 10.5" in hits[0]
    held = float(hits[0].split("left_wrist_pitch is ")[1].split(" N m")[0])
    assert 10.5 < abs(held) < 13.0  # gravity of the 9 kg steak on the wrist, not a solver code


def test_execute_refuses_the_untimeable_load(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    log = tmp_path / "heavy.mcap"
    code = main(["execute", str(HEAVY), "--backend", "bear", "--emulate", "--record", str(log)])
    captured = capsys.readouterr()
    assert code == 3
    assert "nothing moved" in captured.out + captured.err
    assert "left_wrist_pitch" in captured.out + captured.err


def test_validate_names_the_joint_and_the_step(capsys) -> None:  # type: ignore[no-untyped-def]
    code = main(["validate", str(RECIPE), "--level", "dynamic", "--jobs", "1"])
    out = capsys.readouterr().out
    assert code == 3
    line = _line("transport:")
    hits = [t for t in out.splitlines() if f"too_heavy_min_jerk.yaml:{line}:" in t and "D001" in t]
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
