"""Static checks on a compiled plan: parallel resource conflicts and tool state.

* **Resources** (C001/C003): the branches of a ``parallel`` step run at the same time, so they
  may not claim the same tool, appliance or object, and a branch may only drive its own arm.
* **Tool state** (C002): walking the plan in execution order from empty hands, every skill's
  :meth:`~yori.skills.params.base.SkillParams.apply` must accept what the arms hold (an arm
  wearing the tongs cannot grasp a plate with the bare gripper; a transport needs the object
  in hand). Parallel branches start from the same state and each keeps its own arm's result;
  ``on_failure`` steps are checked from the state before the failed step; ``retry`` does not
  change the state.
"""

from __future__ import annotations

from collections.abc import Iterator

from yori.engine.compiler.plan import Parallel, Plan, PlanNode, Sequence, SkillCall
from yori.schemas.diagnostics import Diagnostic, Position
from yori.schemas.world import WorldIndex
from yori.skills.params.base import StateError
from yori.skills.params.hands import Hands

__all__ = ["check_resources", "check_tool_state", "static_checks"]


def static_checks(plan: Plan) -> list[Diagnostic]:
    """Every resource and tool-state problem of ``plan``."""
    found = list(check_resources(plan.root))
    if not found and plan.kind == "recipe":  # a motion alone has no known starting state
        found += check_tool_state(plan)
    return found


def _claimers(node: PlanNode) -> Iterator[tuple[str, str, SkillCall]]:
    for call in node.skill_calls():
        for kind, name in call.claims.items():
            if kind != "arm":
                yield kind, name, call


def check_resources(root: PlanNode) -> Iterator[Diagnostic]:
    """C003 for a branch step using another arm, C001 for a resource claimed by two branches."""
    for node in root.walk():
        if not isinstance(node, Parallel):
            continue
        owners: dict[tuple[str, str], tuple[str, SkillCall]] = {}
        for arm, branch in node.branches:
            for call in branch.skill_calls():
                foreign = [a for a in call.arms if a != arm]
                if foreign:
                    yield Diagnostic(
                        "C003",
                        f"{call.skill} in the {arm!r} branch drives the {', '.join(foreign)} arm; "
                        f"move it to that arm's branch or out of the parallel step",
                        call.position_of("arm" if "arm" in call.field_pos else None),
                        via=call.via,
                    )
            seen: set[tuple[str, str]] = set()
            for kind, name, call in _claimers(branch):
                key = (kind, name)
                if key in seen:
                    continue
                seen.add(key)
                if key in owners and owners[key][0] != arm:
                    other_arm, other = owners[key]
                    yield Diagnostic(
                        "C001",
                        f"parallel branches {other_arm!r} and {arm!r} both use {kind} {name!r} "
                        f"(also at {other.pos}); run these steps one after the other",
                        _field_of(call, name),
                        via=call.via,
                    )
                else:
                    owners.setdefault(key, (arm, call))


def _field_of(call: SkillCall, name: str) -> Position:
    for key, value in call.params:
        if value == name and key in call.field_pos:
            return call.field_pos[key]
    return call.pos


def check_tool_state(plan: Plan) -> list[Diagnostic]:
    """C002 for every skill whose preconditions on held tools/objects fail."""
    out: list[Diagnostic] = []
    _walk(plan.root, Hands(), plan.world, out)
    return out


def _walk(node: PlanNode, hands: Hands, world: WorldIndex, out: list[Diagnostic]) -> Hands:
    before = hands
    if isinstance(node, SkillCall):
        try:
            hands = node.params.apply(hands, world)
        except StateError as exc:
            key = exc.field[0] if exc.field else None
            out.append(
                Diagnostic("C002", f"{node.skill}: {exc}", node.position_of(key), via=node.via)
            )
    elif isinstance(node, Parallel):
        result = hands
        for arm, branch in node.branches:
            end = _walk(branch, hands, world, out)
            result = result.set(arm, end.of(arm))
        hands = result
    elif isinstance(node, Sequence):
        for child in node.steps:
            hands = _walk(child, hands, world, out)
    if node.policy.on_failure is not None:
        _walk(node.policy.on_failure, before, world, out)
    return hands
