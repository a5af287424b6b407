"""Render a compiled plan tree: a unicode tree (text), Graphviz DOT, JSON, and time estimates.

The text follows py_trees' display style, one line per plan node, with a symbol for its kind
(``[-]`` sequence, ``/_/`` parallel, ``-->`` skill call), then its label, the skill summary
(:meth:`SkillParams.summary`), the arms and other resource claims, ``file:line:col`` and, when a
time estimate is given, the planned duration (or ``INFEASIBLE`` and why)::

    [-] steps  sequence  recipes/warmup.yaml:9:1  ~3.12 s
    ├── --> preheat fryer  appliance(device=deep_fryer, ...)  claims: appliance deep_fryer  ...
    └── /_/ swap arms  parallel  arms: left, right  recipes/warmup.yaml:13:5  ~0.89 s (waist 0.30 s)
        ├── [-] swap arms.left  sequence ...

:func:`estimate` turns :meth:`Cell.predict` into per-step planned durations (the sum of each
skill's segment durations) and the critical path of the tree: a sequence takes the sum of its
children, a parallel block the waist turn the executor inserts before it plus its longest
branch. ``on_failure`` recovery steps are shown (marked) but not counted.

DOT output is generated here (no Graphviz Python package): one node per plan node
(``n0``, ``n1``, ... in :meth:`PlanNode.walk` order) and one edge per parent/child pair.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

from yori.engine.compiler.plan import Parallel, Plan, PlanNode, Sequence, SkillCall

__all__ = [
    "StepEstimate",
    "TimeEstimate",
    "estimate",
    "node_fields",
    "to_dot",
    "to_json",
    "unicode_tree",
]


@dataclass(frozen=True)
class StepEstimate:
    """The planned duration of one skill call (``None`` when it could not be planned)."""

    seconds: float | None
    error: str | None = None


@dataclass(frozen=True)
class TimeEstimate:
    """Planned durations per skill call and per parallel block's waist turn (by node id)."""

    steps: dict[int, StepEstimate] = field(default_factory=dict)
    waist: dict[int, float] = field(default_factory=dict)

    def step(self, node: PlanNode) -> StepEstimate | None:
        return self.steps.get(id(node))

    def seconds(self, node: PlanNode) -> float:
        """Critical-path planned duration of ``node`` (infeasible steps count as 0)."""
        if isinstance(node, SkillCall):
            est = self.steps.get(id(node))
            return (est.seconds or 0.0) if est is not None else 0.0
        if isinstance(node, Parallel):
            branches = [self.seconds(seq) for _arm, seq in node.branches]
            return self.waist.get(id(node), 0.0) + max(branches, default=0.0)
        return sum(self.seconds(child) for child in node.children())

    def infeasible(self) -> list[int]:
        return [key for key, est in self.steps.items() if est.error is not None]


def estimate(plan: Plan, predicted: Iterable[Any]) -> TimeEstimate:
    """Per-step planned durations from ``Cell.predict()`` (PredictedStep values)."""
    steps: dict[int, StepEstimate] = {}
    waist: dict[int, float] = {}
    parallels = {
        (str(n.pos), f"turn waist for {n.label}"): n
        for n in plan.root.walk()
        if isinstance(n, Parallel)
    }
    for p in predicted:
        seconds = None if p.plan is None else float(sum(s.duration for s in p.plan.segments))
        if p.call.skill == "waist_turn":
            block = parallels.get((str(p.call.pos), p.call.label))
            if block is not None:
                waist[id(block)] = seconds or 0.0
            continue
        steps[id(p.call)] = StepEstimate(seconds, None if p.error is None else str(p.error))
    return TimeEstimate(steps, waist)


# ---------------------------------------------------------------------------------------------
def _kind(node: PlanNode) -> str:
    if isinstance(node, SkillCall):
        return node.skill
    if isinstance(node, Parallel):
        return "parallel"
    if isinstance(node, Sequence) and node.origin:
        return f"use {node.origin}"
    return "sequence"


def _symbol(node: PlanNode) -> str:
    if isinstance(node, SkillCall):
        return "-->"
    return "/_/" if isinstance(node, Parallel) else "[-]"


def _summary(node: PlanNode) -> str:
    if isinstance(node, SkillCall):
        summary = getattr(node.params, "summary", None)
        return summary() if callable(summary) else node.skill
    return ""


def _arms(node: PlanNode) -> tuple[str, ...]:
    if isinstance(node, SkillCall):
        return node.arms
    return tuple(sorted(node.total_claims().arms))


def _claims(node: PlanNode) -> list[str]:
    if not isinstance(node, SkillCall):
        return []
    return [f"{kind} {name}" for kind, name in node.claims.items() if kind != "arm"]


def _policy(node: PlanNode) -> list[str]:
    p = node.policy
    out = []
    if p.retry:
        out.append(f"retry {p.retry}")
    if p.timeout is not None:
        out.append(f"timeout {p.timeout:g} s")
    return out


def _timing(node: PlanNode, times: TimeEstimate | None) -> str:
    if times is None:
        return ""
    if isinstance(node, SkillCall):
        est = times.step(node)
        if est is None:
            return ""
        if est.error is not None:
            return f"INFEASIBLE: {est.error}"
        return f"~{est.seconds:.2f} s"
    text = f"~{times.seconds(node):.2f} s"
    if isinstance(node, Parallel) and node.keep_waist:
        text += " (waist kept)"
    elif isinstance(node, Parallel) and id(node) in times.waist:
        text += f" (waist {times.waist[id(node)]:.2f} s)"
    return text


def node_fields(node: PlanNode, times: TimeEstimate | None = None) -> list[str]:
    """The parts of one display line after the symbol (label, kind, summary, ...)."""
    parts = [node.label, _kind(node)]
    summary = _summary(node)
    if summary:
        parts.append(summary)
    arms = _arms(node)
    if arms:
        parts.append(f"arms: {', '.join(arms)}")
    claims = _claims(node)
    if claims:
        parts.append(f"claims: {', '.join(claims)}")
    parts += _policy(node)
    parts.append(str(node.pos))
    timing = _timing(node, times)
    if timing:
        parts.append(timing)
    return parts


def _children(node: PlanNode) -> list[tuple[PlanNode, bool]]:
    """(child, is on_failure recovery) in :meth:`PlanNode.walk` order."""
    kids = [(c, False) for c in node.children()]
    if node.policy.on_failure is not None:
        kids.append((node.policy.on_failure, True))
    return kids


def _lines(
    node: PlanNode, times: TimeEstimate | None, prefix: str, connector: str, recovery: bool
) -> Iterator[str]:
    mark = "on_failure: " if recovery else ""
    yield f"{prefix}{connector}{mark}{_symbol(node)} " + "  ".join(node_fields(node, times))
    kids = _children(node)
    inner = prefix + ("" if not connector else ("    " if connector == "└── " else "│   "))
    for i, (child, rec) in enumerate(kids):
        last = i == len(kids) - 1
        yield from _lines(child, times, inner, "└── " if last else "├── ", rec)


def unicode_tree(plan: Plan, times: TimeEstimate | None = None) -> str:
    """The plan as a unicode tree, one line per node (see module docstring)."""
    head = f"{plan.name} ({plan.kind}, {plan.source})"
    if times is not None:
        bad = len(times.infeasible())
        head += f": planned {times.seconds(plan.root):.2f} s"
        if bad:
            head += f", {bad} infeasible step{'s' * (bad != 1)}"
    return "\n".join([head, *_lines(plan.root, times, "", "", False)])


# ---------------------------------------------------------------------------------------------
def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def to_dot(plan: Plan, times: TimeEstimate | None = None) -> str:
    """Graphviz DOT text: one node per plan node, one edge per parent/child pair."""
    ids: dict[int, str] = {}
    lines = [
        f'digraph "{_dot_escape(plan.name)}" {{',
        "  rankdir=TB;",
        '  node [shape=box, style="rounded,filled", fillcolor="#ffffff", fontname="Helvetica", fontsize=10];',
        '  edge [color="#555555"];',
    ]
    for node in plan.root.walk():
        ids[id(node)] = f"n{len(ids)}"
    for node in plan.root.walk():
        fields = node_fields(node, times)
        label = "\n".join([f"{fields[0]} [{fields[1]}]", *fields[2:]])
        attrs = [f'label="{_dot_escape(label)}"']
        if isinstance(node, Parallel):
            attrs.append('shape=parallelogram, fillcolor="#e8f0fe"')
        elif not isinstance(node, SkillCall):
            attrs.append('fillcolor="#f3f3f3"')
        est = times.step(node) if times is not None else None
        if est is not None and est.error is not None:
            attrs.append('fillcolor="#f8d0d0", color="#cc0000"')
        lines.append(f"  {ids[id(node)]} [{', '.join(attrs)}];")
    for node in plan.root.walk():
        for child, recovery in _children(node):
            style = ' [style=dashed, label="on_failure"]' if recovery else ""
            lines.append(f"  {ids[id(node)]} -> {ids[id(child)]}{style};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def to_json(plan: Plan, times: TimeEstimate | None = None) -> dict[str, Any]:
    """The tree as JSON-able nested dicts (``children`` in order, ``on_failure`` apart)."""

    def one(node: PlanNode) -> dict[str, Any]:
        out: dict[str, Any] = {
            "kind": _kind(node),
            "label": node.label,
            "pos": str(node.pos),
            "via": [str(v) for v in node.via],
            "arms": list(_arms(node)),
        }
        if isinstance(node, SkillCall):
            out["skill"] = node.skill
            out["summary"] = _summary(node)
            out["claims"] = [{"kind": k, "name": n} for k, n in node.claims.items()]
        if node.policy.retry or node.policy.timeout is not None:
            out["policy"] = {"retry": node.policy.retry, "timeout_s": node.policy.timeout}
        if times is not None:
            est = times.step(node) if isinstance(node, SkillCall) else None
            out["estimate_s"] = times.seconds(node)
            if est is not None:
                out["feasible"] = est.error is None
                if est.error is not None:
                    out["error"] = est.error
            if isinstance(node, Parallel) and id(node) in times.waist:
                out["waist_turn_s"] = times.waist[id(node)]
        out["children"] = [one(c) for c in node.children()]
        if node.policy.on_failure is not None:
            out["on_failure"] = one(node.policy.on_failure)
        return out

    data: dict[str, Any] = {"name": plan.name, "kind": plan.kind, "source": plan.source}
    if times is not None:
        data["estimate_s"] = times.seconds(plan.root)
        data["infeasible_steps"] = len(times.infeasible())
    data["root"] = one(plan.root)
    return data
