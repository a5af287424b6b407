"""Check a schedule against its graph, independently of the solver (every rule it must keep)."""

from __future__ import annotations

from yori.scheduling.graph import TaskGraph
from yori.scheduling.solver import Schedule

__all__ = ["violations"]

_EPS = 1e-6


def violations(graph: TaskGraph, schedule: Schedule, tick: float = 0.1) -> list[str]:
    """Every broken rule: a task shorter than its duration, an edge, a resource used twice at
    once (holds as spans), two tasks facing different ways at once. Empty when valid."""
    out: list[str] = []
    slots = schedule.slots
    by_id = graph.by_id()
    missing = sorted(set(by_id) - set(slots))
    if missing:
        return [f"tasks without a slot: {missing}"]
    for t in graph.tasks:
        s = slots[t.id]
        if s.end - s.start < t.duration - tick - _EPS:
            out.append(f"{t.id}: runs {s.end - s.start:.2f} s < its {t.duration:.2f} s")
    for e in graph.edges:
        gap = slots[e.after].start - slots[e.before].end
        if gap < e.min_lag - _EPS:
            out.append(f"{e.before} -> {e.after}: starts {gap:.2f} s after (min {e.min_lag})")
        if e.max_lag is not None and gap > e.max_lag + tick + _EPS:
            out.append(f"{e.before} -> {e.after}: starts {gap:.2f} s after (max {e.max_lag})")
    for r, items in _occupancy(graph, schedule).items():
        cap = graph.capacity.get(r, 1)
        for n, (s0, e0, who0) in enumerate(items):
            over = [w for s1, e1, w in items[n + 1 :] if s1 < e0 - _EPS and s0 < e1 - _EPS]
            if len(over) >= cap:
                out.append(f"{r}: {who0} overlaps {over}")
    faced = [t for t in graph.tasks if t.facing is not None and t.arm_options()]
    for i, a in enumerate(faced):
        for b in faced[i + 1 :]:
            assert a.facing is not None and b.facing is not None
            sa, sb = slots[a.id], slots[b.id]
            if (
                abs(a.facing - b.facing) > 0.02
                and sa.start < sb.end - _EPS
                and sb.start < sa.end - _EPS
            ):
                out.append(f"waist: {a.id} and {b.id} overlap facing different ways")
    return out


def _occupancy(graph: TaskGraph, schedule: Schedule) -> dict[str, list[tuple[float, float, str]]]:
    slots = schedule.slots
    items: dict[str, list[tuple[float, float, str]]] = {}
    covered: dict[str, set[str]] = {}
    for k, h in enumerate(graph.holds):
        span = (slots[h.tasks[0]].start, slots[h.tasks[-1]].end, f"hold{k}({h.tasks[0]}..)")
        items.setdefault(h.resource, []).append(span)
        covered.setdefault(h.resource, set()).update(h.tasks)
    for t in graph.tasks:
        arms = schedule.arm_of(t)
        for r in (*t.resources, *(f"arm:{a}" for a in arms)):
            if t.id not in covered.get(r, set()):
                items.setdefault(r, []).append((slots[t.id].start, slots[t.id].end, t.id))
    for v in items.values():
        v.sort()
    return items
