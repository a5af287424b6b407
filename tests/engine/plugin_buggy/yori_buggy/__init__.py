"""``wobble``: a plugin skill whose planner has a bug (it indexes past a joint vector)."""

from __future__ import annotations

from pydantic import Field

from yori.skills.base import Skill
from yori.skills.params.base import Arm, SkillParams
from yori.skills.registry import SkillSpec


class WobbleParams(SkillParams):
    """Wobble: a plugin skill with a bug."""

    skill_name = "wobble"
    arm: Arm = Field(description="Arm that wobbles.")


class Wobble(Skill):
    name = "wobble"

    def plan(self, ctx, q_start):  # type: ignore[no-untyped-def]
        return q_start[len(q_start) + 3]  # the bug: IndexError


SPEC = SkillSpec("wobble", WobbleParams, "Wobble: a plugin skill with a bug.", "yori_buggy:Wobble")
