"""``tool_change``: leave the worn tool (at its rack holder or ``at``) and attach another.

Every tool in the kitchen (tongs, squeegee, fry basket, pan, pot) has the tool-changer
interface: a basket is *worn* to carry it, and parked in the fryer with ``tool: none`` and
``at: deep_fryer.basket_mount``. A tool is picked up wherever it was last parked.
"""

from __future__ import annotations

from pydantic import Field

from yori.schemas.world import WorldIndex
from yori.skills.params.base import Arm, FrameRef, StateError, TimedParams, ToolRef
from yori.skills.params.hands import Hands, Holding
from yori.skills.params.rules import require_no_item

__all__ = ["ToolChangeParams"]


class ToolChangeParams(TimedParams):
    """Exchange the end effector at the tool rack; ``tool: none`` leaves the bare latch."""

    skill_name = "tool_change"

    arm: Arm = Field(description="Arm whose tool changes.")
    tool: ToolRef = Field(description="Tool to attach, or 'none'.")
    at: FrameRef | None = Field(
        default=None, description="Where to leave the worn tool; default: its rack holder."
    )

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_no_item(hands, self.arm, "tool")
        if self.at is not None and hands.of(self.arm).tool is None:
            raise StateError(f"the {self.arm} arm wears no tool to leave at {self.at!r}", ("at",))
        target = None if self.tool == "none" else self.tool
        other = hands.holder_of(self.tool) if target else None
        if other is not None and other != self.arm:
            raise StateError(f"the {self.tool!r} is on the {other} arm", ("tool",))
        return hands.set(self.arm, Holding(tool=target))
