"""The task graph of a recipe order, and of a service of several orders.

::

    dish = Dish.from_recipe("recipes/steak_frites.yaml")   # compile, predict, time the waits
    graph = service_graph([(dish, "o1"), (dish, "o2")])

Precedence (docs/scheduling.md): the units of one top-level step keep their file order (a
wait's successors wait for it and for what came before it); across steps, a unit follows the
last earlier unit that shares a resource with it -- an arm, a tool, a container, an appliance
(used directly or worked at: ``deep_fryer.drop`` is at the fryer), a food object. A wait starts
when the command it waits on ends (an appliance process), holding that appliance only.

Several orders share the kitchen: arms, tools, containers and appliances are shared; each
order's food is its own. An order holds a shared resource from its first unit using it to its
last (the basket from the fries going in to the basket back on the lift); an arm from a unit
that leaves it loaded or away from its parking pose (``ready``, or ``home`` at the start) to
the unit that parks it again, so every unit starts from the configuration it was planned from.
Appliance set-up at the start of a recipe (``heat``, ``hold``, ``home``) and the waits on it
are shared by the orders of a service, unless the recipe switches that appliance ``off``
before it ends; a trailing ``off`` runs once, after every order.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from yori.exceptions import InfeasibleError, InvalidInputError
from yori.scheduling.graph import ARMS, Edge, Hold, Task, TaskGraph
from yori.scheduling.units import Unit, cut_units

if TYPE_CHECKING:
    from yori.engine.compiler.plan import PlanNode

__all__ = ["Dish", "service_graph"]

_PARK_TOL = 0.02  # rad


@dataclass(frozen=True)
class Dish:
    """A recipe cut into units, with everything an order of it needs (built once per recipe)."""

    name: str
    units: tuple[Unit, ...]
    service: frozenset[int]
    """Indices of the units shared by a service (set-up, its waits, the trailing ``off``)."""
    parked: Mapping[tuple[int, str], bool]
    """(unit, arm) -> the arm is empty and at a parking pose after that unit."""
    tools: frozenset[str]
    containers: frozenset[str]
    appliances: frozenset[str]
    hold_max: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    after: Mapping[int, tuple[int, ...]] = field(default_factory=lambda: MappingProxyType({}))
    """Top-level step -> the earlier top-level steps its ``after:`` names (their indices)."""
    file_order_time: float = 0.0
    """How long one order takes run as today: every step in file order (s, on the models)."""

    @classmethod
    def from_recipe(
        cls, path: str | Path, hold_max: Mapping[str, float] | None = None, strict: bool = True
    ) -> Dish:
        """Compile ``path``, plan it against the predicted world, and time its waits.

        ``hold_max`` maps the name of a top-level step to the most seconds its result may wait
        before the next step that uses it starts (food timing: a seared steak is plated within
        N s), beside (and over) the recipe's own ``hold_max:`` steps; ``strict``: a name the
        recipe does not have is an error (else it is ignored). The recipe's ``after:`` steps
        become edges (:func:`_edges`)."""
        from yori.engine.cell import Cell
        from yori.scheduling.timing import replay

        cell = Cell.from_recipe(path)
        predicted = cell.predict()
        bad = [s for s in predicted if s.plan is None]
        if bad:
            raise InfeasibleError(
                f"{bad[0].call.pos}: {cell.plan.name}: step {bad[0].call.label!r} does not plan: "
                f"{bad[0].error}; validate the recipe first"
            )
        timing = replay(cell.layout, predicted)
        world = cell.plan.world
        units = cut_units(cell.plan.root, predicted, timing, world)
        containers = frozenset(
            c for s in predicted if s.after is not None for c, _ in s.after.inside.values()
        )
        dish = cls(
            name=cell.plan.name,
            units=tuple(units),
            service=frozenset(),
            parked=MappingProxyType(_parked(cell, units, predicted)),
            tools=frozenset(world.tools),
            containers=containers - frozenset(world.tools),
            appliances=frozenset(world.appliances),
            hold_max=MappingProxyType({**_recipe_holds(cell.plan.root), **(hold_max or {})}),
            after=MappingProxyType(_recipe_after(cell.plan.root)),
            file_order_time=timing[-1].end if timing else 0.0,
        )
        unknown = sorted(set(dish.hold_max) - dish.step_names)
        if unknown and strict:
            raise InvalidInputError(
                f"hold_max names steps {unknown} that {dish.name} does not have; its "
                f"top-level steps: {', '.join(sorted(dish.step_names))}"
            )
        return _with_service(dish)

    @property
    def step_names(self) -> frozenset[str]:
        """Names of the tasks' steps (what ``hold_max`` may name)."""
        return frozenset(u.label for u in self.units)

    def resources(self, u: Unit, order: str, places: bool = True) -> frozenset[str]:
        """The resources unit ``u`` holds in ``order`` (arms are not among them); without
        ``places``, only those it uses directly (not an appliance it merely works at)."""
        out = set()
        for name in u.names:
            head = name.split(".", 1)[0]
            if name in self.tools:
                out.add(f"tool:{name}")
            elif name in self.containers:
                out.add(f"container:{name}")
            elif name in self.appliances:
                out.add(f"appliance:{name}")
            elif head in self.appliances and places:
                out.add(f"appliance:{head}")  # a frame of an appliance: working at it
            elif "." not in name:
                out.add(f"object:{order}/{name}")  # this order's food
        return frozenset(out)

    @property
    def switched_off(self) -> frozenset[str]:
        """Appliances this dish switches ``off`` while it cooks (their set-up is per order)."""
        return _switched_off(self.units)

    def order(self, order: str, switched_off: frozenset[str] = frozenset()) -> TaskGraph:
        """The task graph of one order of this dish (service units with shared ids);
        ``switched_off``: appliances another dish of the service switches off mid-recipe, whose
        set-up cannot be shared either."""
        dish = _with_service(self, switched_off) if switched_off - self.switched_off else self
        return _order_graph(dish, order)


def service_graph(orders: Iterable[tuple[Dish, str]]) -> TaskGraph:
    """One graph for several ``(dish, order id)`` (their shared set-up and ``off`` merged)."""
    orders = list(orders)
    off = frozenset().union(*(d.switched_off for d, _ in orders))
    return TaskGraph.merge(d.order(o, off) for d, o in orders)


def _parked(
    cell: Any, units: Sequence[Unit], predicted: Sequence[Any]
) -> dict[tuple[int, str], bool]:
    from yori.skills.primitives import NAMED_POSES

    poses = [np.asarray(NAMED_POSES["ready"]), np.asarray(NAMED_POSES["home"])]
    out = {}
    for i, u in enumerate(units):
        after = predicted[u.steps[-1]].after
        for arm in ARMS:
            if after is None:
                out[i, arm] = False
                continue
            idx = list(cell.robot.description.chain_indices(arm))[1:]
            q = np.asarray(after.q)[idx]
            empty = arm not in after.held and arm not in after.tool
            out[i, arm] = empty and any(np.max(np.abs(q - p)) < _PARK_TOL for p in poses)
    return out


def _arm_span(units: Sequence[Unit]) -> tuple[int, int]:
    arm_units = [i for i, u in enumerate(units) if u.arms]
    return (arm_units[0], arm_units[-1]) if arm_units else (len(units), -1)


def _switched_off(units: Sequence[Unit]) -> frozenset[str]:
    first, last = _arm_span(units)
    return frozenset(
        u.device
        for i, u in enumerate(units)
        if u.command == "off" and first <= i <= last and u.device is not None
    )


def _with_service(dish: Dish, also_off: frozenset[str] = frozenset()) -> Dish:
    """Which units a service shares: the leading appliance commands (unless some dish switches
    that appliance off mid-recipe), the waits on them, and the trailing ``off`` commands."""
    units = dish.units
    first, last = _arm_span(units)
    switched_off = _switched_off(units) | also_off
    service = set()
    for i, u in enumerate(units):
        if (u.kind == "appliance" and i < first and u.device not in switched_off) or (
            u.kind == "appliance" and i > last and u.command == "off"
        ):
            service.add(i)
    for i, u in enumerate(units):  # waits on a shared set-up command are shared too
        if u.kind == "wait" and u.trigger is not None:
            t = _unit_of_step(units, u.trigger)
            if t in service and units[t].device == u.device:
                service.add(i)
    return Dish(**{**dish.__dict__, "service": frozenset(service)})


def _unit_of_step(units: Sequence[Unit], k: int) -> int:
    return next(i for i, u in enumerate(units) if k in u.steps)


def _task_id(dish: Dish, i: int, order: str) -> str:
    u = dish.units[i]
    if i in dish.service and u.kind == "wait" and u.trigger is not None:
        return f"{_task_id(dish, _unit_of_step(dish.units, u.trigger), order)}/{u.condition}"
    if i in dish.service:  # one per appliance and command: the first order's arguments win
        return f"service/{u.device}.{u.command or u.condition}"
    return f"{order}/{dish.name}/{i:02d}"


def _order_graph(dish: Dish, order: str) -> TaskGraph:
    if not order or "/" in order:
        raise InvalidInputError(f"order id {order!r}: give a non-empty name without '/'")
    units = dish.units
    ids = [_task_id(dish, i, order) for i in range(len(units))]
    res = [dish.resources(u, order) for u in units]
    _drop_waits_crossed(units, res)
    tasks = tuple(
        Task(
            id=ids[i],
            duration=u.duration,
            order=None if i in dish.service else order,
            label=u.label,
            kind=u.kind,
            arms=u.arms,
            resources=res[i],
            facing=u.facing,
            places=tuple(sorted(n for n in u.names if "." in n)),
            pos=u.pos,
        )
        for i, u in enumerate(units)
    )
    edges = _edges(dish, ids, res)
    direct = [dish.resources(u, order, places=False) & res[i] for i, u in enumerate(units)]
    holds = _holds(dish, ids, res, direct)
    return TaskGraph(tasks, tuple(edges), tuple(holds))


def _drop_waits_crossed(units: Sequence[Unit], res: list[frozenset[str]]) -> None:
    """A wait holds its appliance from its command on; if the recipe uses that appliance in
    between (in file order), the wait does not hold it (it could not start on time)."""
    for i, u in enumerate(units):
        if u.kind != "wait" or u.trigger is None:
            continue
        t = _unit_of_step(units, u.trigger)
        key = f"appliance:{u.device}"
        if any(key in res[j] for j in range(t + 1, i)):
            res[i] = res[i] - {key}


def _edges(dish: Dish, ids: Sequence[str], res: Sequence[frozenset[str]]) -> list[Edge]:
    units = dish.units
    edges: dict[tuple[str, str], Edge] = {}

    def add(a: int, b: int, lo: float = 0.0, hi: float | None = None) -> None:
        if a != b and (ids[a], ids[b]) not in edges:
            edges[ids[a], ids[b]] = Edge(ids[a], ids[b], lo, hi)

    last: dict[str, list[int]] = {}  # resource -> the units the next user must follow
    block_prev: dict[int, int] = {}  # top-level step -> its last non-wait unit
    block_waits: dict[int, list[int]] = {}
    prev_any = None
    for i, u in enumerate(units):
        keys = res[i] | {f"arm:{a}" for a in u.arms}
        if u.kind == "wait" and u.trigger is not None:
            add(_unit_of_step(units, u.trigger), i, 0.0, 0.0)  # the process starts on command
            block_waits.setdefault(u.top, []).append(i)
            for k in keys | {f"appliance:{u.device}"}:  # runs beside other users: one more
                last[k] = [*last.get(k, []), i]
            prev_any = i
            continue
        for k in keys:
            for j in last.get(k, []):
                add(j, i)
        if u.top in block_prev:
            add(block_prev[u.top], i)
        for w in block_waits.pop(u.top, []):
            add(w, i)
        block_prev[u.top] = i
        if u.kind == "delay" and prev_any is not None:
            add(prev_any, i)
        if prev_any is not None and units[prev_any].kind == "delay":
            add(prev_any, i)
        for k in keys:
            last[k] = [i]
        prev_any = i
    for top, befores in dish.after.items():  # the recipe's after: its first unit follows
        first = min((i for i, u in enumerate(units) if u.top == top), default=None)
        for b in befores:
            end = max((j for j, u in enumerate(units) if u.top == b), default=None)
            if first is not None and end is not None:
                add(end, first)
    _hold_max(dish, ids, edges)
    return list(edges.values())


def _recipe_holds(root: PlanNode) -> dict[str, float]:
    """The ``hold_max:`` of the recipe's top-level steps, by name."""
    return {
        s.label: float(s.policy.hold_max) for s in root.children() if s.policy.hold_max is not None
    }


def _recipe_after(root: PlanNode) -> dict[int, tuple[int, ...]]:
    """Top-level step -> the earlier top-level steps its ``after:`` names (the compiler
    checked each names exactly one earlier step)."""
    steps = root.children()
    index = {s.label: i for i, s in reversed(list(enumerate(steps)))}
    return {
        i: tuple(index[n] for n in s.policy.after if n in index)
        for i, s in enumerate(steps)
        if s.policy.after
    }


def _hold_max(dish: Dish, ids: Sequence[str], edges: dict[tuple[str, str], Edge]) -> None:
    """``hold_max``: the successors of a named step start at most N s after it ends."""
    for i, u in enumerate(dish.units):
        limit = dish.hold_max.get(u.label)
        if limit is None:
            continue
        for key, e in list(edges.items()):
            if e.before == ids[i] and e.max_lag is None:
                edges[key] = Edge(e.before, e.after, e.min_lag, float(limit))


def _holds(
    dish: Dish,
    ids: Sequence[str],
    res: Sequence[frozenset[str]],
    direct: Sequence[frozenset[str]],
) -> list[Hold]:
    """An order holds a shared resource it uses directly (a command, a wait, a claim) from its
    first use of it to its last, working at it included (the trolley from the fries going on
    the plate to the trolley moving on); an arm from loading it to parking it."""
    units, own = dish.units, [i for i in range(len(dish.units)) if i not in dish.service]
    holds: list[Hold] = []
    shared = sorted({r for i in own for r in direct[i] if not r.startswith("object:")})
    for r in shared:
        members = [i for i in own if r in res[i]]
        if len(members) > 1:
            holds.append(Hold(r, tuple(ids[i] for i in members)))
    for arm in ARMS:
        chain: list[int] = []
        for i in own:
            if arm not in units[i].arms:
                continue
            chain.append(i)
            if dish.parked[i, arm]:
                if len(chain) > 1:
                    holds.append(Hold(f"arm:{arm}", tuple(ids[j] for j in chain)))
                chain = []
        if len(chain) > 1:
            holds.append(Hold(f"arm:{arm}", tuple(ids[j] for j in chain)))
    return holds
