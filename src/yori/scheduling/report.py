"""A schedule as text: one line per task in start order, then the figures."""

from __future__ import annotations

from yori.scheduling.graph import TaskGraph
from yori.scheduling.solver import Schedule

__all__ = ["format_schedule", "summary"]


def format_schedule(graph: TaskGraph, schedule: Schedule, *, waits: bool = True) -> str:
    """``start - end  arms  order  task`` per line (``waits=False``: arm tasks only)."""
    by_id = graph.by_id()
    rows = [f"{'start':>8} {'end':>8}  {'arms':<10} {'order':<8} task"]
    for slot in schedule.ordered():
        t = by_id[slot.task]
        if not waits and not t.arm_options():
            continue
        arms = "+".join(schedule.arm_of(t)) or "-"
        what = t.label or t.id
        if t.kind == "wait" or t.kind == "appliance":
            devices = ",".join(sorted(r.split(":", 1)[1] for r in t.resources)) or "-"
            what = f"{what} [{devices}]"
        rows.append(
            f"{slot.start:8.1f} {slot.end:8.1f}  {arms:<10} {t.order or 'service':<8} {what}"
        )
    return "\n".join(rows)


def summary(schedule: Schedule) -> str:
    done = ", ".join(f"{o} {t:.1f} s" for o, t in schedule.completion.items())
    return (
        f"makespan {schedule.makespan:.1f} s ({schedule.status}, gap {100 * schedule.gap:.1f} %), "
        f"waist travel {schedule.travel:.2f} rad, solved in {schedule.solve_time:.2f} s; "
        f"orders done: {done}"
    )
