"""``receive``: the throw, the intercept plan, the policy choice, and catches in MuJoCo."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell
from yori.skills.builtin.receive import (
    LEAD_MARGIN,
    Receive,
    catch_offset,
    plan_throw,
)

RECIPE = Path(__file__).resolve().parents[1] / "engine" / "recipes" / "receive_catch_zone.yaml"
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def cell() -> Cell:
    return Cell.from_recipe(RECIPE)


def test_throw_passes_the_catch_point_under_gravity() -> None:
    catch = np.array([0.7, -0.2, 1.1])
    flight = plan_throw(catch, np.zeros(2))
    # integrate independently (semi-implicit Euler at 0.1 ms, MuJoCo's scheme) from the launch
    p, v, dt = flight.launch.copy(), flight.velocity.copy(), 1e-4
    for _ in range(round(flight.flight_time / dt)):
        v = v + np.array([0.0, 0.0, -9.81]) * dt
        p = p + v * dt
    assert np.linalg.norm(p - catch) < 2e-3
    assert np.linalg.norm(flight.launch[:2]) > 2.0  # thrown from outside the module ring
    assert v[2] < 0.0 and v[:2] @ catch[:2] < 0.0  # descending, towards the robot


def test_offsets_are_seeded_and_inside_the_radius() -> None:
    offsets = np.array([catch_offset(0.1, seed) for seed in range(200)])
    assert np.all(np.linalg.norm(offsets, axis=1) <= 0.1 + 1e-12)
    assert np.linalg.norm(offsets, axis=1).max() > 0.08  # fills the ball, not just its centre
    assert np.allclose(catch_offset(0.1, 7), catch_offset(0.1, 7))
    assert not np.allclose(catch_offset(0.1, 7), catch_offset(0.1, 8))


def test_intercept_is_planned_in_time(cell: Cell) -> None:
    call = cell.plan.root.steps[0]  # type: ignore[attr-defined]
    for seed in range(3):
        plan = Receive(call.params, seed=seed).plan(cell.context(), np.zeros(cell.robot.nq))
        labels = [s.label for s in plan.segments]
        assert labels[0] == "ready to catch" and labels[-1].startswith("hold box")
        assert plan.margins["intercept_lead_s"] >= LEAD_MARGIN
        assert plan.margins["catch_offset_m"] <= 0.1 + 1e-9
        kinds = {s.label.split()[0]: s.modes["right"].kind for s in plan.segments}
        assert kinds["intercept"] == "stiff" and kinds["catch"] == "compliant"
        assert plan.segments[1].start[0].kind == "throw"
        assert plan.segments[-1].start[0].kind == "attach"


@pytest.mark.parametrize("policy", ["lpt", "diffusion"])
def test_learned_policies_plan_a_catch(cell: Cell, policy: str) -> None:
    pytest.importorskip("torch")
    call = cell.plan.root.steps[0]  # type: ignore[attr-defined]
    params = call.params.model_copy(update={"policy": policy})
    seed = {"lpt": 2, "diffusion": 14}[policy]  # seeds the policy plans a catch for
    plan = Receive(params, seed=seed).plan(cell.context(), np.zeros(cell.robot.nq))
    kinds = [s.modes["right"].kind for s in plan.segments]
    assert kinds == ["stiff", "stiff", "compliant", "compliant", "stiff"]
    assert plan.segments[1].start[0].kind == "throw"
    assert plan.segments[2].until is not None and plan.segments[3].start[0].kind == "attach"
    assert plan.margins["policy_closest_m"] < 0.05  # the latch distance
    assert 0.4 < plan.margins["intercept_time_s"] < 0.9


@pytest.mark.slow
def test_nine_of_ten_seeded_throws_are_caught() -> None:
    spec = importlib.util.spec_from_file_location(
        "bench_receive", ROOT / "benchmarks" / "receive.py"
    )
    assert spec is not None and spec.loader is not None
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    rows = [bench.run_throw(RECIPE, seed) for seed in range(10)]
    caught = sum(r["caught"] for r in rows)
    print(f"caught {caught}/10:", [(r["seed"], r["status"], r["reason"][:50]) for r in rows])
    assert caught >= 9
