"""Orders of a real recipe: its task graph, two Steak Frites at once, a new order mid-service."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")
pytest.importorskip("mujoco", reason="plan-time collision checks need the 'sim' extra")

from yori.scheduling import SolveOptions, reschedule, solve
from yori.scheduling.check import violations
from yori.scheduling.from_recipe import Dish, service_graph

RECIPE = Path(__file__).resolve().parents[2] / "recipes" / "steak_frites.yaml"
OPTS = SolveOptions(time_limit=5.0, deterministic_limit=5.0)


@pytest.fixture(scope="module")
def dish() -> Dish:
    return Dish.from_recipe(RECIPE)


def _task(graph, label_start: str, kind: str = "motion"):  # type: ignore[no-untyped-def]
    return next(t for t in graph.tasks if t.label.startswith(label_start) and t.kind == kind)


def test_waits_hold_the_appliance_and_last_as_the_models_say(dish: Dish) -> None:
    g = dish.order("o1")
    waits = [t for t in g.tasks if t.kind == "wait"]
    assert waits
    for w in waits:
        assert not w.arms and not w.either_arm and w.facing is None
        assert w.resources and all(r.startswith("appliance:") for r in w.resources)
    fry = _task(g, "wait: deep_fryer.timer_done", "wait")
    sear = _task(g, "wait: cooktop.timer_done", "wait")
    heat = _task(g, "wait: deep_fryer.at_temperature", "wait")
    assert fry.duration == pytest.approx(240.0, abs=1.0)  # fry_time: 240 s
    assert sear.duration == pytest.approx(150.0, abs=1.5)  # sear_time: 150 s
    assert 60.0 < heat.duration < 900.0  # the thermal model, not the 900 s timeout
    # a wait starts when the command it waits on ends
    anchored = {(e.before, e.after) for e in g.edges if e.max_lag == 0.0}
    assert all(any(after == w.id for _, after in anchored) for w in waits)


def test_motion_durations_are_the_predicted_plans(dish: Dish) -> None:
    from yori.engine.cell import Cell

    predicted = Cell.from_recipe(RECIPE).predict()
    g = dish.order("o1")
    for t, u in zip(g.tasks, dish.units, strict=True):
        if u.kind == "motion" and len({predicted[k].call.arms for k in u.steps} - {()}) == 1:
            assert t.duration == pytest.approx(sum(predicted[k].plan.duration for k in u.steps))
    moving = sum(t.duration for t in g.tasks if t.kind == "motion")
    assert 60.0 < moving < 400.0


def test_precedence_follows_resources_not_file_order(dish: Dish) -> None:
    g = dish.order("o1")
    edges = {(e.before, e.after) for e in g.edges}
    heat = _task(g, "wait: deep_fryer.at_temperature", "wait")
    into = _task(g, "fries into the fry basket")
    squeegee = _task(g, "fetch the squeegee")
    assert (heat.id, into.id) in edges  # works at the fryer: needs it hot
    assert not any(after == squeegee.id for _, after in edges)  # needs nothing earlier
    s = solve(g, OPTS)
    assert violations(g, s) == []
    basket_back = _task(g, "basket back on the fryer lift")
    assert s.slots[squeegee.id].start < s.slots[basket_back.id].end
    assert s.makespan < dish.file_order_time


def test_two_steak_frites_take_clearly_less_than_twice_one(dish: Dish) -> None:
    one = solve(dish.order("o1"), OPTS)
    both = service_graph([(dish, "o1"), (dish, "o2")])
    two = solve(both, OPTS)
    ratio = two.makespan / one.makespan
    print(f"one order {one.makespan:.1f} s, two {two.makespan:.1f} s, ratio {ratio:.3f}")
    assert violations(both, two) == []
    assert ratio < 1.5
    assert two.makespan < 2 * dish.file_order_time
    shared = {t.id for t in both.tasks if t.order is None}
    assert any("deep_fryer.heat" in tid for tid in shared)  # preheated once
    objects = {r for t in both.tasks for r in t.resources if r.startswith("object:")}
    assert {"object:o1/steak", "object:o2/steak"} <= objects


def test_a_new_order_mid_service_does_not_move_started_tasks(dish: Dish) -> None:
    g1 = dish.order("o1")
    first = solve(g1, OPTS)
    now = 870.0  # the fryer is hot, the first fries are going in
    started = {tid: s for tid, s in first.slots.items() if s.start < now}
    assert len(started) >= 5
    both = service_graph([(dish, "o1"), (dish, "o2")])
    out = reschedule(both, first, now)
    assert set(out.frozen) == set(started)
    for tid, slot in started.items():
        assert out.schedule.slots[tid] == slot
    assert all(s.start >= now - 1e-9 for tid, s in out.schedule.slots.items() if tid not in started)
    assert violations(both, out.schedule) == []
    assert out.schedule.solve_time < 5.0


def test_hold_max_bounds_the_wait_before_plating(dish: Dish) -> None:
    timed = replace(dish, hold_max={"steak out of the pan": 20.0})
    g = timed.order("o1")
    out = _task(g, "steak out of the pan")
    limited = [e for e in g.edges if e.before == out.id]
    assert limited and all(e.max_lag == 20.0 for e in limited)
    s = solve(service_graph([(timed, "o1"), (timed, "o2")]), OPTS)
    for e in limited:
        assert s.slots[e.after].start - s.slots[e.before].end <= 20.0 + 1e-6
