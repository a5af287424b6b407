"""Cut a predicted recipe into schedulable units (the tasks of one order, in file order).

Each top-level step of the recipe is a block. A block that drives both arms in parallel stays
one unit. Any other block is cut at its appliance commands and at its ``wait: {until: ...}``
steps: each command is a unit holding its appliance, each wait a unit holding the appliance it
waits on (the arms are free meanwhile), and the skill calls between them (with the waist turn
that starts the block) form motion units. Durations come from the predicted plans; a wait's
from the appliance models (:mod:`yori.scheduling.timing`).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from yori.engine.compiler.plan import Parallel, PlanNode, SkillCall
from yori.engine.compiler.plan import Sequence as PlanSequence
from yori.scheduling.timing import StepTiming

__all__ = ["Unit", "cut_units"]


@dataclass
class Unit:
    """One task of an order before it gets its id (see :func:`cut_units`)."""

    top: int
    """Index of the recipe's top-level step it comes from."""
    kind: str  # motion | appliance | wait | delay
    steps: list[int] = field(default_factory=list)
    """Indices of its predicted steps."""
    label: str = ""
    duration: float = 0.0
    arms: frozenset[str] = frozenset()
    device: str | None = None
    command: str | None = None
    args: tuple[tuple[str, Any], ...] = ()
    condition: str | None = None
    trigger: int | None = None
    """For a wait: the predicted step of the command it waits on."""
    names: frozenset[str] = frozenset()
    """Every kitchen name its calls claim or mention (objects, tools, appliances, frames)."""
    facing: float | None = None
    pos: str = ""


def _entries(node: PlanNode, top: int, branch: str | None) -> Iterator[tuple[int, str | None]]:
    """(top-level index, parallel branch) of each predicted step, in the order predict() plans
    them: a parallel block's waist turn first, then its branches one after the other."""
    if isinstance(node, SkillCall):
        yield top, branch
    elif isinstance(node, Parallel):
        yield top, None
        for arm, seq in node.branches:
            yield from _entries(seq, top, arm)
    elif isinstance(node, PlanSequence):
        for child in node.steps:
            yield from _entries(child, top, branch)


def _mentions(call: SkillCall, world: Any) -> frozenset[str]:
    names = set().union(*(getattr(call.claims, k) for k in ("tools", "appliances", "objects")))
    known = world.frames | world.objects | world.tools | frozenset(world.appliances)
    dumped = call.params.model_dump() if call.params is not None else {}
    for value in dumped.values():
        if isinstance(value, str) and value in known:
            names.add(value)
    return frozenset(names)


def _step_time(k: int, predicted: Sequence[Any], timing: Sequence[StepTiming]) -> float:
    """A step's duration: its plan's, or for a wait on a condition the time it took."""
    step = predicted[k]
    if step.call.skill == "wait" and getattr(step.call.params, "condition", None) is not None:
        return timing[k].end - timing[k].start
    return float(step.plan.duration)


def cut_units(
    root: PlanSequence, predicted: Sequence[Any], timing: Sequence[StepTiming], world: Any
) -> list[Unit]:
    """The units of a recipe, in file order."""
    where = [e for i, node in enumerate(root.steps) for e in _entries(node, i, None)]
    if len(where) != len(predicted):
        raise AssertionError(f"plan walk gave {len(where)} steps, predict() {len(predicted)}")
    units: list[Unit] = []
    for i, node in enumerate(root.steps):
        ks = [k for k, (top, _b) in enumerate(where) if top == i]
        if isinstance(node, Parallel) and len(node.branches) > 1:
            units.append(_parallel_unit(i, node, ks, where, predicted, timing))
        else:
            units.extend(_cut_block(i, node, ks, predicted, timing))
    for u in units:
        _describe(u, predicted, world)
    return [u for u in units if u.steps]


def _parallel_unit(
    i: int,
    node: Parallel,
    ks: list[int],
    where: Sequence[tuple[int, str | None]],
    predicted: Sequence[Any],
    timing: Sequence[StepTiming],
) -> Unit:
    turn = sum(_step_time(k, predicted, timing) for k in ks if where[k][1] is None)
    branch = {
        arm: sum(_step_time(k, predicted, timing) for k in ks if where[k][1] == arm)
        for arm, _seq in node.branches
    }
    return Unit(i, "motion", list(ks), node.label, turn + max(branch.values(), default=0.0))


def _cut_block(
    i: int, node: PlanNode, ks: list[int], predicted: Sequence[Any], timing: Sequence[StepTiming]
) -> list[Unit]:
    out: list[Unit] = []
    run = Unit(i, "motion", label=node.label)
    for k in ks:
        call = predicted[k].call
        cond = getattr(call.params, "condition", None) if call.skill == "wait" else None
        if call.skill != "appliance" and cond is None:
            run.steps.append(k)
            run.duration += _step_time(k, predicted, timing)
            continue
        if run.steps:
            out.append(run)
            run = Unit(i, "motion", label=node.label)
        if call.skill == "appliance":
            p = call.params
            out.append(
                Unit(i, "appliance", [k], call.label, _step_time(k, predicted, timing),
                     device=p.device, command=p.command, args=tuple(sorted(p.args.items())))
            )  # fmt: skip
        else:
            assert cond is not None
            process = timing[k].process
            wait = Unit(i, "wait", [k], f"{call.label}: {cond[0]}.{cond[1]}", device=cond[0])
            wait.condition, wait.trigger = cond[1], timing[k].trigger
            wait.duration = process if process is not None else _step_time(k, predicted, timing)
            out.append(wait)
    if run.steps:
        out.append(run)
    return out


def _describe(u: Unit, predicted: Sequence[Any], world: Any) -> None:
    calls = [predicted[k].call for k in u.steps]
    u.pos = str(calls[0].pos)
    arms: set[str] = set()
    names: set[str] = set()
    for c in calls:
        arms |= set(c.arms)
        names |= _mentions(c, world)
    for k in (u.steps[0] - 1, *u.steps):  # food touched: the container it is in is used too
        state = predicted[k].after if k >= 0 else None
        if state is not None:
            names |= {state.inside[n][0] for n in names & set(state.inside)}
    u.arms = frozenset(arms)
    u.names = frozenset(names)
    if u.device:
        u.names |= {u.device}
    if u.kind == "motion" and not u.arms:
        u.kind = "delay"
    if u.arms:
        after = predicted[u.steps[-1]].after
        u.facing = float(np.asarray(after.q)[0]) if after is not None else None
