"""The timing selector (``timing: min_jerk | toppra | jerk_time``) through a small dish.

The same four steps (grasp, transport, release, move) are planned with the recipe timed by
minimum jerk, by TOPP-RA and by the jerk/time optimisation; each passes static -> dynamic, the
TOPP-RA and jerk/time motions keep within their bounds when sampled at the 1 kHz control rate,
TOPP-RA is faster than minimum jerk over the same paths, and a step's ``timing:`` overrides the
recipe's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell
from yori.engine.validation.checks import validate_files
from yori.planning.limits import LimitKind
from yori.planning.timing_law import TIMING_LAWS, Timer
from yori.schemas.timing import TimingLaw
from yori.world.loads import loaded_model, loads_of

RECIPES = Path(__file__).resolve().parents[1] / "engine" / "recipes"
KINDS = (LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.JERK, LimitKind.TORQUE)


def _predict(name: str) -> tuple[Cell, list]:  # type: ignore[type-arg]
    path = RECIPES / f"timing_{name}.yaml"
    report = validate_files([path], "dynamic")
    (file_report,) = report.files
    assert file_report.levels_run == ("static", "kinematic", "dynamic")
    assert not file_report.errors, [f"{d.code} {d.message}" for d in file_report.errors]
    cell = Cell.from_recipe(path)
    steps = cell.predict()
    assert all(s.error is None for s in steps)
    return cell, steps


def _moving(step) -> list:  # type: ignore[no-untyped-def, type-arg]
    return [s for s in step.plan.segments if s.trajectory is not None and not s.trajectory.is_hold]


def _within_bounds_at_control_rate(cell: Cell, steps: list, law: str) -> int:  # type: ignore[type-arg]
    """Every motion of the law's steps, resampled every 1 ms, within the bounds the law keeps
    (speed x velocity/acceleration/jerk limits, continuous torque with the payload)."""
    bounds = Timer(cell.robot, cell.limits, cell.planner.speed).bounds()
    checked = 0
    for step in steps[:3]:
        for seg in _moving(step):
            assert seg.trajectory.label == law
            fine = seg.trajectory.resample(0.001)
            model = loaded_model(cell.robot, loads_of(seg.payloads))
            report = fine.check_limits(bounds, model, kinds=KINDS, tol=1e-6)
            assert report.ok, f"{step.call.label} {seg.label}: {report}"
            checked += 1
    return checked


def test_law_names_are_the_schema_values() -> None:
    import typing

    assert set(typing.get_args(TimingLaw)) == set(TIMING_LAWS)


@pytest.mark.slow
def test_toppra_dish_within_limits_faster_and_overridden() -> None:
    cell, toppra = _predict("toppra")
    _, min_jerk = _predict("min_jerk")
    # (a) every TOPP-RA motion within its bounds at the control rate
    assert _within_bounds_at_control_rate(cell, toppra, "toppra") >= 5
    # (b) faster over the very same paths (every motion ends where the other dish's does)
    t_toppra = sum(s.plan.duration for s in toppra[:3])
    t_min_jerk = sum(s.plan.duration for s in min_jerk[:3])
    for a, b in zip(toppra, min_jerk, strict=True):
        assert np.array_equal(a.plan.q_end, b.plan.q_end)
    print(f"\nTOPP-RA {t_toppra:.3f} s vs minimum jerk {t_min_jerk:.3f} s (3 steps)")
    assert t_toppra < 0.97 * t_min_jerk
    # (c) the step's own `timing: min_jerk` wins over the recipe's toppra: the same plan
    last_t, last_m = toppra[3].plan.segments, min_jerk[3].plan.segments
    labels = {s.trajectory.label for s in last_t if s.trajectory is not None}
    assert labels == {"min_jerk"} and {s.trajectory.label for s in _moving(toppra[1])} == {"toppra"}
    for a, b in zip(last_t, last_m, strict=True):
        assert a.duration == b.duration
        assert np.array_equal(a.trajectory.q, b.trajectory.q)


@pytest.mark.slow
def test_jerk_time_dish_within_limits() -> None:
    cell, steps = _predict("jerk_time")
    assert _within_bounds_at_control_rate(cell, steps, "jerk_time") >= 5
    assert {s.trajectory.label for s in _moving(steps[3])} == {"min_jerk"}


def test_unknown_timing_is_refused_with_the_valid_ones(tmp_path: Path) -> None:
    text = (RECIPES / "timing_toppra.yaml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        text.replace("timing: toppra", "timing: fastest").replace(
            "pose: home, timing: min_jerk", "pose: home, timing: quick"
        ),
        encoding="utf-8",
    )
    report = validate_files([bad], "static")
    (file_report,) = report.files
    found = {(d.position.line, d.position.col): d.message for d in file_report.errors}
    lines = bad.read_text(encoding="utf-8").splitlines()
    recipe_line = 1 + next(i for i, ln in enumerate(lines) if ln.startswith("timing:"))
    step_line = 1 + next(i for i, ln in enumerate(lines) if "timing: quick" in ln)
    assert {line for line, _col in found} >= {recipe_line, step_line}, found
    for message in found.values():
        assert all(law in message for law in TIMING_LAWS), message


def test_planned_path_timed_by_toppra_stays_on_its_segments() -> None:
    """A planned path (three waypoints of the left arm and the waist, long moves) under
    ``toppra``: every sample lies on one of the path's straight segments (its collision check
    holds), it is faster than the minimum-jerk stops at the same waypoints (velocity-bound
    moves: TOPP-RA cruises at the limit, the quintic peaks at 1.875 x its mean) and within the
    bounds."""
    from yori.planning.limits import JointLimits
    from yori.planning.paths.result import PathResult
    from yori.planning.paths.timing import path_trajectory
    from yori.robot.model import RobotModel

    robot = RobotModel.load()
    limits = JointLimits.from_description().scaled(velocity=0.5, acceleration=0.5)
    cols = (0, 1, 2, 3, 4, 5)
    wp = np.zeros((3, robot.nq))
    wp[1, list(cols)] = [2.5, 0.6, -1.0, -0.8, 1.5, 0.4]
    wp[2, list(cols)] = [0.0, 0.1, -1.6, -0.2, 0.5, -0.8]
    names = tuple(robot.joint_names[i] for i in cols)
    result = PathResult(wp, names, cols, 0.0)
    fast = path_trajectory(result, limits, robot, law="toppra")
    slow = path_trajectory(result, limits)
    assert fast.duration < 0.95 * slow.duration, (fast.duration, slow.duration)
    assert np.allclose(fast.q[-1], wp[-1]) and np.allclose(fast.q[0], wp[0])
    # on the segments: each sample is a convex combination of consecutive waypoints
    dist = []
    for q in fast.q:
        best = np.inf
        for a, b in ((wp[0], wp[1]), (wp[1], wp[2])):
            d = b - a
            u = float(np.clip((q - a) @ d / (d @ d), 0.0, 1.0))
            best = min(best, float(np.linalg.norm(q - (a + u * d))))
        dist.append(best)
    assert max(dist) < 1e-9
    bounds = Timer(robot, limits, 1.0).bounds()
    assert fast.resample(0.001).check_limits(bounds, robot, kinds=KINDS).ok


@pytest.mark.slow
def test_toppra_dish_passes_the_physics_level() -> None:
    """The TOPP-RA dish run whole in MuJoCo at 1 kHz and judged (no unplanned contact, the
    steak where it was put, the simulated time the planned one)."""
    report = validate_files([RECIPES / "timing_toppra.yaml"], "physics")
    (file_report,) = report.files
    assert file_report.levels_run == ("static", "kinematic", "dynamic", "physics")
    assert not file_report.errors, [f"{d.code} {d.message}" for d in file_report.errors]
    dish = [d for d in file_report.diagnostics if d.code == "P101"]
    assert dish and "(completed)" in dish[0].message
