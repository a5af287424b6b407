"""Execute the orders of a schedule in the MuJoCo kitchen, each with its own food.

::

    runs = execute_schedule(graph, schedule, {"o1": steak, "o2": steak}, Path("runs/service"))
    runs[0].status, runs[0].simulated, runs[0].log

What runs (docs/scheduling.md): the orders one after the other, in the order in which the
schedule starts them (the start of each order's first task). Each order is its recipe run on
the project's executor (:meth:`yori.engine.cell.Cell.execute`) on a fresh MuJoCo kitchen: the
food bodies of the layout are that order's own (the kitchen restocked between orders), and the
run uses exactly the plans that the plan-time checks passed -- ``checks`` (the static level,
given by the caller) and :meth:`~yori.engine.cell.Cell.predict` (every skill planned with IK and
plan-time collision checking), as ``yori-cli execute`` does. A recipe whose checks fail is
refused before anything moves. The schedule's interleaving of two orders' motions on one loop
is not executed (each order's run is the file order of its recipe).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yori.exceptions import InternalError, YoriError
from yori.scheduling.from_recipe import Dish
from yori.scheduling.graph import TaskGraph
from yori.scheduling.solver import Schedule

__all__ = [
    "OrderRun",
    "execute_order",
    "execute_schedule",
    "execution_order",
    "measured_durations",
]

Span = tuple[float, float]

Checks = Callable[[Any], None]
"""Plan-time checks of a compiled plan (raise a :class:`~yori.exceptions.YoriError` to refuse)."""


@dataclass(frozen=True)
class OrderRun:
    """How the execution of one order ended."""

    order: str
    dish: str
    status: str
    """``completed``, ``failed``, ``faulted`` (the executor's) or ``refused`` (nothing moved)."""
    simulated: float = 0.0
    """Simulated seconds of the run."""
    wall: float = 0.0
    planned: float = 0.0
    """Sum of the predicted plans' durations (an upper bound: parallel branches overlap)."""
    log: str = ""
    reason: str = ""
    steps: tuple[Span | None, ...] = ()
    """(started, finished) in simulated seconds of each predicted step, in ``predict()`` order
    (``None``: a step with no node of its own in the plan tree, a parallel block's waist turn)."""
    blocks: tuple[Span | None, ...] = ()
    """(started, finished) of each top-level step of the recipe."""

    def as_json(self) -> dict[str, Any]:
        return {
            "order": self.order,
            "dish": self.dish,
            "status": self.status,
            "simulated": round(self.simulated, 3),
            "wall": round(self.wall, 3),
            "planned": round(self.planned, 3),
            "log": self.log,
            "reason": self.reason,
        }


def execution_order(graph: TaskGraph, schedule: Schedule) -> list[str]:
    """The orders of ``graph`` by the start of their first scheduled task (ties: by id)."""
    first: dict[str, float] = {}
    for t in graph.tasks:
        slot = schedule.slots.get(t.id)
        if t.order is not None and slot is not None:
            first[t.order] = min(first.get(t.order, slot.start), slot.start)
    return sorted(first, key=lambda o: (first[o], o))


def execute_order(
    recipe: Path,
    order: str,
    log_dir: Path,
    *,
    checks: Checks | None = None,
    progress: Callable[[str], None] | None = None,
) -> OrderRun:
    """Check and run one order of ``recipe`` in simulation; the MCAP log goes to
    ``log_dir/<order>-<dish>.mcap``. Never raises for a recipe that does not check or a run that
    fails: the outcome says so (a bug still raises :class:`~yori.exceptions.InternalError`)."""
    from yori.engine.cell import Cell

    cell = Cell.from_recipe(recipe)
    name = cell.plan.name
    try:
        if checks is not None:
            checks(cell.plan)
        predicted = cell.predict()
    except YoriError as exc:
        return OrderRun(order, name, "refused", reason=f"plan-time checks: {exc}")
    bad = [s for s in predicted if s.error is not None]
    bug = next((s.error for s in bad if isinstance(s.error, InternalError)), None)
    if bug is not None:
        raise bug
    if bad:
        s = bad[0]
        reason = f"{s.call.pos}: step {s.call.label!r} does not plan: {s.error}; nothing moved"
        return OrderRun(order, name, "refused", reason=reason)
    planned = sum(s.plan.duration for s in predicted if s.plan is not None)
    return _run(cell, predicted, order, log_dir / f"{order}-{name}.mcap", planned, progress)


def _run(
    cell: Any,
    predicted: Sequence[Any],
    order: str,
    log_path: Path,
    planned: float,
    progress: Callable[[str], None] | None,
) -> OrderRun:
    from yori.telemetry.writer import RunLog

    log_path.parent.mkdir(parents=True, exist_ok=True)
    main = threading.current_thread() is threading.main_thread()  # signals: main thread only
    t0 = time.perf_counter()
    with RunLog(log_path, cell.robot.joint_names, defer_signals=main) as log:
        log.metadata(backend="sim", recipe=str(cell.recipe), details={"order": order})
        result = cell.execute(log=log, predicted=list(predicted), progress=progress)
        report = {
            "order": order,
            "status": str(result.status),
            "simulated": result.duration,
            "reason": result.reason,
            "max_tracking_error": result.max_tracking_error,
        }
        log.report(report)
    spans = {id(node): (o.started, o.finished) for _sid, node, o in result.outcomes if o.ok}
    return OrderRun(
        order,
        cell.plan.name,
        str(result.status),
        simulated=float(result.duration),
        wall=time.perf_counter() - t0,
        planned=planned,
        log=str(log_path),
        reason=result.reason,
        steps=tuple(spans.get(id(s.call)) for s in predicted),
        blocks=tuple(spans.get(id(node)) for node in cell.plan.root.steps),
    )


def measured_durations(dish: Dish, order: str, run: OrderRun) -> dict[str, float]:
    """The simulated duration of each of ``order``'s own motion and appliance tasks in ``run``
    (task id -> s), for :meth:`TaskGraph.with_durations`: a block run whole (both arms) lasts
    as its block did, any other motion task from its first step's start to its last step's end
    (a block's first task from the block's start: its waist turn). Waits keep the appliance
    models' time (in file order a wait can begin after its condition already held), and so do
    the tasks a service shares."""
    out: dict[str, float] = {}
    if run.status != "completed" or not run.steps:
        return out
    for i, u in enumerate(dish.units):
        if i in dish.service or u.kind not in ("motion", "appliance"):
            continue
        block = run.blocks[u.top] if u.top < len(run.blocks) else None
        mates = [v for v in dish.units if v.top == u.top]
        known = [s for k in u.steps if k < len(run.steps) and (s := run.steps[k]) is not None]
        if block is not None and (len(mates) == 1 or mates[0] is u):
            known.append((block[0], block[1] if len(mates) == 1 else block[0]))
        if known:
            out[f"{order}/{dish.name}/{i:02d}"] = max(f for _, f in known) - min(
                s for s, _ in known
            )
    return out


def execute_schedule(
    graph: TaskGraph,
    schedule: Schedule,
    recipes: Mapping[str, Path],
    log_dir: Path,
    *,
    checks: Checks | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[OrderRun]:
    """Run every order of ``schedule`` (``recipes``: order -> recipe file) in the schedule's
    order, each on its own fresh kitchen; stops at the first order that does not complete."""
    runs: list[OrderRun] = []
    for order in execution_order(graph, schedule):
        run = execute_order(recipes[order], order, log_dir, checks=checks, progress=progress)
        runs.append(run)
        if run.status != "completed":
            break
    return runs
