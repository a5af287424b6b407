"""Schedule a :class:`~yori.scheduling.graph.TaskGraph` with OR-Tools CP-SAT.

::

    schedule = solve(graph, SolveOptions(objective="makespan", time_limit=5.0))
    schedule.status, schedule.makespan, schedule.gap, schedule.slots["o1/fries in"].start

The model (docs/scheduling.md): one interval per task (times in ``tick`` units); for a task that
may take either arm, one optional interval per arm and exactly one present. Per resource, a
no-overlap over its tasks' intervals -- a :class:`~yori.scheduling.graph.Hold` replaces the
intervals of its tasks by one span -- or a cumulative where ``capacity`` allows more than one.
The waist: two arm tasks facing different angles never overlap. Edges are linear constraints
with their lags. Objective: the makespan (or the sum of the orders' completion times), then, in
a second solve with the first objective bounded by its value, the waist travel of each arm's
task sequence (a circuit per arm; ``travel=False`` skips it).

Deterministic: one worker, a fixed seed, and a deterministic-time limit next to the wall one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Literal

from yori.exceptions import InfeasibleError, InvalidInputError, MissingExtraError
from yori.scheduling.graph import ARMS, Task, TaskGraph

__all__ = ["LimitReached", "Schedule", "Slot", "SolveOptions", "solve"]

_FACING_TOL = 0.02  # rad: tasks closer than this face "the same way"


class LimitReached(InfeasibleError):
    """No schedule found within the time limit (none proven impossible either)."""


@dataclass(frozen=True)
class SolveOptions:
    objective: Literal["makespan", "completion"] = "makespan"
    travel: bool = True
    time_limit: float = 30.0
    """Wall-clock budget (s) of the whole solve, model building included (a safety net: on a
    loaded machine it can bind before ``deterministic_limit`` and the result then varies)."""
    deterministic_limit: float = 10.0
    """CP-SAT deterministic-time budget of the whole solve: what makes the result the same on
    any machine. With ``travel`` the first objective gets 70 % of both budgets."""
    seed: int = 0
    workers: int = 1
    tick: float = 0.1
    """Time resolution (s)."""


@dataclass(frozen=True)
class Slot:
    task: str
    start: float
    end: float
    arm: str | None = None
    """The arm an ``either_arm`` task got (``None`` for others)."""


def _no_slots() -> Mapping[str, Slot]:
    return MappingProxyType({})


@dataclass(frozen=True)
class Schedule:
    slots: Mapping[str, Slot] = field(default_factory=_no_slots)
    status: str = "optimal"
    """``optimal`` or ``feasible`` (the first objective; see ``gap``)."""
    objective: float = 0.0
    bound: float = 0.0
    gap: float = 0.0
    """(objective - best bound) / objective of the first objective."""
    makespan: float = 0.0
    travel: float = 0.0
    """Waist rotation (rad) summed over each arm's task sequence."""
    solve_time: float = 0.0
    """Wall time of the whole solve (both passes, model building included)."""
    first_solve_time: float = 0.0
    """Wall time until the first objective was settled (what an online caller waits for)."""
    completion: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    """End of each order's last task (s)."""

    def ordered(self) -> list[Slot]:
        return sorted(self.slots.values(), key=lambda s: (s.start, s.end, s.task))

    def arm_of(self, task: Task) -> tuple[str, ...]:
        """The arms ``task`` runs on in this schedule."""
        slot = self.slots[task.id]
        return (slot.arm,) if task.either_arm and slot.arm else task.arm_options()


def _cp_model() -> Any:
    try:
        from ortools.sat.python import cp_model
    except ImportError as exc:
        raise MissingExtraError("ortools", "schedule") from exc
    return cp_model


@dataclass
class _Vars:
    start: dict[str, Any]
    end: dict[str, Any]
    interval: dict[str, Any]
    on_arm: dict[tuple[str, str], Any]  # (task, arm) -> presence literal (either-arm tasks)
    arm_iv: dict[tuple[str, str], Any]  # (task, arm) -> interval on that arm


def solve(
    graph: TaskGraph,
    options: SolveOptions | None = None,
    *,
    frozen: Mapping[str, Slot] | None = None,
    release: float = 0.0,
    hint: Schedule | None = None,
) -> Schedule:
    """The best schedule found within the limits; ``frozen`` tasks keep their slot, the others
    start at ``release`` or later. Raises :class:`InfeasibleError` when there is none."""
    opts = options or SolveOptions()
    frozen = frozen or {}
    unknown = sorted(set(frozen) - {t.id for t in graph.tasks})
    if unknown:
        raise InvalidInputError(f"frozen tasks not in the graph: {unknown}")
    cp = _cp_model()
    t0 = time.perf_counter()
    model = cp.CpModel()
    tick = opts.tick
    dur = {t.id: max(0, math.ceil(t.duration / tick - 1e-9)) for t in graph.tasks}
    for tid, slot in frozen.items():
        dur[tid] = max(0, round((slot.end - slot.start) / tick))
    lo = max(0, math.ceil(release / tick - 1e-9))
    horizon = lo + sum(dur.values()) + sum(math.ceil(e.min_lag / tick) for e in graph.edges)
    horizon = max([horizon] + [round(s.end / tick) + 1 for s in frozen.values()])
    v = _variables(model, graph, dur, horizon, lo, frozen, tick)
    _precedence(model, graph, v, tick)
    _resources(model, graph, v, dur, horizon)
    _waist(model, graph, v)
    primary = _objective(model, graph, v, opts, horizon)
    if hint is not None:
        _hint(model, graph, v, hint, tick)
    share = 0.7 if opts.travel else 1.0
    solver = _solver(cp, opts, share, time.perf_counter() - t0)
    status = solver.Solve(model)
    if status not in (cp.OPTIMAL, cp.FEASIBLE):
        what = "is infeasible" if status == cp.INFEASIBLE else "found no schedule within the limit"
        raise (InfeasibleError if status == cp.INFEASIBLE else LimitReached)(
            f"scheduling {len(graph.tasks)} tasks: CP-SAT {what} "
            f"(status {solver.StatusName(status)}, {opts.time_limit:g} s limit)"
        )
    best = solver.ObjectiveValue()
    bound = solver.BestObjectiveBound()
    first = "optimal" if status == cp.OPTIMAL else "feasible"
    first_time = time.perf_counter() - t0
    if opts.travel:
        solver = _travel_pass(cp, model, graph, v, primary, best, opts, solver, t0)
    slots = _slots(graph, v, solver, tick)
    out = _result(graph, slots, first, best * tick, bound * tick, time.perf_counter() - t0)
    return replace(out, first_solve_time=first_time)


def _variables(
    model: Any,
    graph: TaskGraph,
    dur: Mapping[str, int],
    horizon: int,
    lo: int,
    frozen: Mapping[str, Slot],
    tick: float,
) -> _Vars:
    v = _Vars({}, {}, {}, {}, {})
    for t in graph.tasks:
        slot = frozen.get(t.id)
        if slot is not None:
            s0 = round(slot.start / tick)
            start = model.NewIntVar(s0, s0, f"s[{t.id}]")
        else:
            start = model.NewIntVar(lo, horizon, f"s[{t.id}]")
        end = model.NewIntVar(0, horizon, f"e[{t.id}]")
        v.start[t.id], v.end[t.id] = start, end
        v.interval[t.id] = model.NewIntervalVar(start, dur[t.id], end, f"i[{t.id}]")
        if t.either_arm:
            lits = []
            for arm in ARMS:
                lit = model.NewBoolVar(f"on[{t.id},{arm}]")
                if slot is not None and slot.arm is not None:
                    model.Add(lit == int(slot.arm == arm))
                v.on_arm[t.id, arm] = lit
                v.arm_iv[t.id, arm] = model.NewOptionalIntervalVar(
                    start, dur[t.id], end, lit, f"i[{t.id},{arm}]"
                )
                lits.append(lit)
            model.AddExactlyOne(lits)
        else:
            for arm in t.arm_options():
                v.arm_iv[t.id, arm] = v.interval[t.id]
    return v


def _precedence(model: Any, graph: TaskGraph, v: _Vars, tick: float) -> None:
    for e in graph.edges:
        model.Add(v.start[e.after] >= v.end[e.before] + math.ceil(e.min_lag / tick - 1e-9))
        if e.max_lag is not None:
            model.Add(v.start[e.after] <= v.end[e.before] + math.floor(e.max_lag / tick + 1e-9))


def _resources(
    model: Any, graph: TaskGraph, v: _Vars, dur: Mapping[str, int], horizon: int
) -> None:
    """No-overlap (or cumulative) per resource over its tasks' intervals and its holds' spans."""
    by_res: dict[str, list[tuple[Any, str]]] = {}
    for t in graph.tasks:
        for r in t.resources:
            by_res.setdefault(r, []).append((v.interval[t.id], t.id))
        for arm in t.arm_options():
            by_res.setdefault(f"arm:{arm}", []).append((v.arm_iv[t.id, arm], t.id))
    for k, h in enumerate(graph.holds):
        members = set(h.tasks)
        span_s, span_e = v.start[h.tasks[0]], v.end[h.tasks[-1]]
        size = model.NewIntVar(0, horizon, f"hold{k}")
        span = model.NewIntervalVar(span_s, size, span_e, f"hold[{h.resource},{k}]")
        for tid in h.tasks:  # the span covers every member
            model.Add(v.start[tid] >= span_s)
            model.Add(v.end[tid] <= span_e)
        rest = [(iv, tid) for iv, tid in by_res.get(h.resource, []) if tid not in members]
        by_res[h.resource] = [*rest, (span, f"hold{k}")]
    for r, items in by_res.items():
        ivs = [iv for iv, _ in items]
        cap = graph.capacity.get(r, 1)
        if cap <= 1:
            model.AddNoOverlap(ivs)
        else:
            model.AddCumulative(ivs, [1] * len(ivs), cap)


def _waist(model: Any, graph: TaskGraph, v: _Vars) -> None:
    """Both arms turn with the waist: two tasks facing different ways never overlap."""
    facing = [t for t in graph.tasks if t.facing is not None and t.arm_options()]
    for i, a in enumerate(facing):
        for b in facing[i + 1 :]:
            assert a.facing is not None and b.facing is not None
            if abs(a.facing - b.facing) <= _FACING_TOL:
                continue
            if not a.either_arm and not b.either_arm and a.arms & b.arms:
                continue  # already apart: they share an arm
            model.AddNoOverlap([v.interval[a.id], v.interval[b.id]])


def _objective(model: Any, graph: TaskGraph, v: _Vars, opts: SolveOptions, horizon: int) -> Any:
    makespan = model.NewIntVar(0, horizon, "makespan")
    model.AddMaxEquality(makespan, list(v.end.values()) or [0])
    if opts.objective == "makespan":
        model.Minimize(makespan)
        return makespan
    if opts.objective != "completion":
        raise InvalidInputError(
            f"unknown scheduling objective {opts.objective!r}; valid: makespan, completion"
        )
    total = []
    for order in graph.orders():
        done = model.NewIntVar(0, horizon, f"done[{order}]")
        model.AddMaxEquality(done, [v.end[t.id] for t in graph.tasks if t.order == order])
        total.append(done)
    expr = sum(total) if total else makespan
    model.Minimize(expr)
    return expr


def _hint(model: Any, graph: TaskGraph, v: _Vars, hint: Schedule, tick: float) -> None:
    for t in graph.tasks:
        slot = hint.slots.get(t.id)
        if slot is not None:
            model.AddHint(v.start[t.id], round(slot.start / tick))


def _solver(cp: Any, opts: SolveOptions, share: float, spent: float) -> Any:
    """A solver with ``share`` of the deterministic budget and what is left of the wall one."""
    solver = cp.CpSolver()
    solver.parameters.num_workers = opts.workers
    solver.parameters.random_seed = opts.seed
    solver.parameters.max_time_in_seconds = max(0.05, share * opts.time_limit - spent)
    solver.parameters.max_deterministic_time = share * opts.deterministic_limit
    return solver


def _travel_pass(
    cp: Any,
    model: Any,
    graph: TaskGraph,
    v: _Vars,
    primary: Any,
    best: float,
    opts: SolveOptions,
    first: Any,
    t0: float,
) -> Any:
    """Second solve: the first objective at most its value, then the least waist travel."""
    for tid in v.start:
        model.AddHint(v.start[tid], first.Value(v.start[tid]))
    for lit in v.on_arm.values():
        model.AddHint(lit, first.Value(lit))
    model.Add(primary <= round(best))
    cost_terms = []
    for arm in ARMS:
        tasks = [t for t in graph.tasks if (t.id, arm) in v.arm_iv]
        if len(tasks) < 2:
            continue
        arcs = []
        for i, a in enumerate(tasks, start=1):
            present = v.on_arm.get((a.id, arm))
            arcs.append((0, i, model.NewBoolVar("")))
            arcs.append((i, 0, model.NewBoolVar("")))
            if present is not None:
                arcs.append((i, i, present.Not()))
            for j, b in enumerate(tasks, start=1):
                if i == j:
                    continue
                lit = model.NewBoolVar("")
                arcs.append((i, j, lit))
                model.Add(v.end[a.id] <= v.start[b.id]).OnlyEnforceIf(lit)
                cost = round(1000 * abs((a.facing or 0.0) - (b.facing or 0.0)))
                if a.facing is not None and b.facing is not None and cost:
                    cost_terms.append(cost * lit)
        model.AddCircuit(arcs)
    if not cost_terms:
        return first
    model.Minimize(sum(cost_terms))
    solver = _solver(cp, opts, 0.3, time.perf_counter() - t0 - 0.7 * opts.time_limit)
    status = solver.Solve(model)
    return solver if status in (cp.OPTIMAL, cp.FEASIBLE) else first


def _slots(graph: TaskGraph, v: _Vars, solver: Any, tick: float) -> dict[str, Slot]:
    slots = {}
    for t in graph.tasks:
        arm = None
        if t.either_arm:
            arm = next(a for a in ARMS if solver.Value(v.on_arm[t.id, a]))
        start, end = solver.Value(v.start[t.id]) * tick, solver.Value(v.end[t.id]) * tick
        slots[t.id] = Slot(t.id, round(start, 6), round(end, 6), arm)
    return slots


def arm_travel(graph: TaskGraph, slots: Mapping[str, Slot]) -> float:
    """Waist rotation (rad) between consecutive tasks of each arm, in schedule order."""
    total = 0.0
    by_id = graph.by_id()
    for arm in ARMS:
        seq = []
        for tid, slot in slots.items():
            t = by_id[tid]
            on = (slot.arm == arm) if t.either_arm else arm in t.arms
            if on and t.facing is not None:
                seq.append((slot.start, slot.end, t.facing))
        seq.sort()
        total += sum(abs(b[2] - a[2]) for a, b in zip(seq, seq[1:], strict=False))
    return total


def _result(
    graph: TaskGraph, slots: dict[str, Slot], status: str, best: float, bound: float, wall: float
) -> Schedule:
    completion = {
        order: max(slots[t.id].end for t in graph.tasks if t.order == order)
        for order in graph.orders()
    }
    makespan = max((s.end for s in slots.values()), default=0.0)
    gap = 0.0 if best <= 0 else max(0.0, (best - bound) / best)
    return Schedule(
        slots=MappingProxyType(slots),
        status=status,
        objective=best,
        bound=bound,
        gap=gap,
        makespan=makespan,
        travel=arm_travel(graph, slots),
        solve_time=wall,
        completion=MappingProxyType(completion),
    )
