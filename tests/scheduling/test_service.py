"""The kitchen service's bookkeeping: orders over time, rescheduling with started tasks frozen."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")
pytest.importorskip("mujoco", reason="plan-time collision checks need the 'sim' extra")

from yori.scheduling.check import violations
from yori.scheduling.execution import execution_order
from yori.scheduling.from_recipe import Dish
from yori.scheduling.service import NotCancellable, Service, UnknownDish, UnknownOrder
from yori.scheduling.solver import SolveOptions

RECIPES = Path(__file__).resolve().parents[2] / "recipes"
OPTS = SolveOptions(time_limit=5.0, deterministic_limit=5.0)


@pytest.fixture(scope="module")
def warmup() -> Dish:
    return Dish.from_recipe(RECIPES / "warmup.yaml")


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _service(warmup: Dish, clock: Clock, log: Path | None = None) -> Service:
    return Service([RECIPES], clock=clock, options=OPTS, log=log, load=lambda _p: warmup)


def _slots(service: Service) -> dict[str, tuple[float, float, tuple[str, ...]]]:
    st = service._state
    assert st.graph is not None and st.schedule is not None
    by_id = st.graph.by_id()
    return {
        tid: (s.start, s.end, st.schedule.arm_of(by_id[tid]))
        for tid, s in st.schedule.slots.items()
    }


def test_a_new_order_mid_run_keeps_started_tasks_and_their_arms(warmup: Dish) -> None:
    clock = Clock()
    service = _service(warmup, clock)
    service.place("warmup", count=2)
    before = _slots(service)
    clock.t = 3.0
    service.place("warmup")
    after = _slots(service)
    started = {tid for tid, (start, _e, _a) in before.items() if start < 3.0}
    assert len(started) >= 3  # the preheat and the first motions of both orders
    for tid in started:
        assert after[tid] == before[tid], tid
    new = [tid for tid in after if tid.startswith("o3/")]
    assert new and all(after[tid][0] >= 3.0 for tid in new)
    assert violations(service._state.graph, service._state.schedule) == []  # type: ignore[arg-type]
    history = service.schedule()["history"]
    assert [h["now"] for h in history] == [0.0, 3.0]
    assert sorted(history[1]["frozen"]) == sorted(started)


def test_an_order_being_cooked_is_frozen_whole(warmup: Dish) -> None:
    clock = Clock()
    service = _service(warmup, clock)
    service.place("warmup", count=2)
    first = execution_order(service._state.graph, service._state.schedule)  # type: ignore[arg-type]
    job = service.take()
    assert job is not None and job[0] == first[0]
    before = _slots(service)
    clock.t = 0.5
    service.place("warmup")
    after = _slots(service)
    cooking = [tid for tid in before if tid.startswith(f"{job[0]}/")]
    assert any(before[tid][0] > 0.5 for tid in cooking)  # frozen although not due yet
    assert all(after[tid] == before[tid] for tid in cooking)
    assert service.order(job[0])["status"] == "cooking"


def test_cancel_only_what_has_not_started(warmup: Dish, tmp_path: Path) -> None:
    clock = Clock()
    log = tmp_path / "schedules.jsonl"
    service = _service(warmup, clock, log)
    service.place("warmup", count=2)
    late = max(service.orders(), key=lambda o: o["start"])
    early = min(service.orders(), key=lambda o: o["start"])
    clock.t = (early["start"] + late["start"]) / 2 + 1e-3
    with pytest.raises(NotCancellable, match="has started"):
        service.cancel(early["id"])
    assert service.cancel(late["id"])["status"] == "cancelled"
    tasks = service.schedule()["tasks"]
    assert tasks and not any(t["order"] == late["id"] for t in tasks)
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    assert [ln["reason"].split()[0] for ln in lines] == ["order", "cancel"]
    assert lines[1]["schedule"] == tasks
    with pytest.raises(UnknownOrder, match="orders: o1, o2"):
        service.order("o9")


def test_dishes_resolve_from_the_menu_or_a_path_inside_the_recipe_dirs(
    warmup: Dish, tmp_path: Path
) -> None:
    service = _service(warmup, Clock())
    assert service.resolve("warmup") == (RECIPES / "warmup.yaml").resolve()
    assert service.resolve("warmup.yaml") == (RECIPES / "warmup.yaml").resolve()
    with pytest.raises(UnknownDish, match=r"the menu: .*steak_frites"):
        service.resolve("steak_frits")
    outside = tmp_path / "x.yaml"
    outside.write_text("yori: 1\n")
    with pytest.raises(UnknownDish, match="no recipe file at that path"):
        service.resolve(str(outside))
    with pytest.raises(UnknownDish):
        service.resolve("../recipes/warmup.yaml/../../pyproject.toml")
    with pytest.raises(Exception, match="count 0"):
        service.place("warmup", 0)
    assert service.orders() == []


def test_an_order_that_fails_its_checks_is_refused_before_moving(
    warmup: Dish, tmp_path: Path
) -> None:
    from yori.exceptions import InvalidInputError
    from yori.scheduling.execution import execute_order

    def refuse(plan: object) -> None:
        raise InvalidInputError(f"{getattr(plan, 'name', '?')}: refused by the static level")

    service = _service(warmup, Clock())
    service.place("warmup", count=2)
    job = service.take()
    assert job is not None
    run = execute_order(job[1], job[0], tmp_path, checks=refuse)
    assert run.status == "refused" and "warmup: refused by the static level" in run.reason
    assert run.simulated == 0.0 and list(tmp_path.iterdir()) == []  # nothing ran, no log
    service.finished(job[0], run)
    assert service.order(job[0])["status"] == "refused"
    tasks = service.schedule()["tasks"]
    assert tasks and {t["order"] for t in tasks} == {"o1", "o2"} - {job[0]} | {None}


@pytest.mark.slow
def test_a_schedule_executes_order_by_order_and_measures_its_tasks(
    warmup: Dish, tmp_path: Path
) -> None:
    from yori.scheduling.execution import execute_schedule, measured_durations

    service = _service(warmup, Clock())
    service.place("warmup", count=2)
    graph, schedule = service._state.graph, service._state.schedule
    assert graph is not None and schedule is not None
    recipes = {o["id"]: Path(o["recipe"]) for o in service.orders()}
    runs = execute_schedule(graph, schedule, recipes, tmp_path)
    assert [r.order for r in runs] == execution_order(graph, schedule) == ["o1", "o2"]
    for run in runs:
        assert run.status == "completed" and Path(run.log).stat().st_size > 10_000
        assert run.simulated == pytest.approx(warmup.file_order_time, rel=0.15)
        measured = measured_durations(warmup, run.order, run)
        own = {t.id: t for t in graph.tasks if t.order == run.order and t.kind == "motion"}
        assert set(measured) == set(own) and len(own) >= 3
        for tid, seconds in measured.items():  # the simulation runs the predicted plans
            assert seconds == pytest.approx(own[tid].duration, rel=0.1, abs=0.3), tid
