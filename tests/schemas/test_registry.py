"""The skill registry shared by validator, JSON Schema export and executor."""

from __future__ import annotations

import pytest

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.skills.params import MoveParams, SkillParams
from yori.skills.registry import REGISTRY, SkillImplementationError, SkillRegistry, SkillSpec

REQUIRED = (
    "transport",
    "grasp",
    "toss",
    "receive",
    "tool_change",
    "appliance",
    "wait",
    "sweep",
    "pour",
    "dispense",
    "move",
)


def test_builtins_registered() -> None:
    assert set(REQUIRED) <= set(REGISTRY.names())
    for spec in REGISTRY:
        assert issubclass(spec.params, SkillParams) and spec.summary
        assert spec.params.model_config.get("extra") in ("forbid", None) or spec.name == "appliance"


def test_unknown_skill_suggests() -> None:
    with pytest.raises(UnknownNameError, match="did you mean 'toss'"):
        REGISTRY.get("tos")


def test_register_refuses_clashes() -> None:
    registry = SkillRegistry((SkillSpec("move", MoveParams, "m"),), entry_points=False)
    with pytest.raises(InvalidInputError):
        registry.register(SkillSpec("move", MoveParams, "again"))
    with pytest.raises(InvalidInputError):
        registry.register(SkillSpec("parallel", MoveParams, "control key"))


def test_claims_and_arms() -> None:
    sweep = REGISTRY.get("sweep").params.model_validate(
        {"pan_arm": "left", "squeegee_arm": "right", "pan": "induction_pan", "squeegee": "squeegee"}
    )
    claims = sweep.claims()
    assert claims.arms == {"left", "right"}
    assert claims.objects == {"induction_pan", "squeegee"}
    dispense = REGISTRY.get("dispense").params.model_validate({"spice": "salt", "amount": "2 g"})
    assert dispense.claims().appliances == {"spice_dispenser"}
    assert dispense.arms() == ()


def test_implementation_is_lazy_and_checked() -> None:
    registry = SkillRegistry(
        (SkillSpec("move", MoveParams, "m", "yori.no_such_module:Move"),), entry_points=False
    )
    with pytest.raises(SkillImplementationError, match=r"cannot import yori\.no_such_module:Move"):
        registry.implementation("move")
