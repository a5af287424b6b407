"""Parameter models of the built-in skills (pure pydantic; no planning or hardware imports)."""

from __future__ import annotations

from yori.skills.params.appliance import ApplianceParams
from yori.skills.params.base import (
    ApplianceRef,
    Arm,
    Claims,
    FrameRef,
    HoldableRef,
    ObjectRef,
    Problem,
    Ref,
    SkillParams,
    StateError,
    ToolRef,
)
from yori.skills.params.dispense import DispenseParams
from yori.skills.params.grasp import GraspParams
from yori.skills.params.hands import Hands, Holding
from yori.skills.params.move import MoveParams
from yori.skills.params.pour import PourParams
from yori.skills.params.receive import ReceiveParams
from yori.skills.params.release import ReleaseParams
from yori.skills.params.sweep import SweepParams
from yori.skills.params.tool_change import ToolChangeParams
from yori.skills.params.toss import TossParams
from yori.skills.params.transport import TransportParams
from yori.skills.params.wait import WaitParams

__all__ = [
    "ApplianceParams",
    "ApplianceRef",
    "Arm",
    "Claims",
    "DispenseParams",
    "FrameRef",
    "GraspParams",
    "Hands",
    "HoldableRef",
    "Holding",
    "MoveParams",
    "ObjectRef",
    "PourParams",
    "Problem",
    "ReceiveParams",
    "Ref",
    "ReleaseParams",
    "SkillParams",
    "StateError",
    "SweepParams",
    "ToolChangeParams",
    "ToolRef",
    "TossParams",
    "TransportParams",
    "WaitParams",
]
