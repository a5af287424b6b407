"""Shared tool-state rules used by the skills' :meth:`SkillParams.apply`."""

from __future__ import annotations

from yori.skills.params.base import StateError
from yori.skills.params.hands import Hands

__all__ = ["require_empty", "require_holding", "require_no_item"]


def require_holding(hands: Hands, arm: str, item: str, field: str) -> None:
    """``arm`` must hold (or wear) ``item``."""
    held = hands.of(arm)
    if item in (held.item, held.tool):
        return
    other = hands.holder_of(item)
    where = f"; the {other} arm has it" if other else "; grasp it first"
    raise StateError(
        f"the {arm} arm does not hold {item!r} (it {held.describe()}){where}", (field,)
    )


def require_no_item(hands: Hands, arm: str, field: str) -> None:
    """``arm`` must not hold an object (it may wear a tool)."""
    held = hands.of(arm)
    if held.item is not None:
        raise StateError(f"the {arm} arm already holds {held.item!r}; release it first", (field,))


def require_empty(hands: Hands, arm: str, field: str) -> None:
    """``arm`` must neither hold an object nor wear a tool."""
    require_no_item(hands, arm, field)
    held = hands.of(arm)
    if held.tool is not None:
        raise StateError(
            f"the {arm} arm wears the {held.tool!r}; add a tool_change to 'none' first", (field,)
        )
