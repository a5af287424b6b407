"""The CP-SAT scheduler on synthetic task graphs: every resource, edge, hold and the waist kept."""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")

from yori.exceptions import InfeasibleError, InvalidInputError
from yori.scheduling import (
    Edge,
    Hold,
    Slot,
    SolveOptions,
    Task,
    TaskGraph,
    reschedule,
    solve,
)
from yori.scheduling.check import violations

FAST = SolveOptions(time_limit=2.0, deterministic_limit=1.0)
ARM_CHOICES = ("none", "left", "right", "both", "either")
RESOURCES = ("appliance:fryer", "appliance:pan", "tool:basket")
FACINGS = (0.0, 0.7, 1.2)


def _task(i: int, dur: int, arms: str, res: frozenset[str], facing: float) -> Task:
    fixed = {"none": (), "left": ("left",), "right": ("right",), "both": ("left", "right")}
    return Task(
        id=f"t{i}",
        order=f"o{i % 2}",
        duration=float(dur),
        arms=frozenset(fixed.get(arms, ())),
        either_arm=arms == "either",
        resources=res,
        facing=None if arms == "none" else facing,
    )


@st.composite
def graphs(draw: st.DrawFn) -> TaskGraph:
    """Random feasible graphs: edges point forward in index order, and the two holds on
    ``hold:x`` take members from disjoint, ordered index ranges (so running every task one
    after the other in index order is a valid schedule)."""
    n = draw(st.integers(3, 9))
    tasks = []
    for i in range(n):
        dur = draw(st.integers(0, 12))
        arms = draw(st.sampled_from(ARM_CHOICES))
        res = frozenset(draw(st.sets(st.sampled_from(RESOURCES), max_size=2)))
        tasks.append(_task(i, dur, arms, res, draw(st.sampled_from(FACINGS))))
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    chosen = draw(st.lists(st.sampled_from(pairs), max_size=min(8, len(pairs)), unique=True))
    edges = [Edge(f"t{a}", f"t{b}", float(draw(st.integers(0, 3)))) for a, b in chosen]
    holds = []
    split = n // 2
    for lo, hi in ((0, split), (split, n)):
        members = sorted(draw(st.sets(st.integers(lo, hi - 1), max_size=3)))
        if len(members) >= 2:
            for m in members:
                tasks[m] = replace(tasks[m], resources=tasks[m].resources | {"hold:x"})
            holds.append(Hold("hold:x", tuple(f"t{m}" for m in members)))
            edges += [Edge(f"t{a}", f"t{b}") for a, b in zip(members, members[1:], strict=False)]
    return TaskGraph(tuple(tasks), tuple(edges), tuple(holds))


def _independent_check(g: TaskGraph, slots: dict[str, Slot]) -> None:
    """The rules, written out again here (not the package's checker)."""
    for t in g.tasks:
        assert slots[t.id].end - slots[t.id].start >= t.duration - 1e-6
        assert slots[t.id].start >= -1e-9
    for e in g.edges:
        assert slots[e.after].start >= slots[e.before].end + e.min_lag - 1e-6, e
    busy: dict[str, list[tuple[float, float]]] = {}
    in_hold = {(h.resource, m) for h in g.holds for m in h.tasks}
    for h in g.holds:
        busy.setdefault(h.resource, []).append((slots[h.tasks[0]].start, slots[h.tasks[-1]].end))
        for m in h.tasks:
            assert slots[h.tasks[0]].start - 1e-6 <= slots[m].start <= slots[m].end
            assert slots[m].end <= slots[h.tasks[-1]].end + 1e-6
    for t in g.tasks:
        s = slots[t.id]
        arms = [s.arm] if t.either_arm else sorted(t.arms)
        assert not t.either_arm or s.arm in ("left", "right")
        for r in [*t.resources, *(f"arm:{a}" for a in arms)]:
            if (r, t.id) not in in_hold:
                busy.setdefault(r, []).append((s.start, s.end))
    for r, spans in busy.items():
        spans.sort()
        for (s0, e0), (s1, e1) in zip(spans, spans[1:], strict=False):
            assert s1 >= e0 - 1e-6 or e1 - s1 < 1e-9 or e0 - s0 < 1e-9, (r, spans)
    faced = [t for t in g.tasks if t.facing is not None]
    for i, a in enumerate(faced):
        for b in faced[i + 1 :]:
            if a.facing != b.facing:
                sa, sb = slots[a.id], slots[b.id]
                overlap = min(sa.end, sb.end) - max(sa.start, sb.start)
                assert overlap <= 1e-6, (a.id, b.id)


@seed(20261222)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(graphs())
def test_every_resource_edge_hold_and_the_waist_are_kept(g: TaskGraph) -> None:
    sched = solve(g, FAST)
    slots = dict(sched.slots)
    _independent_check(g, slots)
    assert violations(g, sched) == []
    assert sched.status in ("optimal", "feasible")
    # never worse than one task after the other
    assert sched.makespan <= sum(t.duration for t in g.tasks) + sum(e.min_lag for e in g.edges)


def _new_order(g: TaskGraph) -> TaskGraph:
    """A copy of ``g``'s tasks as one more order (ids ``n...``), sharing every resource."""
    ren = {t.id: f"n{t.id}" for t in g.tasks}
    tasks = tuple(replace(t, id=ren[t.id], order="new") for t in g.tasks)
    edges = tuple(replace(e, before=ren[e.before], after=ren[e.after]) for e in g.edges)
    holds = tuple(replace(h, tasks=tuple(ren[m] for m in h.tasks)) for h in g.holds)
    return TaskGraph.merge([g, TaskGraph(tasks, edges, holds)])


QUICK = SolveOptions(time_limit=3.0, deterministic_limit=0.3, travel=False)


@pytest.mark.slow
@seed(20261223)
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(graphs(), st.floats(0.0, 1.0))
def test_a_new_order_at_any_time_keeps_what_started_and_every_rule(
    g: TaskGraph, when: float
) -> None:
    first = solve(g, QUICK)
    now = round(when * first.makespan, 1)
    g2 = _new_order(g)
    out = reschedule(g2, first, now, options=QUICK)
    slots = dict(out.schedule.slots)
    _independent_check(g2, slots)
    assert violations(g2, out.schedule) == []
    started = {tid for tid, sl in first.slots.items() if sl.start < now - 1e-9}
    assert set(out.frozen) == started
    for tid in started:  # start, end and arm kept
        assert slots[tid] == first.slots[tid]
    assert all(slots[t].start >= now - 1e-6 for t in slots if t not in started)


def test_the_checker_reports_a_broken_schedule() -> None:
    g = TaskGraph(
        (Task("a", 5.0, arms=frozenset({"left"})), Task("b", 5.0, arms=frozenset({"left"}))),
        (),
    )
    sched = solve(g, FAST)
    bad = replace(sched, slots={"a": Slot("a", 0.0, 5.0), "b": Slot("b", 2.0, 7.0)})
    assert any("arm:left" in v for v in violations(g, bad))


def test_the_waist_serialises_arms_facing_different_ways() -> None:
    left = Task("l", 10.0, arms=frozenset({"left"}), facing=0.0)
    same = Task("r", 8.0, arms=frozenset({"right"}), facing=0.0)
    other = Task("r", 8.0, arms=frozenset({"right"}), facing=1.5)
    assert solve(TaskGraph((left, same)), FAST).makespan == pytest.approx(10.0)
    assert solve(TaskGraph((left, other)), FAST).makespan == pytest.approx(18.0)


def test_either_arm_tasks_are_spread_over_both_arms() -> None:
    tasks = tuple(Task(f"t{i}", 10.0, either_arm=True, facing=0.3) for i in range(3))
    sched = solve(TaskGraph(tasks), FAST)
    assert sched.status == "optimal"
    assert sched.makespan == pytest.approx(20.0)
    assert {s.arm for s in sched.slots.values()} == {"left", "right"}


def test_a_hold_keeps_other_orders_out_of_the_span() -> None:
    """Order 1 holds the fryer from 'in' to 'out' (10 s wait between); order 2's fryer task
    cannot slip into the gap although it would fit."""
    a_in = Task("1/in", 2.0, order="1", resources=frozenset({"appliance:fryer"}))
    a_out = Task("1/out", 2.0, order="1", resources=frozenset({"appliance:fryer"}))
    b = Task("2/fry", 3.0, order="2", resources=frozenset({"appliance:fryer"}))
    edges = (Edge("1/in", "1/out", min_lag=10.0),)
    free = solve(TaskGraph((a_in, a_out, b), edges), FAST)
    held = solve(
        TaskGraph((a_in, a_out, b), edges, (Hold("appliance:fryer", ("1/in", "1/out")),)), FAST
    )
    assert free.makespan == pytest.approx(14.0)
    assert held.makespan == pytest.approx(17.0)


def test_hold_max_limits_how_long_a_result_waits() -> None:
    """The steak is plated at most 2 s after searing, so the long task on the plating arm
    must go first although the objective alone would not care."""
    sear = Task("sear", 5.0, resources=frozenset({"appliance:pan"}))
    plate = Task("plate", 3.0, arms=frozenset({"left"}), facing=0.0)
    other = Task("other", 20.0, arms=frozenset({"left"}), facing=0.0)
    g = TaskGraph((sear, plate, other), (Edge("sear", "plate", 0.0, max_lag=2.0),))
    s = solve(g, FAST)
    assert s.slots["plate"].start - s.slots["sear"].end <= 2.0 + 1e-9
    assert violations(g, s) == []
    with pytest.raises(InvalidInputError, match="max_lag"):
        TaskGraph(g.tasks, (Edge("sear", "plate", 5.0, max_lag=2.0),))


def test_sum_of_completion_times_favours_the_short_order() -> None:
    long = Task("a/x", 30.0, order="a", arms=frozenset({"left"}), facing=0.0)
    short = Task("b/x", 5.0, order="b", arms=frozenset({"left"}), facing=0.0)
    s = solve(TaskGraph((long, short)), replace(FAST, objective="completion"))
    assert s.completion["b"] == pytest.approx(5.0)
    assert s.completion["a"] == pytest.approx(35.0)


def test_infeasible_and_bad_input_are_clear_errors() -> None:
    a = Task("a", 5.0, arms=frozenset({"left"}))
    b = Task("b", 5.0, arms=frozenset({"left"}))
    with pytest.raises(InfeasibleError, match="infeasible"):
        solve(TaskGraph((a, b), (Edge("a", "b"), Edge("b", "a"))), FAST)
    with pytest.raises(InvalidInputError, match="unknown task 'c'"):
        TaskGraph((a,), (Edge("a", "c"),))
    with pytest.raises(InvalidInputError, match="duplicate"):
        TaskGraph((a, a))
    with pytest.raises(InvalidInputError, match="objective"):
        solve(TaskGraph((a,)), replace(FAST, objective="fastest"))  # type: ignore[arg-type]


def test_the_same_graph_gives_the_same_schedule() -> None:
    g = _chain_graph(3)
    one, two = solve(g, FAST), solve(g, FAST)
    assert dict(one.slots) == dict(two.slots)


def _chain_graph(orders: int) -> TaskGraph:
    """Orders of: fetch (left arm) -> fry (fryer, 20 s, arms free) -> plate (left arm)."""
    tasks, edges, holds = [], [], []
    for k in range(orders):
        o = f"o{k}"
        fetch = Task(f"{o}/fetch", 4.0, order=o, arms=frozenset({"left"}), facing=1.0,
                     resources=frozenset({"tool:basket"}))  # fmt: skip
        fry = Task(f"{o}/fry", 20.0, order=o, kind="wait",
                   resources=frozenset({"appliance:fryer", "tool:basket"}))  # fmt: skip
        plate = Task(f"{o}/plate", 5.0, order=o, either_arm=True, facing=2.0)
        tasks += [fetch, fry, plate]
        edges += [Edge(fetch.id, fry.id), Edge(fry.id, plate.id, max_lag=30.0)]
        holds.append(Hold("tool:basket", (fetch.id, fry.id)))
    return TaskGraph(tuple(tasks), tuple(edges), tuple(holds))


def test_a_new_order_mid_run_leaves_started_tasks_alone() -> None:
    g1 = _chain_graph(2)
    first = solve(g1, FAST)
    now = 15.0
    started = {tid: s for tid, s in first.slots.items() if s.start < now}
    assert started, "the test needs tasks that started before the new order"
    extra = _chain_graph(3)  # o0, o1 as before plus the new o2
    out = reschedule(extra, first, now, options=FAST)
    assert set(out.frozen) == set(started)
    for tid, s in started.items():
        assert out.schedule.slots[tid] == s
    for tid, s in out.schedule.slots.items():
        if tid not in started:
            assert s.start >= now - 1e-9, tid
    assert violations(extra, out.schedule) == []
    assert out.schedule.makespan > first.makespan


def test_an_overrun_moves_what_follows_but_not_what_started() -> None:
    g = _chain_graph(2)
    first = solve(g, FAST)
    fry = min((s for tid, s in first.slots.items() if tid.endswith("/fry")), key=lambda s: s.start)
    now = fry.start + 1.0
    late = reschedule(g, first, now, durations={fry.task: 35.0}, options=FAST)
    new = late.schedule.slots[fry.task]
    assert new.start == fry.start
    assert new.end == pytest.approx(fry.start + 35.0)
    assert violations(g.with_durations({fry.task: 35.0}), late.schedule) == []
    assert late.schedule.makespan >= first.makespan


def test_an_appliance_of_capacity_two_runs_two_baskets_at_once() -> None:
    fry = [
        Task(f"f{i}", 20.0, kind="wait", resources=frozenset({"appliance:fryer"})) for i in range(3)
    ]
    one = solve(TaskGraph(tuple(fry)), FAST)
    two = solve(TaskGraph(tuple(fry), capacity={"appliance:fryer": 2}), FAST)
    assert one.makespan == pytest.approx(60.0)
    assert two.makespan == pytest.approx(40.0)
    assert violations(TaskGraph(tuple(fry), capacity={"appliance:fryer": 2}), two) == []
