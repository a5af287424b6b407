"""What each arm holds: :class:`Holding` per arm in a frozen :class:`Hands` value.

An arm wears at most one tool (from the tool changer; ``None`` = the bare latch/gripper) and
holds at most one object (latched directly, or with a grasping tool such as tongs).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = ["Hands", "Holding"]


@dataclass(frozen=True)
class Holding:
    tool: str | None = None
    item: str | None = None

    def describe(self) -> str:
        parts = []
        if self.tool:
            parts.append(f"wears tool {self.tool!r}")
        if self.item:
            parts.append(f"holds {self.item!r}")
        return " and ".join(parts) or "is empty"


@dataclass(frozen=True)
class Hands:
    left: Holding = Holding()
    right: Holding = Holding()

    def of(self, arm: str) -> Holding:
        return self.left if arm == "left" else self.right

    def set(self, arm: str, holding: Holding) -> Hands:
        return replace(self, **{arm: holding})

    def holder_of(self, item: str) -> str | None:
        """The arm holding or wearing ``item`` (None if no arm has it)."""
        for arm in ("left", "right"):
            held = self.of(arm)
            if item in (held.tool, held.item):
                return arm
        return None
