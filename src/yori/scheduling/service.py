"""A kitchen service: orders placed over time, one schedule for all of them, kept up to date.

::

    service = Service([Path("recipes")], clock=lambda: time.monotonic() - t0)
    service.place("steak_frites", count=2)   # scheduled (CP-SAT), or rescheduled at now
    service.take()                           # the next order to cook, by the schedule
    service.finished("o1", run)              # its outcome (an OrderRun)

Orders name a dish: the stem of a recipe file in one of the service's recipe directories
(``steak_frites``), or a path to a recipe inside one of them. The first order is scheduled from
scratch; every later change (a new order, a cancellation) is rescheduled at the service clock's
``now`` with the tasks that have started -- those scheduled before ``now`` and every task of an
order whose execution has begun -- frozen (:func:`~yori.scheduling.reschedule.reschedule`).
Each schedule is appended to ``log`` as one JSON line. Thread-safe: the HTTP handlers and the
cooking worker share one instance.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError
from yori.scheduling.execution import OrderRun, execution_order
from yori.scheduling.from_recipe import Dish, service_graph
from yori.scheduling.graph import TaskGraph
from yori.scheduling.reschedule import reschedule
from yori.scheduling.solver import LimitReached, Schedule, SolveOptions, solve

__all__ = ["MAX_COUNT", "NotCancellable", "Service", "UnknownDish", "UnknownOrder"]

MAX_COUNT = 20
"""The most orders one request may place."""

_LIVE = ("scheduled", "cooking", "completed", "failed", "faulted")
"""Statuses of orders that stay in the service's graph (cancelled and refused ones leave)."""


class UnknownDish(InvalidInputError):
    """No recipe of that name (HTTP 404)."""


class UnknownOrder(InvalidInputError):
    """No order of that id (HTTP 404)."""


class NotCancellable(InvalidInputError):
    """The order has started (HTTP 409)."""


@dataclass
class _Order:
    id: str
    dish: str
    recipe: Path
    placed_at: float
    status: str = "scheduled"
    run: OrderRun | None = None


@dataclass
class _State:
    orders: dict[str, _Order] = field(default_factory=dict)
    graph: TaskGraph | None = None
    schedule: Schedule | None = None
    serial: int = 0
    history: list[dict[str, Any]] = field(default_factory=list)


class Service:
    def __init__(
        self,
        recipe_dirs: Sequence[Path],
        *,
        clock: Callable[[], float],
        options: SolveOptions | None = None,
        log: Path | None = None,
        load: Callable[[Path], Dish] = Dish.from_recipe,
        notify: Callable[[dict[str, Any]], None] | None = None,
    ) -> None:
        """``notify`` is called with each re-solve's summary (the line ``log`` gets, without
        the tasks) while the service lock is held: keep it short (a print)."""
        if not recipe_dirs:
            raise InvalidInputError("the service needs at least one recipe directory")
        self.recipe_dirs = tuple(Path(d).resolve() for d in recipe_dirs)
        self.clock = clock
        self.options = options or SolveOptions(time_limit=5.0, deterministic_limit=5.0)
        self.log = log
        self._load = load
        self._notify = notify
        self._dishes: dict[Path, Dish] = {}
        self._state = _State()
        self._lock = threading.RLock()

    # dishes ----------------------------------------------------------------------------------
    def menu(self) -> dict[str, Path]:
        """Dish name -> recipe file, over the recipe directories (the first directory wins)."""
        out: dict[str, Path] = {}
        for d in self.recipe_dirs:
            for p in sorted(d.glob("*.yaml")):
                out.setdefault(p.stem, p)
        return out

    def resolve(self, dish: str) -> Path:
        """The recipe file of ``dish`` (a menu name, or a path inside a recipe directory)."""
        menu = self.menu()
        if dish in menu:
            return menu[dish]
        if dish.endswith((".yaml", ".yml")) or "/" in dish:
            path = Path(dish)
            candidates = [path] if path.is_absolute() else [d / path for d in self.recipe_dirs]
            candidates.append(Path.cwd() / path)
            for c in candidates:
                real = c.resolve()
                inside = any(real.is_relative_to(d) for d in self.recipe_dirs)
                if inside and real.is_file():
                    return real
            dirs = ", ".join(str(d) for d in self.recipe_dirs)
            raise UnknownDish(f"dish {dish!r}: no recipe file at that path inside {dirs}")
        raise UnknownDish(
            f"unknown dish {dish!r}; the menu: {', '.join(menu) or '(empty)'} "
            "(or a recipe path inside the service's recipe directories)"
        )

    def _dish(self, recipe: Path) -> Dish:
        if recipe not in self._dishes:
            self._dishes[recipe] = self._load(recipe)
        return self._dishes[recipe]

    # orders ----------------------------------------------------------------------------------
    def place(self, dish: str, count: int = 1) -> list[dict[str, Any]]:
        """Place ``count`` orders of ``dish``; returns them, scheduled."""
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_COUNT:
            raise InvalidInputError(f"count {count!r}: give an integer from 1 to {MAX_COUNT}")
        recipe = self.resolve(dish)
        d = self._dish(recipe)  # compile, plan, time (InfeasibleError: not placed); unlocked
        with self._lock:
            st = self._state
            now = self.clock()
            new = []
            for _ in range(count):
                st.serial += 1
                o = _Order(f"o{st.serial}", d.name, recipe, now)
                st.orders[o.id] = o
                new.append(o)
            try:
                self._reschedule(f"order {', '.join(o.id for o in new)} ({d.name})", now)
            except Exception:
                for o in new:
                    del st.orders[o.id]
                raise
            return [self._view(o) for o in new]

    def cancel(self, order_id: str) -> dict[str, Any]:
        with self._lock:
            o = self._get(order_id)
            if o.status != "scheduled" or self._started(o, self.clock()):
                raise NotCancellable(
                    f"order {order_id} cannot be cancelled: it is {o.status} and its first task "
                    "has started; only an order none of whose tasks has started can be"
                )
            o.status = "cancelled"
            self._reschedule(f"cancel {order_id}", self.clock())
            return self._view(o)

    def take(self) -> tuple[str, Path] | None:
        """The next scheduled order to cook (the earliest first task), now marked cooking."""
        with self._lock:
            st = self._state
            if st.graph is None or st.schedule is None:
                return None
            for oid in execution_order(st.graph, st.schedule):
                o = st.orders[oid]
                if o.status == "scheduled":
                    o.status = "cooking"
                    return o.id, o.recipe
            return None

    def finished(self, order_id: str, run: OrderRun) -> None:
        with self._lock:
            o = self._get(order_id)
            o.run = run
            o.status = run.status if run.status in _LIVE else "refused"
            if o.status == "refused":
                self._reschedule(f"{order_id} refused: {run.reason}", self.clock())

    # views -----------------------------------------------------------------------------------
    def orders(self) -> list[dict[str, Any]]:
        with self._lock:
            return [self._view(o) for o in self._state.orders.values()]

    def order(self, order_id: str) -> dict[str, Any]:
        with self._lock:
            return self._view(self._get(order_id))

    def schedule(self) -> dict[str, Any]:
        """The current schedule (tasks in start order) and the history of re-solves."""
        with self._lock:
            st = self._state
            out: dict[str, Any] = {"now": self.clock(), "history": list(st.history)}
            if st.graph is None or st.schedule is None:
                return out | {"makespan": 0.0, "status": "empty", "tasks": []}
            return out | _schedule_json(st.graph, st.schedule)

    def _get(self, order_id: str) -> _Order:
        o = self._state.orders.get(order_id)
        if o is None:
            known = ", ".join(self._state.orders) or "(none yet)"
            raise UnknownOrder(f"unknown order {order_id!r}; orders: {known}")
        return o

    def _view(self, o: _Order) -> dict[str, Any]:
        st = self._state
        start = end = None
        if st.graph is not None and st.schedule is not None and o.status in _LIVE:
            slots = [st.schedule.slots[t.id] for t in st.graph.tasks if t.order == o.id]
            if slots:
                start, end = min(s.start for s in slots), max(s.end for s in slots)
        return {
            "id": o.id,
            "dish": o.dish,
            "recipe": str(o.recipe),
            "status": o.status,
            "placed_at": round(o.placed_at, 3),
            "start": start,
            "end": end,
            "run": o.run.as_json() if o.run is not None else None,
        }

    # scheduling ------------------------------------------------------------------------------
    def _started(self, o: _Order, now: float) -> bool:
        st = self._state
        if st.graph is None or st.schedule is None:
            return False
        ids = [t.id for t in st.graph.tasks if t.order == o.id]
        return any(st.schedule.slots[i].start < now - 1e-9 for i in ids if i in st.schedule.slots)

    def _reschedule(self, reason: str, now: float) -> None:
        st = self._state
        live = [o for o in st.orders.values() if o.status in _LIVE]
        if not live:
            st.graph, st.schedule = None, None
            self._record(reason, now, (), None)
            return
        graph = service_graph([(self._dish(o.recipe), o.id) for o in live])
        frozen: tuple[str, ...] = ()
        if st.schedule is None:
            schedule = solve(graph, self.options, release=now)
        else:
            begun = {o.id for o in live if o.status != "scheduled"}
            keep = [t.id for t in graph.tasks if t.order in begun]
            try:
                update = reschedule(graph, st.schedule, now, keep=keep)
            except LimitReached:  # the bounded re-solve found nothing: the service's budget
                full = replace(self.options, travel=False)
                update = reschedule(graph, st.schedule, now, keep=keep, options=full)
                reason += f" (bounded re-solve found none; {full.time_limit:g} s budget)"
            schedule, frozen = update.schedule, update.frozen
        st.graph, st.schedule = graph, schedule
        self._record(reason, now, frozen, schedule)

    def _record(
        self, reason: str, now: float, frozen: Sequence[str], schedule: Schedule | None
    ) -> None:
        entry: dict[str, Any] = {
            "now": round(now, 3),
            "reason": reason,
            "frozen": list(frozen),
            "status": schedule.status if schedule else "empty",
            "makespan": schedule.makespan if schedule else 0.0,
            "solve_time": round(schedule.solve_time, 4) if schedule else 0.0,
        }
        self._state.history.append(entry)
        if self._notify is not None:
            self._notify(entry)
        if self.log is not None:
            line = entry | ({"schedule": _schedule_json(self._state.graph, schedule)["tasks"]}
                            if schedule is not None and self._state.graph is not None else {})  # fmt: skip
            self.log.parent.mkdir(parents=True, exist_ok=True)
            with self.log.open("a", encoding="utf-8") as f:
                f.write(json.dumps(line) + "\n")


def _schedule_json(graph: TaskGraph, schedule: Schedule) -> dict[str, Any]:
    by_id = graph.by_id()
    return {
        "status": schedule.status,
        "makespan": schedule.makespan,
        "gap": schedule.gap,
        "completion": dict(schedule.completion),
        "tasks": [
            {
                "id": s.task,
                "order": by_id[s.task].order,
                "label": by_id[s.task].label,
                "kind": by_id[s.task].kind,
                "start": s.start,
                "end": s.end,
                "arms": list(schedule.arm_of(by_id[s.task])),
            }
            for s in schedule.ordered()
        ],
    }
