"""What an author can do when a top-level step's motion is blocked by the other, idle arm.

A step outside a ``parallel`` block turns the waist with its own arm, carrying the other arm
with it as it stands; when that arm is what hits the cell, the step's error says so and what
to do (docs/limitations.md item 4).
"""

from __future__ import annotations

from typing import Any

__all__ = ["idle_arm_hint"]


def idle_arm_hint(ctx: Any, arm: str, hit: Any) -> str:
    """What an author can do when the contact is the other arm's, carried by the waist this
    step turns (a top-level step; docs/limitations.md item 4)."""
    other = "right" if arm == "left" else "left"
    if hit is None or not ctx.with_waist or not hit.robot_geom.startswith(f"{other}_"):
        return ""
    return (
        f"; the {other} arm, idle, is carried into it as the waist turns: move it out of the "
        f"way first (e.g. `move: {{arm: {other}, pose: stow}}`), or put this step in a "
        f"`parallel` block, whose waist turn comes first"
    )
