"""``grasp``: latch or grip an object with impedance control; friction-aware force (seed 4.4)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from yori.schemas.units import Force, Stiffness
from yori.schemas.world import WorldIndex
from yori.skills.params.base import (
    Arm,
    FrameRef,
    ObjectRef,
    StateError,
    TimedParams,
    ToolRef,
)
from yori.skills.params.hands import Hands, Holding
from yori.skills.params.rules import require_no_item

__all__ = ["GraspParams"]


class GraspParams(TimedParams):
    """Approach compliantly, close on ``object`` and hold it."""

    skill_name = "grasp"

    arm: Arm = Field(description="Arm that grasps.")
    object: ObjectRef = Field(description="Object to grasp (tools are worn: tool_change).")
    at: FrameRef | None = Field(default=None, description="Where it is; default: its home frame.")
    tool: ToolRef | None = Field(
        default=None,
        description="Grasp with this worn tool (e.g. tongs); default: the bare latch/gripper.",
    )
    force: Force | Literal["friction_aware"] = Field(
        default="friction_aware",
        description="Grip force, or 'friction_aware' (seed 4.4.1, safety factor below).",
    )
    friction: Annotated[float, Field(gt=0.0, le=2.0)] | Literal["estimate"] = Field(
        default="estimate",
        description=(
            "Friction coefficient the grip law uses: 'estimate' (the shipped estimator on a "
            "rendered view of the object's SMDRA material, seed 4.3; the material's friction "
            "where it names none or nothing can render) or a number."
        ),
    )
    safety_factor: float = Field(default=3.0, ge=1.0, le=10.0, description="Grip safety factor.")
    stiffness: Stiffness | Literal["soft", "medium", "stiff"] = Field(
        default="medium", description="Impedance during approach (N/m or a preset)."
    )

    def apply(self, hands: Hands, world: WorldIndex) -> Hands:
        require_no_item(hands, self.arm, "object")
        other = hands.holder_of(self.object)
        if other is not None:
            raise StateError(f"{self.object!r} is already held by the {other} arm", ("object",))
        worn = hands.of(self.arm).tool
        if self.tool is not None and worn != self.tool:
            raise StateError(
                f"the {self.arm} arm does not wear the {self.tool!r} (it wears "
                f"{worn or 'no tool'}); add a tool_change first",
                ("tool",),
            )
        if self.tool is None and worn is not None:
            raise StateError(
                f"the {self.arm} arm wears the {worn!r} and cannot grasp {self.object!r} with the "
                f"bare gripper; change the tool to 'none' or write 'tool: {worn}'",
                ("object",),
            )
        if self.tool is not None and world.grasping_tools and self.tool not in world.grasping_tools:
            raise StateError(
                f"the {self.tool!r} cannot grasp; grasping tools: "
                f"{', '.join(sorted(world.grasping_tools))}",
                ("tool",),
            )
        return hands.set(self.arm, Holding(tool=worn, item=self.object))

    def picks_up(self) -> str | None:
        return self.object
