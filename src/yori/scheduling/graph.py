"""The task graph the scheduler consumes: tasks, precedence edges, resource holds.

::

    TaskGraph
     ├── tasks:  Task(id="o1/fries out#2", order="o1", duration=14.3 s, arms={"left"},
     │                resources={"appliance:deep_fryer", "tool:fry_basket"}, facing=1.22 rad)
     ├── edges:  Edge(before="o1/lower#1", after="o1/timer#1", min_lag=0, max_lag=0)
     └── holds:  Hold(resource="arm:left", tasks=("o1/fetch fries", "o1/fries in"))

* A task runs for a fixed ``duration`` (SI seconds) on the arms it names (``either_arm``: the
  scheduler picks one), holding its ``resources`` (appliances, tools, containers, food) and, when
  it moves an arm, the waist at angle ``facing``: tasks facing different ways never overlap.
* An edge says ``start(after) >= end(before) + min_lag`` and, with ``max_lag``,
  ``start(after) <= end(before) + max_lag`` (``max_lag = 0``: right after; a ``hold_max``).
* A hold keeps ``resource`` busy from the start of its first task to the end of its last
  (an arm carrying food between two tasks, a fryer with an order's basket in the oil); other
  orders' tasks on that resource stay outside it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

from yori.exceptions import InvalidInputError

__all__ = ["ARMS", "Edge", "Hold", "Task", "TaskGraph"]

ARMS: tuple[str, str] = ("left", "right")


def _no_capacity() -> Mapping[str, int]:
    return MappingProxyType({})


@dataclass(frozen=True)
class Task:
    """One schedulable unit: a block of skill calls, an appliance command or an appliance wait."""

    id: str
    duration: float
    order: str | None = None
    """The order it belongs to (``None``: a service task shared by every order)."""
    label: str = ""
    kind: str = "motion"
    """``motion`` (moves arms), ``appliance`` (a command), ``wait`` (an appliance process)."""
    arms: frozenset[str] = frozenset()
    either_arm: bool = False
    resources: frozenset[str] = frozenset()
    facing: float | None = None
    """Waist angle (rad) the task works at; ``None``: the task does not use the waist."""
    places: tuple[str, ...] = ()
    pos: str = ""
    """Where its step is written (file:line:col)."""

    def arm_options(self) -> tuple[str, ...]:
        """The arms the task may run on (one of them when ``either_arm``)."""
        return ARMS if self.either_arm else tuple(a for a in ARMS if a in self.arms)


@dataclass(frozen=True)
class Edge:
    before: str
    after: str
    min_lag: float = 0.0
    max_lag: float | None = None


@dataclass(frozen=True)
class Hold:
    """``resource`` is busy from the start of ``tasks[0]`` to the end of ``tasks[-1]``."""

    resource: str
    tasks: tuple[str, ...]


@dataclass(frozen=True)
class TaskGraph:
    tasks: tuple[Task, ...]
    edges: tuple[Edge, ...] = ()
    holds: tuple[Hold, ...] = ()
    capacity: Mapping[str, int] = field(default_factory=_no_capacity)
    """Resources that take more than one task at a time (default 1 for every resource)."""

    def __post_init__(self) -> None:
        ids = [t.id for t in self.tasks]
        if len(set(ids)) != len(ids):
            dup = sorted({i for i in ids if ids.count(i) > 1})
            raise InvalidInputError(f"task graph: duplicate task ids {dup}")
        known = set(ids)
        for e in self.edges:
            for end in (e.before, e.after):
                if end not in known:
                    raise InvalidInputError(f"task graph: edge names unknown task {end!r}")
            if e.max_lag is not None and e.max_lag < e.min_lag:
                raise InvalidInputError(
                    f"task graph: edge {e.before} -> {e.after}: max_lag {e.max_lag} < min_lag"
                )
        for h in self.holds:
            missing = [t for t in h.tasks if t not in known]
            if missing or not h.tasks:
                raise InvalidInputError(f"task graph: hold on {h.resource} names {missing}")
        for t in self.tasks:
            if t.duration < 0:
                raise InvalidInputError(f"task {t.id}: negative duration {t.duration}")
            if t.either_arm and t.arms:
                raise InvalidInputError(f"task {t.id}: either_arm with fixed arms {set(t.arms)}")

    def task(self, task_id: str) -> Task:
        return self.by_id()[task_id]

    def by_id(self) -> dict[str, Task]:
        return {t.id: t for t in self.tasks}

    def orders(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(t.order for t in self.tasks if t.order is not None))

    def resources(self) -> tuple[str, ...]:
        """Every resource named by a task or a hold (arms as ``arm:left``/``arm:right``)."""
        names: set[str] = set()
        for t in self.tasks:
            names |= t.resources | {f"arm:{a}" for a in t.arm_options()}
        names |= {h.resource for h in self.holds}
        return tuple(sorted(names))

    def with_durations(self, durations: Mapping[str, float]) -> TaskGraph:
        """The same graph with some tasks' durations replaced (a measured overrun)."""
        tasks = tuple(
            replace(t, duration=float(durations[t.id])) if t.id in durations else t
            for t in self.tasks
        )
        return replace(self, tasks=tasks)

    @staticmethod
    def merge(graphs: Iterable[TaskGraph]) -> TaskGraph:
        """One graph of several (task ids must be distinct, shared service tasks merged)."""
        tasks: dict[str, Task] = {}
        edges: dict[Edge, None] = {}
        holds: dict[Hold, None] = {}
        capacity: dict[str, int] = {}
        for g in graphs:
            for t in g.tasks:
                tasks.setdefault(t.id, t)
            edges.update(dict.fromkeys(g.edges))
            holds.update(dict.fromkeys(g.holds))
            capacity.update(g.capacity)
        return TaskGraph(tuple(tasks.values()), tuple(edges), tuple(holds), capacity)
