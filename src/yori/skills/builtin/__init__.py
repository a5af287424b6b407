"""The built-in skills, one module each; registered by name in :data:`SKILLS`."""

from __future__ import annotations

from yori.skills.base import Skill
from yori.skills.builtin.appliance import ApplianceSkill
from yori.skills.builtin.dispense import Dispense
from yori.skills.builtin.grasp import Grasp
from yori.skills.builtin.move import Move
from yori.skills.builtin.pour import Pour
from yori.skills.builtin.receive import Receive
from yori.skills.builtin.release import Release
from yori.skills.builtin.sweep import Sweep
from yori.skills.builtin.tool_change import ToolChange
from yori.skills.builtin.toss import Toss
from yori.skills.builtin.transport import Transport
from yori.skills.builtin.wait import Wait

__all__ = ["SKILLS"]

SKILLS: dict[str, type[Skill]] = {
    cls.name: cls
    for cls in (
        ApplianceSkill,
        Dispense,
        Grasp,
        Move,
        Pour,
        Receive,
        Release,
        Sweep,
        ToolChange,
        Toss,
        Transport,
        Wait,
    )
}
