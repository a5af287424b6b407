"""Online rescheduling: freeze what has started, re-solve the rest within a bounded time.

::

    current = solve(graph)                          # the service so far
    graph2 = TaskGraph.merge([graph, new_order])    # an order arrives at t = now
    update = reschedule(graph2, current, now=95.0)  # started tasks keep their slot

Events it covers (docs/scheduling.md): a new order (a larger graph), a task running over its
duration or an appliance late to temperature (``durations``: the new estimate of a task, started
or not), a failed step retried (its task's new duration, or a new task appended).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, replace

from yori.exceptions import InvalidInputError
from yori.scheduling.graph import TaskGraph
from yori.scheduling.solver import Schedule, Slot, SolveOptions, solve

__all__ = ["RESCHEDULE_OPTIONS", "Rescheduled", "reschedule"]

RESCHEDULE_OPTIONS = SolveOptions(time_limit=0.9, deterministic_limit=1.5, travel=False)
"""The bound of an online re-solve: 0.9 s of wall time, model building included, and 1.5 s of
CP-SAT deterministic time; the makespan only (the waist-travel pass waits for the next full
solve)."""


@dataclass(frozen=True)
class Rescheduled:
    schedule: Schedule
    frozen: tuple[str, ...]
    """The tasks that had started by ``now`` (their start and arm kept)."""
    now: float


def reschedule(
    graph: TaskGraph,
    current: Schedule,
    now: float,
    *,
    durations: Mapping[str, float] | None = None,
    keep: Collection[str] = (),
    options: SolveOptions = RESCHEDULE_OPTIONS,
) -> Rescheduled:
    """Re-solve ``graph`` at time ``now``: tasks of ``current`` that started before ``now`` keep
    their start (and arm), with their new duration if ``durations`` names them; so do the tasks
    named in ``keep`` (an order whose execution has begun); everything else starts at ``now`` or
    later."""
    durations = dict(durations or {})
    unknown = sorted(set(durations) - {t.id for t in graph.tasks})
    if unknown:
        raise InvalidInputError(f"rescheduling: durations for unknown tasks {unknown}")
    if now < 0:
        raise InvalidInputError(f"rescheduling: now = {now} s is before the service started")
    g = graph.with_durations(durations)
    by_id = g.by_id()
    frozen: dict[str, Slot] = {}
    for tid, slot in current.slots.items():
        if tid in by_id and (slot.start < now - 1e-9 or tid in keep):
            length = by_id[tid].duration if tid in durations else slot.end - slot.start
            frozen[tid] = replace(slot, end=slot.start + length)
    schedule = solve(g, options, frozen=frozen, release=now, hint=current)
    return Rescheduled(schedule, tuple(sorted(frozen)), now)
