"""The scheduling modifiers of a recipe's steps: ``after:`` names earlier top-level steps,
``hold_max:`` bounds how long a top-level step's result waits (docs/recipes.md, "Steps").

The scheduler's tasks are cut from the top-level steps (docs/scheduling.md), so both belong
there: a nested step carrying one is ``S008``, and so is an ``after:`` name that is not the
name of exactly one earlier top-level step (a later one, an unknown one, one used twice).
"""

from __future__ import annotations

from collections import Counter

from yori.engine.compiler.plan import PlanNode, Sequence
from yori.exceptions import closest
from yori.schemas.diagnostics import Diagnostic

__all__ = ["order_diagnostics"]


def order_diagnostics(root: Sequence) -> list[Diagnostic]:
    """``S008`` for each misplaced or unresolved ``after:`` / ``hold_max:`` (module docstring)."""
    out: list[Diagnostic] = []
    labels = [step.label for step in root.steps]
    for i, step in enumerate(root.steps):
        earlier = Counter(labels[:i])
        for name in step.policy.after:
            problem = _unresolved(name, earlier, labels[i + 1 :], step.label)
            if problem:
                out.append(Diagnostic("S008", problem, step.pos, via=step.via))
        for inner in _nested(step):
            if inner.policy.after or inner.policy.hold_max is not None:
                key = "after" if inner.policy.after else "hold_max"
                out.append(
                    Diagnostic(
                        "S008",
                        f"step {inner.label!r}: {key}: belongs to a top-level step (the "
                        f"scheduler's tasks are the recipe's top-level steps); move it to "
                        f"{step.label!r}",
                        inner.pos,
                        via=inner.via,
                    )
                )
    return out


def _unresolved(name: str, earlier: Counter[str], later: list[str], who: str) -> str:
    """What is wrong with ``after: name`` on step ``who`` ('' when it names one earlier step)."""
    if earlier[name] == 1:
        return ""
    if earlier[name] > 1:
        return (
            f"step {who!r}: after: {name!r} names {earlier[name]} earlier steps; give the one "
            f"meant a name of its own"
        )
    if name in later:
        return (
            f"step {who!r}: after: {name!r} comes later in the file; a step can only follow "
            f"steps before it"
        )
    valid = sorted(n for n, k in earlier.items() if k == 1)
    hint = closest(name, valid)
    did = f" (did you mean {hint!r}?)" if hint else ""
    listed = ", ".join(repr(n) for n in valid) or "none: it is the first step"
    return f"step {who!r}: after: no earlier top-level step is named {name!r}{did}; valid: {listed}"


def _nested(node: PlanNode) -> list[PlanNode]:
    """Every node below ``node`` (recovery steps included), not ``node`` itself."""
    return [n for n in node.walk() if n is not node]
